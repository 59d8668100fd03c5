#pragma once
/// \file
/// \brief Rendering-side effects as policy classes and their composition `shading<Effects...>`.
///
/// A value is π · f_r · (n·ω_i)₊ with the local (height-field) normal n, so a flat white Lambertian
/// surface measures cos θ_i: the BTF already contains the cosine (FMF cosine flag set).
/// An effect not listed in `shading<...>` is not compiled into the configuration.

#include <btfx/core/direction.hpp>
#include <btfx/sim/surface_point.hpp>

#include <Eigen/Core>

#include <algorithm>
#include <cmath>

BTFX_BEGIN_NAMESPACE
namespace sim {

/// What an effect sees at one texel for one light/view pair.
struct shading_context {
  const surface_point& point;
  Eigen::Vector3d n, wi, wo;  ///< local normal, light and view directions (unit, local frame)
  double n_dot_l, n_dot_v;    ///< both > 0 when an effect is evaluated
};

/// Lambertian diffuse reflection.
struct lambert {
  static Eigen::Array3d radiance(const shading_context& c) noexcept { return c.point.albedo * c.n_dot_l; }
};

/// Microfacet specular: GGX distribution, Smith height-correlated masking, Schlick Fresnel.
struct ggx_specular {
  static Eigen::Array3d radiance(const shading_context& c) noexcept {
    const Eigen::Vector3d h = (c.wi + c.wo).normalized();
    const double a2 = std::max(1e-6, c.point.roughness * c.point.roughness);
    const double nh = std::max(0.0, c.n.dot(h)), vh = std::max(0.0, c.wo.dot(h));
    const double den = nh * nh * (a2 - 1) + 1;
    const double d = a2 / (pi * den * den);
    const double gl = c.n_dot_v * std::sqrt(c.n_dot_l * c.n_dot_l * (1 - a2) + a2);
    const double gv = c.n_dot_l * std::sqrt(c.n_dot_v * c.n_dot_v * (1 - a2) + a2);
    const double vis = 0.5 / (gl + gv);  // G / (4 n·l n·v)
    const double f = c.point.specular + (1 - c.point.specular) * std::pow(1 - vh, 5);
    return Eigen::Array3d::Constant(pi * d * vis * f * c.n_dot_l);
  }
};

/// \brief The sum of the listed effects; facets turned away from the light or the view are black.
template <class... Effects>
struct shading {
  static_assert(sizeof...(Effects) > 0, "btfx: shading<> needs at least one effect, e.g. shading<lambert>");
  static Eigen::Array3d eval(const surface_point& p, const Eigen::Vector3d& n, const Eigen::Vector3d& wi,
                             const Eigen::Vector3d& wo) noexcept {
    const double nl = n.dot(wi), nv = n.dot(wo);
    if (!(nl > 0) || !(nv > 0) || !(wi.z() > 0)) return Eigen::Array3d::Zero();
    const shading_context c{p, n, wi, wo, nl, nv};
    return (Effects::radiance(c) + ...);
  }
};

using default_shading = shading<lambert, ggx_specular>;

}  // namespace sim
BTFX_END_NAMESPACE
