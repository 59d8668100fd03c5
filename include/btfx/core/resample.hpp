#pragma once
/// \file
/// \brief Resampling from the scanner's dpi to the BTF's texel pitch with a Gaussian low-pass (Sec. 4.2: the
/// 1200 dpi scans were downsampled to 300 dpi), its 1-D weights (the footprint the simulated devices share),
/// and the bilinear and cubic lookups registration uses.
///
/// Reducing by a factor f keeps frequencies below the output's Nyquist limit 1/(2f): before sampling, the
/// image is blurred with a Gaussian of σ = `sigma_per_factor` · f input pixels (default 0.4 f: the response
/// at the output Nyquist frequency is exp(−2π²σ²/(4f²)) ≈ 0.45, against 0.66 for a plain f × f box, which
/// aliases more; border taps are renormalised, so a constant image stays constant). Output texel i covers
/// input pixels [i f, (i + 1) f): its centre is input pixel (i + ½) f − ½.

#include <btfx/core/detail/separable_filter.hpp>
#include <btfx/core/error.hpp>
#include <btfx/core/image.hpp>

#include <algorithm>
#include <cmath>
#include <utility>
#include <vector>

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

/// Keys' cubic convolution (a = −½) of channel c at (x, y), clamped to the edge: exact for quadratics, and
/// unlike bilinear it does not low-pass a half-pixel shift to [½, ½] (registration warps at the texel pitch).
inline double bicubic(const image<float>& img, double x, double y, index_t c) noexcept {
  x = std::clamp(x, 0.0, double(img.width() - 1));
  y = std::clamp(y, 0.0, double(img.height() - 1));
  const index_t ix = index_t(std::floor(x)), iy = index_t(std::floor(y));
  auto keys = [](double t, double* w) {
    w[0] = ((-0.5 * t + 1.0) * t - 0.5) * t;
    w[1] = (1.5 * t - 2.5) * t * t + 1.0;
    w[2] = ((-1.5 * t + 2.0) * t + 0.5) * t;
    w[3] = (0.5 * t - 0.5) * t * t;
  };
  double wx[4], wy[4];
  keys(x - double(ix), wx);
  keys(y - double(iy), wy);
  double v = 0;
  for (index_t j = 0; j < 4; ++j) {
    const index_t yy = std::clamp<index_t>(iy - 1 + j, 0, img.height() - 1);
    double row = 0;
    for (index_t i = 0; i < 4; ++i)
      row += wx[i] * double(img(std::clamp<index_t>(ix - 1 + i, 0, img.width() - 1), yy, c));
    v += wy[j] * row;
  }
  return v;
}
}  // namespace detail

/// \brief `img` blurred for a reduction by `factor` (identity for factor ≤ 1).
inline image<float> low_pass(const image<float>& img, double factor, const resample_params& p = {}) {
  if (!std::isfinite(factor) || !(factor > 0) || !std::isfinite(p.sigma_per_factor) || p.sigma_per_factor < 0)
    detail::fail(errc::invalid_argument, "low_pass: reduction factor ", factor,
                 " must be finite and positive, σ per factor ", p.sigma_per_factor, " finite and ≥ 0");
  image<float> out = img;
  if (factor > 1 && p.sigma_per_factor > 0)
    detail::separable_filter(out.planes(), out.width(), out.height(),
                             detail::gaussian_taps(p.sigma_per_factor * factor));
  return out;
}

/// One output sample of a 1-D resampling: Σ_k weights[k] · in[first + k].
struct resampling_taps {
  index_t first = 0;
  std::vector<double> weights;
};

/// \brief The footprint of `resample` along one axis: for each of `n_out` outputs of `n_in` inputs reduced by
/// `factor`, the low-pass (border taps dropped and the rest renormalised, as `low_pass`) followed by the linear
/// interpolation at (i + ½) f − ½. `resample` applies exactly these weights along x and then y, and the
/// simulated devices use them as their sensor footprint (sim/footprint.hpp), so all share one footprint.
inline std::vector<resampling_taps> resampling_weights(index_t n_in, index_t n_out, double factor,
                                                       const resample_params& p = {}) {
  if (n_in < 1 || n_out < 1 || !std::isfinite(factor) || !(factor > 0) || !std::isfinite(p.sigma_per_factor) ||
      p.sigma_per_factor < 0)
    detail::fail(errc::invalid_argument, "resampling_weights: ", n_in, " → ", n_out, " samples at factor ", factor,
                 ", σ per factor ", p.sigma_per_factor,
                 ": the counts must be ≥ 1, the factor finite and positive, σ finite and ≥ 0");
  const std::vector<double> g = factor > 1 && p.sigma_per_factor > 0
                                    ? detail::gaussian_taps(p.sigma_per_factor * factor)
                                    : std::vector<double>{1.0};
  const index_t r = index_t(g.size()) - 1;
  auto norm = [&](index_t j) {
    double n = 0;
    for (index_t q = std::max<index_t>(0, j - r); q <= std::min(n_in - 1, j + r); ++q) n += g[size_t(std::abs(q - j))];
    return n;
  };
  std::vector<resampling_taps> out(static_cast<size_t>(n_out));
  for (index_t i = 0; i < n_out; ++i) {
    const double x = std::clamp((double(i) + 0.5) * factor - 0.5, 0.0, double(n_in - 1));
    const index_t x0 = std::min(index_t(x), std::max<index_t>(n_in - 2, 0)), x1 = std::min(x0 + 1, n_in - 1);
    const double fx = x - double(x0);
    resampling_taps& t = out[size_t(i)];
    t.first = std::max<index_t>(0, x0 - r);
    t.weights.assign(size_t(std::min(n_in - 1, x1 + r) - t.first + 1), 0.0);
    for (const auto& [centre, share] : {std::pair<index_t, double>{x0, 1 - fx}, std::pair<index_t, double>{x1, fx}}) {
      const double n = norm(centre);
      for (index_t q = std::max<index_t>(0, centre - r); q <= std::min(n_in - 1, centre + r); ++q)
        t.weights[size_t(q - t.first)] += share * g[size_t(std::abs(q - centre))] / n;
    }
  }
  return out;
}

namespace detail {
/// `img` resampled with the weights `wx` along x and `wy` along y, accumulated in double.
inline image<float> apply_resampling(const image<float>& img, const std::vector<resampling_taps>& wx,
                                     const std::vector<resampling_taps>& wy) {
  const index_t w = index_t(wx.size()), h = index_t(wy.size()), nc = img.channels();
  Eigen::MatrixXd rows(w * img.height(), nc);  // x resampled, y not yet
  for (index_t y = 0; y < img.height(); ++y)
    for (index_t x = 0; x < w; ++x)
      for (index_t c = 0; c < nc; ++c) {
        double v = 0;
        const resampling_taps& t = wx[size_t(x)];
        for (size_t k = 0; k < t.weights.size(); ++k) v += t.weights[k] * double(img(t.first + index_t(k), y, c));
        rows(x + w * y, c) = v;
      }
  image<float> out(w, h, nc);
  for (index_t y = 0; y < h; ++y)
    for (index_t x = 0; x < w; ++x)
      for (index_t c = 0; c < nc; ++c) {
        double v = 0;
        const resampling_taps& t = wy[size_t(y)];
        for (size_t k = 0; k < t.weights.size(); ++k) v += t.weights[k] * rows(x + w * (t.first + index_t(k)), c);
        out(x, y, c) = float(v);
      }
  return out;
}
}  // namespace detail

/// \brief Resamples a scan of `from_dpi` to `to_dpi` (e.g. 1200 → 300): low-pass, then linear interpolation at
/// the output texel centres (the weights of `resampling_weights`); the output has ⌊size · to / from⌋ texels per side.
inline image<float> resample(const image<float>& img, double from_dpi, double to_dpi, const resample_params& p = {}) {
  if (!std::isfinite(from_dpi) || !std::isfinite(to_dpi) || !(from_dpi > 0) || !(to_dpi > 0))
    detail::fail(errc::invalid_argument, "resample: ", from_dpi, " dpi → ", to_dpi,
                 " dpi: both must be finite and positive");
  require_finite(img, "resample input");
  const double f = from_dpi / to_dpi;
  const index_t w = index_t(std::floor(double(img.width()) / f + 1e-9)),
                h = index_t(std::floor(double(img.height()) / f + 1e-9));
  if (w < 1 || h < 1)
    detail::fail(errc::invalid_argument, "resample: a ", img.width(), "x", img.height(), " image at ", from_dpi,
                 " dpi has no texel at ", to_dpi, " dpi");
  return detail::apply_resampling(img, resampling_weights(img.width(), w, f, p),
                                  resampling_weights(img.height(), h, f, p));
}

BTFX_END_NAMESPACE
