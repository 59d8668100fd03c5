// L̃ computed before downsampling (Sec. 4.2): the mean L* of a texel's scan pixels, resampled with the scans'
// registration; image_set::lightness as the surface descriptor's input; the checks on both.
#include <btfx/device/four_orientation_scan.hpp>
#include <btfx/device/simulated_scanner.hpp>
#include <btfx/features/features.hpp>
#include <btfx/features/fine_lightness.hpp>
#include <btfx/sim/leather.hpp>

#include <catch2/catch.hpp>

#include "../test_support.hpp"

#include <limits>

using btfx::index_t;

namespace {
// 1-px stripes of black and white along x (sub-texel contrast at 4 scan pixels per texel), the same in all four.
btfx::image_set stripes(index_t w, index_t h) {
  btfx::image<float> im(w, h, 3);
  for (index_t y = 0; y < h; ++y)
    for (index_t x = 0; x < w; ++x)
      for (index_t c = 0; c < 3; ++c) im(x, y, c) = x % 2 ? 1.f : 0.f;
  return btfx::image_set{{im, im, im, im}};
}
double interior_mean(const btfx::image<float>& im, index_t margin) {
  double s = 0, n = 0;
  for (index_t y = margin; y < im.height() - margin; ++y)
    for (index_t x = margin; x < im.width() - margin; ++x) s += im(x, y, 0), n += 1;
  return s / n;
}
double ncc(const btfx::image<float>& a, const btfx::image<float>& b) {
  const Eigen::ArrayXd x = a.plane(0).cast<double>().array() - a.plane(0).cast<double>().mean();
  const Eigen::ArrayXd y = b.plane(0).cast<double>().array() - b.plane(0).cast<double>().mean();
  return (x * y).sum() / std::sqrt((x * x).sum() * (y * y).sum());
}
const std::vector<double> unit{1.0, 1.0, 1.0};
}  // namespace

TEST_CASE("fine lightness is the mean L* of a texel's pixels, not the L* of its mean colour",
          "[features][fine_lightness]") {
  // Black (L* 0) and white (L* 100) pixels: the texel's mean colour is grey 0.5, L* 76.07; its mean L* is 50.
  const btfx::image_set fine = stripes(64, 64);
  const auto l = btfx::fine_lightness(fine, 1200, 300, unit);
  REQUIRE(l[0].width() == 16);
  REQUIRE(l[0].channels() == 1);
  CHECK(interior_mean(l[0], 2) == Approx(50.0).margin(0.05));
  const btfx::image<float> coarse = btfx::lightness_image(btfx::resample(fine[0], 1200, 300));
  CHECK(interior_mean(coarse, 2) == Approx(76.07).margin(0.05));
  // Through the registration's resampling (identity placements) the same values.
  btfx::registration_result r;
  r.width = r.height = 15, r.crop_x = r.crop_y = 0, r.factor = 4;
  const auto lr = btfx::fine_lightness(fine, r, unit, false);
  CHECK(interior_mean(lr[2], 2) == Approx(50.0).margin(0.05));
  // f_c scales the channels before L*: white × 0.125 has L* 42.0, black stays 0.
  const auto ls = btfx::fine_lightness(fine, 1200, 300, {0.125, 0.125, 0.125});
  CHECK(interior_mean(ls[0], 2) == Approx(0.5 * btfx::cielab_lightness(0.125, 0.125, 0.125)).margin(0.05));
}

TEST_CASE("where a texel is uniform, fine and texel L* agree", "[features][fine_lightness]") {
  // A slow colour ramp: no sub-texel contrast, so the order of L* and the low-pass does not matter.
  btfx::image<float> im(96, 64, 3);
  for (index_t y = 0; y < 64; ++y)
    for (index_t x = 0; x < 96; ++x)
      im(x, y, 0) = 0.1f + 0.004f * float(x), im(x, y, 1) = 0.2f + 0.003f * float(y), im(x, y, 2) = 0.3f;
  const btfx::image_set s{{im, im, im, im}};
  const auto fine = btfx::fine_lightness(s, 1200, 300, unit);
  const btfx::image<float> coarse = btfx::lightness_image(btfx::resample(im, 1200, 300));
  double worst = 0;
  for (index_t t = 0; t < coarse.texels(); ++t)
    worst = std::max(worst, std::abs(double(fine[0].planes()(t, 0) - coarse.planes()(t, 0))));
  CHECK(worst < 0.05);  // L* units (0 … 100)
}

TEST_CASE("fine lightness follows the registration of misplaced relief scans", "[features][fine_lightness]") {
  btfx::simulated_scanner_params sp;
  sp.size = 48;
  btfx::simulated_scanner<btfx::sim::leather, btfx::misplacement, btfx::illumination_falloff, btfx::sensor_noise>
      scanner(btfx::sim::leather{}, sp);
  btfx::scan_request req;
  req.dpi = 1200;
  const btfx::image_set raw = btfx::four_orientation_scan(scanner, req, [&](double phi) { scanner.place(phi); }).images;
  const btfx::registration_result r = btfx::register_scans(raw, 1200, 300);
  const auto fine = btfx::fine_lightness(raw, r, unit);
  for (size_t o = 0; o < 4; ++o) {
    CAPTURE(o);
    REQUIRE(fine[o].width() == r.width);
    REQUIRE(fine[o].height() == r.height);
    // Leather's texels are nearly uniform at 4 scan pixels each: the fine L* is the registered colour's L*
    // up to the sub-texel contrast; without the placements it is not (the test can fail).
    CHECK(ncc(fine[o], btfx::lightness_image(r.images[o])) > 0.99);
  }
  btfx::registration_result unplaced = r;
  for (size_t o = 1; o < 4; ++o) unplaced.transforms[o] = {};
  const auto unregistered = btfx::fine_lightness(raw, unplaced, unit);
  for (size_t o = 1; o < 4; ++o) CHECK(ncc(unregistered[o], btfx::lightness_image(r.images[o])) < 0.9);
}

TEST_CASE("fine lightness refuses bad factors and scans other than those registered",
          "[features][fine_lightness][hard]") {
  const btfx::image_set fine = stripes(32, 32);
  CHECK_THROWS_WITH(btfx::fine_lightness(fine, 1200, 300, {1.0, 1.0}),
                    Catch::Contains("2 alignment factors for scans of 3 channels"));
  CHECK_THROWS_WITH(btfx::fine_lightness(fine, 1200, 300, {1.0, 0.0, 1.0}),
                    Catch::Contains("f_1 = 0 must be finite and positive"));
  CHECK_THROWS_WITH(btfx::fine_lightness(fine, 1200, 300, {1.0, std::numeric_limits<double>::quiet_NaN(), 1.0}),
                    Catch::Contains("must be finite and positive"));
  btfx::registration_result r;
  r.width = r.height = 16, r.factor = 4, r.crop_x = 1;  // needs 68 pixels
  CHECK_THROWS_WITH(btfx::fine_lightness(fine, r, unit, false), Catch::Contains("not the scans that were registered"));
  btfx::image_set bad = fine;
  {
    btfx_test::fp_traps_off traps;
    bad[3](5, 7, 1) = std::numeric_limits<float>::infinity();
  }
  CHECK_THROWS_WITH(btfx::fine_lightness(bad, 1200, 300, unit), Catch::Contains("scan 270°"));
}

TEST_CASE("the surface descriptor uses a set's lightness; the set checks it", "[features][fine_lightness][hard]") {
  using sd = btfx::features<btfx::surface_descriptor>;
  btfx::feature_params p;
  p.w_s = 1, p.w_c = 0;
  btfx::image_set s = stripes(16, 12);
  for (size_t o = 0; o < 4; ++o)
    for (index_t x = 0; x < 16; ++x) s[o](x, 3, 0) = 0.2f * float(o);  // some structure in the differences
  const btfx::constraint_matrix own = sd::compute(s, p);
  // The lightness the descriptor would compute itself gives the same vectors.
  for (size_t o = 0; o < 4; ++o) s.lightness[o] = btfx::lightness_image(s[o]);
  CHECK((sd::compute(s, p) - own).cwiseAbs().maxCoeff() < 1e-6f);
  // Other lightness, other vectors.
  for (index_t x = 0; x < 16; ++x) s.lightness[0](x, 8, 0) += 10.f;
  CHECK((sd::compute(s, p) - own).cwiseAbs().maxCoeff() > 0.5f);

  btfx::image_set partial = stripes(16, 12);
  partial.lightness[2] = btfx::lightness_image(partial[2]);
  CHECK_THROWS_WITH(btfx::validate_image_set(partial, "scan"),
                    Catch::Contains("lightness 180° is given but lightness 0° is not"));
  btfx::image_set wrong = s;
  wrong.lightness[1] = btfx::image<float>(15, 12, 1, 50.f);
  CHECK_THROWS_WITH(btfx::validate_image_set(wrong, "scan"),
                    Catch::Contains("lightness 90° is 15x12x1 but must be 16x12x1"));
  btfx::image_set nan = s;
  {
    btfx_test::fp_traps_off traps;
    nan.lightness[3](4, 4, 0) = std::numeric_limits<float>::quiet_NaN();
  }
  CHECK_THROWS_WITH(sd::compute(nan, p), Catch::Contains("lightness 270°"));
}
