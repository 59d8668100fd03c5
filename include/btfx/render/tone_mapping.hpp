#pragma once
/// \file
/// \brief Exposure and tone mapping of linear renderings for display, and the 8-bit sRGB luma SSIM works on.
///
/// Operators (docs/rendering.md, "Tone mapping"): `clamp` is exposure then clipping to [0, 1] (what a camera does;
/// the default, so a white Lambertian surface under intensity 1 shows as white); `reinhard` is the extended
/// Reinhard curve L' = L (1 + L / L_w²) / (1 + L) applied to the luminance L of the exposed colour (the hue is
/// kept), with white point L_w: highlights roll off instead of clipping.

#include <btfx/core/colour.hpp>
#include <btfx/core/error.hpp>
#include <btfx/core/image.hpp>

#include <algorithm>
#include <cmath>
#include <vector>

BTFX_BEGIN_NAMESPACE

/// \brief The tone curve.
enum class tone_operator { clamp, reinhard };

/// \brief Exposure (a linear scale applied first) and operator.
struct tone_mapping_params {
  double exposure = 1;
  tone_operator op = tone_operator::clamp;
  double white = 4;  ///< Reinhard white point L_w (exposed units): mapped to 1
};

namespace detail {
inline void check_tone_params(const tone_mapping_params& p) {
  if (!std::isfinite(p.exposure) || !(p.exposure > 0) || p.exposure > 1e30)
    fail(errc::invalid_argument, "tone mapping: exposure ", p.exposure, " must be finite, positive and at most 1e30");
  if (!std::isfinite(p.white) || !(p.white > 0) || p.white > 1e30)
    fail(errc::invalid_argument, "tone mapping: white point ", p.white, " must be finite, positive and at most 1e30");
}
}  // namespace detail

/// \brief Extended Reinhard curve: 0 ↦ 0, L_w ↦ 1, increasing, slope 1 at 0.
inline double reinhard(double l, double white) noexcept { return l * (1 + l / (white * white)) / (1 + l); }

/// \brief Display-linear values in [0, 1] (sRGB-encode them to show them, e.g. `write_png_srgb8(img, path)`).
/// Channels beyond the first three are copied.
/// \throws btfx::error `errc::invalid_input` for a non-finite pixel, `errc::invalid_argument` for bad parameters.
inline image<float> tone_map(const image<float>& linear, const tone_mapping_params& p = {}) {
  detail::check_tone_params(p);
  require_finite(linear, "tone_map");
  image<float> out = linear;
  const index_t nc = std::min<index_t>(3, linear.channels());
  for (index_t t = 0; t < linear.texels(); ++t) {
    double c[3] = {0, 0, 0};
    for (index_t k = 0; k < nc; ++k) c[k] = std::max(0.0, double(linear.planes()(t, k)) * p.exposure);
    if (p.op == tone_operator::reinhard) {
      const double y = nc == 3 ? luminance_y(c[0], c[1], c[2]) : c[0];
      const double scale = y > 0 ? reinhard(y, p.white) / y : 0.0;
      for (double& v : c) v *= scale;
    }
    for (index_t k = 0; k < nc; ++k) out.planes()(t, k) = float(std::min(1.0, c[k]));
  }
  return out;
}

/// \brief The exposure that maps the `percentile` quantile of the pixels' largest channel to `target`
/// (1 when the image is black): a robust automatic exposure. Non-finite pixels are ignored.
inline double auto_exposure(const image<float>& linear, double percentile = 0.99, double target = 0.9) {
  std::vector<float> peak;
  peak.reserve(std::size_t(linear.texels()));
  for (index_t t = 0; t < linear.texels(); ++t) {
    float m = 0;
    for (index_t k = 0; k < std::min<index_t>(3, linear.channels()); ++k)
      if (std::isfinite(linear.planes()(t, k))) m = std::max(m, linear.planes()(t, k));
    peak.push_back(m);
  }
  if (peak.empty()) return 1;
  const auto at = std::min(peak.size() - 1, std::size_t(std::clamp(percentile, 0.0, 1.0) * double(peak.size())));
  std::nth_element(peak.begin(), peak.begin() + std::ptrdiff_t(at), peak.end());
  const double q = peak[at];
  return q > 1e-20 ? std::min(1e30, target / q) : 1.0;
}

/// \brief Luma of the 8-bit sRGB codes of a display-linear image: Y' = 0.2126 R' + 0.7152 G' + 0.0722 B' on codes
/// 0 … 255 (Rec. 709 weights), the grey image SSIM is computed on. One channel is taken as grey.
inline image<float> srgb8_luma(const image<float>& display) {
  image<float> out(display.width(), display.height(), 1);
  const bool grey = display.channels() < 3;
  auto code = [](double v) { return std::round(255.0 * srgb_encode(std::isfinite(v) ? v : 0.0)); };
  for (index_t t = 0; t < display.texels(); ++t) {
    const auto& px = display.planes();
    out.planes()(t, 0) = grey ? float(code(px(t, 0)))
                              : float(0.2126 * code(px(t, 0)) + 0.7152 * code(px(t, 1)) + 0.0722 * code(px(t, 2)));
  }
  return out;
}

BTFX_END_NAMESPACE
