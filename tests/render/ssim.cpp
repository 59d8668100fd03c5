#include <btfx/btfx.hpp>

#include <catch2/catch.hpp>

#include "../test_support.hpp"

#include <cmath>

using btfx::index_t;

namespace {
btfx::image<float> pattern(index_t w, index_t h, double noise, std::uint64_t seed) {
  btfx::image<float> img(w, h, 1);
  for (index_t y = 0; y < h; ++y)
    for (index_t x = 0; x < w; ++x) {
      const double base = 128 + 60 * std::sin(0.4 * double(x)) * std::cos(0.3 * double(y));
      const double n = noise * (btfx::uniform01(seed, std::uint64_t(x + w * y)) - 0.5) * 2;
      img(x, y, 0) = float(std::clamp(base + n, 0.0, 255.0));
    }
  return img;
}
/// The paper's definition at one window position, by direct 2-D sums (no separable filter).
double ssim_at(const btfx::image<float>& a, const btfx::image<float>& b, index_t x0, index_t y0) {
  double wsum = 0, ma = 0, mb = 0;
  double g[11][11];
  for (int i = 0; i < 11; ++i)
    for (int j = 0; j < 11; ++j) wsum += g[i][j] = std::exp(-((i - 5) * (i - 5) + (j - 5) * (j - 5)) / (2 * 1.5 * 1.5));
  for (int i = 0; i < 11; ++i)
    for (int j = 0; j < 11; ++j)
      ma += g[i][j] / wsum * a(x0 + j, y0 + i, 0), mb += g[i][j] / wsum * b(x0 + j, y0 + i, 0);
  double va = 0, vb = 0, cab = 0;
  for (int i = 0; i < 11; ++i)
    for (int j = 0; j < 11; ++j) {
      const double da = a(x0 + j, y0 + i, 0) - ma, db = b(x0 + j, y0 + i, 0) - mb, w = g[i][j] / wsum;
      va += w * da * da, vb += w * db * db, cab += w * da * db;
    }
  const double c1 = std::pow(0.01 * 255, 2), c2 = std::pow(0.03 * 255, 2);
  return (2 * ma * mb + c1) * (2 * cab + c2) / ((ma * ma + mb * mb + c1) * (va + vb + c2));
}
}  // namespace

TEST_CASE("SSIM is 1 for identical images, symmetric, and falls as noise grows", "[render][ssim]") {
  const auto x = pattern(48, 40, 0, 1);
  CHECK(btfx::ssim(x, x).mean == Approx(1).margin(1e-12));
  const auto y = pattern(48, 40, 20, 2);
  CHECK(btfx::ssim(x, y).mean == Approx(btfx::ssim(y, x).mean).epsilon(1e-12));
  double previous = 1;
  for (const double noise : {5.0, 20.0, 60.0}) {
    const double s = btfx::ssim(x, pattern(48, 40, noise, 3)).mean;
    CHECK(s < previous);
    CHECK(s > -1);
    previous = s;
  }
  CHECK(previous < 0.7);
}

TEST_CASE("SSIM matches the paper's formula computed directly, window by window", "[render][ssim]") {
  const auto a = pattern(30, 25, 30, 4), b = pattern(30, 25, 30, 5);
  const auto r = btfx::ssim(a, b, {}, true);
  REQUIRE(r.map.width() == 20);
  REQUIRE(r.map.height() == 15);
  double sum = 0;
  for (index_t y = 0; y < 15; ++y)
    for (index_t x = 0; x < 20; ++x) {
      const double direct = ssim_at(a, b, x, y);
      CHECK(r.map(x, y, 0) == Approx(direct).epsilon(1e-5));
      sum += direct;
    }
  CHECK(r.mean == Approx(sum / 300).epsilon(1e-9));
  // Constant images: only the luminance term is left.
  const btfx::image<float> c1(16, 16, 1, 100.f), c2(16, 16, 1, 150.f);
  const double k = std::pow(0.01 * 255, 2);
  CHECK(btfx::ssim(c1, c2).mean == Approx((2 * 100.0 * 150 + k) / (100.0 * 100 + 150.0 * 150 + k)).epsilon(1e-9));
}

TEST_CASE("SSIM refuses images it cannot compare", "[render][ssim]") {
  CHECK_THROWS_AS(btfx::ssim(btfx::image<float>(10, 20, 1), btfx::image<float>(10, 20, 1)), btfx::error);  // < window
  CHECK_THROWS_AS(btfx::ssim(btfx::image<float>(20, 20, 1), btfx::image<float>(21, 20, 1)), btfx::error);
  CHECK_THROWS_AS(btfx::ssim(btfx::image<float>(20, 20, 3), btfx::image<float>(20, 20, 3)), btfx::error);
  btfx::image<float> nan(20, 20, 1);
  {
    btfx_test::fp_traps_off guard;
    nan(3, 4, 0) = std::nanf("");
  }
  CHECK_THROWS_AS(btfx::ssim(nan, btfx::image<float>(20, 20, 1)), btfx::error);
}
