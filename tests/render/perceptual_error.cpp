#include "fixtures.hpp"

#include <catch2/catch.hpp>

using btfx::index_t;

TEST_CASE("perceptual error: SSIM 1 for the same BTF, lower as the eigen-textures are disturbed", "[render][ssim]") {
  const auto ref = render_test::leather(32, 32, 8);
  const auto same = btfx::perceptual_error(ref, ref);
  CHECK(same.mean_ssim == 1.0);
  CHECK(same.min_ssim == 1.0);
  CHECK(same.per_condition.size() == btfx::standard_conditions().size());
  double previous = 1;
  for (const double noise : {0.05, 0.4, 2.0}) {
    auto test = ref;
    const double scale = ref.eigen_textures().cwiseAbs().mean();
    for (index_t t = 0; t < ref.texels(); ++t)
      for (index_t j = 0; j < ref.components(); ++j)
        test.eigen_textures()(t, j) += float(noise * scale * btfx::normal01(7, std::uint64_t(t * 64 + j)));
    const auto r = btfx::perceptual_error(ref, test);
    CHECK(r.mean_ssim < previous);
    CHECK(r.min_ssim <= r.mean_ssim);
    previous = r.mean_ssim;
  }
  CHECK(previous < 0.85);
}

TEST_CASE("perceptual error of DFMF BTFs: rendered through dfmf_evaluator, no conversion", "[render][ssim]") {
  const auto ref = render_test::leather(32, 32, 8);
  auto low = ref;
  low.truncate(2);
  // RGB: the DFMF renders as the TSVD it came from, to float rounding.
  const auto tsvd = btfx::perceptual_error(ref, low);
  const auto dfmf = btfx::perceptual_error(btfx::to_dfmf(ref), btfx::to_dfmf(low));
  REQUIRE(dfmf.per_condition.size() == tsvd.per_condition.size());
  for (size_t i = 0; i < tsvd.per_condition.size(); ++i)
    CHECK(dfmf.per_condition[i] == Approx(tsvd.per_condition[i]).margin(2e-3));
  CHECK(tsvd.mean_ssim < 0.999);
  // The renderings themselves give the same numbers, also for mixed kinds and a non-linear colour model.
  const auto from_images =
      btfx::perceptual_error(btfx::condition_renderings(ref), btfx::condition_renderings(low), btfx::ssim_params{});
  CHECK(from_images.per_condition == tsvd.per_condition);
  btfx::dfmf_conversion_params ylog;
  ylog.colour.model = btfx::colour_model::ylog_u_over_y;
  const auto ref_ylog = btfx::to_dfmf(ref, ylog);
  const auto mixed = btfx::perceptual_error(ref, ref_ylog);
  CHECK(mixed.per_condition ==
        btfx::perceptual_error(btfx::condition_renderings(ref), btfx::condition_renderings(ref_ylog)).per_condition);
  CHECK(mixed.mean_ssim < 1);
  CHECK(btfx::perceptual_error(ref_ylog, ref_ylog).mean_ssim == 1.0);
  CHECK_THROWS_AS(btfx::perceptual_error(btfx::condition_renderings(ref), {}), btfx::error);
}

TEST_CASE("condition renderings fill the frame: no background at the borders", "[render]") {
  const auto btf = render_test::leather(20, 16);
  const btfx::btf_evaluator<float, btfx::knn_directions<3>> ev(btf);
  for (const auto& c : btfx::standard_conditions()) {
    const auto img = btfx::render_condition(ev, c, 256, 1);
    CHECK(img.width() >= 14);
    for (const index_t x : {index_t(0), img.width() - 1})
      for (const index_t y : {index_t(0), img.height() - 1}) CHECK(img(x, y, 0) + img(x, y, 1) + img(x, y, 2) > 0.f);
  }
}
