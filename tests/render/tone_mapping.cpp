#include <btfx/btfx.hpp>

#include <catch2/catch.hpp>

#include "../test_support.hpp"

TEST_CASE("clamp tone mapping is exposure then clipping; Reinhard keeps hue and maps the white point to 1",
          "[render]") {
  btfx::image<float> img(3, 1, 3);
  img(0, 0, 0) = 0.2f, img(0, 0, 1) = 0.1f, img(0, 0, 2) = 0.05f;
  img(1, 0, 0) = 3.f, img(1, 0, 1) = 3.f, img(1, 0, 2) = 3.f;
  img(2, 0, 0) = -1.f;
  btfx::tone_mapping_params p;
  p.exposure = 2;
  const auto c = btfx::tone_map(img, p);
  CHECK(c(0, 0, 0) == Approx(0.4f));
  CHECK(c(0, 0, 2) == Approx(0.1f));
  CHECK(c(1, 0, 1) == 1.f);  // clipped
  CHECK(c(2, 0, 0) == 0.f);  // negative light is black
  p.op = btfx::tone_operator::reinhard;
  p.white = 6;
  const auto r = btfx::tone_map(img, p);
  CHECK(r(1, 0, 0) == Approx(1).epsilon(1e-6));               // 3 · 2 = the white point
  CHECK(r(0, 0, 0) / r(0, 0, 1) == Approx(2).epsilon(1e-5));  // hue kept
  CHECK(r(0, 0, 0) < c(0, 0, 0));                             // the curve lies below the identity
  for (double l = 0.0; l < 10; l += 0.5) CHECK(btfx::reinhard(l + 0.5, 6) > btfx::reinhard(l, 6));
}

TEST_CASE("automatic exposure puts the 99th percentile at the target; luma of sRGB codes", "[render]") {
  btfx::image<float> ramp(100, 1, 3);
  for (btfx::index_t x = 0; x < 100; ++x)
    for (btfx::index_t c = 0; c < 3; ++c) ramp(x, 0, c) = float(x + 1) / 50;
  CHECK(btfx::auto_exposure(ramp, 0.99, 0.9) == Approx(0.9 / 2.0).epsilon(1e-6));
  CHECK(btfx::auto_exposure(btfx::image<float>(4, 4, 3), 0.99, 0.9) == 1.0);  // black
  btfx::image<float> grey(2, 1, 3);
  for (btfx::index_t c = 0; c < 3; ++c) grey(0, 0, c) = 1.f, grey(1, 0, c) = 0.5f;
  const auto y = btfx::srgb8_luma(grey);
  CHECK(y(0, 0, 0) == Approx(255));
  CHECK(y(1, 0, 0) == Approx(std::round(255 * btfx::srgb_encode(0.5))));
  btfx::image<float> nan(2, 2, 3);
  {
    btfx_test::fp_traps_off guard;
    nan(1, 1, 1) = std::nanf("");
  }
  CHECK_THROWS_AS(btfx::tone_map(nan), btfx::error);
  btfx::tone_mapping_params bad;
  bad.exposure = 0;
  CHECK_THROWS_AS(btfx::tone_map(grey, bad), btfx::error);
}
