#pragma once
/// \file
/// \brief Scene `embossed_wallpaper`: a printed ornament (quatrefoils on a diamond lattice) raised in the
/// paper, with a metallic print that shines.

#include <btfx/sim/noise.hpp>
#include <btfx/sim/self_shadowing.hpp>
#include <btfx/sim/shading.hpp>
#include <btfx/sim/surface_point.hpp>

#include <algorithm>
#include <cmath>

BTFX_BEGIN_NAMESPACE
namespace sim {

/// Embossed wallpaper; `period` is the ornament repeat in texels, `relief` the embossing depth.
struct embossed_wallpaper {
  std::uint64_t seed = 1;
  double period = 28.0;
  double relief = 1.4;

  using effects = shading<lambert, ggx_specular, self_shadowing>;
  static std::string name() { return "embossed_wallpaper"; }
  effect_params effect_settings() const noexcept {
    effect_params p;
    p.march_reach = 8;
    return p;
  }

  /// The ornament in [0, 1]: 1 on the print.
  double motif(double x, double y) const noexcept {
    // Diamond lattice: cell coordinates rotated by 45°; the print is registered with slight jitter per repeat.
    const double a = (x + y) / (period * std::sqrt(2.0)), b = (x - y) / (period * std::sqrt(2.0));
    const double ca = std::floor(a), cb = std::floor(b);
    const double la = a - ca - 0.5, lb = b - cb - 0.5;
    const double r = std::hypot(la, lb), th = std::atan2(lb, la);
    const double petals = 0.30 * (0.62 + 0.38 * std::cos(4 * th));
    const double edge = 0.035;
    const double flower = 1 - smoothstep(petals - edge, petals + edge, r);
    const double ring = 1 - smoothstep(0.025, 0.025 + edge, std::abs(r - 0.43));
    const double eye = smoothstep(0.05, 0.05 + edge, r);  // an unraised centre in each flower
    return std::max(flower * eye, ring * (r < 0.5 ? 1.0 : 0.0));
  }

  surface_point at(double x, double y) const noexcept {
    const double m = motif(x, y);
    const double paper = fbm(hash_combine(seed, 21), x / 1.3, y / 1.3, 2);
    const double cloud = fbm(hash_combine(seed, 22), x / 50.0, y / 50.0, 3);
    surface_point p;
    p.height = relief * m + 0.12 * paper;
    const Eigen::Array3d ground = Eigen::Array3d(0.80, 0.74, 0.62) * (0.93 + 0.1 * cloud);
    const Eigen::Array3d ink(0.55, 0.40, 0.16);
    p.albedo = (ground + (ink - ground) * m) * (0.96 + 0.08 * paper);
    p.specular = 0.03 + 0.35 * m;  // metallic ink
    p.roughness = 0.55 - 0.3 * m;
    return p;
  }
};
static_assert(is_scene_v<embossed_wallpaper>);

}  // namespace sim
BTFX_END_NAMESPACE
