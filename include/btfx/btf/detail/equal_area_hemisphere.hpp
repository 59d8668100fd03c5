#pragma once
/// \file
/// \brief The equal-area map of the unit square onto the upper hemisphere and its inverse (internal): Shirley
/// and Chiu's concentric map onto the unit disk, then Lambert's azimuthal equal-area lift. Both steps keep
/// area up to a constant, so dω = 2π d(square area): a piecewise-constant density on a square grid is a
/// piecewise-constant density on the hemisphere, and its pdf is a table lookup.

#include <btfx/core/direction.hpp>

#include <Eigen/Core>

#include <algorithm>
#include <cmath>

BTFX_BEGIN_NAMESPACE
namespace detail {

/// Shirley–Chiu concentric map: [0, 1]² → unit disk, area-preserving up to π/4, continuous.
inline Eigen::Vector2d square_to_disk(double s, double t) noexcept {
  const double a = 2 * s - 1, b = 2 * t - 1;
  if (a == 0 && b == 0) return {0, 0};
  double r, phi;
  if (std::abs(a) > std::abs(b)) r = a, phi = (pi / 4) * (b / a);
  else r = b, phi = pi / 2 - (pi / 4) * (a / b);
  return {r * std::cos(phi), r * std::sin(phi)};
}

/// The point of the square that `square_to_disk` maps to the disk point of radius r ≤ 1 and angle φ ∈ (−π, π].
inline Eigen::Vector2d polar_to_square(double r, double phi) noexcept {
  if (phi < -pi / 4) phi += 2 * pi;  // [−π/4, 7π/4)
  double a, b;
  if (phi < pi / 4) a = r, b = r * phi * (4 / pi);
  else if (phi < 3 * pi / 4) b = r, a = r * (pi / 2 - phi) * (4 / pi);
  else if (phi < 5 * pi / 4) a = -r, b = -r * (phi - pi) * (4 / pi);
  else b = -r, a = -r * (3 * pi / 2 - phi) * (4 / pi);
  return {std::clamp(0.5 * (a + 1), 0.0, 1.0), std::clamp(0.5 * (b + 1), 0.0, 1.0)};
}

/// [0, 1]² → upper hemisphere, equal area (dω = 2π ds dt): z = 1 − r², (x, y) scaled by √(2 − r²).
inline Eigen::Vector3d square_to_hemisphere(double s, double t) noexcept {
  const Eigen::Vector2d d = square_to_disk(s, t);
  const double r2 = std::min(1.0, d.squaredNorm()), k = std::sqrt(2 - r2);
  return {d.x() * k, d.y() * k, 1 - r2};
}

/// The inverse of `square_to_hemisphere` for a unit vector with z ≥ 0: the disk point has radius r = √(1 − z)
/// and w's azimuth.
inline Eigen::Vector2d hemisphere_to_square(const Eigen::Vector3d& w) noexcept {
  return polar_to_square(std::sqrt(1 - std::clamp(w.z(), 0.0, 1.0)), std::atan2(w.y(), w.x()));
}

/// Cosine-weighted hemisphere sample (Malley: a uniform disk point lifted), pdf cos θ / π.
inline Eigen::Vector3d square_to_cosine_hemisphere(double s, double t) noexcept {
  const Eigen::Vector2d d = square_to_disk(s, t);
  return {d.x(), d.y(), std::sqrt(std::max(0.0, 1 - d.squaredNorm()))};
}

}  // namespace detail
BTFX_END_NAMESPACE
