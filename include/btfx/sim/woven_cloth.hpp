#pragma once
/// \file
/// \brief Scene `woven_cloth`: a plain weave of round threads made of twisted fibres, with sheen on the
/// thread crowns, shadowed and masked between the threads, and light scattered inside the yarn.

#include <btfx/sim/masking.hpp>
#include <btfx/sim/noise.hpp>
#include <btfx/sim/self_shadowing.hpp>
#include <btfx/sim/shading.hpp>
#include <btfx/sim/subsurface_blur.hpp>
#include <btfx/sim/surface_point.hpp>

#include <algorithm>
#include <cmath>

BTFX_BEGIN_NAMESPACE
namespace sim {

/// \brief Plain weave: warp threads run along the image columns (y), weft threads along the rows (x); at
/// thread crossing (i, j) the warp lies on top when i + j is even. `pitch` is the thread spacing in texels.
struct woven_cloth {
  std::uint64_t seed = 1;
  double pitch = 8.0;
  double thread_radius = 1.6;  ///< crown height of a thread above its centre line, texels
  double undulation = 0.8;     ///< how far a thread dips under its crossing threads, texels
  /// How much of the threads' colour is kept around its luminance (1: blue warp, beige weft; 0.1: a greige
  /// cloth whose threads differ mostly in lightness).
  double chroma = 1.0;

  using effects = shading<lambert, ggx_specular, self_shadowing, masking, subsurface_blur>;
  static std::string name() { return "woven_cloth"; }
  effect_params effect_settings() const noexcept {
    effect_params p;
    p.march_reach = 16;
    p.blur_sigma = 0.7;  // light diffuses within a thread
    return p;
  }

  surface_point at(double x, double y) const noexcept {
    const double u = x / pitch, v = y / pitch;
    const double iu = std::floor(u), jv = std::floor(v);
    const double wx = u - iu - 0.5, wy = v - jv - 0.5;  // across the warp / weft, in thread spacings
    auto profile = [](double w) { return std::sqrt(std::max(0.0, 1.0 - (w / 0.46) * (w / 0.46))); };
    // Each thread rises over the threads it crosses on top and dips under the others (cos of the crossing phase).
    const double warp_z = undulation * std::cos(pi * (v - 0.5 - iu)) + thread_radius * profile(wx);
    const double weft_z = -undulation * std::cos(pi * (u - 0.5 - jv)) + thread_radius * profile(wy);
    const bool on_warp = profile(wx) > 0 && (warp_z >= weft_z || !(profile(wy) > 0));
    const bool on_weft = !on_warp && profile(wy) > 0;
    surface_point p;
    p.specular = 0.045;
    if (!on_warp && !on_weft) {  // a gap between threads: the dark back of the fabric
      p.height = -thread_radius;
      p.albedo = Eigen::Array3d(0.03, 0.03, 0.04);
      p.roughness = 0.8;
      return p;
    }
    // Fibres: stretched noise along the thread axis, twisted by 25°, and a slow per-thread dye variation.
    const double along = on_warp ? y : x, across = on_warp ? x : y;
    const double twist = 0.45;
    const double fibre = fbm(hash_combine(seed, on_warp ? 3 : 4), (across + twist * along) * 1.6, along * 0.18, 3);
    const double dye = value_noise(hash_combine(seed, on_warp ? 5 : 6), (on_warp ? iu : jv) * 0.7, along / 60.0);
    const Eigen::Array3d warp_colour(0.08, 0.13, 0.36), weft_colour(0.62, 0.55, 0.42);
    const Eigen::Array3d base = on_warp ? warp_colour : weft_colour;
    p.height = (on_warp ? warp_z : weft_z) + 0.25 * (fibre - 0.5);
    p.albedo = (base * (0.75 + 0.5 * fibre) * (0.9 + 0.2 * dye)).min(0.95);
    if (chroma != 1.0) p.albedo = desaturate(p.albedo, chroma);
    p.roughness = 0.28 + 0.2 * (1 - fibre);  // crowns of polished fibres give the highlights
    return p;
  }
};
static_assert(is_scene_v<woven_cloth>);

}  // namespace sim
BTFX_END_NAMESPACE
