#include <btfx/io/pnm.hpp>

#include "../test_support.hpp"
#include "image_samples.hpp"

#include <catch2/catch.hpp>

#include <cstdio>
#include <filesystem>
#include <limits>
#include <string>
#include <vector>

using btfx::errc;
using btfx::index_t;
using btfx_test::data_path;
using io_test::code_mismatches;
using io_test::coded_image;
using io_test::header_then;
using io_test::is_error;

TEST_CASE("PGM and PPM round trips are exact at 8 and 16 bits", "[io][image][pnm]") {
  for (index_t c : {1, 3})
    for (int depth : {8, 16}) {
      INFO(c << " channel(s), " << depth << " bit");
      const double maxval = depth == 8 ? 255 : 65535;
      const unsigned step = depth == 8 ? 1 : 301;
      const std::string path = data_path("io_pnm_c" + std::to_string(c) + "_" + std::to_string(depth) + ".pnm");
      btfx::write_pnm(coded_image(10, 5, c, maxval, step), path, depth);
      const std::string expected_header =
          std::string(c == 1 ? "P5" : "P6") + "\n10 5\n" + (depth == 8 ? "255" : "65535") + "\n";
      const auto bytes = io_test::file_bytes(path);
      CHECK(std::string(bytes.begin(), bytes.begin() + std::ptrdiff_t(expected_header.size())) == expected_header);
      CHECK(bytes.size() == expected_header.size() + std::size_t(10 * 5 * c * depth / 8));
      CHECK(code_mismatches(btfx::read_pnm(path), 10, 5, c, maxval, step) == 0);
    }
}

TEST_CASE("a hand-made 16-bit binary PPM reads big-endian samples pixel by pixel", "[io][image][pnm]") {
  // Sample i is 0x0100·(i + 1) + i + 3: both bytes differ, so a little-endian reading would give other values.
  std::vector<unsigned char> body;
  std::vector<unsigned> samples;
  for (unsigned i = 0; i < 2 * 2 * 3; ++i) {
    samples.push_back(0x100u * (i + 1) + i + 3);
    body.push_back(static_cast<unsigned char>(samples.back() >> 8));
    body.push_back(static_cast<unsigned char>(samples.back() & 0xff));
  }
  const std::string path = data_path("io_pnm_hand16.ppm");
  io_test::write_bytes(path, header_then("P6\n# written by hand\n2 2\n65535\n", body));
  const auto img = btfx::read_pnm(path);
  REQUIRE((img.width() == 2 && img.height() == 2 && img.channels() == 3));
  for (index_t y = 0; y < 2; ++y)
    for (index_t x = 0; x < 2; ++x)
      for (index_t c = 0; c < 3; ++c) {
        INFO("pixel (" << x << ", " << y << ") channel " << c);
        CHECK(double(img(x, y, c)) == Approx(samples[std::size_t((x + 2 * y) * 3 + c)] / 65535.0).epsilon(1e-7));
      }
  CHECK(double(img(1, 0, 1)) == Approx(0x0507 / 65535.0).epsilon(1e-7));  // sample 4, spelled out
}

TEST_CASE("PGM samples map linearly through any maxval", "[io][image][pnm]") {
  const std::string path = data_path("io_pnm_maxval.pgm");
  io_test::write_bytes(path, header_then("P5 2 2 1000\n", {0, 0, 0x01, 0xf4, 0x03, 0xe8, 0, 250}));
  auto img = btfx::read_pnm(path);
  CHECK(img(0, 0, 0) == 0.0f);
  CHECK(img(1, 0, 0) == 0.5f);
  CHECK(img(0, 1, 0) == 1.0f);
  CHECK(img(1, 1, 0) == 0.25f);
  io_test::write_bytes(path, header_then("P5\n2 2\n100\n", {0, 50, 100, 25}));
  img = btfx::read_pnm(path);
  CHECK(img(1, 0, 0) == 0.5f);
  CHECK(img(0, 1, 0) == 1.0f);
  CHECK(img(1, 1, 0) == 0.25f);
}

TEST_CASE("reading a missing, truncated or corrupt PNM throws a btfx::error naming the problem", "[io][image][pnm]") {
  const std::string missing = data_path("io_pnm_missing.ppm");
  std::remove(missing.c_str());
  CHECK_THROWS_MATCHES(btfx::read_pnm(missing), btfx::error, is_error(errc::io, {"cannot open", "io_pnm_missing.ppm"}));

  const std::string good = data_path("io_pnm_good.ppm"), cut = data_path("io_pnm_cut.ppm");
  btfx::write_pnm(coded_image(10, 5, 3, 65535, 301), good, 16);
  const auto bytes = io_test::file_bytes(good);
  const std::size_t header = std::string("P6\n10 5\n65535\n").size();
  for (std::size_t n : {std::size_t(0), std::size_t(1), std::size_t(2), std::size_t(4), std::size_t(6), std::size_t(10),
                        header - 1, header, header + 1, bytes.size() / 2, bytes.size() - 1}) {
    INFO("cut after " << n << " of " << bytes.size() << " bytes");
    io_test::write_bytes(cut, std::vector<unsigned char>(bytes.begin(), bytes.begin() + std::ptrdiff_t(n)));
    CHECK_THROWS_MATCHES(btfx::read_pnm(cut), btfx::error,
                         is_error(errc::format, {"io_pnm_cut.ppm", n < 2 ? "not a binary PGM/PPM" : "truncated"}));
  }

  const std::string path = data_path("io_pnm_bad.ppm");
  const std::vector<unsigned char> few(16, 7);
  const auto rejects = [&](const std::string& head, std::vector<std::string> parts) {
    INFO("header " << head);
    io_test::write_bytes(path, header_then(head, few));
    parts.push_back("io_pnm_bad.ppm");
    CHECK_THROWS_MATCHES(btfx::read_pnm(path), btfx::error, is_error(errc::format, parts));
  };
  rejects("P6\n100000 100000\n255\n", {"100000x100000", "truncated or corrupt"});
  rejects("P6\n4294967296 4294967296\n255\n", {"4294967296x4294967296", "not supported"});
  rejects("P6\n99999999999999999999999 2\n255\n", {"width", "too large"});
  rejects("P6\n0 5\n255\n", {"0x5", "at least 1"});
  rejects("P5\nabc 5\n255\n", {"width 'abc' is not an unsigned integer"});
  rejects("P6\n2 2\n0\n", {"maxval 0 is not supported"});
  rejects("P6\n2 2\n70000\n", {"maxval 70000 is not supported"});
  rejects("P3\n2 2\n255\n", {"P3 is not supported"});
  rejects("P5x 2 2\n255\n", {"magic number must be followed by whitespace"});
  rejects("P5\n2 2\n255#no\n", {"one whitespace byte after the maxval"});
  io_test::write_bytes(path, header_then("P5\n2 1\n100\n", {50, 200}));
  CHECK_THROWS_MATCHES(btfx::read_pnm(path), btfx::error,
                       is_error(errc::format, {"sample 200 of pixel (1, 0) channel 0 exceeds the file's maxval 100"}));
}

TEST_CASE("writing a PNM rejects non-finite pixels and channel counts other than 1 and 3", "[io][image][pnm]") {
  const std::string path = data_path("io_pnm_rejected.ppm");
  std::remove(path.c_str());
  btfx::image<float> img = coded_image(6, 4, 3, 255);
  {
    btfx_test::fp_traps_off guard;
    img(5, 3, 2) = std::numeric_limits<float>::infinity();
  }
  CHECK_THROWS_MATCHES(btfx::write_pnm(img, path, 8), btfx::error,
                       is_error(errc::invalid_input, {"io_pnm_rejected.ppm", "pixel (5, 3) channel 2", "not finite"}));
  CHECK_THROWS_MATCHES(btfx::write_pnm(coded_image(6, 4, 4, 255), path), btfx::error,
                       is_error(errc::invalid_argument, {"PNM stores 1, 3 channel(s)", "has 4"}));
  CHECK_THROWS_MATCHES(btfx::write_pnm(coded_image(6, 4, 1, 255), path, 32), btfx::error,
                       is_error(errc::invalid_argument, {"bit depth 32"}));
  CHECK_FALSE(std::filesystem::exists(path));
}
