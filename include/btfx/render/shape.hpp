#pragma once
/// \file
/// \brief Shapes for the renderer: `plane`, `sphere` and `cylinder`, each giving hit point, normal, tangent frame
/// and texture coordinates in world units of arc length.
///
/// The tangent frame is that of docs/conventions.md: `tangent` = x = direction of increasing texture column
/// (∂p/∂s), `bitangent` = y = n × x (towards texture row 0), z = n. Texture coordinates (s, r) are arc lengths:
/// s along the tangent, r growing down the texture (against the bitangent); the renderer divides them by the
/// world size of one BTF tile, so texels stay square on every shape.

#include <btfx/core/direction.hpp>
#include <btfx/core/error.hpp>
#include <btfx/render/camera.hpp>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>
#include <type_traits>
#include <utility>

BTFX_BEGIN_NAMESPACE

/// \brief Where a ray meets a shape: distance, point, frame and texture coordinates (arc lengths).
struct surface_hit {
  double t = 0;                        ///< ray parameter
  Eigen::Vector3d point{0, 0, 0};      ///< hit point
  Eigen::Vector3d normal{0, 0, 1};     ///< outward unit normal (z of the local frame)
  Eigen::Vector3d tangent{1, 0, 0};    ///< unit ∂p/∂s (x of the local frame)
  Eigen::Vector3d bitangent{0, 1, 0};  ///< normal × tangent (y of the local frame, towards texture row 0)
  double s = 0, r = 0;                 ///< texture coordinates in world units: column and row direction
};

/// Rays start this far along (world units) so a ray leaving a surface does not hit it again.
inline constexpr double ray_epsilon = 1e-9;

/// \brief The rectangle |x| ≤ width/2, |y| ≤ height/2 in z = 0, facing +z; its frame is the world frame.
struct plane {
  double width = 1, height = 1;

  bool intersect(const ray& q, surface_hit& h) const noexcept {
    if (q.dir.z() == 0) return false;
    const double t = -q.origin.z() / q.dir.z();
    if (!(t > ray_epsilon)) return false;
    const Eigen::Vector3d p = q.origin + t * q.dir;
    if (!(std::abs(p.x()) <= width / 2 && std::abs(p.y()) <= height / 2)) return false;
    h.t = t, h.point = p;
    h.normal = {0, 0, 1}, h.tangent = {1, 0, 0}, h.bitangent = {0, 1, 0};
    h.s = p.x() + width / 2, h.r = height / 2 - p.y();
    return true;
  }
};

/// \brief A sphere; texture longitude s = R·(φ + π) about the +y axis (φ = 0 faces +z), r = R·colatitude.
struct sphere {
  Eigen::Vector3d centre{0, 0, 0};
  double radius = 1;

  bool intersect(const ray& q, surface_hit& h) const noexcept {
    const Eigen::Vector3d oc = q.origin - centre;
    const double b = oc.dot(q.dir), c = oc.squaredNorm() - radius * radius, disc = b * b - c;
    if (!(disc >= 0)) return false;
    const double root = std::sqrt(disc);
    double t = -b - root;
    if (!(t > ray_epsilon)) t = -b + root;  // the ray starts inside: the far side
    if (!(t > ray_epsilon)) return false;
    h.t = t, h.point = q.origin + t * q.dir;
    h.normal = (h.point - centre) / radius;
    const double phi = std::atan2(h.normal.x(), h.normal.z()), colat = std::acos(std::clamp(h.normal.y(), -1.0, 1.0));
    h.tangent = {std::cos(phi), 0, -std::sin(phi)};  // ∂p/∂φ, normalised; also defined at the poles
    h.bitangent = h.normal.cross(h.tangent);
    h.s = radius * (phi + pi), h.r = radius * colat;
    return true;
  }
};

/// \brief An open tube around the +y axis through `centre`, `height` tall: a piece of cloth draped over a roll.
/// s = R·(φ + π) around the axis (φ = 0 faces +z), r = distance below the top rim. Seen through its open ends the
/// inside is hit too; the renderer shades both sides.
struct cylinder {
  Eigen::Vector3d centre{0, 0, 0};
  double radius = 1, height = 2;

  bool intersect(const ray& q, surface_hit& h) const noexcept {
    const Eigen::Vector3d oc = q.origin - centre;
    const double a = q.dir.x() * q.dir.x() + q.dir.z() * q.dir.z();
    if (!(a > 0)) return false;  // parallel to the axis
    const double b = oc.x() * q.dir.x() + oc.z() * q.dir.z(), c = oc.x() * oc.x() + oc.z() * oc.z() - radius * radius;
    const double disc = b * b - a * c;
    if (!(disc >= 0)) return false;
    const double root = std::sqrt(disc);
    for (const double t : {(-b - root) / a, (-b + root) / a}) {
      if (!(t > ray_epsilon)) continue;
      const Eigen::Vector3d p = q.origin + t * q.dir;
      const double y = p.y() - centre.y();
      if (!(std::abs(y) <= height / 2)) continue;
      h.t = t, h.point = p;
      h.normal = Eigen::Vector3d(p.x() - centre.x(), 0, p.z() - centre.z()) / radius;
      const double phi = std::atan2(h.normal.x(), h.normal.z());
      h.tangent = {std::cos(phi), 0, -std::sin(phi)};
      h.bitangent = h.normal.cross(h.tangent);  // = +y
      h.s = radius * (phi + pi), h.r = height / 2 - y;
      return true;
    }
    return false;
  }
};

/// \brief Trait: `S` has `bool intersect(const ray&, surface_hit&) const` (the Shape requirement, docs/rendering.md).
template <class S, class = void>
struct is_shape : std::false_type {};
template <class S>
struct is_shape<
    S,
    std::enable_if_t<std::is_same_v<
        decltype(std::declval<const S&>().intersect(std::declval<const ray&>(), std::declval<surface_hit&>())), bool>>>
    : std::true_type {};
template <class S>
inline constexpr bool is_shape_v = is_shape<S>::value;

BTFX_END_NAMESPACE
