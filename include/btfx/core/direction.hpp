#pragma once
/// \file
/// \brief Directions on the hemisphere in the local frame of docs/conventions.md.
///
/// x = increasing image column, y = decreasing image row (towards row 0), z = out of the surface;
/// φ is measured from +x towards +y. Angles are radians, as in the Bonn files.

#include <btfx/core/config.hpp>

#include <Eigen/Core>

#include <cmath>

BTFX_BEGIN_NAMESPACE

inline constexpr double pi = 3.14159265358979323846;
inline constexpr double deg_to_rad(double d) noexcept { return d * pi / 180.0; }
inline constexpr double rad_to_deg(double r) noexcept { return r * 180.0 / pi; }

/// Wraps an azimuth into [−π, π), the Bonn files' convention.
inline double wrap_phi(double phi) noexcept {
  double p = std::fmod(phi + pi, 2.0 * pi);
  if (p < 0) p += 2.0 * pi;
  return p - pi;
}

/// A direction given by elevation θ (from the normal) and azimuth φ, in radians.
struct direction {
  double theta = 0, phi = 0;

  static direction from_degrees(double theta_deg, double phi_deg) noexcept {
    return {deg_to_rad(theta_deg), wrap_phi(deg_to_rad(phi_deg))};
  }
  /// Unit vector (sinθ cosφ, sinθ sinφ, cosθ).
  Eigen::Vector3d vector() const noexcept {
    const double s = std::sin(theta);
    return {s * std::cos(phi), s * std::sin(phi), std::cos(theta)};
  }
  static direction from_vector(const Eigen::Vector3d& v) noexcept {
    const double n = v.norm();
    if (!(n > 0)) return {};
    const double z = std::max(-1.0, std::min(1.0, v.z() / n));
    return {std::acos(z), (v.x() == 0 && v.y() == 0) ? 0.0 : std::atan2(v.y(), v.x())};
  }
};

/// Angle between two directions in radians, robust near 0.
inline double angle_between(const direction& a, const direction& b) noexcept {
  const Eigen::Vector3d u = a.vector(), v = b.vector();
  // ‖u × v‖ written out: <Eigen/Geometry> for cross() alone would pull SVD, QR and LU into every TU.
  const Eigen::Vector3d c(u.y() * v.z() - u.z() * v.y(), u.z() * v.x() - u.x() * v.z(), u.x() * v.y() - u.y() * v.x());
  return std::atan2(c.norm(), u.dot(v));
}

BTFX_END_NAMESPACE
