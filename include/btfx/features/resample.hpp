#pragma once
/// \file
/// \brief Resampling from the scanner's dpi to the BTF's texel pitch with a Gaussian low-pass (Sec. 4.2: the
/// 1200 dpi scans were downsampled to 300 dpi), and the bilinear lookup registration warps with.
///
/// Reducing by a factor f keeps frequencies below the output's Nyquist limit 1/(2f): before sampling, the
/// image is blurred with a Gaussian of σ = `sigma_per_factor` · f input pixels (default 0.4 f: the response
/// at the output Nyquist frequency is exp(−2π²σ²/(4f²)) ≈ 0.45, against 0.66 for a plain f × f box, which
/// aliases more; border taps are renormalised, so a constant image stays constant). Output texel i covers
/// input pixels [i f, (i + 1) f): its centre is input pixel (i + ½) f − ½.

#include <btfx/core/error.hpp>
#include <btfx/core/image.hpp>
#include <btfx/sim/detail/separable_filter.hpp>

#include <algorithm>
#include <cmath>

BTFX_BEGIN_NAMESPACE

/// Knobs of the resampling low-pass.
struct resample_params {
  double sigma_per_factor = 0.4;  ///< Gaussian σ in input pixels per unit of reduction factor
};

namespace detail {
/// Bilinear value of channel c at pixel coordinates (x, y) (pixel centres at integers), clamped to the edge.
inline double bilinear(const image<float>& img, double x, double y, index_t c) noexcept {
  x = std::clamp(x, 0.0, double(img.width() - 1));
  y = std::clamp(y, 0.0, double(img.height() - 1));
  const index_t x0 = std::min(index_t(x), img.width() - 2 < 0 ? 0 : img.width() - 2);
  const index_t y0 = std::min(index_t(y), img.height() - 2 < 0 ? 0 : img.height() - 2);
  const index_t x1 = std::min(x0 + 1, img.width() - 1), y1 = std::min(y0 + 1, img.height() - 1);
  const double fx = x - double(x0), fy = y - double(y0);
  return (1 - fy) * ((1 - fx) * double(img(x0, y0, c)) + fx * double(img(x1, y0, c))) +
         fy * ((1 - fx) * double(img(x0, y1, c)) + fx * double(img(x1, y1, c)));
}
}  // namespace detail

/// \brief `img` blurred for a reduction by `factor` (identity for factor ≤ 1).
inline image<float> low_pass(const image<float>& img, double factor, const resample_params& p = {}) {
  if (!std::isfinite(factor) || !(factor > 0) || !std::isfinite(p.sigma_per_factor) || p.sigma_per_factor < 0)
    detail::fail(errc::invalid_argument, "low_pass: reduction factor ", factor, " must be finite and positive, σ per factor ",
                 p.sigma_per_factor, " finite and ≥ 0");
  image<float> out = img;
  if (factor > 1 && p.sigma_per_factor > 0)
    sim::detail::separable_filter(out.planes(), out.width(), out.height(), sim::detail::gaussian_taps(p.sigma_per_factor * factor));
  return out;
}

/// \brief Resamples a scan of `from_dpi` to `to_dpi` (e.g. 1200 → 300): low-pass, then bilinear samples at
/// the output texel centres; the output has ⌊size · to / from⌋ texels per side.
inline image<float> resample(const image<float>& img, double from_dpi, double to_dpi, const resample_params& p = {}) {
  if (!std::isfinite(from_dpi) || !std::isfinite(to_dpi) || !(from_dpi > 0) || !(to_dpi > 0))
    detail::fail(errc::invalid_argument, "resample: ", from_dpi, " dpi → ", to_dpi, " dpi: both must be finite and positive");
  require_finite(img, "resample input");
  const double f = from_dpi / to_dpi;
  const index_t w = index_t(std::floor(double(img.width()) / f + 1e-9)), h = index_t(std::floor(double(img.height()) / f + 1e-9));
  if (w < 1 || h < 1)
    detail::fail(errc::invalid_argument, "resample: a ", img.width(), "x", img.height(), " image at ", from_dpi, " dpi has no texel at ",
                 to_dpi, " dpi");
  const image<float> blurred = low_pass(img, f, p);
  image<float> out(w, h, img.channels());
  for (index_t y = 0; y < h; ++y)
    for (index_t x = 0; x < w; ++x)
      for (index_t c = 0; c < img.channels(); ++c)
        out(x, y, c) = float(detail::bilinear(blurred, (double(x) + 0.5) * f - 0.5, (double(y) + 0.5) * f - 0.5, c));
  return out;
}

BTFX_END_NAMESPACE
