#include <btfx/btf/evaluator.hpp>
#include <btfx/btf/mip_pyramid.hpp>

#include <catch2/catch.hpp>

#include <algorithm>
#include <cstdlib>
#include <limits>

using btfx::index_t;

namespace {
btfx::tsvd_btf<float> random_btf(index_t w, index_t h, index_t k, unsigned seed) {
  std::srand(seed);
  const auto smp = btfx::angular_sampling::coarse();
  using M = btfx::tsvd_btf<float>::matrix;
  M u = M::Random(3 * smp.light_count() * smp.view_count(), k), vs = M::Random(w * h, k);
  return btfx::tsvd_btf<float>(u, btfx::tsvd_btf<float>::vector::Ones(k), vs, smp, w, h);
}
float gap(const Eigen::Array3f& a, const Eigen::Array3f& b) {
  return (a - b).abs().maxCoeff() / std::max(1e-3f, b.abs().maxCoeff());
}
const Eigen::Vector3d mip_wi = btfx::direction::from_degrees(35, 70).vector(),
                      mip_wo = btfx::direction::from_degrees(20, 250).vector();
}  // namespace

TEST_CASE("mip pyramid: a level-L texel evaluates to the mean of the finer texels' evaluations", "[btf][mip]") {
  for (auto [w, h] : {std::pair<index_t, index_t>{8, 8}, {5, 3}}) {
    const auto btf = random_btf(w, h, 5, 3);
    const btfx::btf_evaluator<float, btfx::barycentric_directions, btfx::nearest_texel> texel(btf);
    const btfx::btf_evaluator<float, btfx::barycentric_directions, btfx::bilinear_texels> ev(btf);
    const btfx::mip_pyramid<decltype(ev)> pyr(ev);
    float worst = 0;
    for (int level = 1; level < pyr.levels(); ++level) {
      const index_t lw = pyr.width(level), lh = pyr.height(level), s = index_t(1) << level;
      for (index_t y = 0; y < lh; ++y)
        for (index_t x = 0; x < lw; ++x) {
          Eigen::Array3d mean(0, 0, 0);
          int n = 0;  // the level-0 texels under (x, y): the edge ones of odd sizes cover fewer
          for (index_t yy = y * s; yy < std::min((y + 1) * s, h); ++yy)
            for (index_t xx = x * s; xx < std::min((x + 1) * s, w); ++xx, ++n)
              mean += texel.eval((double(xx) + 0.5) / double(w), (double(yy) + 0.5) / double(h), mip_wi, mip_wo)
                          .cast<double>();
          if (w % 2 == 0)  // odd sizes: a coarse texel is the mean of means, equal only for the power-of-two case
            worst = std::max(worst, gap(pyr.eval_level(level, (double(x) + 0.5) / double(lw),
                                                       (double(y) + 0.5) / double(lh), mip_wi, mip_wo),
                                        (mean / n).cast<float>()));
        }
    }
    INFO(w << "×" << h);
    CHECK(worst < 1e-5f);
    // The top level is the texture mean, `eval_mean` (exact for 8 × 8).
    if (w == 8)
      CHECK(gap(pyr.eval_level(pyr.levels() - 1, 0.3, 0.9, mip_wi, mip_wo), ev.eval_mean(mip_wi, mip_wo)) < 1e-5f);
    CHECK(pyr.width(pyr.levels() - 1) == 1);
    CHECK(pyr.height(pyr.levels() - 1) == 1);
  }
}

TEST_CASE("mip pyramid: footprints 0, NaN and Inf; anisotropic probes; wrap vs clamp; memory", "[btf][mip]") {
  const auto btf = random_btf(16, 16, 4, 4);
  const btfx::btf_evaluator<float, btfx::nearest_direction, btfx::bilinear_texels> ev(btf);
  const btfx::mip_pyramid<decltype(ev)> wrap(ev);
  const btfx::mip_pyramid<decltype(ev), btfx::clamp_addressing> clamp(ev);
  btfx::filter_params iso;
  iso.max_anisotropy = 1;
  const btfx::mip_pyramid<decltype(ev)> isotropic(ev, iso);
  const double nan = std::numeric_limits<double>::quiet_NaN(), inf = std::numeric_limits<double>::infinity();
  for (double u : {0.13, 0.5, 0.97})
    for (double v : {0.02, 0.41}) {
      // zero footprint: the bilinear evaluation of the BTF itself
      CHECK(gap(wrap.eval({u, v, 0, 0, 0, 0}, mip_wi, mip_wo), ev.eval(u, v, mip_wi, mip_wo)) < 1e-5f);
      CHECK(gap(wrap.eval({u, v, nan, 0, 0, nan}, mip_wi, mip_wo), ev.eval(u, v, mip_wi, mip_wo)) < 1e-5f);
      // infinite footprint: the coarsest level, the texture mean
      CHECK(gap(wrap.eval({u, v, inf, 0, 0, inf}, mip_wi, mip_wo), ev.eval_mean(mip_wi, mip_wo)) < 1e-5f);
      // 8 texels along x, 1 along y: isotropic = level 3; anisotropic = 8 bilinear probes one texel apart
      const btfx::footprint f{u, v, 8.0 / 16, 0, 0, 1.0 / 16};
      Eigen::Array3d probes(0, 0, 0);
      for (int i = 0; i < 8; ++i)
        probes += ev.eval(u + ((i + 0.5) / 8 - 0.5) * 0.5, v, mip_wi, mip_wo).cast<double>() / 8;
      CHECK(gap(wrap.eval(f, mip_wi, mip_wo), probes.cast<float>()) < 1e-5f);
      CHECK(gap(isotropic.eval(f, mip_wi, mip_wo), wrap.eval_level(3, u, v, mip_wi, mip_wo)) < 1e-5f);
    }
  // At u = 0 wrap blends the last and first columns, clamp takes the first.
  const double v = (3 + 0.5) / 16;
  const auto first = ev.eval(0.5 / 16, v, mip_wi, mip_wo), last = ev.eval(15.5 / 16, v, mip_wi, mip_wo);
  CHECK(gap(wrap.eval_level(0, 0, v, mip_wi, mip_wo), (first + last) / 2) < 1e-5f);
  CHECK(gap(clamp.eval_level(0, 0, v, mip_wi, mip_wo), first) < 1e-5f);
  CHECK(gap(clamp.eval_level(0, -3.0, v, mip_wi, mip_wo), first) < 1e-5f);
  CHECK(gap(wrap.eval_level(0, 1.5, 0.25, mip_wi, mip_wo), ev.eval(0.5, 0.25, mip_wi, mip_wo)) < 1e-5f);
  // Memory: levels 1 … above the eigen-textures: ≤ 0.34 of them for 256² (1/3 for powers of two).
  const auto big = random_btf(256, 256, 4, 5);
  const btfx::btf_evaluator<float> eb(big);
  const btfx::mip_pyramid<decltype(eb)> pb(eb);
  const double ratio = double(pb.extra_bytes()) / (double(big.eigen_textures().size()) * double(sizeof(float)));
  INFO("extra / VΣ = " << ratio);
  CHECK(ratio < 0.34);
  CHECK(pb.levels() == 9);
}
