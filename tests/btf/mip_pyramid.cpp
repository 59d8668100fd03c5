#include <btfx/btf/dfmf_btf.hpp>
#include <btfx/btf/dfmf_evaluator.hpp>
#include <btfx/btf/dfmf_mip_pyramid.hpp>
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
/// All values positive (U and VΣ in [0.1, 1.1]), so the DFMF's log-luminance model can store them.
btfx::tsvd_btf<float> positive_btf(index_t w, index_t h, index_t k, unsigned seed) {
  std::srand(seed);
  const auto smp = btfx::angular_sampling::coarse();
  using M = btfx::tsvd_btf<float>::matrix;
  const M u = (M::Random(3 * smp.light_count() * smp.view_count(), k).array().abs() + 0.1f).matrix(),
          vs = (M::Random(w * h, k).array().abs() + 0.1f).matrix();
  return btfx::tsvd_btf<float>(u, btfx::tsvd_btf<float>::vector::Ones(k), vs, smp, w, h);
}
btfx::dfmf_btf<float> as_dfmf(const btfx::tsvd_btf<float>& t, btfx::colour_model m) {
  btfx::dfmf_conversion_params p;
  p.colour.model = m;
  return btfx::to_dfmf(t, p);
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

TEST_CASE("mip pyramid of a DFMF: rgb averages the values, a non-linear model its stored values", "[btf][mip][dfmf]") {
  const auto tsvd = positive_btf(8, 8, 4, 6);
  const btfx::btf_evaluator<float, btfx::nearest_direction, btfx::bilinear_texels> tsvd_ev(tsvd);
  const btfx::mip_pyramid<decltype(tsvd_ev)> tsvd_pyr(tsvd_ev);
  using texel_eval = btfx::dfmf_evaluator<float, btfx::nearest_direction, btfx::nearest_texel>;
  using bilinear_eval = btfx::dfmf_evaluator<float, btfx::nearest_direction, btfx::bilinear_texels>;

  // rgb: linear, so a level-1 texel is the mean of the four texels' values; the same filtered values as the TSVD's
  // pyramid (the conversion is exact), for any footprint; the top level is the texture mean.
  const auto rgb = as_dfmf(tsvd, btfx::colour_model::rgb);
  const texel_eval rgb_texel(rgb);
  const bilinear_eval rgb_ev(rgb);
  const btfx::mip_pyramid<bilinear_eval> rgb_pyr(rgb_ev);
  CHECK(rgb_pyr.levels() == tsvd_pyr.levels());
  float worst_mean = 0, worst_tsvd = 0;
  for (index_t y = 0; y < 4; ++y)
    for (index_t x = 0; x < 4; ++x) {
      Eigen::Array3f mean(0, 0, 0);
      for (index_t yy = 2 * y; yy < 2 * y + 2; ++yy)
        for (index_t xx = 2 * x; xx < 2 * x + 2; ++xx)
          mean += rgb_texel.eval((double(xx) + 0.5) / 8, (double(yy) + 0.5) / 8, mip_wi, mip_wo) / 4;
      worst_mean = std::max(
          worst_mean, gap(rgb_pyr.eval_level(1, (double(x) + 0.5) / 4, (double(y) + 0.5) / 4, mip_wi, mip_wo), mean));
    }
  for (const btfx::footprint& f :
       {btfx::footprint{0.31, 0.62, 0, 0, 0, 0}, btfx::footprint{0.31, 0.62, 0.2, 0, 0, 0.05},
        btfx::footprint{0.7, 0.1, 0.1, 0.1, -0.1, 0.1}})
    worst_tsvd = std::max(worst_tsvd, gap(rgb_pyr.eval(f, mip_wi, mip_wo), tsvd_pyr.eval(f, mip_wi, mip_wo)));
  CHECK(worst_mean < 1e-5f);
  CHECK(worst_tsvd < 1e-4f);
  CHECK(gap(rgb_pyr.eval_level(rgb_pyr.levels() - 1, 0.2, 0.7, mip_wi, mip_wo), rgb_ev.eval_mean(mip_wi, mip_wo)) <
        1e-5f);
  CHECK(rgb_pyr.extra_bytes() == 3 * btfx::mip_pyramid<btfx::btf_evaluator<float>>(rgb_ev.plane(0)).extra_bytes());

  // Ylog U/Y V/Y: a level-1 texel decodes the mean of the four texels' stored values (log Y averaged: Y's
  // geometric mean), which is not the mean of their values; at a texel centre level 0 is the evaluator's value.
  const auto ylog = as_dfmf(tsvd, btfx::colour_model::ylog_u_over_y);
  const texel_eval ylog_texel(ylog);
  const bilinear_eval ylog_ev(ylog);
  const btfx::mip_pyramid<bilinear_eval> ylog_pyr(ylog_ev);
  float worst_decoded = 0, worst_centre = 0, largest_gap_to_mean = 0;
  for (index_t y = 0; y < 4; ++y)
    for (index_t x = 0; x < 4; ++x) {
      std::array<double, 3> stored{};
      Eigen::Array3f mean(0, 0, 0);
      for (index_t yy = 2 * y; yy < 2 * y + 2; ++yy)
        for (index_t xx = 2 * x; xx < 2 * x + 2; ++xx) {
          const double u = (double(xx) + 0.5) / 8, v = (double(yy) + 0.5) / 8;
          for (index_t c = 0; c < 3; ++c) stored[size_t(c)] += ylog_texel.plane(c).eval(u, v, mip_wi, mip_wo)(0) / 4;
          mean += ylog_texel.eval(u, v, mip_wi, mip_wo) / 4;
          worst_centre = std::max(worst_centre, gap(ylog_pyr.eval({u, v, 0, 0, 0, 0}, mip_wi, mip_wo),
                                                    ylog_texel.eval(u, v, mip_wi, mip_wo)));
        }
      const auto want = btfx::decode_colour(ylog.colour(), stored);
      const Eigen::Array3f level1 =
          ylog_pyr.eval_level(1, (double(x) + 0.5) / 4, (double(y) + 0.5) / 4, mip_wi, mip_wo);
      worst_decoded = std::max(worst_decoded, gap(level1, Eigen::Array3d(want[0], want[1], want[2]).cast<float>()));
      largest_gap_to_mean = std::max(largest_gap_to_mean, gap(level1, mean));
    }
  INFO("ylog level 1 against the mean of the values: up to " << largest_gap_to_mean);
  CHECK(worst_decoded < 1e-5f);
  CHECK(worst_centre < 1e-5f);
  CHECK(largest_gap_to_mean > 1e-3f);
  // Non-finite and infinite footprints stay defined: level 0 and the coarsest level.
  const double inf = std::numeric_limits<double>::infinity();
  CHECK(ylog_pyr.eval({0.3, 0.4, inf, 0, 0, inf}, mip_wi, mip_wo).isFinite().all());
  CHECK(gap(ylog_pyr.eval({0.3, 0.4, inf, 0, 0, inf}, mip_wi, mip_wo),
            ylog_pyr.eval_level(ylog_pyr.levels() - 1, 0.9, 0.9, mip_wi, mip_wo)) < 1e-6f);
}
