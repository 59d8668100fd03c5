#pragma once
/// \file
/// \brief March along a ray over the height field of a `surface_map` (shadowing, masking, horizons).

#include <btfx/sim/surface_map.hpp>

#include <Eigen/Core>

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

}  // namespace detail
}  // namespace sim
BTFX_END_NAMESPACE
