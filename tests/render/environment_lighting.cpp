// render_environment: a BTF-covered sphere under a sky and a sun, estimated by BTF sampling, light sampling and
// MIS. All three are unbiased, so they must converge to the same image ("[mis]": the test renderer engineers
// run on a material plugin).
#include <btfx/btf/evaluator.hpp>
#include <btfx/btf/exact_svd.hpp>
#include <btfx/btf/sampling.hpp>
#include <btfx/render/environment_lighting.hpp>
#include <btfx/sim/dome_simulator.hpp>
#include <btfx/sim/shading.hpp>
#include <btfx/sim/surface_map.hpp>

#include <catch2/catch.hpp>

#include <cmath>
#include <string>

using btfx::index_t;

namespace {
/// A glossy leather-like material: brown diffuse, F0 = 0.3, GGX α 0.2 … 0.35, grain relief.
struct mis_glossy_scene {
  btfx::sim::surface_point at(double x, double y) const {
    btfx::sim::surface_point p;
    p.height = 0.4 * std::sin(1.1 * x + 0.3 * y) * std::cos(0.8 * y - 0.2 * x);
    p.albedo = Eigen::Array3d(0.30, 0.18, 0.10) * (0.8 + 0.2 * std::sin(0.7 * x * y));
    p.specular = 0.3;
    p.roughness = 0.2 + 0.15 * (0.5 + 0.5 * std::cos(0.9 * x - 1.7 * y));
    return p;
  }
  static std::string name() { return "mis glossy"; }
};

btfx::tsvd_btf<float> mis_glossy_btf() {
  const auto smp = btfx::angular_sampling::coarse();
  const auto map = btfx::sim::surface_map::of(mis_glossy_scene{}, 0, 0, 8, 8);
  const btfx::sim::dome_simulator<btfx::sim::shading<btfx::sim::lambert, btfx::sim::ggx_specular>> dome(map, smp);
  btfx::compression_params p;
  p.components = 8;
  btfx::btf_metadata meta;
  meta.cosine_included = true;
  return btfx::make_tsvd_btf<float>(btfx::exact_svd::compress(dome, p), smp, 8, 8, 3, meta);
}

double image_mean(const btfx::image<float>& img) {
  double s = 0;
  for (index_t i = 0; i < img.planes().size(); ++i) s += double(img.planes().data()[i]);
  return s / double(img.planes().size());
}
}  // namespace

TEST_CASE("BTF sampling, light sampling and MIS converge to the same image", "[render][mis]") {
  const auto btf = mis_glossy_btf();
  const btfx::btf_evaluator<float, btfx::barycentric_directions, btfx::bilinear_texels> ev(btf);
  const btfx::btf_sampler<decltype(ev)> sampler(ev);
  const auto cam = btfx::orthographic_camera::toward_origin(btfx::direction::from_degrees(30, 60), 1.1, 1.1);
  const btfx::sphere ball;
  // A large sun (20°): BTF sampling alone must find it often enough for its per-pixel error estimate to hold
  // (with the default 6° sun most pixels see it in none of their samples, so their variance is underestimated).
  btfx::sky_and_sun env;
  env.sun_half_angle_deg = 20, env.sun = {6, 5.7, 5.1};
  constexpr int spp = 384;
  constexpr index_t size = 32;
  using btfx::lighting_strategy;
  const auto run = [&](lighting_strategy s) {
    return btfx::render_environment(sampler, cam, ball, env, s, spp, size, size, 2.0);
  };
  const btfx::environment_image bsdf = run(lighting_strategy::bsdf), light = run(lighting_strategy::light),
                                mis = run(lighting_strategy::mis);
  const double m_mis = image_mean(mis.mean);
  REQUIRE(m_mis > 0.05);  // the sphere is lit
  // Every pixel of every pair: the difference in units of its standard error.
  const auto agreement = [&](const btfx::environment_image& a, const btfx::environment_image& b, double& mean_z2,
                             double& far) {
    double z2 = 0;
    index_t n = 0, beyond = 0;
    for (index_t i = 0; i < a.mean.planes().size(); ++i) {
      const double d = double(a.mean.planes().data()[i]) - double(b.mean.planes().data()[i]);
      const double v = double(a.variance.planes().data()[i]) + double(b.variance.planes().data()[i]);
      if (!(v > 0)) continue;  // a miss in both
      const double z = d * d / v;
      z2 += z, ++n, beyond += z > 16 ? 1 : 0;
    }
    mean_z2 = z2 / double(std::max<index_t>(1, n)), far = double(beyond) / double(std::max<index_t>(1, n));
  };
  double z_bsdf = 0, z_light = 0, far_bsdf = 0, far_light = 0;
  agreement(bsdf, mis, z_bsdf, far_bsdf);
  agreement(light, mis, z_light, far_light);
  const double v_bsdf = image_mean(bsdf.variance), v_light = image_mean(light.variance),
               v_mis = image_mean(mis.variance);
  WARN("sphere " << size << "² px, " << spp << " samples per pixel and strategy: image mean BTF sampling "
                 << image_mean(bsdf.mean) << ", light sampling " << image_mean(light.mean) << ", MIS " << m_mis
                 << "; mean variance of a pixel " << v_bsdf << ", " << v_light << ", " << v_mis
                 << "; mean z² against MIS " << z_bsdf << ", " << z_light);
  // Unbiased estimators of one integral: the image means agree and the pixels differ by their noise alone.
  CHECK(std::abs(image_mean(bsdf.mean) - m_mis) <= 0.02 * m_mis);
  CHECK(std::abs(image_mean(light.mean) - m_mis) <= 0.02 * m_mis);
  CHECK(z_bsdf < 2);
  CHECK(z_light < 2);
  CHECK(far_bsdf < 0.01);  // beyond 4 σ
  CHECK(far_light < 0.01);
  // MIS is never much worse than the better of the two strategies it combines (it takes one sample of each).
  CHECK(v_mis <= 1.1 * std::min(v_bsdf, v_light));

  SECTION("deterministic for a seed, whatever the thread count") {
    const auto one = btfx::render_environment(sampler, cam, ball, env, lighting_strategy::mis, 8, 12, 12, 2.0, 7, 1);
    const auto two = btfx::render_environment(sampler, cam, ball, env, lighting_strategy::mis, 8, 12, 12, 2.0, 7, 2);
    CHECK(one.mean.planes() == two.mean.planes());
  }
  SECTION("bad parameters are refused") {
    CHECK_THROWS_AS(btfx::render_environment(sampler, cam, ball, env, lighting_strategy::mis, 0, 4, 4), btfx::error);
    CHECK_THROWS_AS(btfx::render_environment(sampler, cam, ball, env, lighting_strategy::mis, 4, 0, 4), btfx::error);
  }
}
