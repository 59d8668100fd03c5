// The frame assembler on hand-made frames: stride, host byte order, bit packing, passes, unknown length.
#include "sane_support.hpp"

#include <cstdint>
#include <cstring>

namespace {

SANE_Parameters frame(SANE_Frame format, int depth, int ppl, int bpl, int lines, bool last = true) {
  SANE_Parameters p{};
  p.format = format;
  p.depth = depth;
  p.pixels_per_line = ppl;
  p.bytes_per_line = bpl;
  p.lines = lines;
  p.last_frame = last ? SANE_TRUE : SANE_FALSE;
  return p;
}

}  // namespace

TEST_CASE("16-bit samples are read in host byte order, with bytes_per_line as the stride", "[device][sane][frame]") {
  btfx::detail::sane_frame_assembler a("synthetic");
  // 2 RGB pixels = 12 bytes of samples, padded to 16 bytes per line (as with ppl-loss), 2 lines.
  a.begin_frame(frame(SANE_FRAME_RGB, 16, 2, 16, 2));
  std::vector<unsigned char> bytes(32, 0xEE);  // padding bytes must not leak into the image
  for (int y = 0; y < 2; ++y)
    for (int s = 0; s < 6; ++s) {
      const std::uint16_t v = std::uint16_t(0x1234 + 0x0101 * (6 * y + s));
      std::memcpy(bytes.data() + 16 * y + 2 * s, &v, 2);
    }
  a.feed(bytes.data(), 5);  // chunks that split samples and lines
  a.feed(bytes.data() + 5, 27);
  a.end_frame();
  REQUIRE(a.complete());
  const btfx::sane_scan s = a.take();
  REQUIRE((s.width == 2 && s.height == 2 && s.channels == 3 && s.depth == 16));
  for (int y = 0; y < 2; ++y)
    for (int x = 0; x < 2; ++x)
      for (int c = 0; c < 3; ++c) CHECK(s.at(x, y, c) == 0x1234 + 0x0101 * (6 * y + 3 * x + c));
}

TEST_CASE("1-bit lines unpack most significant bit first; 1-bit gray 1 is black", "[device][sane][frame]") {
  btfx::detail::sane_frame_assembler a("synthetic");
  a.begin_frame(frame(SANE_FRAME_GRAY, 1, 10, 2, 1));
  const unsigned char line[2] = {0xA0, 0x40};  // 1010 0000 | 0100 0000
  a.feed(line, 2);
  a.end_frame();
  const btfx::sane_scan s = a.take();
  const int expected[10] = {1, 0, 1, 0, 0, 0, 0, 0, 0, 1};
  for (int x = 0; x < 10; ++x) CHECK(s.at(x, 0, 0) == expected[x]);
  const btfx::image<float> img = btfx::to_image(s);
  CHECK(img(0, 0, 0) == 0.0f);  // a set bit is black
  CHECK(img(1, 0, 0) == 1.0f);
}

TEST_CASE("three passes interleave into RGB in whatever order they arrive", "[device][sane][frame]") {
  btfx::detail::sane_frame_assembler a("synthetic");
  const SANE_Frame order[3] = {SANE_FRAME_BLUE, SANE_FRAME_RED, SANE_FRAME_GREEN};
  for (int f = 0; f < 3; ++f) {
    a.begin_frame(frame(order[f], 8, 3, 3, -1, f == 2));  // unknown length too
    const unsigned char v[6] = {static_cast<unsigned char>(10 * f), 1, 2, 3, 4, static_cast<unsigned char>(5 + f)};
    a.feed(v, 6);
    a.end_frame();
    CHECK(a.complete() == (f == 2));
  }
  const btfx::sane_scan s = a.take();
  REQUIRE((s.width == 3 && s.height == 2 && s.channels == 3));
  CHECK(s.at(0, 0, 2) == 0);   // blue pass
  CHECK(s.at(0, 0, 0) == 10);  // red pass
  CHECK(s.at(0, 0, 1) == 20);  // green pass
  CHECK(s.at(2, 1, 1) == 7);
}

TEST_CASE("unknown length grows; short, misaligned or overlong frames are errors", "[device][sane][frame]") {
  SECTION("lines = -1 grows to what arrives") {
    btfx::detail::sane_frame_assembler a("synthetic");
    a.begin_frame(frame(SANE_FRAME_GRAY, 8, 4, 4, -1));
    std::vector<unsigned char> bytes(4 * 300);
    for (size_t i = 0; i < bytes.size(); ++i) bytes[i] = static_cast<unsigned char>(i / 4);
    a.feed(bytes.data(), bytes.size());
    a.end_frame();
    const btfx::sane_scan s = a.take();
    CHECK(s.height == 300);
    CHECK(s.at(3, 299, 0) == (299 & 0xFF));
  }
  SECTION("a frame ending early is not an image") {
    btfx::detail::sane_frame_assembler a("dev:short");
    a.begin_frame(frame(SANE_FRAME_GRAY, 8, 4, 4, 3));
    const unsigned char v[8] = {};
    a.feed(v, 8);
    CHECK_THROWS_WITH(a.end_frame(), Catch::Contains("dev:short") && Catch::Contains("8 of 12 bytes"));
  }
  SECTION("a frame ending inside a line of unknown count") {
    btfx::detail::sane_frame_assembler a("synthetic");
    a.begin_frame(frame(SANE_FRAME_GRAY, 8, 4, 4, -1));
    const unsigned char v[6] = {};
    a.feed(v, 6);
    CHECK_THROWS_WITH(a.end_frame(), Catch::Contains("inside line 2"));
  }
  SECTION("more lines than announced") {
    btfx::detail::sane_frame_assembler a("synthetic");
    a.begin_frame(frame(SANE_FRAME_GRAY, 8, 4, 4, 1));
    const unsigned char v[8] = {};
    CHECK_THROWS_WITH(a.feed(v, 8), Catch::Contains("more than the 1 lines"));
  }
  SECTION("bytes_per_line too small for the pixels") {
    btfx::detail::sane_frame_assembler a("synthetic");
    CHECK_THROWS_WITH(a.begin_frame(frame(SANE_FRAME_RGB, 16, 4, 20, 1)), Catch::Contains("cannot hold"));
  }
  SECTION("a three-pass scan without all colours") {
    btfx::detail::sane_frame_assembler a("synthetic");
    a.begin_frame(frame(SANE_FRAME_GREEN, 8, 1, 1, 1, false));
    const unsigned char v = 1;
    a.feed(&v, 1);
    a.end_frame();
    a.begin_frame(frame(SANE_FRAME_BLUE, 8, 1, 1, 1, true));
    a.feed(&v, 1);
    a.end_frame();
    CHECK_THROWS_WITH(a.take(), Catch::Contains("without its RED frame"));
  }
}
