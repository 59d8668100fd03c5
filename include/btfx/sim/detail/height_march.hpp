#pragma once
/// \file
/// \brief March along a ray over the height field of a `surface_map` (shadowing, masking, horizons).

#include <btfx/sim/surface_map.hpp>

#include <Eigen/Core>

#include <algorithm>
#include <cmath>

BTFX_BEGIN_NAMESPACE
namespace sim {
namespace detail {

/// A ray leaving a point of the height field in local direction w, in padded texel coordinates.
struct height_ray {
  double dx = 0, drow = 0;  ///< per texel of horizontal travel: columns and rows (y points to row 0)
  double rise = 0;          ///< height gained per texel of horizontal travel
  bool vertical = true;     ///< w ≈ the normal of the plane: the ray never meets a neighbour

  explicit height_ray(const Eigen::Vector3d& w) noexcept {
    const double h = std::hypot(w.x(), w.y());
    if (!(h > 1e-9) || !(w.z() > 0)) return;
    dx = w.x() / h;
    drow = -w.y() / h;
    rise = w.z() / h;
    vertical = false;
  }
};

/// Calls `f(s, excess, px, py)` for s = 1 … reach texels along the ray from padded texel (x, y) while the ray
/// is below the highest point of the map; excess = terrain height − ray height (> 0: the ray is blocked).
template <class F>
void march(const surface_map& m, index_t x, index_t y, const height_ray& ray, index_t reach, F&& f) noexcept {
  if (ray.vertical) return;
  const double h0 = m.padded_heights[size_t(x + m.padded_width() * y)];
  for (index_t s = 1; s <= reach; ++s) {
    const double z = h0 + double(s) * ray.rise;
    if (z > m.max_height) return;
    const double px = double(x) + double(s) * ray.dx, py = double(y) + double(s) * ray.drow;
    f(s, m.height_at(px, py) - z, px, py);
  }
}

/// max over s = 1 … reach of (terrain height − ray height) / s along the ray from padded texel (x, y), at least 0:
/// the tangent of the horizon's elevation for a horizontal ray. Stops once no farther texel can raise it: the
/// excess at step s is at most max_height − h0, so (max_height − h0) / s ≤ the maximum so far ends the search with
/// the same result as the full march (the slack covers bilinear rounding above max_height).
inline double horizon_tangent(const surface_map& m, index_t x, index_t y, const height_ray& ray,
                              index_t reach) noexcept {
  if (ray.vertical) return 0;
  const double h0 = m.padded_heights[size_t(x + m.padded_width() * y)];
  const double headroom = (m.max_height - h0) + 1e-12 * (std::abs(m.max_height) + std::abs(h0));
  double tan_beta = 0;
  for (index_t s = 1; s <= reach; ++s) {
    if (headroom <= tan_beta * double(s)) break;
    const double z = h0 + double(s) * ray.rise;
    if (z > m.max_height) break;
    const double px = double(x) + double(s) * ray.dx, py = double(y) + double(s) * ray.drow;
    tan_beta = std::max(tan_beta, (m.height_at(px, py) - z) / double(s));
  }
  return tan_beta;
}

}  // namespace detail
}  // namespace sim
BTFX_END_NAMESPACE
