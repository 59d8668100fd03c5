#pragma once
/// \file
/// \brief The sensor footprint of the simulated devices: a texel (or scan pixel) integrates the surface over
/// the low-pass footprint of core/resample.hpp, simulated by rendering `s` times finer and reducing.
///
/// Why (docs/calibration.md#footprint): shading depends on the pitch a surface is rendered at — normals are
/// central differences of the height field at that pitch, and the scenes have relief finer than a texel
/// (leather's fine grain has a 1.7-texel period, above the 300 dpi Nyquist limit). A dome that samples the
/// surface at one point per texel and a scanner at 1200 dpi, resampled to 300, see two different surfaces: on
/// ideal devices the two images of leather differ by 21 % RMS, and the cross-device error doubled. Both devices
/// now integrate the same surface through the same footprint, as physical sensors do.

#include <btfx/core/angular_sampling.hpp>
#include <btfx/core/resample.hpp>
#include <btfx/sim/dome_simulator.hpp>
#include <btfx/sim/surface_map.hpp>

#include <cmath>
#include <string>
#include <vector>

BTFX_BEGIN_NAMESPACE
namespace sim {

/// Effect reaches are in texels of the scene; a map rendered `pixels_per_texel` times finer needs them in pixels.
inline effect_params scaled_effect_params(effect_params ep, double pixels_per_texel) {
  auto px = [&](index_t v) { return index_t(std::ceil(double(v) * pixels_per_texel)); };
  ep.shadow_softness *= pixels_per_texel;
  ep.march_reach = px(ep.march_reach);
  ep.sky_reach = px(ep.sky_reach);
  ep.bounce_radius = px(ep.bounce_radius);
  ep.blur_sigma *= pixels_per_texel;
  return ep;
}

/// \brief `Scene` rendered `s` times finer: pixel (x, y) is the scene at texel ((x + ½)/s − ½, (y + ½)/s − ½)
/// (so the footprint of `resample` by s centres output texel i on texel i), heights in pixels.
template <class Scene>
struct supersampled_scene {
  const Scene* scene;
  index_t s;
  static std::string name() { return Scene::name(); }
  surface_point at(double x, double y) const noexcept {
    const double k = double(s);
    surface_point p = scene->at((x + 0.5) / k - 0.5, (y + 0.5) / k - 0.5);
    p.height *= k;
    return p;
  }
};

/// Output samples of margin around a window whose footprint (reduction by `s`) must not reach the render's border.
inline index_t footprint_margin(index_t s, const resample_params& rp = {}) {
  if (s <= 1) return 0;
  const index_t r =
      rp.sigma_per_factor > 0 ? index_t(btfx::detail::gaussian_taps(rp.sigma_per_factor * double(s)).size()) - 1 : 0;
  return (r + 1 + s - 1) / s;  // the taps reach r + 1 fine pixels (the interpolation adds one) from a texel centre
}

/// \brief The measurement matrix (3 · #lights · #views rows, as `dome_simulator`, × w·h texels) of texels
/// (x0 … x0 + w − 1, y0 … y0 + h − 1) of `scene`, each integrating the footprint of `resample` by `s` over an
/// s-times finer rendering. A window inside another gets bit-identical texels (its margin and halo are rendered).
template <class Shading, class Scene>
Eigen::MatrixXd measure_with_footprint(const Scene& scene, index_t x0, index_t y0, index_t w, index_t h, index_t s,
                                       const angular_sampling& sampling, unsigned threads, const effect_params& ep,
                                       const resample_params& rp = {}) {
  if (s < 1 || w < 1 || h < 1)
    btfx::detail::fail(errc::invalid_argument, "measure_with_footprint: supersampling ", s, " and window ", w, "x", h,
                       " must be ≥ 1");
  const index_t m = footprint_margin(s, rp), ww = w + 2 * m, wh = h + 2 * m, hw = ww * s, hh = wh * s;
  const effect_params eps = scaled_effect_params(ep, double(s));
  const supersampled_scene<Scene> fine{&scene, s};
  const surface_map map = surface_map::of(fine, (x0 - m) * s, (y0 - m) * s, hw, hh, threads, Shading::halo(eps));
  const dome_simulator<Shading> dome(map, sampling, threads, eps);
  const std::vector<resampling_taps> wx = resampling_weights(hw, ww, double(s), rp),
                                     wy = resampling_weights(hh, wh, double(s), rp);
  Eigen::MatrixXd out = Eigen::MatrixXd::Zero(dome.rows(), w * h), line(dome.rows(), hw), across(dome.rows(), w);
  for (index_t y = 0; y < hh; ++y) {  // one fine row at a time: x reduced, then added to the rows whose y taps hold it
    dome.read_columns(y * hw, hw, line);
    across.setZero();
    for (index_t x = 0; x < w; ++x) {
      const resampling_taps& t = wx[size_t(x + m)];
      for (size_t k = 0; k < t.weights.size(); ++k) across.col(x) += t.weights[k] * line.col(t.first + index_t(k));
    }
    for (index_t oy = 0; oy < h; ++oy) {
      const resampling_taps& t = wy[size_t(oy + m)];
      if (y >= t.first && y < t.first + index_t(t.weights.size()))
        out.middleCols(oy * w, w) += t.weights[size_t(y - t.first)] * across;
    }
  }
  return out;
}

}  // namespace sim
BTFX_END_NAMESPACE
