#pragma once
/// \file
/// \brief `render`: ray-casts one shape under directional and point lights through a `btf_evaluator`, in parallel
/// over image rows, with an optional progress callback.
///
/// Per sample: the camera ray hits the shape; ω_o (towards the eye) and each ω_i (towards a light) are expressed
/// in the hit's tangent frame (docs/conventions.md), and radiance = Σ_lights BTF(u, v, ω_i, ω_o) · intensity.
/// The cosine: a Bonn BTF holds reflectance × cos θ_i as measured (the FMF cosine flag, `btf_metadata::
/// cosine_included`, set for btfx's own files), so the renderer multiplies by cos θ_i only when the flag is clear.
/// Lights below a point's horizon contribute nothing; there are no cast shadows between parts of a shape (plane
/// and sphere are convex; the cylinder's inside is lit as if the tube were not there). Surfaces are two-sided:
/// seen from behind, the frame is mirrored (x, −y, −n).
///
/// A material that takes a ray footprint (`mip_pyramid`: `eval(const footprint&, ω_i, ω_o)`) gets one per sample,
/// from ray differentials (Igehy 1999): the rays through the next sample position to the right and below meet the
/// hit's tangent plane, and their offsets along the tangent and against the bitangent are the arc-length
/// derivatives of (s, r) along the screen axes, divided by the tile size like (s, r) themselves.

#include <btfx/btf/mip_pyramid.hpp>
#include <btfx/core/finite.hpp>
#include <btfx/core/image.hpp>
#include <btfx/core/parallel.hpp>
#include <btfx/render/camera.hpp>
#include <btfx/render/light.hpp>
#include <btfx/render/shape.hpp>

#include <Eigen/Core>

#include <algorithm>
#include <functional>
#include <mutex>
#include <type_traits>
#include <utility>
#include <vector>

BTFX_BEGIN_NAMESPACE

namespace detail {
template <class B, class = void>
struct has_planes : std::false_type {};
template <class B>
struct has_planes<B, std::void_t<decltype(std::declval<const B&>().planes())>> : std::true_type {};
/// Whether a material takes a ray footprint: `eval(const footprint&, ω_i, ω_o)`.
template <class M, class = void>
struct takes_footprint : std::false_type {};
template <class M>
struct takes_footprint<M, std::void_t<decltype(std::declval<const M&>().eval(
                              std::declval<const footprint&>(), std::declval<const Eigen::Vector3d&>(),
                              std::declval<const Eigen::Vector3d&>()))>> : std::true_type {};

/// (∂s, ∂r) in world units between `hit` and where the camera ray through (sx, sy) meets the hit's tangent plane
/// (s along the tangent, r against the bitangent: the shapes' convention); 0 when that ray runs parallel to the
/// plane or meets it behind the camera.
template <class Camera>
Eigen::Vector2d tangent_plane_offset(const Camera& camera, double sx, double sy, index_t width, index_t height,
                                     const surface_hit& hit) noexcept {
  const ray q = camera.generate(sx, sy, width, height);
  const double along = q.dir.dot(hit.normal);
  if (!(std::abs(along) > 1e-12)) return {0, 0};
  const double t = (hit.point - q.origin).dot(hit.normal) / along;
  if (!(t > 0) || !std::isfinite(t)) return {0, 0};
  const Eigen::Vector3d d = q.origin + t * q.dir - hit.point;
  return {d.dot(hit.tangent), -d.dot(hit.bitangent)};
}

/// Whether every factor of a `tsvd_btf`, or of each channel plane of a `dfmf_btf`, is finite.
template <class Btf>
bool factors_finite(const Btf& btf) {
  if constexpr (has_planes<Btf>::value) {
    for (const auto& p : btf.planes())
      if (!factors_finite(p)) return false;
    return true;
  } else {
    return all_finite(btf.eigen_abrdfs()) && all_finite(btf.eigen_textures());
  }
}
}  // namespace detail

/// \brief Image size, sampling, texture scale, background, threads and progress of a rendering.
struct render_params {
  index_t width = 256, height = 256;
  int supersampling = 1;  ///< n × n stratified samples per pixel (anti-aliasing at silhouettes)
  /// World size of one BTF tile across (its columns); the tile's height follows the BTF's aspect ratio.
  double tile_width = 1;
  Eigen::Array3f background{0, 0, 0};  ///< linear RGB where no shape is hit
  unsigned threads = 0;                ///< 0 = all hardware threads
  /// Called with (rows done, rows) from the worker threads, serialised, at most ~100 times, last with done = rows.
  std::function<void(index_t done, index_t rows)> progress;
};

/// \brief Renders `shape` seen by `camera` under `lights` with the BTF behind `material` (a `btf_evaluator`).
/// \tparam Evaluator has `Eigen::Array3f eval(double u, double v, const Eigen::Vector3d& wi, const Eigen::Vector3d& wo)
/// const noexcept` and `btf()` (for the cosine flag, the texture aspect and a finiteness check): `btf_evaluator`
/// or `dfmf_evaluator`; or `mip_pyramid`, which is given each sample's ray footprint (filtered lookups)
/// \tparam Camera `orthographic_camera`, `perspective_camera` or anything with `ray generate(sx, sy, w, h) const`
/// \tparam Shape has `bool intersect(const ray&, surface_hit&) const` (`plane`, `sphere`, `cylinder`)
/// \return linear RGB, width × height
/// \throws btfx::error `errc::invalid_argument` for bad parameters or lights, `errc::invalid_input` for
/// non-finite BTF factors
template <class Evaluator, class Camera, class Shape>
image<float> render(const Evaluator& material, const Camera& camera, const Shape& shape,
                    const std::vector<scene_light>& lights, const render_params& p = {}) {
  static_assert(is_shape_v<Shape>,
                "btfx::render: the shape needs `bool intersect(const ray&, surface_hit&) const` "
                "(docs/rendering.md#shapes)");
  if (p.width < 1 || p.height < 1 || p.width > 65536 || p.height > 65536)
    detail::fail(errc::invalid_argument, "render: image size ", p.width, "x", p.height, " must be 1 … 65536 each");
  if (p.supersampling < 1 || p.supersampling > 16)
    detail::fail(errc::invalid_argument, "render: supersampling ", p.supersampling, " must be 1 … 16");
  if (!std::isfinite(p.tile_width) || !(p.tile_width > 0))
    detail::fail(errc::invalid_argument, "render: tile width ", p.tile_width, " must be finite and positive");
  if (!detail::all_finite(p.background)) detail::fail(errc::invalid_argument, "render: the background is not finite");
  const auto& btf = material.btf();
  if (!detail::factors_finite(btf)) detail::fail(errc::invalid_input, "render: the BTF has non-finite factors");
  const std::vector<scene_light> scene = checked_lights(lights);
  const bool multiply_cosine = !btf.metadata().cosine_included;
  const double tile_w = p.tile_width, tile_h = p.tile_width * double(btf.height()) / double(btf.width());
  const int n = p.supersampling;
  const double weight = 1.0 / double(n * n);

  image<float> out(p.width, p.height, 3);
  std::mutex progress_lock;
  index_t rows_done = 0;
  const index_t step = std::max<index_t>(1, p.height / 100);
  parallel_for(p.height, p.threads, [&](index_t y0, index_t y1) {
    surface_hit h;
    for (index_t py = y0; py < y1; ++py) {
      for (index_t px = 0; px < p.width; ++px) {
        Eigen::Array3d sum(0, 0, 0);
        for (int j = 0; j < n; ++j)
          for (int i = 0; i < n; ++i) {
            const double sx = double(px) + (i + 0.5) / n, sy = double(py) + (j + 0.5) / n;
            const ray q = camera.generate(sx, sy, p.width, p.height);
            if (!shape.intersect(q, h)) {
              sum += p.background.cast<double>();
              continue;
            }
            Eigen::Vector3d nz = h.normal, ty = h.bitangent;
            const Eigen::Vector3d wo = -q.dir;
            if (nz.dot(wo) < 0) nz = -nz, ty = -ty;  // seen from behind: mirrored frame
            const Eigen::Vector3d wo_l(h.tangent.dot(wo), ty.dot(wo), nz.dot(wo));
            const double u = h.s / tile_w, v = h.r / tile_h;
            [[maybe_unused]] footprint f{u, v, 0, 0, 0, 0};
            if constexpr (detail::takes_footprint<Evaluator>::value) {
              const Eigen::Vector2d dx = detail::tangent_plane_offset(camera, sx + 1.0 / n, sy, p.width, p.height, h);
              const Eigen::Vector2d dy = detail::tangent_plane_offset(camera, sx, sy + 1.0 / n, p.width, p.height, h);
              f.dudx = dx.x() / tile_w, f.dvdx = dx.y() / tile_h, f.dudy = dy.x() / tile_w, f.dvdy = dy.y() / tile_h;
            }
            for (const scene_light& l : scene) {
              const light_sample ls = sample_light(l, h.point);
              const Eigen::Vector3d wi_l(h.tangent.dot(ls.to_light), ty.dot(ls.to_light), nz.dot(ls.to_light));
              if (!(wi_l.z() > 0) || !(ls.intensity > 0).any()) continue;  // below the horizon, or dark
              const double cosine = multiply_cosine ? wi_l.z() : 1.0;
              Eigen::Array3f value;
              if constexpr (detail::takes_footprint<Evaluator>::value) value = material.eval(f, wi_l, wo_l);
              else value = material.eval(u, v, wi_l, wo_l);
              sum += value.template cast<double>() * ls.intensity * cosine;
            }
          }
        for (index_t c = 0; c < 3; ++c)
          out(px, py, c) = float(std::clamp(sum(c) * weight, -3e38, 3e38));  // stays finite
      }
      if (p.progress) {
        const std::lock_guard<std::mutex> lock(progress_lock);
        ++rows_done;
        if (rows_done % step == 0 || rows_done == p.height) p.progress(rows_done, p.height);
      }
    }
  });
  return out;
}

BTFX_END_NAMESPACE
