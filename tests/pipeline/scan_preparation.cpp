#include "support.hpp"

#include <catch2/catch.hpp>

using btfx_test::error_of;

TEST_CASE("prepare_scans refuses the combinations that cannot work, before any work", "[pipeline]") {
  const btfx::btf_file sample = btfx_test::pipeline_sample();
  auto refusal = [&](auto&& set) {
    btfx::pipeline_params p;
    set(p);
    return error_of([&] { btfx::prepare_scans(btfx_test::pipeline_scans(), sample, p); });
  };
  using Catch::Contains;
  CHECK_THAT(refusal([](btfx::pipeline_params& p) { p.preparation.register_scans = true; }),
             Contains("--register needs --scan-dpi") && Contains("register_scans needs scan_dpi"));
  CHECK_THAT(
      refusal([](btfx::pipeline_params& p) { p.preparation.scan_dpi = 600, p.preparation.repair_defocus = true; }),
      Contains("--repair-defocus needs --register") && Contains("repair_defocus needs register_scans"));
  CHECK_THAT(refusal([](btfx::pipeline_params& p) { p.preparation.repair_defocus = true; }),
             Contains("--repair-defocus needs --register"));
  CHECK_THAT(refusal([](btfx::pipeline_params& p) {
               p.preparation.scan_dpi = 600;
               p.preparation.same_light = btfx::registration_params::same_light_use::never;
             }),
             Contains("--same-light needs --register") && Contains("same_light needs register_scans"));
  CHECK_THAT(refusal([](btfx::pipeline_params& p) {
               p.preparation.scan_dpi = 600, p.preparation.fine_descriptors = true;  // w_s = 0
             }),
             Contains("--fine-descriptors needs --ws > 0") && Contains("features.w_s > 0"));
  CHECK_THAT(refusal([](btfx::pipeline_params& p) {
               p.preparation.fine_descriptors = true, p.extrapolation.features.w_s = 1;
             }),
             Contains("--fine-descriptors needs --scan-dpi"));
  CHECK_THAT(refusal([](btfx::pipeline_params& p) { p.preparation.texel_dpi = 0; }),
             Contains("--texel-dpi must be positive"));
  CHECK_THAT(refusal([](btfx::pipeline_params& p) { p.preparation.scan_dpi = -300; }),
             Contains("--scan-dpi must be positive"));
}

TEST_CASE("prepare_scans: scans on the texel grid pass through; with a scan dpi they are resampled to the texel dpi",
          "[pipeline]") {
  const btfx::btf_file sample = btfx_test::pipeline_sample();
  const auto& g = btfx_test::pipeline_truth();
  btfx::pipeline_params p;
  btfx::prepared_scans same = btfx::prepare_scans(btfx_test::pipeline_scans(), sample, p);
  for (size_t o = 0; o < 4; ++o) CHECK(same.images[o].planes() == g.scans[o].planes());
  CHECK_FALSE(same.registration);
  CHECK_FALSE(same.sample_topviews);  // nothing needed them
  // The texel pitch falls back to the sample's ppmm, else 300 dpi.
  const double ppmm = double(sample.metadata().ppmm);
  CHECK(same.texel_dpi == Approx(ppmm > 0 ? ppmm * 25.4 : 300.0));

  p.preparation.scan_dpi = 300;
  p.preparation.texel_dpi = 150;
  const btfx::prepared_scans half = btfx::prepare_scans(btfx_test::pipeline_scans(), sample, p);
  for (size_t o = 0; o < 4; ++o) CHECK(half.images[o].planes() == btfx::resample(g.scans[o], 300, 150).planes());
  CHECK(half.texel_dpi == 150);
  REQUIRE(half.stage_seconds.size() == 1);
  CHECK(half.stage_seconds[0].first == "resample");

  // Fine descriptors: L̃ from the scans at their own resolution, of the colour aligned to the sample (Eq. 1–2).
  p.preparation.fine_descriptors = true;
  p.extrapolation.features.w_s = 1;
  btfx::prepared_scans fine = btfx::prepare_scans(btfx_test::pipeline_scans(), sample, p);
  REQUIRE(fine.images.has_lightness());
  REQUIRE(fine.sample_topviews);
  const auto f = btfx::histogram_alignment_factors(*fine.sample_topviews, fine.images);
  const auto expected = btfx::fine_lightness(g.scans, 300, 150, f);
  for (size_t o = 0; o < 4; ++o) CHECK(fine.images.lightness[o].planes() == expected[o].planes());
}

TEST_CASE("prepare_scans refuses saturated raw scans, naming the scan", "[pipeline][hard]") {
  const btfx::btf_file sample = btfx_test::pipeline_sample();
  auto clipped = [&](btfx::index_t per_mille) {
    btfx::raw_scans raw = btfx_test::pipeline_scans();
    btfx::image<float>& img = raw.images[2];
    for (btfx::index_t t = 0; t < img.texels() * per_mille / 1000; ++t) img.planes()(t, 1) = 1.f;
    btfx::pipeline_params p;
    p.preparation.scan_dpi = 600, p.preparation.register_scans = true;
    return error_of([&] { btfx::prepare_scans(std::move(raw), sample, p); });
  };
  CHECK_THAT(clipped(50), Catch::Contains("scan 180°: 5 % of its pixels are saturated") &&
                              Catch::Contains("scan again with less brightness or exposure"));
  CHECK_THAT(clipped(5), !Catch::Contains("saturated"));  // a few clipped highlights pass
}
