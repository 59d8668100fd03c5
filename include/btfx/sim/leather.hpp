#pragma once
/// \file
/// \brief Scene `leather`: grain cells (Worley) separated by darker creases, with slow colour variation.

#include <btfx/sim/noise.hpp>
#include <btfx/sim/self_shadowing.hpp>
#include <btfx/sim/shading.hpp>
#include <btfx/sim/surface_point.hpp>

#include <algorithm>
#include <cmath>

BTFX_BEGIN_NAMESPACE
namespace sim {

/// Procedural leather; `grain` is the cell size in texels. Shallow creases: they shadow a little at grazing light.
struct leather {
  std::uint64_t seed = 1;
  double grain = 6.0;
  double relief = 2.5;  ///< crease depth in texels
  /// How much of the albedo's colour is kept around its luminance (1: tan hide; 0.05: a grey hide whose hue
  /// barely varies, the case registration cannot match on hue, docs/calibration.md#same-light).
  double chroma = 1.0;

  using effects = shading<lambert, ggx_specular, self_shadowing>;
  static std::string name() { return "leather"; }
  effect_params effect_settings() const noexcept {
    effect_params p;
    p.march_reach = 12;  // the relief is ≤ 3 texels: at θ_i = 75° a shadow is at most ~11 texels long
    return p;
  }

  surface_point at(double x, double y) const noexcept {
    const worley_result w = worley(seed, x / grain, y / grain);
    const double ridge = std::min(1.0, (w.f2 - w.f1) * 2.2);  // 0 in creases, 1 inside cells
    const double bump = std::sqrt(ridge);
    const double fine = fbm(hash_combine(seed, 7), x / 1.7, y / 1.7, 2);
    const double stain = fbm(hash_combine(seed, 11), x / 40.0, y / 40.0, 3);
    const double cell = lattice(hash_combine(seed, 13), w.cell_x, w.cell_y);
    surface_point p;
    p.height = relief * (bump + 0.15 * fine);
    const Eigen::Array3d base(0.42, 0.22, 0.11), dark(0.12, 0.06, 0.035), tan(0.62, 0.40, 0.22);
    const Eigen::Array3d top = base + (tan - base) * (0.8 * stain + 0.3 * cell - 0.1);
    p.albedo = (dark + (top - dark) * (0.25 + 0.75 * bump)).max(0.01).min(0.95);
    if (chroma != 1.0) p.albedo = desaturate(p.albedo, chroma);
    p.specular = 0.04;
    p.roughness = 0.35 + 0.25 * (1 - bump);
    return p;
  }
};
static_assert(is_scene_v<leather>);

}  // namespace sim
BTFX_END_NAMESPACE
