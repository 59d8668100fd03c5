#pragma once
/// \file
/// \brief Cameras for the renderer: `orthographic_camera` and `perspective_camera`, both built by look-at.
///
/// World frame (docs/rendering.md): right-handed, the plane shape lies in z = 0 facing +z, its frame is the
/// direction frame of docs/conventions.md (x right, y up, z out), so a camera at direction (θ, φ) from the
/// origin sees that plane as a measurement view (θ, φ) does. Pixel (px, py) has row 0 on top.

#include <btfx/core/finite.hpp>
#include <btfx/core/direction.hpp>
#include <btfx/core/error.hpp>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include <cmath>

BTFX_BEGIN_NAMESPACE

/// \brief A ray `origin + t · dir`, `dir` of unit length.
struct ray {
  Eigen::Vector3d origin{0, 0, 0}, dir{0, 0, -1};
};

namespace detail {
/// Right, up and backward axes of a camera looking from `eye` at `target`; `up` need not be orthogonal.
struct camera_basis {
  Eigen::Vector3d right, up, back;
};
inline camera_basis look_at_basis(const Eigen::Vector3d& eye, const Eigen::Vector3d& target, const Eigen::Vector3d& up,
                                  const char* who) {
  const Eigen::Vector3d back = eye - target;
  if (!detail::all_finite(eye) || !detail::all_finite(target) || !detail::all_finite(up) || !(back.norm() > 0))
    fail(errc::invalid_argument, who, ": eye and target must be finite and distinct");
  camera_basis b;
  b.back = back.normalized();
  const Eigen::Vector3d r = up.cross(b.back);
  if (!(r.norm() > 1e-9 * up.norm()))
    fail(errc::invalid_argument, who, ": the up vector is parallel to the viewing direction; choose another up");
  b.right = r.normalized();
  b.up = b.back.cross(b.right);
  return b;
}
/// An up vector for a camera looking along `dir`: world +y, or ±z when `dir` is (nearly) vertical.
inline Eigen::Vector3d default_up(const Eigen::Vector3d& dir) noexcept {
  return std::abs(dir.normalized().y()) < 0.999 ? Eigen::Vector3d(0, 1, 0) : Eigen::Vector3d(0, 0, -dir.y());
}
}  // namespace detail

/// \brief Parallel projection: every ray has the viewing direction; the image spans
/// 2·half_width × 2·half_height world units centred on the target.
class orthographic_camera {
 public:
  orthographic_camera(const Eigen::Vector3d& eye, const Eigen::Vector3d& target, const Eigen::Vector3d& up,
                      double half_width, double half_height)
      : b_(detail::look_at_basis(eye, target, up, "orthographic_camera")),
        eye_(eye),
        hw_(half_width),
        hh_(half_height) {
    if (!std::isfinite(half_width) || !std::isfinite(half_height) || !(half_width > 0) || !(half_height > 0))
      detail::fail(errc::invalid_argument, "orthographic_camera: half extents ", half_width, " x ", half_height,
                   " must be finite and positive");
  }
  /// Looking at the origin from direction `from` (θ, φ) at `distance`, with the default up vector.
  static orthographic_camera toward_origin(const direction& from, double half_width, double half_height,
                                           double distance = 10) {
    const Eigen::Vector3d eye = from.vector() * distance;
    return {eye, Eigen::Vector3d::Zero(), detail::default_up(-eye), half_width, half_height};
  }

  /// \brief The ray through image position (sx, sy) in pixels (pixel centres at +0.5) of a width × height image.
  ray generate(double sx, double sy, index_t width, index_t height) const noexcept {
    const double x = (2 * sx / double(width) - 1) * hw_, y = (1 - 2 * sy / double(height)) * hh_;
    return {eye_ + x * b_.right + y * b_.up, -b_.back};
  }

 private:
  detail::camera_basis b_;
  Eigen::Vector3d eye_;
  double hw_, hh_;
};

/// \brief Pinhole projection with a vertical field of view; the horizontal one follows the image aspect.
class perspective_camera {
 public:
  perspective_camera(const Eigen::Vector3d& eye, const Eigen::Vector3d& target, const Eigen::Vector3d& up,
                     double vertical_fov_deg)
      : b_(detail::look_at_basis(eye, target, up, "perspective_camera")), eye_(eye) {
    if (!std::isfinite(vertical_fov_deg) || !(vertical_fov_deg > 0) || !(vertical_fov_deg < 179))
      detail::fail(errc::invalid_argument, "perspective_camera: field of view ", vertical_fov_deg,
                   "° must be in (0, 179)");
    tan_half_ = std::tan(deg_to_rad(vertical_fov_deg) / 2);
  }
  /// Looking at the origin from direction `from` (θ, φ) at `distance`, with the default up vector.
  static perspective_camera toward_origin(const direction& from, double distance, double vertical_fov_deg) {
    const Eigen::Vector3d eye = from.vector() * distance;
    return {eye, Eigen::Vector3d::Zero(), detail::default_up(-eye), vertical_fov_deg};
  }

  /// \brief The ray through image position (sx, sy) in pixels (pixel centres at +0.5) of a width × height image.
  ray generate(double sx, double sy, index_t width, index_t height) const noexcept {
    const double aspect = double(width) / double(height);
    const double x = (2 * sx / double(width) - 1) * tan_half_ * aspect, y = (1 - 2 * sy / double(height)) * tan_half_;
    return {eye_, (x * b_.right + y * b_.up - b_.back).normalized()};
  }

 private:
  detail::camera_basis b_;
  Eigen::Vector3d eye_;
  double tan_half_ = 1;
};

BTFX_END_NAMESPACE
