#include <btfx/btf/dfmf_evaluator.hpp>
#include <btfx/btf/exact_svd.hpp>
#include <btfx/btf/sampling.hpp>
#include <btfx/render/camera.hpp>
#include <btfx/render/renderer.hpp>
#include <btfx/render/shape.hpp>
#include <btfx/sim/dome_simulator.hpp>
#include <btfx/sim/leather.hpp>
#include <btfx/sim/surface_map.hpp>

#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <random>

using btfx::index_t;

namespace {
btfx::tsvd_btf<float> leather_btf() {
  const auto map = btfx::sim::surface_map::of(btfx::sim::leather{}, 0, 0, 4, 3);
  const btfx::sim::dome_simulator<btfx::sim::shading<btfx::sim::lambert, btfx::sim::ggx_specular>> dome(
      map, btfx::angular_sampling::coarse());
  btfx::compression_params p;
  p.components = 6;
  return btfx::make_tsvd_btf<float>(btfx::exact_svd::compress(dome, p), dome.sampling(), 4, 3);
}
btfx::dfmf_btf<float> as_dfmf(const btfx::tsvd_btf<float>& t, btfx::colour_model m, bool cosine_included) {
  btfx::dfmf_conversion_params p;
  p.colour.model = m;
  auto d = btfx::to_dfmf(t, p);
  d.metadata().cosine_included = cosine_included;
  return d;
}
/// The decoded DFMF as an exact TSVD: U = the decoded values (rows × texels), VΣ = identity.
btfx::tsvd_btf<float> decoded(const btfx::dfmf_btf<float>& d) {
  const btfx::dfmf_column_source<float> src(d);
  Eigen::MatrixXd values(src.rows(), src.cols());
  src.read_columns(0, src.cols(), values);
  using M = btfx::tsvd_btf<float>::matrix;
  btfx::btf_metadata meta;
  meta.cosine_included = d.metadata().cosine_included;
  return btfx::tsvd_btf<float>(M(values.cast<float>()), btfx::tsvd_btf<float>::vector::Ones(src.cols()),
                               M(M::Identity(src.cols(), src.cols())), d.sampling(), d.width(), d.height(), 3, meta);
}
/// The same BTF with |x| for every factor. Evaluated like the original it gives, per value, the sum of the
/// magnitudes of the terms the float evaluation adds (all pair, tap and fade weights are ≥ 0): a sum of n terms
/// is exact to n·u times that scale (u = 2⁻²⁴), whatever the order of its additions.
btfx::dfmf_btf<float> magnitudes(const btfx::dfmf_btf<float>& d) {
  using P = btfx::tsvd_btf<float>;
  std::vector<P> planes;
  for (const P& p : d.planes())
    planes.emplace_back(P::matrix(p.eigen_abrdfs().cwiseAbs()), P::vector(p.sigma().cwiseAbs()),
                        P::matrix(p.eigen_textures().cwiseAbs()), p.sampling(), p.width(), p.height(), 1, p.metadata());
  return btfx::dfmf_btf<float>(std::move(planes), d.colour(), d.metadata());
}
/// The worst difference between the direct and the decode-then-evaluate value over 2000 random lookups:
/// relative to the value (floor 10⁻³) or, with `in_rounding_units`, in units of u times the value's term
/// magnitudes (rgb only: a non-linear model's decode is not a sum of the factors' terms).
template <class Angular, class Spatial>
double worst_difference(const btfx::dfmf_btf<float>& d, const btfx::tsvd_btf<float>& ref, bool in_rounding_units) {
  const auto mag = magnitudes(d);
  const btfx::dfmf_evaluator<float, Angular, Spatial> direct(d), scale(mag);
  const btfx::btf_evaluator<float, Angular, Spatial> reference(ref);
  std::mt19937 rng(21);
  std::uniform_real_distribution<double> u01(0, 1);
  double worst = 0;
  for (int i = 0; i < 2000; ++i) {
    const double u = 2 * u01(rng) - 0.5, v = u01(rng);
    // θ_i up to 89°: inside and beyond the hull (67.5°), where the fade applies
    const Eigen::Vector3d wi = btfx::direction::from_degrees(89 * u01(rng), 360 * u01(rng)).vector();
    const Eigen::Vector3d wo = btfx::direction::from_degrees(80 * u01(rng), 360 * u01(rng)).vector();
    const Eigen::Array3d a = direct.eval(u, v, wi, wo).template cast<double>(),
                         b = reference.eval(u, v, wi, wo).template cast<double>();
    if (in_rounding_units)
      worst = std::max(
          worst, ((a - b).abs() / (scale.eval(u, v, wi, wo).template cast<double>() + b.abs()).max(1e-30)).maxCoeff() /
                     0x1p-24);
    else worst = std::max(worst, (a - b).abs().maxCoeff() / std::max(1e-3, b.abs().maxCoeff()));
  }
  return worst;
}
}  // namespace

TEST_CASE("dfmf_evaluator equals decode-then-evaluate, colour models 0 and 11", "[btf][eval][dfmf]") {
  const auto t = leather_btf();
  for (auto model : {btfx::colour_model::rgb, btfx::colour_model::ylog_u_over_y})
    for (bool cos_in : {true, false}) {
      const auto d = as_dfmf(t, model, cos_in);
      const auto ref = decoded(d);
      INFO("model " << btfx::to_string(model) << ", cosine flag " << cos_in);
      // rgb: each value is a float sum of ~20 terms (k = 6 products, 4 taps, up to 9 pairs, fade), so its
      // rounding is bounded by ~20 u of the terms' magnitudes (measured: 2–5 u), while a value near zero made
      // of cancelling terms may be off by more than 2e-5 of itself. Model 11's decode is no sum of the factors'
      // terms: it keeps the bound relative to the value (measured: under 1e-6).
      const bool rgb = model == btfx::colour_model::rgb;
      const double bound = rgb ? 20 : 2e-5;
      CHECK(worst_difference<btfx::barycentric_directions, btfx::bilinear_texels>(d, ref, rgb) < bound);
      CHECK(worst_difference<btfx::nearest_direction, btfx::nearest_texel>(d, ref, rgb) < bound);
      CHECK(worst_difference<btfx::knn_directions<3>, btfx::bilinear_texels>(d, ref, rgb) < bound);
    }
}

TEST_CASE("dfmf_evaluator: model 11 interpolates decoded values, not log-domain ones", "[btf][eval][dfmf]") {
  // Halfway between two texels the value is the mean of the two decoded values; blending the stored
  // Ylog values would give their geometric mean, darker where the texels differ.
  const auto d = as_dfmf(leather_btf(), btfx::colour_model::ylog_u_over_y, true);
  const btfx::dfmf_evaluator<float, btfx::nearest_direction, btfx::bilinear_texels> ev(d);
  const Eigen::Vector3d wi = d.sampling().lights[5].vector(), wo = d.sampling().views[2].vector();
  const auto a = ev.eval((0.5) / 4, 0.5 / 3, wi, wo), b = ev.eval(1.5 / 4, 0.5 / 3, wi, wo),
             mid = ev.eval(1.0 / 4, 0.5 / 3, wi, wo);
  CHECK(((a + b) / 2 - mid).abs().maxCoeff() < 1e-5f * std::max(1.f, mid.abs().maxCoeff()));
}

TEST_CASE("btf_sampler and render take a dfmf_evaluator", "[btf][eval][dfmf][sampling]") {
  const auto t = leather_btf();
  const auto d = as_dfmf(t, btfx::colour_model::ylog_u_over_y, true);
  const btfx::dfmf_evaluator<float, btfx::barycentric_directions> ev(d);
  const btfx::btf_sampler<decltype(ev)> s(ev);
  std::mt19937_64 rng(22);
  std::uniform_real_distribution<double> u01(0, 1);
  const Eigen::Vector3d wo = btfx::direction::from_degrees(35, 60).vector();
  double integral = 0, worst = 0;
  constexpr int n = 200000;
  for (int i = 0; i < n; ++i) {
    const double z = u01(rng), phi = 2 * btfx::pi * u01(rng), r = std::sqrt(1 - z * z);
    integral += 2 * btfx::pi * s.pdf(0, 0, Eigen::Vector3d(r * std::cos(phi), r * std::sin(phi), z), wo) / n;
    const double xi1 = u01(rng), xi2 = u01(rng);
    const auto smp = s.sample(0.4, 0.7, wo, xi1, xi2);
    REQUIRE(smp.pdf > 0);
    const Eigen::Array3f f = ev.eval_cos(0.4, 0.7, smp.wi, wo);
    worst = std::max(worst, double((f / float(smp.pdf) - smp.weight).abs().maxCoeff() /
                                   std::max(1e-30f, f.abs().maxCoeff() / float(smp.pdf))));
  }
  CHECK(integral == Approx(1).margin(0.01));
  CHECK(worst < 4e-7);
  // rgb DFMF renders as its exact TSVD
  const auto drgb = as_dfmf(t, btfx::colour_model::rgb, true);
  const auto trgb = btfx::to_tsvd(drgb);
  const btfx::dfmf_evaluator<float, btfx::knn_directions<3>> e1(drgb);
  const btfx::btf_evaluator<float, btfx::knn_directions<3>> e2(trgb);
  const auto cam = btfx::orthographic_camera::toward_origin(btfx::direction::from_degrees(20, 30), 1.05, 1.05);
  btfx::render_params p;
  p.width = p.height = 24;
  const std::vector<btfx::scene_light> lights{btfx::directional_light::from(btfx::direction::from_degrees(40, 100))};
  const auto a = btfx::render(e1, cam, btfx::sphere{}, lights, p), b = btfx::render(e2, cam, btfx::sphere{}, lights, p);
  double diff = 0, peak = 0;
  for (index_t i = 0; i < a.planes().size(); ++i) {
    diff = std::max(diff, double(std::abs(a.planes().data()[i] - b.planes().data()[i])));
    peak = std::max(peak, double(std::abs(b.planes().data()[i])));
  }
  CHECK(peak > 0);
  CHECK(diff < 1e-5 * peak);
}
