// Colour calibration (Sec. 3.2.1, Table 1): the fit recovers the simulated scanner's o, m, γ from a chart scan.
#include <btfx/device/simulated_colour_checker.hpp>
#include <btfx/features/colour_calibration.hpp>

#include <catch2/catch.hpp>

#include "../test_support.hpp"

#include <limits>

using btfx::index_t;

namespace {
// m and γ within 1 %, o within ±0.002 of the scanner's response (the bound the issue asks for).
void check_recovers(const btfx::colour_calibration& cal, const btfx::colour_response::params& truth,
                    double m_scale = 1.0) {
  for (size_t c = 0; c < 3; ++c) {
    INFO("channel " << c << ": o " << cal.correction.offset[c] << " m " << cal.correction.multiplier[c] << " γ "
                    << cal.correction.gamma[c] << " rms " << cal.rms_raw[c]);
    CHECK(std::abs(cal.correction.offset[c] - truth.offset[c]) <= 0.002);
    CHECK(std::abs(cal.correction.multiplier[c] / (truth.multiplier[c] * m_scale) - 1) <= 0.01);
    CHECK(std::abs(cal.correction.gamma[c] / truth.gamma[c] - 1) <= 0.01);
  }
}
}  // namespace

TEST_CASE("the fit recovers Table 1b exactly from noiseless grey values", "[features][calibration]") {
  const btfx::colour_response::params truth;
  btfx::colour_calibration_params p;
  for (index_t c = 0; c < 3; ++c) {
    std::array<double, 6> raw{};
    for (size_t s = 0; s < 6; ++s)
      raw[s] = btfx::colour_response::encode(truth, c, btfx::colour_checker_grey_reflectance[s]);
    double o, m, g, rms;
    std::array<bool, 6> used{true, true, true, true, true, true};
    btfx::fit_colour_channel(raw, btfx::colour_checker_grey_reflectance, used, p, o, m, g, rms, c);
    CHECK(o == Approx(truth.offset[size_t(c)]).margin(1e-7));
    CHECK(m == Approx(truth.multiplier[size_t(c)]).epsilon(1e-6));
    CHECK(g == Approx(truth.gamma[size_t(c)]).epsilon(1e-6));
    CHECK(rms < 1e-9);
  }
}

TEST_CASE("a chart scan, placed with an offset and rotation, calibrates within 1 % (m, γ) and ±0.002 (o)",
          "[features][calibration]") {
  btfx::sim::colour_checker_params p;
  p.rotation_deg = GENERATE(0.0, 2.5, -7.0);
  p.shift_x_px = 5.3;
  p.shift_y_px = -3.7;
  p.noise = GENERATE(false, true);
  const auto cal = btfx::calibrate_colour(btfx::sim::colour_checker_scan(p));
  CHECK(cal.patches.rotation_deg == Approx(p.rotation_deg).margin(0.3));
  CHECK(!cal.patches.upside_down);
  check_recovers(cal, p.response);
  // Corrected greys land on Table 1a.
  for (size_t c = 0; c < 3; ++c) CHECK(cal.max_linear_error[c] < 0.004);
}

TEST_CASE("other scanner responses and a chart turned by 180° are recovered too", "[features][calibration]") {
  btfx::sim::colour_checker_params p;
  p.upside_down = true;
  p.rotation_deg = 1.5;
  p.response.offset = {0.0, 0.03, -0.01};
  p.response.multiplier = {0.9, 1.3, 1.05};
  p.response.gamma = {2.2, 1.4, 1.0};
  p.patch_px = 40;  // γ = 2.2 squeezes the dark greys together: more pixels per patch average the noise down
  const auto cal = btfx::calibrate_colour(btfx::sim::colour_checker_scan(p));
  CHECK(cal.patches.upside_down);
  check_recovers(cal, p.response);
}

TEST_CASE("calibration applies Table 1b's correction to a scan", "[features][calibration]") {
  const btfx::colour_response::params truth;
  btfx::colour_correction k{truth.offset, truth.multiplier, truth.gamma};
  btfx::image<float> scan(3, 1, 3);
  const double v[3] = {0.02, 0.3, 0.9};
  for (index_t x = 0; x < 3; ++x)
    for (index_t c = 0; c < 3; ++c) scan(x, 0, c) = float(btfx::colour_response::encode(truth, c, v[x]));
  k.apply(scan);
  for (index_t x = 0; x < 3; ++x)
    for (index_t c = 0; c < 3; ++c) CHECK(scan(x, 0, c) == Approx(v[x]).epsilon(1e-5));
}

TEST_CASE("calibration hard cases: saturated whites, flat scans, NaN pixels, too few patches",
          "[features][calibration][hard]") {
  SECTION("saturated bright patches are left out; the rest still fits") {
    btfx::sim::colour_checker_params p;
    p.illumination = 1.5;  // white and N8 clip in every channel
    const auto cal = btfx::calibrate_colour(btfx::sim::colour_checker_scan(p));
    for (size_t c = 0; c < 3; ++c) {
      CHECK(!cal.used[c][5]);
      CHECK(cal.used[c][0]);
    }
    check_recovers(cal, p.response, 1 / 1.5);  // the scan is 1.5× brighter, so linear = reflectance needs m / 1.5
  }
  SECTION("an overexposed chart with fewer than three unclipped greys is a clear error") {
    btfx::sim::colour_checker_params p;
    p.illumination = 12;
    CHECK_THROWS_WITH(btfx::calibrate_colour(btfx::sim::colour_checker_scan(p)), Catch::Contains("unclipped"));
  }
  SECTION("a flat scan has no chart") {
    const btfx::image<float> flat(80, 60, 3, 0.5f);
    CHECK_THROWS_WITH(btfx::calibrate_colour(flat), Catch::Contains("no chart found"));
  }
  SECTION("NaN pixels are named") {
    auto scan = btfx::sim::colour_checker_scan({});
    {
      btfx_test::fp_traps_off guard;
      scan(10, 12, 1) = std::numeric_limits<float>::quiet_NaN();
    }
    CHECK_THROWS_WITH(btfx::calibrate_colour(scan), Catch::Contains("pixel (10, 12) channel 1 is not finite"));
  }
  SECTION("greys that get darker with reflectance are refused") {
    std::array<double, 6> raw{0.9, 0.8, 0.6, 0.5, 0.3, 0.1};
    double o, m, g, rms;
    CHECK_THROWS_WITH(btfx::fit_colour_channel(raw, btfx::colour_checker_grey_reflectance,
                                               {true, true, true, true, true, true}, {}, o, m, g, rms),
                      Catch::Contains("do not get brighter"));
  }
  SECTION("a correction with a non-positive gamma is refused when applied") {
    btfx::colour_correction k;
    k.gamma[1] = 0;
    btfx::image<float> img(2, 2, 3, 0.5f);
    CHECK_THROWS_WITH(k.apply(img), Catch::Contains("γ = 0"));
  }
}
