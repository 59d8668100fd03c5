#pragma once
/// \file
/// \brief Rows-per-texel images (row x + width·y) at coarser scales and their neighbourhood vectors, for
/// the multi-scale texture optimisation. Internal.

#include <btfx/core/config.hpp>
#include <btfx/core/parallel.hpp>

#include <Eigen/Core>

#include <algorithm>

BTFX_BEGIN_NAMESPACE
namespace detail {

/// A width × height image whose texel x + width·y is a row of `rows`.
template <class Scalar>
struct texel_rows {
  using matrix = Eigen::Matrix<Scalar, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;
  matrix rows;
  index_t width = 0, height = 0;
  index_t at(index_t x, index_t y) const noexcept {
    return std::clamp<index_t>(x, 0, width - 1) + width * std::clamp<index_t>(y, 0, height - 1);
  }
};

/// Box average over s × s blocks (the last block of a row or column may be smaller), in double.
template <class Scalar, class Derived>
texel_rows<Scalar> box_downsample(const Eigen::MatrixBase<Derived>& rows, index_t width, index_t height, index_t s) {
  texel_rows<Scalar> out;
  out.width = (width + s - 1) / s;
  out.height = (height + s - 1) / s;
  out.rows.resize(out.width * out.height, rows.cols());
  Eigen::RowVectorXd acc(rows.cols());
  for (index_t y = 0; y < out.height; ++y)
    for (index_t x = 0; x < out.width; ++x) {
      acc.setZero();
      index_t n = 0;
      for (index_t yy = y * s; yy < std::min(height, y * s + s); ++yy)
        for (index_t xx = x * s; xx < std::min(width, x * s + s); ++xx, ++n)
          acc += rows.row(xx + width * yy).template cast<double>();
      out.rows.row(x + out.width * y) = (acc / double(n)).template cast<Scalar>();
    }
  return out;
}

/// Nearest (replicating) upsampling of a coarse image to width × height at scale ratio `s`.
template <class Scalar>
texel_rows<Scalar> replicate_upsample(const texel_rows<Scalar>& coarse, index_t width, index_t height, index_t s) {
  texel_rows<Scalar> out;
  out.width = width;
  out.height = height;
  out.rows.resize(width * height, coarse.rows.cols());
  for (index_t y = 0; y < height; ++y)
    for (index_t x = 0; x < width; ++x) out.rows.row(x + width * y) = coarse.rows.row(coarse.at(x / s, y / s));
  return out;
}

/// \brief Neighbourhood vectors at the given centres: for each tap offset (dx, dy) in
/// {−R, −R + tap, …, R}², window rows outer, the first `columns` entries of the texel's row times
/// `weight`; texels beyond the border repeat the edge. Written into `out` from column `col`.
template <class Scalar, class Out>
void gather_neighbourhoods(const texel_rows<Scalar>& img, index_t columns, float weight,
                           const std::vector<index_t>& centres, index_t radius, index_t tap, Out& out, index_t col,
                           index_t stride, unsigned threads) {
  parallel_for(index_t(centres.size()), threads, [&](index_t b, index_t e) {
    for (index_t k = b; k < e; ++k) {
      const index_t x = centres[size_t(k)] % img.width, y = centres[size_t(k)] / img.width;
      index_t c = col;
      for (index_t dy = -radius; dy <= radius; dy += tap)
        for (index_t dx = -radius; dx <= radius; dx += tap, c += stride)
          out.row(k).segment(c, columns) =
              img.rows.row(img.at(x + dx, y + dy)).head(columns).template cast<float>() * weight;
    }
  });
}

}  // namespace detail
BTFX_END_NAMESPACE
