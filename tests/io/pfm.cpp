#include <btfx/io/pfm.hpp>

#include "../test_support.hpp"
#include "image_samples.hpp"

#include <catch2/catch.hpp>

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <initializer_list>
#include <limits>
#include <string>
#include <vector>

using btfx::errc;
using btfx::index_t;
using btfx_test::data_path;
using io_test::header_then;
using io_test::is_error;

namespace {
std::uint32_t bits_of(float v) {
  std::uint32_t b;
  std::memcpy(&b, &v, sizeof b);
  return b;
}
/// Floats as bytes, least (little-endian) or most significant byte first.
std::vector<unsigned char> float_bytes(std::initializer_list<float> values, bool little) {
  std::vector<unsigned char> out;
  for (float v : values)
    for (int i = 0; i < 4; ++i) {
      const int shift = 8 * (little ? i : 3 - i);
      out.push_back(static_cast<unsigned char>((bits_of(v) >> shift) & 0xffu));
    }
  return out;
}
float le_float_at(const std::vector<unsigned char>& bytes, std::size_t at) {
  std::uint32_t b = 0;
  for (int i = 3; i >= 0; --i) b = (b << 8) | bytes[at + std::size_t(i)];
  float v;
  std::memcpy(&v, &b, sizeof v);
  return v;
}
/// Pixel (x, y, c) = (x + 10·y + 100·c)·0.37 − 5: negative, non-dyadic, and different under any flip.
btfx::image<float> pfm_sample(index_t w, index_t h, index_t channels) {
  btfx::image<float> img(w, h, channels);
  for (index_t c = 0; c < channels; ++c)
    for (index_t y = 0; y < h; ++y)
      for (index_t x = 0; x < w; ++x) img(x, y, c) = float(double(x + 10 * y + 100 * c) * 0.37 - 5.0);
  return img;
}
index_t bit_mismatches(const btfx::image<float>& a, const btfx::image<float>& b) {
  REQUIRE(a.width() == b.width());
  REQUIRE(a.height() == b.height());
  REQUIRE(a.channels() == b.channels());
  index_t bad = 0;
  for (index_t c = 0; c < a.channels(); ++c)
    for (index_t t = 0; t < a.texels(); ++t) bad += bits_of(a.planes()(t, c)) != bits_of(b.planes()(t, c));
  return bad;
}
}  // namespace

TEST_CASE("PFM round trips are bit-exact for 1 and 3 channels", "[io][image][pfm]") {
  for (index_t c : {1, 3}) {
    INFO(c << " channel(s)");
    auto img = pfm_sample(7, 5, c);
    img(0, 0, 0) = 1e-40f;  // subnormal
    img(1, 0, 0) = -0.0f;
    img(2, 0, 0) = 3e38f;
    const std::string path = data_path("io_pfm_c" + std::to_string(c) + ".pfm");
    btfx::write_pfm(img, path);
    CHECK(bit_mismatches(btfx::read_pfm(path), img) == 0);
  }
}

TEST_CASE("PFM keeps infinities and NaN as stored", "[io][image][pfm]") {
  btfx::image<float> img = pfm_sample(3, 2, 1);
  {
    btfx_test::fp_traps_off guard;
    img(1, 0, 0) = std::numeric_limits<float>::infinity();
    img(2, 1, 0) = std::numeric_limits<float>::quiet_NaN();
  }
  const std::string path = data_path("io_pfm_nonfinite.pfm");
  btfx::write_pfm(img, path);
  const auto back = btfx::read_pfm(path);
  CHECK(std::isinf(back(1, 0, 0)));
  CHECK(std::isnan(back(2, 1, 0)));
  CHECK(bit_mismatches(back, img) == 0);
}

TEST_CASE("a written PFM is little-endian with its bottom row stored first", "[io][image][pfm]") {
  const auto img = pfm_sample(7, 5, 3);
  const std::string path = data_path("io_pfm_layout.pfm");
  btfx::write_pfm(img, path);
  const auto bytes = io_test::file_bytes(path);
  const std::string header = "PF\n7 5\n-1.0\n";
  REQUIRE(bytes.size() == header.size() + 7 * 5 * 3 * 4);
  CHECK(std::string(bytes.begin(), bytes.begin() + std::ptrdiff_t(header.size())) == header);
  const auto stored = [&](index_t i) { return le_float_at(bytes, header.size() + 4 * std::size_t(i)); };
  CHECK(stored(0) == img(0, 4, 0));              // first stored pixel: bottom-left, red
  CHECK(stored(2) == img(0, 4, 2));              // its blue
  CHECK(stored(3) == img(1, 4, 0));              // next pixel of the bottom row
  CHECK(stored(21) == img(0, 3, 0));             // second stored row is image row 3
  CHECK(stored(7 * 5 * 3 - 1) == img(6, 0, 2));  // last stored: top-right, blue
}

TEST_CASE("a hand-made little-endian PFM reads pixel by pixel", "[io][image][pfm]") {
  const std::string path = data_path("io_pfm_hand.pfm");
  io_test::write_bytes(path, header_then("PF\n2 1\n-1.0\n", float_bytes({1.f, 2.f, 3.f, -4.5f, 0.25f, 1e10f}, true)));
  auto img = btfx::read_pfm(path);
  REQUIRE((img.width() == 2 && img.height() == 1 && img.channels() == 3));
  CHECK(img(0, 0, 0) == 1.f);
  CHECK(img(0, 0, 1) == 2.f);
  CHECK(img(0, 0, 2) == 3.f);
  CHECK(img(1, 0, 0) == -4.5f);
  CHECK(img(1, 0, 1) == 0.25f);
  CHECK(img(1, 0, 2) == 1e10f);

  // Two rows: the first stored row is the bottom one (image row 1; row 0 is the top).
  io_test::write_bytes(path,
                       header_then("PF\n2 2\n-1.0\n", float_bytes({1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12}, true)));
  img = btfx::read_pfm(path);
  REQUIRE((img.width() == 2 && img.height() == 2 && img.channels() == 3));
  for (index_t c = 0; c < 3; ++c) {
    CHECK(img(0, 1, c) == float(1 + c));
    CHECK(img(1, 1, c) == float(4 + c));
    CHECK(img(0, 0, c) == float(7 + c));
    CHECK(img(1, 0, c) == float(10 + c));
  }
}

TEST_CASE("a big-endian gray PFM reads, and |scale| ≠ 1 scales the values", "[io][image][pfm]") {
  const std::string path = data_path("io_pfm_be.pfm");
  io_test::write_bytes(path, header_then("Pf\n1 3\n1.0\n", float_bytes({1.5f, -2.f, 1e-3f}, false)));
  auto img = btfx::read_pfm(path);
  REQUIRE((img.width() == 1 && img.height() == 3 && img.channels() == 1));
  CHECK(img(0, 2, 0) == 1.5f);
  CHECK(img(0, 1, 0) == -2.f);
  CHECK(img(0, 0, 0) == 1e-3f);
  io_test::write_bytes(path, header_then("Pf\n1 1\n-2.5\n", float_bytes({1.5f}, true)));
  CHECK(btfx::read_pfm(path)(0, 0, 0) == 3.75f);
}

TEST_CASE("reading a missing, truncated or corrupt PFM throws a btfx::error naming the problem", "[io][image][pfm]") {
  const std::string missing = data_path("io_pfm_missing.pfm");
  std::remove(missing.c_str());
  CHECK_THROWS_MATCHES(btfx::read_pfm(missing), btfx::error, is_error(errc::io, {"cannot open", "io_pfm_missing.pfm"}));

  const std::string good = data_path("io_pfm_good.pfm"), cut = data_path("io_pfm_cut.pfm");
  btfx::write_pfm(pfm_sample(7, 5, 3), good);
  const auto bytes = io_test::file_bytes(good);
  const std::size_t header = std::string("PF\n7 5\n-1.0\n").size();
  for (std::size_t n : {std::size_t(0), std::size_t(1), std::size_t(3), std::size_t(5), std::size_t(8), header - 1,
                        header, header + 3, bytes.size() / 2, bytes.size() - 1}) {
    INFO("cut after " << n << " of " << bytes.size() << " bytes");
    io_test::write_bytes(cut, std::vector<unsigned char>(bytes.begin(), bytes.begin() + std::ptrdiff_t(n)));
    CHECK_THROWS_MATCHES(btfx::read_pfm(cut), btfx::error,
                         is_error(errc::format, {"io_pfm_cut.pfm", n < 2 ? "not a PFM" : "truncated"}));
  }

  const std::string path = data_path("io_pfm_bad.pfm");
  const auto few = float_bytes({1, 2}, true);
  const auto rejects = [&](const std::string& head, std::vector<std::string> parts) {
    INFO("header " << head);
    io_test::write_bytes(path, header_then(head, few));
    parts.push_back("io_pfm_bad.pfm");
    CHECK_THROWS_MATCHES(btfx::read_pfm(path), btfx::error, is_error(errc::format, parts));
  };
  rejects("PF\n100000 100000\n-1.0\n", {"100000x100000", "truncated or corrupt"});
  rejects("Pf\n2 0\n-1.0\n", {"2x0", "at least 1"});
  rejects("PX\n1 1\n-1.0\n", {"not a PFM"});
  rejects("PF4\n1 1\n-1.0\n", {"magic number must be followed by whitespace"});
  rejects("Pf\n1 1\n0\n", {"scale 0 is invalid"});
  rejects("Pf\n1 1\nnan\n", {"scale nan is invalid"});
  rejects("Pf\n1 1\nminus-one\n", {"scale 'minus-one' is not a number"});
  io_test::write_bytes(path, header_then("Pf\n1 1\n-1e30\n", float_bytes({1e20f}, true)));
  CHECK_THROWS_MATCHES(btfx::read_pfm(path), btfx::error,
                       is_error(errc::format, {"pixel (0, 0) channel 0 times the scale 1e+30 overflows a float"}));
}

TEST_CASE("writing a PFM rejects channel counts other than 1 and 3", "[io][image][pfm]") {
  const std::string path = data_path("io_pfm_rejected.pfm");
  std::remove(path.c_str());
  CHECK_THROWS_MATCHES(
      btfx::write_pfm(pfm_sample(3, 3, 2), path), btfx::error,
      is_error(errc::invalid_argument, {"io_pfm_rejected.pfm", "PFM stores 1, 3 channel(s)", "has 2"}));
  CHECK_THROWS_MATCHES(btfx::write_pfm(btfx::image<float>(3, 0, 1), path), btfx::error,
                       is_error(errc::invalid_argument, {"empty"}));
  CHECK_FALSE(std::filesystem::exists(path));
}
