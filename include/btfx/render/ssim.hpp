#pragma once
/// \file
/// \brief `ssim`: the structural similarity index of Wang, Bovik, Sheikh and Simoncelli (IEEE TIP 13(4), 2004).
///
/// As in the paper: an 11 × 11 circular-symmetric Gaussian window with σ = 1.5, normalised to sum 1; local means,
/// variances and covariance; SSIM = ((2 μ_x μ_y + C1)(2 σ_xy + C2)) / ((μ_x² + μ_y² + C1)(σ_x² + σ_y² + C2)) with
/// C1 = (K1 L)², C2 = (K2 L)², K1 = 0.01, K2 = 0.03, L the dynamic range (255 for 8-bit codes); the index of two
/// images is the mean of the map over the windows that fit inside them (MATLAB's 'valid'). No downsampling.
/// Sums are in double.

#include <btfx/core/error.hpp>
#include <btfx/core/image.hpp>

#include <Eigen/Core>

#include <cmath>
#include <vector>

BTFX_BEGIN_NAMESPACE

/// \brief Window and constants of SSIM; the defaults are the paper's.
struct ssim_params {
  double dynamic_range = 255;  ///< L
  double k1 = 0.01, k2 = 0.03;
  int window = 11;     ///< odd window size
  double sigma = 1.5;  ///< Gaussian σ in pixels
};

/// \brief The mean SSIM and, on request, the map (width − window + 1) × (height − window + 1).
struct ssim_result {
  double mean = 1;
  image<float> map;
};

namespace detail {
/// 'valid' separable filtering of a w × h plane (row-major, double) by `g`.
inline Eigen::MatrixXd filter_valid(const Eigen::MatrixXd& img, const std::vector<double>& g) {
  const index_t n = index_t(g.size()), h = img.rows() - n + 1, w = img.cols() - n + 1;
  Eigen::MatrixXd rows(img.rows(), w), out(h, w);
  for (index_t y = 0; y < img.rows(); ++y)
    for (index_t x = 0; x < w; ++x) {
      double s = 0;
      for (index_t k = 0; k < n; ++k) s += g[size_t(k)] * img(y, x + k);
      rows(y, x) = s;
    }
  for (index_t y = 0; y < h; ++y)
    for (index_t x = 0; x < w; ++x) {
      double s = 0;
      for (index_t k = 0; k < n; ++k) s += g[size_t(k)] * rows(y + k, x);
      out(y, x) = s;
    }
  return out;
}
/// The normalised 1-D Gaussian whose outer product is the paper's window.
inline std::vector<double> gaussian_taps(int n, double sigma) {
  std::vector<double> g(static_cast<size_t>(n));
  double sum = 0;
  for (int i = 0; i < n; ++i) {
    const double d = i - (n - 1) / 2.0;
    sum += g[size_t(i)] = std::exp(-d * d / (2 * sigma * sigma));
  }
  for (double& v : g) v /= sum;
  return g;
}
}  // namespace detail

/// \brief SSIM of two single-channel images of the same size, at least `window` pixels in each direction.
/// \throws btfx::error `errc::invalid_argument` for mismatched or too small images or bad parameters,
/// `errc::invalid_input` for non-finite pixels.
inline ssim_result ssim(const image<float>& a, const image<float>& b, const ssim_params& p = {},
                        bool keep_map = false) {
  if (p.window < 1 || p.window % 2 == 0 || !std::isfinite(p.sigma) || !(p.sigma > 0) ||
      !std::isfinite(p.dynamic_range) || !(p.dynamic_range > 0) || !std::isfinite(p.k1) || !std::isfinite(p.k2) ||
      !(p.k1 > 0) || !(p.k2 > 0))
    detail::fail(errc::invalid_argument, "ssim: the window must be odd and σ, L, K1, K2 finite and positive");
  if (a.channels() != 1 || b.channels() != 1 || a.width() != b.width() || a.height() != b.height())
    detail::fail(errc::invalid_argument, "ssim: needs two single-channel images of one size, got ", a.width(), "x",
                 a.height(), "x", a.channels(), " and ", b.width(), "x", b.height(), "x", b.channels());
  if (a.width() < p.window || a.height() < p.window)
    detail::fail(errc::invalid_argument, "ssim: images of ", a.width(), "x", a.height(), " are smaller than the ",
                 p.window, "-pixel window");
  require_finite(a, "ssim: first image");
  require_finite(b, "ssim: second image");
  const index_t w = a.width(), h = a.height();
  Eigen::MatrixXd x(h, w), y(h, w);
  for (index_t r = 0; r < h; ++r)
    for (index_t c = 0; c < w; ++c) x(r, c) = a(c, r, 0), y(r, c) = b(c, r, 0);
  const auto g = detail::gaussian_taps(p.window, p.sigma);
  const Eigen::MatrixXd mx = detail::filter_valid(x, g), my = detail::filter_valid(y, g);
  const Eigen::MatrixXd sxx = detail::filter_valid(x.cwiseProduct(x), g) - mx.cwiseProduct(mx);
  const Eigen::MatrixXd syy = detail::filter_valid(y.cwiseProduct(y), g) - my.cwiseProduct(my);
  const Eigen::MatrixXd sxy = detail::filter_valid(x.cwiseProduct(y), g) - mx.cwiseProduct(my);
  const double c1 = (p.k1 * p.dynamic_range) * (p.k1 * p.dynamic_range),
               c2 = (p.k2 * p.dynamic_range) * (p.k2 * p.dynamic_range);
  ssim_result r;
  if (keep_map) r.map = image<float>(mx.cols(), mx.rows(), 1);
  double sum = 0;
  for (index_t i = 0; i < mx.rows(); ++i)
    for (index_t j = 0; j < mx.cols(); ++j) {
      const double s = ((2 * mx(i, j) * my(i, j) + c1) * (2 * sxy(i, j) + c2)) /
                       ((mx(i, j) * mx(i, j) + my(i, j) * my(i, j) + c1) * (sxx(i, j) + syy(i, j) + c2));
      sum += s;
      if (keep_map) r.map(j, i, 0) = float(s);
    }
  r.mean = sum / double(mx.size());
  return r;
}

BTFX_END_NAMESPACE
