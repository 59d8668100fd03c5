#pragma once
/// \file
/// \brief Lights for the renderer: `directional_light` and `point_light` (inverse-square falloff).
///
/// Intensity unit: a white Lambertian surface facing a directional light of intensity I renders as I (the BTF
/// of such a surface is cos θ_i, so radiance = BTF · I); a point light of intensity I gives I / d² at distance d.

#include <btfx/core/finite.hpp>
#include <btfx/core/direction.hpp>
#include <btfx/core/error.hpp>

#include <Eigen/Core>

#include <cmath>
#include <variant>
#include <vector>

BTFX_BEGIN_NAMESPACE

/// \brief What a light delivers at a point: the unit direction towards it and the intensity that arrives.
struct light_sample {
  Eigen::Vector3d to_light{0, 0, 1};
  Eigen::Array3d intensity{0, 0, 0};
};

/// \brief Light from one direction (the sun, a distant lamp): the same direction and intensity everywhere.
struct directional_light {
  Eigen::Vector3d to_light{0, 0, 1};  ///< unit vector towards the light, world frame
  Eigen::Array3d intensity{1, 1, 1};

  /// A light from (θ, φ) in the world frame with grey intensity `i`.
  static directional_light from(const direction& d, double i = 1) { return {d.vector(), Eigen::Array3d::Constant(i)}; }
  light_sample at(const Eigen::Vector3d&) const noexcept { return {to_light, intensity}; }
};

/// \brief An isotropic point light: intensity / d² at distance d.
struct point_light {
  Eigen::Vector3d position{0, 0, 1};
  Eigen::Array3d intensity{1, 1, 1};

  light_sample at(const Eigen::Vector3d& p) const noexcept {
    const Eigen::Vector3d d = position - p;
    const double d2 = d.squaredNorm();
    if (!(d2 > 0)) return {};  // at the light itself: no defined direction, no contribution
    return {d / std::sqrt(d2), intensity / d2};
  }
};

/// \brief One light of a scene (a directional or a point light).
using scene_light = std::variant<directional_light, point_light>;

/// \brief The sample of `l` at point `p`.
inline light_sample sample_light(const scene_light& l, const Eigen::Vector3d& p) noexcept {
  return std::visit([&](const auto& x) { return x.at(p); }, l);
}

/// \brief Throws `errc::invalid_argument` naming light `i` unless it is finite, non-negative and (directional) of
/// non-zero direction; normalises directional lights.
inline std::vector<scene_light> checked_lights(std::vector<scene_light> lights) {
  for (std::size_t i = 0; i < lights.size(); ++i) {
    if (auto* d = std::get_if<directional_light>(&lights[i])) {
      if (!detail::all_finite(d->to_light) || !(d->to_light.norm() > 0) || !detail::all_finite(d->intensity) ||
          (d->intensity < 0).any())
        detail::fail(errc::invalid_argument, "light ", i,
                     ": a directional light needs a finite non-zero direction and a "
                     "finite non-negative intensity");
      d->to_light.normalize();
    } else {
      const auto& p = std::get<point_light>(lights[i]);
      if (!detail::all_finite(p.position) || !detail::all_finite(p.intensity) || (p.intensity < 0).any())
        detail::fail(errc::invalid_argument, "light ", i,
                     ": a point light needs a finite position and a finite "
                     "non-negative intensity");
    }
  }
  return lights;
}

BTFX_END_NAMESPACE
