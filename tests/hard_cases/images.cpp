// [hard] images through histogram alignment, the features and the matcher: constant, black, a zero-mean
// channel, tiny σ, saturated 16-bit scans, NaN/Inf pixels, HDR highlights, values near 1e-30 and 1e30.
// Expected behaviour per case: docs/hard_cases.md.
#include "hard_support.hpp"
#include "../test_support.hpp"

#include <btfx/device/scanner_effects.hpp>

#include <limits>

using btfx::errc;
using btfx::index_t;

namespace {
using both_features = btfx::features<btfx::surface_descriptor, btfx::colour>;

btfx::image_set constant_set(index_t w, index_t h, float v) {
  btfx::image_set s;
  for (auto& im : s) im = btfx::image<float>(w, h, 3, v);
  return s;
}
/// Random positive images (a texture stand-in), every texel distinct.
btfx::image_set random_set(index_t w, index_t h, unsigned seed, float lo = 0.05f, float hi = 0.8f) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<float> u(lo, hi);
  btfx::image_set s;
  for (auto& im : s) {
    im = btfx::image<float>(w, h, 3);
    for (index_t i = 0; i < im.planes().size(); ++i) im.planes().data()[i] = u(rng);
  }
  return s;
}
btfx::extrapolation_params with_descriptor() {
  btfx::extrapolation_params p;
  p.features.w_s = 1;
  p.features.w_c = 1;
  return p;
}
bool finite_report(const btfx::match_report& r) {
  return hard::all_finite(r.matches.distance) && hard::all_finite(r.alignment);
}
}  // namespace

TEST_CASE("hard: constant and black images", "[hard][images]") {
  btfx::pixel_extrapolator<> ex;
  const auto sample = random_set(8, 8, 1);
  for (float v : {0.f, 0.37f}) {
    INFO("scans constant " << v);
    const auto r = ex.match(sample, constant_set(12, 10, v), with_descriptor());
    CHECK(finite_report(r));
    // One constraint vector for all scan texels: one match for all (ties go to the lowest index).
    for (index_t i : r.matches.index) CHECK(i == r.matches.index[0]);
    if (v == 0) CHECK(r.alignment == std::vector<double>{1, 1, 1});  // black: f_c = 1, documented
  }
  // A constant (or black) sample: every texel is equally near, so index 0 everywhere.
  for (float v : {0.f, 0.5f}) {
    const auto r = ex.match(constant_set(6, 6, v), random_set(9, 9, 2), with_descriptor());
    CHECK(finite_report(r));
    for (index_t i : r.matches.index) CHECK(i == 0);
  }
  // The surface descriptor of constant images is 0 (no structure), not 0/0.
  const auto c = both_features::compute(constant_set(5, 5, 0.2f), with_descriptor().features);
  CHECK(c.col(0).isZero(0));
  CHECK(c.col(1).isZero(0));
}

TEST_CASE("hard: a channel whose mean is 0, and tiny sigma relative to mu", "[hard][images]") {
  auto scans = random_set(10, 10, 3);
  for (auto& im : scans) im.plane(2).setZero();  // no blue in the scans
  auto sample = random_set(8, 8, 4);
  const auto f = btfx::histogram_alignment_factors(sample, scans);
  CHECK(f[2] == 1.0);
  CHECK(f[0] == Approx(btfx::channel_means(sample)[0] / btfx::channel_means(scans)[0]));
  btfx::pixel_extrapolator<> ex;
  CHECK(finite_report(ex.match(sample, scans, with_descriptor())));
  // Zero mean by cancellation (signed values, e.g. after an offset correction): f_c stays 1.
  for (auto& im : scans) {
    im.plane(1).setConstant(0.25f);
    for (index_t t = 0; t < im.texels(); t += 2) im.plane(1)(t) = -0.25f;
  }
  CHECK(btfx::histogram_alignment_factors(sample, scans)[1] == 1.0);
  // σ/μ = 1e-7: the descriptor images hold only rounding noise; they must stay finite and bounded.
  auto flat = constant_set(16, 16, 1000.f);
  for (auto& im : flat)
    for (index_t t = 0; t < im.texels(); ++t) im.plane(0)(t) += 1e-4f * float(t % 3);
  const auto c = both_features::compute(flat, with_descriptor().features);
  CHECK(c.array().isFinite().all());
  CHECK(c.leftCols(2).cwiseAbs().maxCoeff() <= 16.f);  // standardised (|n| ≤ √#texels) or 0
  CHECK(finite_report(ex.match(flat, flat, with_descriptor())));
}

TEST_CASE("hard: saturated 16-bit scans", "[hard][images]") {
  // Over-exposed scans: ×20 then the scanner's 16-bit quantisation clips most texels at code 65535 (1.0).
  auto scans = random_set(16, 16, 5);
  for (auto& im : scans) {
    im.planes() *= 20.f;
    btfx::quantisation::apply({}, {}, im, 16);
    CHECK(im.planes().maxCoeff() == 1.f);
  }
  index_t saturated = -1;
  for (index_t t = 0; t < scans[0].texels(); ++t) {
    bool all = true;
    for (const auto& im : scans) all = all && (im.planes().row(t).array() == 1.f).all();
    if (all) saturated = t;
  }
  REQUIRE(saturated >= 0);
  btfx::pixel_extrapolator<> ex;
  const auto sample = random_set(8, 8, 6);
  const auto r = ex.match(sample, scans, with_descriptor());
  CHECK(finite_report(r));
  // Every fully saturated texel has the same colour constraint; with w_s = 0 they share one match.
  const auto rc = ex.match(sample, scans);
  for (index_t t = 0; t < scans[0].texels(); ++t) {
    bool all = true;
    for (const auto& im : scans) all = all && (im.planes().row(t).array() == 1.f).all();
    if (all) CHECK(rc.matches.index[size_t(t)] == rc.matches.index[size_t(saturated)]);
  }
}

TEST_CASE("hard: NaN and Inf pixels give a clear error naming the image and pixel", "[hard][images]") {
  btfx::pixel_extrapolator<> ex;
  const float bad_values[] = {std::numeric_limits<float>::quiet_NaN(), std::numeric_limits<float>::infinity()};
  for (float bad : bad_values) {
    auto scans = random_set(6, 5, 7), sample = random_set(4, 4, 8);
    {
      btfx_test::fp_traps_off guard;
      scans[1](3, 2, 1) = bad;
      sample[2](1, 1, 0) = bad;
    }
    const auto a = hard::error_of([&] { ex.match(random_set(4, 4, 8), scans); });
    CHECK(a.first == errc::invalid_input);
    CHECK_THAT(a.second, Catch::Contains("scan image 90°: pixel (3, 2) channel 1 is not finite"));
    const auto b = hard::error_of([&] { ex.match(sample, random_set(6, 5, 7)); });
    CHECK_THAT(b.second, Catch::Contains("sample topview image 180°: pixel (1, 1) channel 0"));
    CHECK(hard::error_of([&] { both_features::compute(scans, with_descriptor().features); }).first ==
          errc::invalid_input);
    // Histogram alignment alone screens the means: f_c = 1 for the channel with the bad pixel, no trap.
    const auto f = btfx::histogram_alignment_factors(sample, random_set(4, 4, 9));
    CHECK(f[0] == 1.0);
    CHECK(hard::all_finite(f));
  }
}

TEST_CASE("hard: HDR highlights and values near 1e-30 and 1e30 through alignment, features and matching",
          "[hard][images]") {
  btfx::pixel_extrapolator<> ex;
  const auto sample = random_set(10, 10, 10);
  auto scans = random_set(14, 14, 11);
  const auto plain = ex.match(sample, scans);
  // Highlights 1e4 × the median in 2 % of the scan texels: finite, and the other texels keep good matches.
  auto hdr = scans;
  for (auto& im : hdr)
    for (index_t t = 0; t < im.texels(); t += 50) im.planes().row(t) *= 1e4f;
  const auto r = ex.match(sample, hdr, with_descriptor());
  CHECK(finite_report(r));
  // Power-of-two scales are exact through f_c (the ratio of means is unchanged) and the colour feature:
  // the same matches at 2^-100 and 2^100.
  for (float s : {0x1p-100f, 0x1p100f}) {
    auto sa = sample, sc = scans;
    for (auto& im : sa) im.planes() *= s;
    for (auto& im : sc) im.planes() *= s;
    const auto got = ex.match(sa, sc);
    CHECK(got.matches.index == plain.matches.index);
    CHECK(finite_report(got));
    // With the surface descriptor (L* is not scale-invariant) the output is finite.
    CHECK(finite_report(ex.match(sa, sc, with_descriptor())));
  }
  // Scans 1e30 against a sample near 1: f_c ≈ 1e-30, finite; aligned values that would overflow a float
  // are an error, not Inf.
  auto bright = scans;
  for (auto& im : bright) im.planes() *= 1e30f;
  CHECK(finite_report(ex.match(sample, bright)));
  btfx::image_set huge = constant_set(4, 4, 3e38f);
  CHECK(hard::error_of([&] { btfx::apply_histogram_alignment(huge, {2.0, 1.0, 1.0}); }).first == errc::invalid_input);
}
