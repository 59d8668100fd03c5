// simulate_scene — a user-defined material Scene that names only the effects it needs.
//
// Shows: the Scene concept (docs/concepts.md#scene, include/btfx/sim/surface_point.hpp) — a
// `surface_point at(double x, double y) const` defined everywhere and a `static std::string name()` — and
// the optional `using effects = sim::shading<...>`: this matte tiled floor lists a Lambertian term and
// self-shadowing only, so no specular, masking or interreflection code is compiled into its simulation
// (checked by static_assert). btfx::sim::simulate_ground_truth measures it on the virtual dome (Sec. 4.1:
// the whole material, a cut-out, four topview scans); the cut-out is extrapolated to the whole and the
// program prints e, failing unless it beats random assignment.
#include <btfx/btf/relative_error.hpp>
#include <btfx/extrap/pixel_extrapolator.hpp>
#include <btfx/extrap/random_search.hpp>
#include <btfx/features/colour.hpp>
#include <btfx/features/features.hpp>
#include <btfx/features/surface_descriptor.hpp>
#include <btfx/sim/ground_truth.hpp>
#include <btfx/sim/interreflection.hpp>
#include <btfx/sim/noise.hpp>
#include <btfx/sim/self_shadowing.hpp>
#include <btfx/sim/shading.hpp>
#include <btfx/sim/surface_point.hpp>

#include <cmath>
#include <cstdio>
#include <exception>

/// Square tiles, `tile` texels wide, with grooves between them and one random colour per tile.
struct matte_tiles {
  std::uint64_t seed = 3;
  double tile = 6.0;
  double groove_depth = 1.5;  ///< texels

  using effects = btfx::sim::shading<btfx::sim::lambert, btfx::sim::self_shadowing>;
  static std::string name() { return "matte_tiles"; }

  btfx::sim::surface_point at(double x, double y) const noexcept {
    const double cx = std::floor(x / tile), cy = std::floor(y / tile);
    const double fx = x / tile - cx, fy = y / tile - cy;
    const double edge = std::min(std::min(fx, 1 - fx), std::min(fy, 1 - fy)) * tile;  // texels to the groove
    const double r = btfx::sim::lattice(seed, (long long)cx, (long long)cy);          // in [0, 1)
    const double g = btfx::sim::lattice(seed + 1, (long long)cx, (long long)cy);
    btfx::sim::surface_point p;
    p.height = -groove_depth * (1 - btfx::sim::smoothstep(0.0, 1.0, edge));
    p.albedo = Eigen::Array3d(0.25 + 0.6 * r, 0.2 + 0.4 * g, 0.15 + 0.3 * (1 - r)) * (edge < 0.5 ? 0.5 : 1.0);
    return p;
  }
};
static_assert(btfx::sim::is_scene_v<matte_tiles>, "matte_tiles must model Scene");
static_assert(!btfx::sim::has_effect_v<matte_tiles::effects, btfx::sim::ggx_specular> &&
                  !btfx::sim::has_effect_v<matte_tiles::effects, btfx::sim::interreflection>,
              "an effect the scene does not name is not compiled into its simulation");

int main() try {
  btfx::sim::ground_truth_params gp;
  gp.size = 48;
  gp.sample_size = 24;
  gp.sample_x = gp.sample_y = 12;
  gp.compression.components = 6;
  const auto truth = btfx::sim::simulate_ground_truth(matte_tiles{}, gp);  // the scene's own effects

  const auto ours = btfx::pixel_extrapolator<>().run(truth.sample, truth.scans);
  using feats = btfx::features<btfx::surface_descriptor, btfx::colour>;
  const auto random = btfx::pixel_extrapolator<feats, btfx::random_search>().run(truth.sample, truth.scans);
  const double e = btfx::relative_error(truth.reference, ours.btf).percent;
  const double e_random = btfx::relative_error(truth.reference, random.btf).percent;

  std::printf("%s with %s: relative error e %.3f %% (random assignment %.3f %%)\n", matte_tiles::name().c_str(),
              matte_tiles::effects::names().c_str(), e, e_random);
  if (!(e < e_random)) {
    std::fprintf(stderr, "simulate_scene: the extrapolation does not beat random assignment\n");
    return 1;
  }
  return 0;
} catch (const std::exception& e) {
  std::fprintf(stderr, "simulate_scene: %s\n", e.what());
  return 1;
}
