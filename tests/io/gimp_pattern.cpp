// GIMP patterns (.pat): synthetic files byte by byte, the photographs Debian's gimp-data ships, and corrupt headers.
#include <btfx/io/image_io.hpp>

#include "../test_support.hpp"
#include "image_samples.hpp"

#include <catch2/catch.hpp>

#include <filesystem>
#include <string>
#include <vector>

using btfx::errc;
using btfx_test::data_path;
using io_test::is_error;

namespace {
void pat_be32(std::vector<unsigned char>& b, std::uint32_t v) {
  for (int s = 24; s >= 0; s -= 8) b.push_back(static_cast<unsigned char>(v >> s));
}
/// A pattern file: header (five words, "GPAT", a NUL-terminated name) and `raster`.
std::vector<unsigned char> pat_file(std::uint32_t w, std::uint32_t h, std::uint32_t bpp,
                                    const std::vector<unsigned char>& raster, std::uint32_t version = 1) {
  const std::string name = "test";
  std::vector<unsigned char> b;
  pat_be32(b, std::uint32_t(24 + name.size() + 1));
  pat_be32(b, version);
  pat_be32(b, w);
  pat_be32(b, h);
  pat_be32(b, bpp);
  for (char c : std::string("GPAT") + name) b.push_back(static_cast<unsigned char>(c));
  b.push_back(0);
  b.insert(b.end(), raster.begin(), raster.end());
  return b;
}
}  // namespace

TEST_CASE("GIMP patterns decode to v / 255, RGB and grey, through read_image too", "[io][gimp_pattern]") {
  const std::string path = data_path("io_pattern_rgb.pat");
  io_test::write_bytes(path, pat_file(2, 1, 3, {0, 51, 255, 102, 204, 153}));
  for (const auto& img : {btfx::read_gimp_pattern(path), btfx::read_image(path)}) {
    REQUIRE(img.width() == 2);
    REQUIRE(img.height() == 1);
    REQUIRE(img.channels() == 3);
    CHECK(img(0, 0, 1) == float(51.0 / 255));
    CHECK(img(1, 0, 0) == float(102.0 / 255));
    CHECK(img(1, 0, 2) == float(153.0 / 255));
  }
  io_test::write_bytes(path, pat_file(1, 2, 1, {0, 255}));
  const auto grey = btfx::read_gimp_pattern(path);
  CHECK(grey.channels() == 1);
  CHECK(grey(0, 1, 0) == 1.0f);
}

TEST_CASE("GIMP patterns with a bad header or a short raster are refused with the file named", "[io][gimp_pattern]") {
  const std::string path = data_path("io_pattern_bad.pat");
  io_test::write_bytes(path, pat_file(4, 4, 3, std::vector<unsigned char>(47)));
  CHECK_THROWS_MATCHES(btfx::read_gimp_pattern(path), btfx::error,
                       is_error(errc::format, {"io_pattern_bad.pat", "truncated"}));
  io_test::write_bytes(path, pat_file(1, 1, 3, {1, 2, 3}, 2));
  CHECK_THROWS_MATCHES(btfx::read_gimp_pattern(path), btfx::error, is_error(errc::format, {"version 2"}));
  io_test::write_bytes(path, pat_file(1, 1, 7, std::vector<unsigned char>(7)));
  CHECK_THROWS_MATCHES(btfx::read_gimp_pattern(path), btfx::error, is_error(errc::format, {"7 bytes per pixel"}));
  io_test::write_bytes(path, pat_file(0, 1, 3, {}));
  CHECK_THROWS_MATCHES(btfx::read_gimp_pattern(path), btfx::error, is_error(errc::format, {"0x1"}));
  auto huge_header = pat_file(1, 1, 3, {1, 2, 3});
  huge_header[0] = 0x7f;  // header size beyond the file
  io_test::write_bytes(path, huge_header);
  CHECK_THROWS_MATCHES(btfx::read_gimp_pattern(path), btfx::error, is_error(errc::format, {"header size"}));
}

TEST_CASE("the texture photographs of Debian's gimp-data read as images", "[io][gimp_pattern][photo]") {
  const std::string dir = "/usr/share/gimp/2.0/patterns";
  if (!std::filesystem::exists(dir)) {
    WARN("gimp-data is not installed (scripts/install-deps installs it): skipped");
    return;
  }
  int read = 0;
  for (const auto& e : std::filesystem::recursive_directory_iterator(dir)) {
    if (e.path().extension() != ".pat") continue;
    const auto img = btfx::read_image(e.path().string());
    CHECK(img.width() > 0);
    CHECK((img.channels() >= 1 && img.channels() <= 4));
    ++read;
  }
  CHECK(read >= 20);
}
