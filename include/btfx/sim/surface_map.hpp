#pragma once
/// \file
/// \brief `surface_map`: a scene evaluated on a window of texels, with height-field normals.

#include <btfx/core/parallel.hpp>
#include <btfx/sim/surface_point.hpp>

#include <Eigen/Core>

#include <vector>

BTFX_BEGIN_NAMESPACE
namespace sim {

/// \brief The surface of `width × height` texels starting at texel (x0, y0) of a scene.
/// Normals come from central differences of the height field, sampled one texel beyond the window so a
/// cut-out has exactly the normals it has inside the large sample. Frame of docs/conventions.md: x to the
/// right, y towards image row 0, so ∂h/∂y = (h(row − 1) − h(row + 1)) / 2.
struct surface_map {
  index_t width = 0, height = 0;
  std::vector<surface_point> points;   ///< texel x + width·y
  std::vector<Eigen::Vector3d> normals;

  template <class Scene>
  static surface_map of(const Scene& scene, index_t x0, index_t y0, index_t width, index_t height, unsigned threads = 0) {
    static_assert(is_scene_v<Scene>, "btfx: not a Scene: it needs `surface_point at(double x, double y) const` and "
                                     "`static std::string name()` (docs/concepts.md#scene)");
    surface_map m;
    m.width = width;
    m.height = height;
    m.points.resize(size_t(width * height));
    m.normals.resize(size_t(width * height));
    const index_t hw = width + 2;
    std::vector<double> h(size_t(hw * (height + 2)));
    parallel_for(height + 2, threads, [&](index_t b, index_t e) {
      for (index_t r = b; r < e; ++r)
        for (index_t c = 0; c < hw; ++c) {
          const surface_point p = scene.at(double(x0 + c - 1), double(y0 + r - 1));
          h[size_t(c + hw * r)] = p.height;
          if (r >= 1 && r <= height && c >= 1 && c <= width) m.points[size_t((c - 1) + width * (r - 1))] = p;
        }
    });
    for (index_t y = 0; y < height; ++y)
      for (index_t x = 0; x < width; ++x) {
        auto H = [&](index_t dx, index_t dy) { return h[size_t((x + 1 + dx) + hw * (y + 1 + dy))]; };
        const double hx = 0.5 * (H(1, 0) - H(-1, 0)), hy = 0.5 * (H(0, -1) - H(0, 1));
        m.normals[size_t(x + width * y)] = Eigen::Vector3d(-hx, -hy, 1.0).normalized();
      }
    return m;
  }
};

}  // namespace sim
BTFX_END_NAMESPACE
