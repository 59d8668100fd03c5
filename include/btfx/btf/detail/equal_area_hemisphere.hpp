#pragma once
/// \file
/// \brief The equal-area map of the unit square onto the upper hemisphere and its inverse (internal): Shirley
/// and Chiu's concentric map onto the unit disk, then Lambert's azimuthal equal-area lift. Both steps keep
/// area up to a constant, so dω = 2π d(square area): a piecewise-constant density on a square grid is a
/// piecewise-constant density on the hemisphere, and its pdf is a table lookup.

#include <btfx/btf/detail/octant_trig.hpp>
#include <btfx/core/direction.hpp>

#include <Eigen/Core>

#include <algorithm>
#include <cmath>

BTFX_BEGIN_NAMESPACE
namespace detail {

/// Shirley–Chiu concentric map: [0, 1]² → unit disk, area-preserving up to π/4, continuous. The angle from
/// the nearer axis is (π/4)·(ratio of the coordinates), within ±π/4: an octant's sin and cos.
inline Eigen::Vector2d square_to_disk(double s, double t) noexcept {
  const double a = 2 * s - 1, b = 2 * t - 1;
  if (a == 0 && b == 0) return {0, 0};
  double sn, cs;
  if (std::abs(a) > std::abs(b)) {
    sin_cos_octant((pi / 4) * (b / a), sn, cs);
    return {a * cs, a * sn};
  }
  sin_cos_octant((pi / 4) * (a / b), sn, cs);  // φ = π/2 − θ
  return {b * sn, b * cs};
}

/// [0, 1]² → upper hemisphere, equal area (dω = 2π ds dt): z = 1 − r², (x, y) scaled by √(2 − r²).
inline Eigen::Vector3d square_to_hemisphere(double s, double t) noexcept {
  const Eigen::Vector2d d = square_to_disk(s, t);
  const double r2 = std::min(1.0, d.squaredNorm()), k = std::sqrt(2 - r2);
  return {d.x() * k, d.y() * k, 1 - r2};
}

/// The inverse of `square_to_hemisphere` for a unit vector with z ≥ 0: the disk point has radius r = √(1 − z)
/// and w's azimuth, whose angle from the nearer axis is atan of |ratio| ≤ 1 of w's coordinates.
inline Eigen::Vector2d hemisphere_to_square(const Eigen::Vector3d& w) noexcept {
  const double r = std::sqrt(1 - std::clamp(w.z(), 0.0, 1.0)), x = w.x(), y = w.y();
  double a = r, b = 0;  // the pole, and (0, 0, z < 1) as atan2(0, 0) = 0 placed it
  if (std::abs(x) >= std::abs(y)) {
    if (x != 0) a = std::copysign(r, x), b = a * (4 / pi) * atan_octant(y / x);
  } else {
    b = std::copysign(r, y), a = b * (4 / pi) * atan_octant(x / y);
  }
  return {std::clamp(0.5 * (a + 1), 0.0, 1.0), std::clamp(0.5 * (b + 1), 0.0, 1.0)};
}

/// Cosine-weighted hemisphere sample (Malley: a uniform disk point lifted), pdf cos θ / π.
inline Eigen::Vector3d square_to_cosine_hemisphere(double s, double t) noexcept {
  const Eigen::Vector2d d = square_to_disk(s, t);
  return {d.x(), d.y(), std::sqrt(std::max(0.0, 1 - d.squaredNorm()))};
}

}  // namespace detail
BTFX_END_NAMESPACE
