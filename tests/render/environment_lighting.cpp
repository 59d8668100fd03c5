// render_environment: a BTF-covered sphere under a sky and a sun, estimated by BTF sampling, light sampling and
// MIS. All three are unbiased, so they must converge to the same image ("[mis]": the test renderer engineers
// run on a material plugin).
#include "fixtures.hpp"

#include <btfx/render/environment_lighting.hpp>

#include <catch2/catch.hpp>

#include <cmath>

using btfx::index_t;

namespace {
double image_mean(const btfx::image<float>& img) { return img.planes().cast<double>().mean(); }
}  // namespace

TEST_CASE("BTF sampling, light sampling and MIS converge to the same image", "[render][mis]") {
  const auto btf = render_test::leather(8, 8);  // diffuse and GGX specular, coarse sampling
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
