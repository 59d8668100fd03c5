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
inline void separable_filter(planar_map& m, index_t width, index_t height, const std::vector<double>& w) {
  const index_t r = index_t(w.size()) - 1;
  if (r <= 0) return;
  planar_map tmp(m.rows(), m.cols());
  for (int pass = 0; pass < 2; ++pass) {
    const planar_map& src = pass == 0 ? m : tmp;
    planar_map& dst = pass == 0 ? tmp : m;
    const index_t n = pass == 0 ? width : height;  // extent along the filtered axis
    for (index_t c = 0; c < m.cols(); ++c)
      for (index_t y = 0; y < height; ++y)
        for (index_t x = 0; x < width; ++x) {
          const index_t at = pass == 0 ? x : y;
          double sum = 0, norm = 0;
          for (index_t k = -r; k <= r; ++k) {
            const index_t q = at + k;
            if (q < 0 || q >= n) continue;
            const double wk = w[size_t(std::abs(k))];
            sum += wk * double(src(pass == 0 ? q + width * y : x + width * q, c));
            norm += wk;
          }
          dst(x + width * y, c) = float(sum / norm);
        }
  }
}

}  // namespace detail
BTFX_END_NAMESPACE
