#pragma once
// Where the scanner really put the sample: the ground truth registration is measured against.
#include <btfx/device/scanner_effects.hpp>
#include <btfx/features/registration.hpp>

#include <Eigen/Core>

#include <array>
#include <cmath>

namespace btfx_test {

/// Where reference pixel q of scan 0 lies in scan o, from the scanner's placements (scan pixels in the sample
/// frame, `centre` the scan's centre, `pitch_mm` its pixel pitch): in the sample frame (mm about the centre, y up)
/// a scan pixel p shows the sample point u = R(−δ) p − d, so p_o = R(δ_o)(R(−δ_0) p_0 − d_0 + d_o).
inline Eigen::Vector2d expected_position(const btfx::sample_placement& p0, const btfx::sample_placement& po,
                                         const Eigen::Vector2d& q, const Eigen::Vector2d& centre, double pitch_mm) {
  auto rotate = [](double a_deg, const Eigen::Vector2d& v) {
    const double a = a_deg * 3.14159265358979323846 / 180, c = std::cos(a), s = std::sin(a);
    return Eigen::Vector2d(c * v.x() - s * v.y(), s * v.x() + c * v.y());
  };
  const Eigen::Vector2d p((q.x() - centre.x()) * pitch_mm, -(q.y() - centre.y()) * pitch_mm);
  const Eigen::Vector2d d0(p0.dx_mm, p0.dy_mm), d1(po.dx_mm, po.dy_mm);
  const Eigen::Vector2d pk = rotate(po.rotation_deg, rotate(-p0.rotation_deg, p) - d0 + d1);
  return {centre.x() + pk.x() / pitch_mm, centre.y() - pk.y() / pitch_mm};
}

/// The rigid map of an exactly placed scan's pixels (the ground truth's frame) onto those of a scan placed at `p`.
inline btfx::rigid_transform true_transform(const btfx::sample_placement& p, const Eigen::Vector2d& centre,
                                            double pitch_mm) {
  const Eigen::Vector2d a = expected_position({}, p, centre, centre, pitch_mm);
  const Eigen::Vector2d b = expected_position({}, p, centre + Eigen::Vector2d(1, 0), centre, pitch_mm);
  return {std::atan2(b.y() - a.y(), b.x() - a.x()) * 180 / 3.14159265358979323846, a.x() - centre.x(),
          a.y() - centre.y()};
}

/// a ∘ b: first b, then a (both about `centre`).
inline btfx::rigid_transform compose(const btfx::rigid_transform& a, const btfx::rigid_transform& b) {
  const double r = a.rotation_deg * 3.14159265358979323846 / 180, c = std::cos(r), s = std::sin(r);
  return {a.rotation_deg + b.rotation_deg, c * b.dx - s * b.dy + a.dx, s * b.dx + c * b.dy + a.dy};
}

}  // namespace btfx_test
