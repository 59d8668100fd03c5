// to_sample_frame (core/scan_frame.hpp): the lossless quarter turns from the glass into the sample frame, and the
// same turn with a cut in one pass, as registration takes a glass that is not square.
#include <btfx/core/scan_frame.hpp>

#include <catch2/catch.hpp>

using btfx::index_t;

TEST_CASE("to_sample_frame turns a scan losslessly, and cuts any part of the turned scan in the same pass",
          "[core][scan_frame]") {
  btfx::image<float> glass(5, 3, 2);  // portrait or landscape, every pixel and channel distinct
  for (index_t c = 0; c < 2; ++c)
    for (index_t y = 0; y < 3; ++y)
      for (index_t x = 0; x < 5; ++x) glass(x, y, c) = float(x + 10 * y + 100 * c);
  // The lamp's side of the glass (the top row) ends where the light comes from: at 90° the scan stays as it is,
  // each further 90° turns it a quarter counter-clockwise (y up).
  const btfx::image<float> at90 = btfx::to_sample_frame(glass, 90);
  CHECK(at90.planes() == glass.planes());
  const btfx::image<float> at180 = btfx::to_sample_frame(glass, 180), at0 = btfx::to_sample_frame(glass, 0);
  REQUIRE((at180.width() == 3 && at180.height() == 5 && at0.width() == 3 && at0.height() == 5));
  CHECK(at180(0, 0, 1) == glass(4, 0, 1));  // the glass's top-right corner comes to the top left
  CHECK(at0(0, 0, 1) == glass(0, 2, 1));    // … and at 0° its bottom-left corner
  CHECK(btfx::to_sample_frame(glass, 270)(0, 0, 0) == glass(4, 2, 0));
  for (double a : {0.0, 90.0, 180.0, 270.0}) {
    const btfx::image<float> whole = btfx::to_sample_frame(glass, a);
    const auto [w, h] = btfx::sample_frame_size(5, 3, a);
    REQUIRE((whole.width() == w && whole.height() == h));
    const btfx::image<float> part = btfx::to_sample_frame(glass, a, 1, 1, w - 2, h - 1);
    for (index_t c = 0; c < 2; ++c)
      for (index_t y = 0; y < h - 1; ++y)
        for (index_t x = 0; x < w - 2; ++x) CHECK(part(x, y, c) == whole(x + 1, y + 1, c));
    CHECK_THROWS_AS(btfx::to_sample_frame(glass, a, 1, 1, w, h), btfx::error);
  }
  CHECK_THROWS_AS(btfx::to_sample_frame(glass, 45), btfx::error);
}
