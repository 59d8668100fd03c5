// read_image_rows and read_image_shape (io/image_file.hpp): the rows of a file without the whole image, equal to
// read_image's rows for every format, depth and PNG colour type (palette, low bit depths, transparency,
// interlacing), and clear errors for bad ranges and files damaged within the rows read.

#include <btfx/io/image_io.hpp>

#include <png.h>

#include "../test_support.hpp"
#include "image_samples.hpp"

#include <catch2/catch.hpp>

#include <csetjmp>
#include <cstdint>
#include <cstdio>
#include <string>
#include <vector>

using btfx::errc;
using btfx::index_t;
using btfx_test::data_path;
using io_test::coded_image;
using io_test::is_error;

namespace {
/// How a PNG written by `write_png_raw` stores its pixels.
struct png_kind {
  int depth, colour_type;
  bool interlaced = false, transparency = false;
};

/// Writes a w × h PNG of `kind` with libpng's own writer, each sample a code that varies with x, y and the channel.
bool write_png_raw(const std::string& path, int w, int h, const png_kind& kind) {
  std::FILE* f = std::fopen(path.c_str(), "wb");
  if (!f) return false;
  png_structp png = png_create_write_struct(PNG_LIBPNG_VER_STRING, nullptr, nullptr, nullptr);
  png_infop info = png_create_info_struct(png);
  const int samples = kind.colour_type == PNG_COLOR_TYPE_RGB          ? 3
                      : kind.colour_type == PNG_COLOR_TYPE_RGB_ALPHA  ? 4
                      : kind.colour_type == PNG_COLOR_TYPE_GRAY_ALPHA ? 2
                                                                      : 1;
  const int bytes_per_row = (w * samples * kind.depth + 7) / 8;
  std::vector<unsigned char> pixels(std::size_t(bytes_per_row * h), 0);
  const unsigned top = (1u << kind.depth) - 1;
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x)
      for (int c = 0; c < samples; ++c) {
        const unsigned v = unsigned(x * 7 + y * 13 + c * 5) * (kind.depth == 16 ? 251u : 1u) % (top + 1);
        const int i = (x * samples + c);
        unsigned char* row = &pixels[std::size_t(y * bytes_per_row)];
        if (kind.depth == 16) row[2 * i] = (unsigned char)(v >> 8), row[2 * i + 1] = (unsigned char)v;
        else if (kind.depth == 8) row[i] = (unsigned char)v;
        else row[i * kind.depth / 8] |= (unsigned char)(v << (8 - kind.depth - (i * kind.depth) % 8));
      }
  std::vector<png_bytep> rows(static_cast<std::size_t>(h));
  for (int y = 0; y < h; ++y) rows[std::size_t(y)] = &pixels[std::size_t(y * bytes_per_row)];
  if (setjmp(png_jmpbuf(png))) {
    png_destroy_write_struct(&png, &info);
    std::fclose(f);
    return false;
  }
  png_init_io(png, f);
  png_set_IHDR(png, info, png_uint_32(w), png_uint_32(h), kind.depth, kind.colour_type,
               kind.interlaced ? PNG_INTERLACE_ADAM7 : PNG_INTERLACE_NONE, PNG_COMPRESSION_TYPE_DEFAULT,
               PNG_FILTER_TYPE_DEFAULT);
  png_color palette[16];
  png_byte alpha[16];
  for (int i = 0; i < 16; ++i) {
    palette[i] = {png_byte(16 * i), png_byte(255 - 9 * i), png_byte(i * i)};
    alpha[i] = png_byte(255 - 15 * i);
  }
  if (kind.colour_type == PNG_COLOR_TYPE_PALETTE) png_set_PLTE(png, info, palette, 1 << kind.depth);
  png_color_16 transparent{};
  transparent.gray = png_uint_16(top / 3), transparent.red = 1, transparent.green = 2, transparent.blue = 3;
  if (kind.transparency)
    png_set_tRNS(png, info, alpha, kind.colour_type == PNG_COLOR_TYPE_PALETTE ? 1 << kind.depth : 0, &transparent);
  png_write_info(png, info);
  png_write_image(png, rows.data());
  png_write_end(png, info);
  png_destroy_write_struct(&png, &info);
  return std::fclose(f) == 0;
}

/// Rows [y0, y1) of `whole`.
btfx::image<float> rows_of(const btfx::image<float>& whole, index_t y0, index_t y1) {
  btfx::image<float> out(whole.width(), y1 - y0, whole.channels());
  for (index_t y = y0; y < y1; ++y)
    for (index_t x = 0; x < whole.width(); ++x)
      for (index_t c = 0; c < whole.channels(); ++c) out(x, y - y0, c) = whole(x, y, c);
  return out;
}

/// read_image_shape and read_image_rows of `path` against read_image, for several row ranges.
void check_rows_match(const std::string& path) {
  const btfx::image<float> whole = btfx::read_image(path);
  const btfx::image_shape shape = btfx::read_image_shape(path);
  CHECK(shape.width == whole.width());
  CHECK(shape.height == whole.height());
  CHECK(shape.channels == whole.channels());
  const index_t h = whole.height();
  for (const auto& [y0, y1] : {std::pair<index_t, index_t>{0, h}, {0, 1}, {h - 1, h}, {2, 5}, {h / 2, h}}) {
    INFO(path << " rows " << y0 << " to " << y1);
    const btfx::image<float> part = btfx::read_image_rows(path, y0, y1);
    REQUIRE(part.width() == whole.width());
    REQUIRE(part.height() == y1 - y0);
    REQUIRE(part.channels() == whole.channels());
    CHECK(part.planes() == rows_of(whole, y0, y1).planes());  // bit for bit
  }
}
}  // namespace

TEST_CASE("read_image_rows gives read_image's rows of PNG files of every colour type, depth and interlacing",
          "[io][image][png][rows]") {
  struct named {
    const char* name;
    png_kind kind;
  };
  const named kinds[] = {
      {"gray1", {1, PNG_COLOR_TYPE_GRAY}},
      {"gray2_trns", {2, PNG_COLOR_TYPE_GRAY, false, true}},
      {"gray4", {4, PNG_COLOR_TYPE_GRAY}},
      {"gray8", {8, PNG_COLOR_TYPE_GRAY}},
      {"gray16_trns", {16, PNG_COLOR_TYPE_GRAY, false, true}},
      {"graya8", {8, PNG_COLOR_TYPE_GRAY_ALPHA}},
      {"graya16", {16, PNG_COLOR_TYPE_GRAY_ALPHA}},
      {"rgb8", {8, PNG_COLOR_TYPE_RGB}},
      {"rgb16", {16, PNG_COLOR_TYPE_RGB}},
      {"rgb16_trns", {16, PNG_COLOR_TYPE_RGB, false, true}},
      {"rgba8", {8, PNG_COLOR_TYPE_RGB_ALPHA}},
      {"rgba16", {16, PNG_COLOR_TYPE_RGB_ALPHA}},
      {"palette2", {2, PNG_COLOR_TYPE_PALETTE}},
      {"palette4_trns", {4, PNG_COLOR_TYPE_PALETTE, false, true}},
      {"rgb16_adam7", {16, PNG_COLOR_TYPE_RGB, true}},
      {"palette4_adam7", {4, PNG_COLOR_TYPE_PALETTE, true, true}},
  };
  for (const named& k : kinds) {
    const std::string path = data_path(std::string("io_rows_") + k.name + ".png");
    REQUIRE(write_png_raw(path, 37, 11, k.kind));
    check_rows_match(path);
  }
}

TEST_CASE("read_image_rows gives read_image's rows of PGM/PPM, PFM and btfx's own PNGs", "[io][image][rows]") {
  for (index_t channels : {index_t(1), index_t(3)})
    for (int depth : {8, 16}) {
      const std::string pnm = data_path("io_rows_" + std::to_string(channels) + "_" + std::to_string(depth) + ".pnm");
      btfx::write_image(coded_image(23, 9, channels, depth == 8 ? 255 : 65535, 3), pnm, {depth});
      check_rows_match(pnm);
    }
  for (index_t channels : {index_t(1), index_t(2), index_t(3), index_t(4)}) {
    const std::string png = data_path("io_rows_btfx_" + std::to_string(channels) + ".png");
    btfx::write_image(coded_image(23, 9, channels, 65535, 301), png);
    check_rows_match(png);
  }
  const std::string pfm = data_path("io_rows.pfm");
  btfx::write_image(coded_image(23, 9, 3, 1000, 7), pfm);
  check_rows_match(pfm);
}

TEST_CASE("read_image_rows refuses a bad range and names a file damaged within the rows it reads",
          "[io][image][rows]") {
  const std::string png = data_path("io_rows_range.png"), ppm = data_path("io_rows_range.ppm");
  btfx::write_image(coded_image(40, 30, 3, 65535, 301), png);
  btfx::write_image(coded_image(40, 30, 3, 65535, 301), ppm);
  for (const std::string& path : {png, ppm})
    for (const auto& [y0, y1] : {std::pair<index_t, index_t>{-1, 3}, {3, 3}, {5, 2}, {0, 31}}) {
      INFO(path << " rows " << y0 << " to " << y1);
      CHECK_THROWS_MATCHES(btfx::read_image_rows(path, y0, y1), btfx::error,
                           is_error(errc::invalid_argument, {"rows [", "of 30 rows"}));
    }

  // Cut within the image data (noise, which does not compress: libpng reads 8 KiB of it at a time): rows above
  // the cut read, a range reaching past it names the file and the row.
  const std::string big = data_path("io_rows_big.png");
  btfx::image<float> noise(200, 100, 3);
  std::uint32_t s = 12345;
  for (float& v : noise.planes().reshaped()) v = float((s = s * 1664525u + 1013904223u) >> 16) / 65535.0f;
  btfx::write_image(noise, big);
  const auto bytes = io_test::file_bytes(big);
  const std::string cut = data_path("io_rows_cut.png");
  io_test::write_bytes(cut,
                       std::vector<unsigned char>(bytes.begin(), bytes.begin() + std::ptrdiff_t(bytes.size() / 2)));
  CHECK(btfx::read_image_rows(cut, 0, 20).planes() == rows_of(btfx::read_image(big), 0, 20).planes());
  CHECK_THROWS_MATCHES(btfx::read_image_rows(cut, 0, 100), btfx::error,
                       is_error(errc::format, {"io_rows_cut.png", "truncated or corrupt PNG at row"}));
  io_test::write_bytes(cut, std::vector<unsigned char>(bytes.begin(), bytes.begin() + 20));
  CHECK_THROWS_MATCHES(btfx::read_image_shape(cut), btfx::error,
                       is_error(errc::format, {"io_rows_cut.png", "PNG header"}));

  const auto pnm_bytes = io_test::file_bytes(ppm);
  const std::string cut_ppm = data_path("io_rows_cut.ppm");
  io_test::write_bytes(cut_ppm, std::vector<unsigned char>(pnm_bytes.begin(), pnm_bytes.end() - 10));
  CHECK_THROWS_MATCHES(btfx::read_image_rows(cut_ppm, 0, 2), btfx::error,
                       is_error(errc::format, {"io_rows_cut.ppm", "truncated"}));

  const std::string missing = data_path("io_rows_missing.png");
  std::remove(missing.c_str());
  CHECK_THROWS_MATCHES(btfx::read_image_rows(missing, 0, 1), btfx::error,
                       is_error(errc::io, {"cannot open", "io_rows_missing.png"}));
  CHECK_THROWS_MATCHES(btfx::read_image_shape(missing), btfx::error,
                       is_error(errc::io, {"cannot open", "io_rows_missing.png"}));
}

TEST_CASE("read_binned_image bins b x b blocks of every format as it reads them, after the row step",
          "[io][image][rows]") {
  std::vector<std::string> paths;
  for (const char* ext : {".png", ".ppm", ".pfm"}) {
    paths.push_back(data_path(std::string("io_binned") + ext));
    btfx::write_image(coded_image(37, 23, 3, 65535, 301), paths.back());
  }
  paths.push_back(data_path("io_binned_adam7.png"));
  REQUIRE(write_png_raw(paths.back(), 37, 23, {16, PNG_COLOR_TYPE_RGB, true}));
  for (const std::string& path : paths)
    for (index_t b : {index_t(1), index_t(2), index_t(3), index_t(4), index_t(23)}) {
      INFO(path << " binned by " << b);
      const btfx::image<float> whole = btfx::read_image(path);
      const btfx::image<float> got = btfx::read_binned_image(path, b);
      REQUIRE(got.width() == 37 / b);
      REQUIRE(got.height() == 23 / b);
      // Summation order may differ (rows interleaved, then x, against x then rows): equal to float rounding.
      CHECK((got.planes() - io_test::binned(whole, b).planes()).cwiseAbs().maxCoeff() <= 1e-6f);
      // The row step sees raw rows, once each, in order, before the sum: squaring them bins the squares.
      index_t next = 0;
      bool in_order = true;
      const btfx::image<float> squared =
          btfx::read_binned_image(path, b, [&](index_t y, float* v, index_t width, index_t channels) {
            in_order = in_order && y == next++ && width == 37 && channels == 3;
            for (index_t i = 0; i < width * channels; ++i) v[i] *= v[i];
          });
      CHECK(in_order);
      CHECK(next == (23 / b) * b);
      btfx::image<float> sq = whole;
      sq.planes() = whole.planes().cwiseProduct(whole.planes());
      CHECK((squared.planes() - io_test::binned(sq, b).planes()).cwiseAbs().maxCoeff() <= 1e-6f);
    }
  for (index_t b : {index_t(0), index_t(24)})
    CHECK_THROWS_MATCHES(btfx::read_binned_image(paths[0], b), btfx::error,
                         is_error(errc::invalid_argument, {"io_binned.png", "binning by"}));
}
