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
