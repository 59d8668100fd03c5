#pragma once
/// \file
/// \brief Scene `finished_wood`: a flat, varnished board whose look is its colour — growth rings and pores.

#include <btfx/sim/noise.hpp>
#include <btfx/sim/shading.hpp>
#include <btfx/sim/surface_point.hpp>

#include <algorithm>
#include <cmath>

BTFX_BEGIN_NAMESPACE
namespace sim {

/// \brief A flat-sawn board, grain along the image columns (y): rings every `ring_spacing` texels bent by
/// slow noise, darker late wood, pores streaked along the grain, under a smooth clear coat (local terms only:
/// the surface is nearly flat, so no neighbourhood effect is worth its cost).
struct finished_wood {
  std::uint64_t seed = 1;
  double ring_spacing = 11.0;

  using effects = shading<lambert, ggx_specular>;
  static std::string name() { return "finished_wood"; }

  surface_point at(double x, double y) const noexcept {
    const double bend = 26.0 * fbm(hash_combine(seed, 31), x / 90.0, y / 260.0, 3) +
                        3.0 * fbm(hash_combine(seed, 32), x / 9.0, y / 45.0, 2);
    const double d = (x + bend) / ring_spacing;
    const double ring = d - std::floor(d);
    const double late = smoothstep(0.55, 0.85, ring) * (1 - smoothstep(0.9, 1.0, ring));
    const double pore = smoothstep(0.72, 0.9, value_noise(hash_combine(seed, 33), x / 0.9, y / 9.0));
    const double figure = fbm(hash_combine(seed, 34), x / 30.0, y / 120.0, 2);
    const Eigen::Array3d early(0.66, 0.43, 0.23), dark(0.36, 0.19, 0.08);
    surface_point p;
    p.albedo = (early + (dark - early) * (0.85 * late + 0.25 * figure)) * (1 - 0.45 * pore);
    p.height = 0.04 * late - 0.12 * pore;  // pores are slightly open under the varnish
    p.specular = 0.05;
    p.roughness = 0.12 + 0.2 * pore;
    return p;
  }
};
static_assert(is_scene_v<finished_wood>);

}  // namespace sim
BTFX_END_NAMESPACE
