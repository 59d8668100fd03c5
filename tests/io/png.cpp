#include <btfx/io/png.hpp>

#include <png.h>
#include <stb/stb_image.h>
#include <stb/stb_image_write.h>

#include "../test_support.hpp"
#include "image_samples.hpp"

#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <limits>
#include <memory>
#include <string>
#include <vector>

using btfx::errc;
using btfx::index_t;
using btfx_test::data_path;
using io_test::code_mismatches;
using io_test::coded_image;
using io_test::is_error;

namespace {
/// PNG colour type (IHDR byte 25) for 1–4 channels.
constexpr unsigned char colour_type[] = {0, 4, 2, 6};

/// The codes a PNG stores for a 1 × n gray image, read back through `read_png`.
std::vector<long> png_codes(const std::vector<float>& values, int bit_depth, const std::string& name) {
  btfx::image<float> img(index_t(values.size()), 1, 1);
  for (std::size_t i = 0; i < values.size(); ++i) img(index_t(i), 0, 0) = values[i];
  btfx::write_png(img, data_path(name), bit_depth);
  const auto back = btfx::read_png(data_path(name));
  const double maxval = bit_depth == 8 ? 255.0 : 65535.0;
  std::vector<long> codes;
  for (index_t x = 0; x < back.width(); ++x) codes.push_back(std::lround(double(back(x, 0, 0)) * maxval));
  return codes;
}

bool contains_chunk(const std::vector<unsigned char>& bytes, const std::string& type) {
  return std::search(bytes.begin(), bytes.end(), type.begin(), type.end()) != bytes.end();
}

/// A PNG signature, an IHDR claiming width × height, `idat` bytes of (meaningless) IDAT and an IEND; CRCs are zero.
std::vector<unsigned char> claimed_png(std::uint32_t width, std::uint32_t height, std::size_t idat) {
  std::vector<unsigned char> b = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n', 0, 0, 0, 13, 'I', 'H', 'D', 'R'};
  for (std::uint32_t v : {width, height})
    for (int s = 24; s >= 0; s -= 8) b.push_back(static_cast<unsigned char>(v >> s));
  b.insert(b.end(), {8, 2, 0, 0, 0, 0, 0, 0, 0});  // depth 8, RGB, no interlace; CRC
  b.insert(b.end(), {0, 0, 0, static_cast<unsigned char>(idat), 'I', 'D', 'A', 'T'});
  b.insert(b.end(), idat + 4, 0x78);
  b.insert(b.end(), {0, 0, 0, 0, 'I', 'E', 'N', 'D', 0xae, 0x42, 0x60, 0x82});
  return b;
}
}  // namespace

TEST_CASE("16-bit PNG round trip is exact for gray, gray+alpha, RGB and RGBA", "[io][image][png]") {
  for (index_t c = 1; c <= 4; ++c) {
    INFO(c << " channel(s)");
    const std::string path = data_path("io_png16_c" + std::to_string(c) + ".png");
    btfx::write_png(coded_image(10, 5, c, 65535, 301), path, 16);
    const auto bytes = io_test::file_bytes(path);
    REQUIRE(bytes.size() > 26);
    CHECK(bytes[24] == 16);
    CHECK(bytes[25] == colour_type[c - 1]);
    CHECK(code_mismatches(btfx::read_png(path), 10, 5, c, 65535, 301) == 0);
  }
}

TEST_CASE("8-bit PNG round trip is exact for gray, gray+alpha, RGB and RGBA", "[io][image][png]") {
  for (index_t c = 1; c <= 4; ++c) {
    INFO(c << " channel(s)");
    const std::string path = data_path("io_png8_c" + std::to_string(c) + ".png");
    btfx::write_png(coded_image(10, 5, c, 255), path, 8);
    const auto bytes = io_test::file_bytes(path);
    REQUIRE(bytes.size() > 26);
    CHECK(bytes[24] == 8);
    CHECK(bytes[25] == colour_type[c - 1]);
    CHECK(code_mismatches(btfx::read_png(path), 10, 5, c, 255) == 0);
  }
}

TEST_CASE("PNG writing clamps to [0, 1] and rounds to nearest", "[io][image][png]") {
  CHECK(png_codes({-0.5f, float(1000.4 / 65535), float(1000.6 / 65535), 0.2f, 1.0f, 3.0f}, 16, "io_png_round16.png") ==
        std::vector<long>{0, 1000, 1001, 13107, 65535, 65535});
  CHECK(png_codes({-0.5f, float(100.4 / 255), float(100.6 / 255), 0.2f, 1.0f, 3.0f}, 8, "io_png_round8.png") ==
        std::vector<long>{0, 100, 101, 51, 255, 255});
}

TEST_CASE("a 16-bit PNG written by libpng reads back with stb as 16-bit", "[io][image][png]") {
  const std::string path = data_path("io_png16_stb.png");
  btfx::write_png(coded_image(10, 5, 3, 65535, 301), path, 16);
  REQUIRE(stbi_is_16_bit(path.c_str()) == 1);
  int w = 0, h = 0, n = 0;
  const std::unique_ptr<stbi_us, void (*)(void*)> p(stbi_load_16(path.c_str(), &w, &h, &n, 0), stbi_image_free);
  REQUIRE(p);
  REQUIRE((w == 10 && h == 5 && n == 3));
  index_t bad = 0;
  for (index_t y = 0; y < 5; ++y)
    for (index_t x = 0; x < 10; ++x)
      for (index_t c = 0; c < 3; ++c) bad += p.get()[(x + 10 * y) * 3 + c] != io_test::code(x, y, c) * 301;
  CHECK(bad == 0);
}

TEST_CASE("an 8-bit PNG written by stb_image_write reads with exact codes", "[io][image][png]") {
  // An independent writer, so the reader is not only checked against our own libpng output.
  const std::string path = data_path("io_png8_stbw.png");
  std::vector<unsigned char> rgb(10 * 5 * 3);
  for (index_t y = 0; y < 5; ++y)
    for (index_t x = 0; x < 10; ++x)
      for (index_t c = 0; c < 3; ++c)
        rgb[std::size_t((x + 10 * y) * 3 + c)] = static_cast<unsigned char>(io_test::code(x, y, c));
  REQUIRE(stbi_write_png(path.c_str(), 10, 5, 3, rgb.data(), 10 * 3) != 0);
  CHECK(code_mismatches(btfx::read_png(path), 10, 5, 3, 255) == 0);
}

TEST_CASE("a palette PNG (written by libpng) reads as RGB with the palette's codes", "[io][image][png]") {
  const std::string path = data_path("io_png_palette.png");
  const unsigned char palette[] = {10, 20, 30, 200, 100, 0, 1, 2, 254};  // three RGB entries
  const unsigned char index[] = {0, 1, 2, 2, 1, 0};                      // 3 × 2, row 0 first
  png_image desc{};
  desc.version = PNG_IMAGE_VERSION;
  desc.width = 3;
  desc.height = 2;
  desc.format = PNG_FORMAT_RGB_COLORMAP;
  desc.colormap_entries = 3;
  REQUIRE(png_image_write_to_file(&desc, path.c_str(), 0, index, 0, palette) != 0);
  REQUIRE(io_test::file_bytes(path)[25] == 3);  // colour type: palette
  const auto img = btfx::read_png(path);
  REQUIRE((img.width() == 3 && img.height() == 2 && img.channels() == 3));
  for (index_t y = 0; y < 2; ++y)
    for (index_t x = 0; x < 3; ++x)
      for (index_t c = 0; c < 3; ++c) {
        INFO("pixel (" << x << ", " << y << ") channel " << c);
        CHECK(std::lround(double(img(x, y, c)) * 255) == palette[3 * index[x + 3 * y] + c]);
      }
}

TEST_CASE("write_png_srgb8 exposes, clamps and sRGB-encodes colour but keeps alpha linear", "[io][image][png]") {
  // Linear values after an exposure of 2, and their 8-bit sRGB codes (18% gray is the familiar 118).
  const float before[] = {0.f, 0.09f, 0.0005f, 0.025f, 0.6f};  // ×2 = 0, 0.18, 0.001, 0.05, 1.2 (clamped)
  const long srgb[] = {0, 118, 3, 63, 255};
  const float alpha[] = {0.f, 0.25f, 0.5f, 0.75f, 1.f};
  const long alpha_code[] = {0, 64, 128, 191, 255};
  btfx::image<float> img(5, 1, 4);
  for (index_t x = 0; x < 5; ++x) {
    for (index_t c = 0; c < 3; ++c) img(x, 0, c) = before[(x + c) % 5];  // channels differ: a swap shows
    img(x, 0, 3) = alpha[x];
  }
  const std::string path = data_path("io_png_srgb8.png");
  btfx::write_png_srgb8(img, path, 2.0);
  const auto bytes = io_test::file_bytes(path);
  CHECK(bytes[24] == 8);
  CHECK(contains_chunk(bytes, "sRGB"));
  const auto back = btfx::read_png(path);
  REQUIRE(back.channels() == 4);
  for (index_t x = 0; x < 5; ++x) {
    INFO("pixel " << x);
    for (index_t c = 0; c < 3; ++c) CHECK(std::lround(double(back(x, 0, c)) * 255) == srgb[(x + c) % 5]);
    CHECK(std::lround(double(back(x, 0, 3)) * 255) == alpha_code[x]);
  }
  btfx::write_png(img, data_path("io_png_linear_tag.png"), 16);
  const auto linear = io_test::file_bytes(data_path("io_png_linear_tag.png"));
  CHECK(contains_chunk(linear, "gAMA"));
  CHECK_FALSE(contains_chunk(linear, "sRGB"));
}

TEST_CASE("reading a missing, foreign, truncated or corrupt PNG throws a btfx::error naming the problem",
          "[io][image][png]") {
  const std::string missing = data_path("io_png_missing.png");
  std::remove(missing.c_str());
  CHECK_THROWS_MATCHES(btfx::read_png(missing), btfx::error, is_error(errc::io, {"cannot open", "io_png_missing.png"}));

  const std::string foreign = data_path("io_png_foreign.png");
  io_test::write_bytes(foreign, {'h', 'e', 'l', 'l', 'o', ' ', 'p', 'n', 'g', '\n'});
  CHECK_THROWS_MATCHES(btfx::read_png(foreign), btfx::error,
                       is_error(errc::format, {"not a PNG", "io_png_foreign.png"}));

  const std::string good = data_path("io_png_good.png"), cut = data_path("io_png_cut.png");
  btfx::write_png(coded_image(10, 5, 3, 65535, 301), good, 16);
  const auto bytes = io_test::file_bytes(good);
  for (std::size_t n : {std::size_t(0), std::size_t(7), std::size_t(8), std::size_t(20), std::size_t(33),
                        std::size_t(45), bytes.size() / 2, bytes.size() - 12, bytes.size() - 1}) {
    INFO("cut after " << n << " of " << bytes.size() << " bytes");
    io_test::write_bytes(cut, std::vector<unsigned char>(bytes.begin(), bytes.begin() + std::ptrdiff_t(n)));
    CHECK_THROWS_MATCHES(btfx::read_png(cut), btfx::error,
                         is_error(errc::format, {"io_png_cut.png", n < 8 ? "not a PNG" : "truncated PNG"}));
  }

  // A broken zlib header inside IDAT: only stb can tell, and its reason goes into the message.
  auto corrupt = bytes;
  const std::string idat = "IDAT";
  const auto at = std::search(corrupt.begin(), corrupt.end(), idat.begin(), idat.end());
  REQUIRE(at != corrupt.end());
  at[4] = 0xff;
  at[5] = 0xff;
  const std::string bad = data_path("io_png_corrupt.png");
  io_test::write_bytes(bad, corrupt);
  CHECK_THROWS_MATCHES(btfx::read_png(bad), btfx::error,
                       is_error(errc::format, {"io_png_corrupt.png", "cannot decode PNG", "zlib"}));
}

TEST_CASE("a PNG header claiming an absurd or empty size is rejected before decoding", "[io][image][png]") {
  const std::string path = data_path("io_png_claim.png");
  io_test::write_bytes(path, claimed_png(100000, 100000, 10));
  CHECK_THROWS_MATCHES(btfx::read_png(path), btfx::error,
                       is_error(errc::format, {"io_png_claim.png", "100000x100000"}));
  // Under the 2^28-pixel cap, but 768 MB of pixels cannot come out of 10 bytes of deflate data.
  io_test::write_bytes(path, claimed_png(16000, 16000, 10));
  CHECK_THROWS_MATCHES(btfx::read_png(path), btfx::error, is_error(errc::format, {"16000x16000", "1032:1"}));
  io_test::write_bytes(path, claimed_png(0, 7, 10));
  CHECK_THROWS_MATCHES(btfx::read_png(path), btfx::error, is_error(errc::format, {"0x7", "at least 1"}));
}

TEST_CASE("writing a PNG rejects non-finite pixels, bad depths, channel counts and exposures", "[io][image][png]") {
  const std::string path = data_path("io_png_rejected.png");
  std::remove(path.c_str());
  btfx::image<float> img = coded_image(10, 5, 3, 65535);
  {
    btfx_test::fp_traps_off guard;
    img(3, 2, 1) = std::numeric_limits<float>::quiet_NaN();
  }
  // Traps are on again: the writer must screen the NaN before any comparison.
  CHECK_THROWS_MATCHES(btfx::write_png(img, path), btfx::error,
                       is_error(errc::invalid_input, {"io_png_rejected.png", "pixel (3, 2) channel 1", "not finite"}));
  CHECK_THROWS_MATCHES(btfx::write_png_srgb8(img, path), btfx::error, is_error(errc::invalid_input, {"pixel (3, 2)"}));
  CHECK_FALSE(std::filesystem::exists(path));

  const auto ok = coded_image(4, 4, 3, 255);
  CHECK_THROWS_MATCHES(btfx::write_png(ok, path, 12), btfx::error, is_error(errc::invalid_argument, {"bit depth 12"}));
  CHECK_THROWS_MATCHES(btfx::write_png(coded_image(4, 4, 5, 255), path), btfx::error,
                       is_error(errc::invalid_argument, {"PNG stores 1, 2, 3, 4 channel(s)", "has 5"}));
  CHECK_THROWS_MATCHES(btfx::write_png(btfx::image<float>(0, 3, 1), path), btfx::error,
                       is_error(errc::invalid_argument, {"empty"}));
  CHECK_THROWS_MATCHES(btfx::write_png_srgb8(ok, path, -1.0), btfx::error,
                       is_error(errc::invalid_argument, {"exposure"}));
  CHECK_THROWS_MATCHES(btfx::write_png_srgb8(ok, path, std::numeric_limits<double>::infinity()), btfx::error,
                       is_error(errc::invalid_argument, {"exposure"}));
  CHECK_FALSE(std::filesystem::exists(path));
}
