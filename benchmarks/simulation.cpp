// What each rendering effect costs: one full read of the dome ColumnSource (64² texels, coarse sampling:
// 25 lights × 25 views) per configuration. "bare" is a hand-written loop over the two local terms; the
// configuration shading<lambert, ggx_specular> must cost the same (nothing of the unlisted effects is in it).

#include <btfx/sim.hpp>

#include <catch2/catch.hpp>

#include <vector>

namespace sim = btfx::sim;
using btfx::index_t;

namespace {
constexpr index_t n = 64;

/// The bare renderer: the two local terms written out, no composition.
double bare(const sim::surface_map& map, const btfx::angular_sampling& smp, Eigen::MatrixXd& out) {
  const index_t nl = smp.light_count(), nv = smp.view_count();
  std::vector<Eigen::Vector3d> lights, views;  // as the simulator does: direction vectors computed once
  for (const auto& d : smp.lights) lights.push_back(d.vector());
  for (const auto& d : smp.views) views.push_back(d.vector());
  for (index_t t = 0; t < n * n; ++t)
    for (index_t v = 0; v < nv; ++v)
      for (index_t l = 0; l < nl; ++l) {
        const Eigen::Vector3d& wi = lights[size_t(l)];
        const Eigen::Vector3d& wo = views[size_t(v)];
        const Eigen::Vector3d& nn = map.normals[size_t(t)];
        const double a = nn.dot(wi), b = nn.dot(wo);
        Eigen::Array3d rgb = Eigen::Array3d::Zero();
        if (a > 0 && b > 0 && wi.z() > 0) {
          const sim::shading_context c{map.points[size_t(t)], nn, wi, wo, a, b};
          rgb = sim::lambert::radiance(c) + sim::ggx_specular::radiance(c);
        }
        out.block<3, 1>(3 * (l + nl * v), t) = rgb.matrix();
      }
  return out(0, 0);
}

/// Builds the simulator (its per-map precomputation included) and reads every column once, single-threaded.
template <class Shading>
double measure(const sim::surface_map& map, const btfx::angular_sampling& smp, const sim::effect_params& ep,
               Eigen::MatrixXd& out) {
  const sim::dome_simulator<Shading> dome(map, smp, 1, ep);
  dome.read_columns(0, n * n, out);
  return out(0, 0);
}
}  // namespace

TEST_CASE("rendering effects: cost of one full read of the dome (64^2 texels, coarse sampling, 1 thread)",
          "[simulation]") {
  const sim::cobblestones scene;
  const auto smp = btfx::angular_sampling::coarse();
  const sim::effect_params ep = sim::scene_effect_params(scene);
  const auto local_map = sim::surface_map::of(scene, 0, 0, n, n, 1);
  const auto halo_map = sim::surface_map::of(scene, 0, 0, n, n, 1, sim::all_effects::halo(ep));
  Eigen::MatrixXd out(3 * smp.light_count() * smp.view_count(), n * n);
  using namespace sim;
  BENCHMARK("bare (hand-written lambert + ggx)") { return bare(local_map, smp, out); };
  BENCHMARK("shading<lambert, ggx_specular>") {
    return measure<shading<lambert, ggx_specular>>(local_map, smp, ep, out);
  };
  BENCHMARK("shading<lambert>") { return measure<shading<lambert>>(local_map, smp, ep, out); };
  BENCHMARK("+ self_shadowing") {
    return measure<shading<lambert, ggx_specular, self_shadowing>>(halo_map, smp, ep, out);
  };
  BENCHMARK("+ masking") { return measure<shading<lambert, ggx_specular, masking>>(halo_map, smp, ep, out); };
  BENCHMARK("+ interreflection") {
    return measure<shading<lambert, ggx_specular, interreflection>>(halo_map, smp, ep, out);
  };
  BENCHMARK("+ subsurface_blur") {
    return measure<shading<lambert, ggx_specular, subsurface_blur>>(halo_map, smp, ep, out);
  };
  BENCHMARK("all effects") { return measure<all_effects>(halo_map, smp, ep, out); };
}
