#include <btfx/btfx.hpp>

#include <catch2/catch.hpp>

#include "../test_support.hpp"

#include <limits>

using btfx::index_t;

namespace {
btfx::image_set gradient_set(index_t w, index_t h) {
  btfx::image_set s;
  for (size_t o = 0; o < 4; ++o) {
    s[o] = btfx::image<float>(w, h, 3);
    for (index_t y = 0; y < h; ++y)
      for (index_t x = 0; x < w; ++x)
        for (index_t c = 0; c < 3; ++c) s[o](x, y, c) = 0.1f + 0.01f * float(x + 2 * y + c) + 0.05f * float(o);
  }
  return s;
}
using eq5 = btfx::features<btfx::surface_descriptor, btfx::colour>;
}  // namespace

TEST_CASE("constraint vectors have the paper's dimensions and leave zero weights out", "[features]") {
  const auto s = gradient_set(6, 5);
  btfx::feature_params p;
  CHECK(eq5::dimensions(s, p) == 12);
  p.w_s = 1;
  p.w_c = 0;
  CHECK(eq5::dimensions(s, p) == 2);
  p.w_c = 10;
  p.radius = 1;
  CHECK(eq5::dimensions(s, p) == 126);
  p.radius = 2;
  CHECK(eq5::dimensions(s, p) == 350);
  p.w_s = p.w_c = 0;
  CHECK_THROWS_AS(eq5::compute(s, p), btfx::error);
}

TEST_CASE("weights beyond float's range are refused, not turned into Inf or 0 features", "[features][hard]") {
  const auto s = gradient_set(6, 5);
  btfx::feature_params p;
  p.radius = 0;
  for (double w : {1e300, 1e39, 1e-300, 1e-40}) {
    p.w_c = w;
    CHECK_THROWS_WITH(eq5::compute(s, p), Catch::Contains("must be 0 or within") && Catch::Contains("ratio"));
  }
  // The ends of the range give finite, non-zero constraint vectors.
  for (double w : {eq5::min_weight, eq5::max_weight}) {
    p.w_c = w;
    const auto c = eq5::compute(s, p);
    CHECK(btfx::detail::all_finite(c));
    CHECK(c.cwiseAbs().maxCoeff() > 0);
  }
  p.w_c = 1;
  p.w_s = 1e25;
  CHECK_THROWS_AS(eq5::compute(s, p), btfx::error);
}

TEST_CASE("colour feature enrolls the four images and is weighted by w_c", "[features]") {
  const auto s = gradient_set(4, 3);
  btfx::feature_params p;
  p.w_c = 2;
  const auto c = eq5::compute(s, p);
  REQUIRE(c.cols() == 12);
  CHECK(c(1 + 4 * 2, 3 * 2 + 1) == Approx(2 * s[2](1, 2, 1)));
}

TEST_CASE("neighbourhood vectors clamp at the border, window rows outer", "[features]") {
  const auto s = gradient_set(5, 4);
  btfx::feature_params p;
  p.radius = 1;
  const auto c0 = btfx::features<btfx::colour>::base(s, p);
  const auto cr = btfx::features<btfx::colour>::compute(s, p);
  const index_t d = c0.cols();
  // texel (0, 0): window (-1,-1) … (1,1) clamps to rows/cols 0..1
  CHECK(cr.row(0).segment(0, d) == c0.row(0));              // (dx, dy) = (-1, -1) -> (0, 0)
  CHECK(cr.row(0).segment(5 * d, d) == c0.row(1));          // (1, 0) -> (1, 0)
  CHECK(cr.row(0).segment(7 * d, d) == c0.row(0 + 5 * 1));  // (0, 1) -> (0, 1)
}

TEST_CASE("surface descriptor is standardised, and 0 for flat images (sigma -> 0)", "[features][hard]") {
  auto s = gradient_set(8, 8);
  for (index_t y = 0; y < 8; ++y)
    for (index_t x = 0; x < 8; ++x) s[0](x, y, 0) += 0.2f * float(x % 3);
  btfx::constraint_matrix n(64, 2);
  btfx::surface_descriptor::compute(s, n);
  CHECK(n.col(0).cast<double>().mean() == Approx(0).margin(1e-6));
  CHECK(std::sqrt(n.col(0).cast<double>().squaredNorm() / 64) == Approx(1).epsilon(1e-5));

  btfx::image_set flat;
  for (auto& im : flat) im = btfx::image<float>(8, 8, 3, 0.25f);
  flat[1].planes().array() += 1e-9f;  // a constant offset: tiny deviation against the mean
  btfx::surface_descriptor::compute(flat, n);
  CHECK(n.isZero(0));
}

TEST_CASE("histogram alignment matches channel means; a black channel keeps factor 1", "[features][hard]") {
  const auto b = gradient_set(6, 6);
  auto s = gradient_set(6, 6);
  for (auto& im : s) {
    im.plane(0) *= 0.5f;
    im.plane(2).setZero();
  }
  const auto f = btfx::histogram_alignment_factors(b, s);
  CHECK(f[0] == Approx(2.0).epsilon(1e-6));
  CHECK(f[1] == Approx(1.0).epsilon(1e-6));
  CHECK(f[2] == 1.0);
  btfx::apply_histogram_alignment(s, f);
  CHECK(btfx::channel_means(s)[0] == Approx(btfx::channel_means(b)[0]).epsilon(1e-6));
}

TEST_CASE("non-finite scan pixels are rejected with the pixel named", "[features][hard]") {
  auto s = gradient_set(4, 4);
  {
    btfx_test::fp_traps_off guard;
    s[2](3, 1, 0) = std::numeric_limits<float>::quiet_NaN();
  }
  btfx::feature_params p;
  CHECK_THROWS_WITH(eq5::compute(s, p), Catch::Contains("pixel (3, 1)"));
}
