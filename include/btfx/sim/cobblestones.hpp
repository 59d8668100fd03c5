#pragma once
/// \file
/// \brief Scene `cobblestones`: deep relief — rounded stones in bright mortar — where shadows, masking and
/// light bounced between the stones dominate (strong non-local effects).

#include <btfx/sim/interreflection.hpp>
#include <btfx/sim/masking.hpp>
#include <btfx/sim/noise.hpp>
#include <btfx/sim/self_shadowing.hpp>
#include <btfx/sim/shading.hpp>
#include <btfx/sim/surface_point.hpp>

#include <algorithm>
#include <cmath>

BTFX_BEGIN_NAMESPACE
namespace sim {

/// Cobblestones: Worley cells of `stone` texels, domed `relief` texels above the mortar joints.
struct cobblestones {
  std::uint64_t seed = 1;
  double stone = 16.0;
  double relief = 7.0;

  using effects = shading<lambert, ggx_specular, self_shadowing, masking, interreflection>;
  static std::string name() { return "cobblestones"; }
  effect_params effect_settings() const noexcept {
    effect_params p;
    p.march_reach = 20;
    p.sky_reach = 10;
    p.bounce_radius = 4;
    return p;
  }

  surface_point at(double x, double y) const noexcept {
    const worley_result w = worley(seed, x / stone, y / stone);
    const double gap = (w.f2 - w.f1) * stone;                  // texels from the joint
    const double dome = std::sqrt(smoothstep(0.6, 6.0, gap));  // steep flanks, rounded top
    const double grit = fbm(hash_combine(seed, 41), x / 2.0, y / 2.0, 3);
    const double tone = lattice(hash_combine(seed, 42), w.cell_x, w.cell_y);
    surface_point p;
    p.height = relief * dome + 0.5 * grit * dome;
    const Eigen::Array3d mortar(0.74, 0.70, 0.62);
    const Eigen::Array3d rock = Eigen::Array3d(0.50, 0.48, 0.46) + Eigen::Array3d(0.28, 0.22, 0.14) * tone;
    const double on_stone = smoothstep(0.3, 1.2, gap);
    p.albedo = (mortar + (rock * (0.85 + 0.3 * grit) - mortar) * on_stone).min(0.95);
    p.specular = 0.04;
    p.roughness = 0.75 - 0.25 * on_stone * dome;
    return p;
  }
};
static_assert(is_scene_v<cobblestones>);

}  // namespace sim
BTFX_END_NAMESPACE
