#pragma once
/// \file
/// \brief `surface_map`: a scene evaluated on a window of texels, with height-field normals and a halo of
/// neighbours for the effects that need a neighbourhood (shadowing, masking, interreflection, blur).

#include <btfx/core/error.hpp>
#include <btfx/core/parallel.hpp>
#include <btfx/sim/surface_point.hpp>

#include <Eigen/Core>

#include <algorithm>
#include <cmath>
#include <vector>

BTFX_BEGIN_NAMESPACE
namespace sim {

/// \brief The surface of `width × height` texels starting at texel (x0, y0) of a scene, plus `halo` texels
/// of neighbourhood on every side.
///
/// Normals come from central differences of the height field, sampled one texel beyond the padded region,
/// so a cut-out has exactly the normals — and, with a halo at least as wide as the effects reach, exactly
/// the shading — it has inside the large sample. Frame of docs/conventions.md: x to the right, y towards
/// image row 0, so ∂h/∂y = (h(row − 1) − h(row + 1)) / 2.
struct surface_map {
  index_t width = 0, height = 0;
  index_t halo = 0;                          ///< texels of neighbourhood on each side of the window
  std::vector<surface_point> points;         ///< window texel x + width·y
  std::vector<Eigen::Vector3d> normals;      ///< window texel x + width·y
  std::vector<surface_point> padded_points;  ///< padded texel (x + halo) + padded_width()·(y + halo)
  std::vector<Eigen::Vector3d> padded_normals;
  std::vector<double> padded_heights;     ///< the same heights, contiguous, for ray marches
  double min_height = 0, max_height = 0;  ///< over the padded region

  index_t padded_width() const noexcept { return width + 2 * halo; }
  index_t padded_height() const noexcept { return height + 2 * halo; }
  index_t padded_texels() const noexcept { return padded_width() * padded_height(); }
  /// Padded index of window texel t = x + width·y.
  index_t padded_index(index_t t) const noexcept { return (t % width + halo) + padded_width() * (t / width + halo); }

  /// Bilinear height at padded position (px, py) (column, row); clamped at the padded border.
  double height_at(double px, double py) const noexcept {
    const index_t pw = padded_width(), ph = padded_height();
    px = std::clamp(px, 0.0, double(pw - 1));
    py = std::clamp(py, 0.0, double(ph - 1));
    const index_t ix = std::min<index_t>(index_t(px), pw - 2 < 0 ? 0 : pw - 2);
    const index_t iy = std::min<index_t>(index_t(py), ph - 2 < 0 ? 0 : ph - 2);
    const double fx = px - double(ix), fy = py - double(iy);
    const index_t ix1 = std::min(ix + 1, pw - 1), iy1 = std::min(iy + 1, ph - 1);
    const double* h = padded_heights.data();
    const double a = h[ix + pw * iy], b = h[ix1 + pw * iy], c = h[ix + pw * iy1], d = h[ix1 + pw * iy1];
    return (a + (b - a) * fx) + ((c + (d - c) * fx) - (a + (b - a) * fx)) * fy;
  }

  /// \brief Evaluates `scene` on the window and its halo.
  /// \param halo texels of neighbourhood kept around the window (see `required_halo`).
  template <class Scene>
  static surface_map of(const Scene& scene, index_t x0, index_t y0, index_t width, index_t height, unsigned threads = 0,
                        index_t halo = 0) {
    static_assert(is_scene_v<Scene>,
                  "btfx: not a Scene: it needs `surface_point at(double x, double y) const` and "
                  "`static std::string name()` (docs/concepts.md#scene)");
    if (width < 1 || height < 1 || halo < 0)
      btfx::detail::fail(errc::invalid_argument, "surface_map: window ", width, "x", height, " with halo ", halo,
                         " must be at least 1x1 with a non-negative halo");
    surface_map m;
    m.width = width;
    m.height = height;
    m.halo = halo;
    const index_t pw = m.padded_width(), ph = m.padded_height(), ew = pw + 2;
    m.padded_points.resize(size_t(pw * ph));
    m.padded_normals.resize(size_t(pw * ph));
    m.padded_heights.resize(size_t(pw * ph));
    std::vector<double> h(size_t(ew * (ph + 2)));
    parallel_for(ph + 2, threads, [&](index_t b, index_t e) {
      for (index_t r = b; r < e; ++r)
        for (index_t c = 0; c < ew; ++c) {
          const surface_point p = scene.at(double(x0 - halo + c - 1), double(y0 - halo + r - 1));
          h[size_t(c + ew * r)] = p.height;
          if (r >= 1 && r <= ph && c >= 1 && c <= pw) m.padded_points[size_t((c - 1) + pw * (r - 1))] = p;
        }
    });
    for (index_t y = 0; y < ph; ++y)
      for (index_t x = 0; x < pw; ++x) {
        auto H = [&](index_t dx, index_t dy) { return h[size_t((x + 1 + dx) + ew * (y + 1 + dy))]; };
        const double hx = 0.5 * (H(1, 0) - H(-1, 0)), hy = 0.5 * (H(0, -1) - H(0, 1));
        m.padded_normals[size_t(x + pw * y)] = Eigen::Vector3d(-hx, -hy, 1.0).normalized();
        m.padded_heights[size_t(x + pw * y)] = H(0, 0);
        if (!std::isfinite(H(0, 0)) || !std::isfinite(hx) || !std::isfinite(hy))
          btfx::detail::fail(errc::invalid_input, "surface_map: scene '", Scene::name(),
                             "' has a non-finite height near texel (", x0 - halo + x, ", ", y0 - halo + y, ")");
      }
    const auto mm = std::minmax_element(m.padded_heights.begin(), m.padded_heights.end());
    m.min_height = *mm.first;
    m.max_height = *mm.second;
    m.points.resize(size_t(width * height));
    m.normals.resize(size_t(width * height));
    for (index_t t = 0; t < width * height; ++t) {
      m.points[size_t(t)] = m.padded_points[size_t(m.padded_index(t))];
      m.normals[size_t(t)] = m.padded_normals[size_t(m.padded_index(t))];
    }
    return m;
  }
};

}  // namespace sim
BTFX_END_NAMESPACE
