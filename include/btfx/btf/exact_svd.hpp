#pragma once
/// \file
/// \brief Compression policy `exact_svd`: the optimal rank-k truncation by Eigen's BDCSVD (small inputs only).

#include <btfx/core/finite.hpp>
#include <btfx/btf/column_source.hpp>
#include <btfx/btf/svd_factors.hpp>

#include <Eigen/SVD>

#include <algorithm>

BTFX_BEGIN_NAMESPACE

/// \brief Reads the whole source into memory (double) and truncates its full SVD: by Eckart–Young the
/// error is exactly √(Σ_{i>k} σ_i²). Memory O(rows · cols): use `randomized_svd` for large inputs.
struct exact_svd {
  template <class Source>
  static svd_factors compress(const Source& src, const compression_params& p) {
    BTFX_CHECK_COLUMN_SOURCE(Source);
    const index_t rows = src.rows(), cols = src.cols();
    if (rows < 1 || cols < 1) detail::fail(errc::invalid_argument, "exact_svd: empty matrix ", rows, "x", cols);
    if (p.components < 1) detail::fail(errc::invalid_argument, "exact_svd: k = ", p.components, " must be ≥ 1");
    Eigen::MatrixXd s(rows, cols);
    for (index_t c = 0; c < cols; c += p.block_columns) {
      const index_t n = std::min(p.block_columns, cols - c);
      src.read_columns(c, n, s.middleCols(c, n));
    }
    if (!detail::all_finite(s))
      detail::fail(errc::invalid_input, "exact_svd: the measurement matrix has non-finite values");
    if (p.progress) p.progress(1, 1);
    const index_t k = std::min({p.components, rows, cols});
    Eigen::BDCSVD<Eigen::MatrixXd> svd(s, Eigen::ComputeThinU | Eigen::ComputeThinV);
    svd_factors f{svd.matrixU().leftCols(k), svd.singularValues().head(k), svd.matrixV().leftCols(k)};
    detail::normalise_signs(f);
    return f;
  }
};

BTFX_END_NAMESPACE
