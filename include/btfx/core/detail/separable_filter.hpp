#pragma once
/// \file
/// \brief Separable, border-renormalised filtering of a planar image (texels × channels), shared by the
/// simulator's neighbourhood effects (bounce gather, subsurface blur), the scanner's defocus, resampling's
/// low-pass and defocus detection.
///
/// Every output texel is a direct weighted sum over its own window (no running sums), so a texel's value
/// depends only on its neighbourhood: a cut-out with a wide enough halo gets bit-identical results.

#include <btfx/core/config.hpp>

#include <Eigen/Core>

#include <algorithm>
#include <cmath>
#include <vector>

BTFX_BEGIN_NAMESPACE
namespace detail {

using planar_map = Eigen::Matrix<float, Eigen::Dynamic, Eigen::Dynamic>;  ///< #texels × #channels

/// Normalised Gaussian taps w[0 … r], r = ⌈3σ⌉; σ ≤ 0 gives the identity.
inline std::vector<double> gaussian_taps(double sigma) {
  if (!(sigma > 0)) return {1.0};
  const index_t r = index_t(std::ceil(3 * sigma));
  std::vector<double> w(size_t(r + 1));
  for (index_t i = 0; i <= r; ++i) w[size_t(i)] = std::exp(-0.5 * double(i * i) / (sigma * sigma));
  return w;
}
/// Box taps of radius r.
inline std::vector<double> box_taps(index_t r) { return std::vector<double>(size_t(std::max<index_t>(r, 0) + 1), 1.0); }

/// Filters `m` (width·height × channels) with the symmetric taps `w` along rows, then columns. Taps that
/// fall outside the image are dropped and the rest renormalised, so a constant image stays constant.
/// Each texel's taps are added in the order k = −r … r, in double; the loops run over whole rows per tap
/// (contiguous, vectorisable) rather than over taps per texel, which gives the same sums.
inline void separable_filter(planar_map& m, index_t width, index_t height, const std::vector<double>& w) {
  const index_t r = index_t(w.size()) - 1;
  if (r <= 0 || width <= 0 || height <= 0) return;
  planar_map tmp(m.rows(), m.cols());
  // Along rows, texel x adds src(x + k) for the k that stay inside the row: its weights' sum depends on x alone.
  std::vector<double> sum(static_cast<size_t>(width)), norm(static_cast<size_t>(width), 0.0);
  for (index_t k = -r; k <= r; ++k)
    for (index_t x = std::max<index_t>(0, -k), end = std::min(width, width - k); x < end; ++x)
      norm[size_t(x)] += w[size_t(std::abs(k))];
  for (index_t c = 0; c < m.cols(); ++c) {
    for (index_t y = 0; y < height; ++y) {
      const float* src = m.col(c).data() + width * y;
      std::fill(sum.begin(), sum.end(), 0.0);
      for (index_t k = -r; k <= r; ++k) {
        const double wk = w[size_t(std::abs(k))];
        for (index_t x = std::max<index_t>(0, -k), end = std::min(width, width - k); x < end; ++x)
          sum[size_t(x)] += wk * double(src[x + k]);
      }
      float* dst = tmp.col(c).data() + width * y;
      for (index_t x = 0; x < width; ++x) dst[x] = float(sum[size_t(x)] / norm[size_t(x)]);
    }
    // Along columns: row y adds rows y + k inside the image.
    for (index_t y = 0; y < height; ++y) {
      std::fill(sum.begin(), sum.end(), 0.0);
      double row_norm = 0;
      for (index_t k = -r; k <= r; ++k) {
        const index_t q = y + k;
        if (q < 0 || q >= height) continue;
        const double wk = w[size_t(std::abs(k))];
        const float* src = tmp.col(c).data() + width * q;
        for (index_t x = 0; x < width; ++x) sum[size_t(x)] += wk * double(src[x]);
        row_norm += wk;
      }
      float* dst = m.col(c).data() + width * y;
      for (index_t x = 0; x < width; ++x) dst[x] = float(sum[size_t(x)] / row_norm);
    }
  }
}

}  // namespace detail
BTFX_END_NAMESPACE
