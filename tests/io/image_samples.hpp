#pragma once
// Test images for the image I/O tests: every pixel and channel has its own integer code, so a flipped row
// order, a mirrored row, a channel swap or a byte-order mistake changes what is read back.
#include <btfx/core/error.hpp>
#include <btfx/core/image.hpp>

#include <catch2/catch.hpp>

#include <cmath>
#include <fstream>
#include <iterator>
#include <string>
#include <utility>
#include <vector>

namespace io_test {

using btfx::index_t;

/// The code of pixel (x, y) channel c: x + 10·y + 50·c (≤ 199 for 10×5×4, so it fits in 8 bits).
inline unsigned code(index_t x, index_t y, index_t c) { return unsigned(x + 10 * y + 50 * c); }

/// An image whose pixel (x, y, c) is code·step / maxval: exact in an integer file of that maxval.
inline btfx::image<float> coded_image(index_t w, index_t h, index_t channels, double maxval, unsigned step = 1) {
  btfx::image<float> img(w, h, channels);
  for (index_t c = 0; c < channels; ++c)
    for (index_t y = 0; y < h; ++y)
      for (index_t x = 0; x < w; ++x) img(x, y, c) = float(double(code(x, y, c) * step) / maxval);
  return img;
}

/// How many samples of `img` differ from `coded_image(…, maxval, step)` by more than 1/(4·maxval); the size must match.
inline index_t code_mismatches(const btfx::image<float>& img, index_t w, index_t h, index_t channels, double maxval,
                               unsigned step = 1) {
  REQUIRE(img.width() == w);
  REQUIRE(img.height() == h);
  REQUIRE(img.channels() == channels);
  index_t bad = 0;
  for (index_t c = 0; c < channels; ++c)
    for (index_t y = 0; y < h; ++y)
      for (index_t x = 0; x < w; ++x) {
        const double expected = double(code(x, y, c) * step) / maxval;
        const double v = double(img(x, y, c));  // screen NaN first: the comparison would trap
        if (!std::isfinite(v) || !(std::abs(v - expected) <= 0.25 / maxval)) {
          if (bad == 0)
            UNSCOPED_INFO("first mismatch at (" << x << ", " << y << ", " << c << "): " << img(x, y, c)
                                                << " instead of " << expected);
          ++bad;
        }
      }
  return bad;
}

/// Matches a `btfx::error` with code `code` whose message contains each of `parts` (Catch's Contains).
class error_matcher : public Catch::MatcherBase<btfx::error> {
 public:
  error_matcher(btfx::errc code, std::vector<std::string> parts) : code_(code), parts_(std::move(parts)) {}
  bool match(const btfx::error& e) const override {
    seen_ = std::string(btfx::to_string(e.code())) + ": " + e.what();
    if (e.code() != code_) return false;
    for (const std::string& p : parts_)
      if (!Catch::Matchers::Contains(p).match(e.what())) return false;
    return true;
  }
  std::string describe() const override {
    std::string d = std::string("is a btfx::error (") + btfx::to_string(code_) + ") containing";
    for (const std::string& p : parts_) d += " \"" + p + "\"";
    return d + "; got " + seen_;
  }

 private:
  btfx::errc code_;
  std::vector<std::string> parts_;
  mutable std::string seen_;
};
inline error_matcher is_error(btfx::errc code, std::vector<std::string> parts) { return {code, std::move(parts)}; }

inline std::vector<unsigned char> file_bytes(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

inline void write_bytes(const std::string& path, const std::vector<unsigned char>& bytes) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out.write(reinterpret_cast<const char*>(bytes.data()), std::streamsize(bytes.size()));
  REQUIRE(out.good());
}

/// The header text followed by raw bytes.
inline std::vector<unsigned char> header_then(const std::string& header, const std::vector<unsigned char>& body) {
  std::vector<unsigned char> bytes(header.begin(), header.end());
  bytes.insert(bytes.end(), body.begin(), body.end());
  return bytes;
}

/// `img` binned by b as `read_binned_image` defines it (the mean of b × b blocks, partial ones dropped).
inline btfx::image<float> binned(const btfx::image<float>& img, index_t b) {
  btfx::image<float> out(img.width() / b, img.height() / b, img.channels());
  for (index_t y = 0; y < out.height(); ++y)
    for (index_t c = 0; c < img.channels(); ++c)
      for (index_t x = 0; x < out.width(); ++x) {
        double sum = 0;
        for (index_t yy = y * b; yy < (y + 1) * b; ++yy)
          for (index_t xx = x * b; xx < (x + 1) * b; ++xx) sum += double(img(xx, yy, c));
        out(x, y, c) = float(sum * (1.0 / double(b * b)));
      }
  return out;
}

}  // namespace io_test
