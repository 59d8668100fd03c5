#pragma once
/// \file
/// \brief Compression policy `randomized_svd`: Halko–Martinsson–Tropp randomized range finder with power
/// iterations, streaming over a ColumnSource in 2 + 2q passes.

#include <btfx/core/finite.hpp>
#include <btfx/btf/column_source.hpp>
#include <btfx/btf/svd_factors.hpp>
#include <btfx/core/random.hpp>

#include <Eigen/QR>
#include <Eigen/SVD>

#include <algorithm>

BTFX_BEGIN_NAMESPACE

/// \brief Randomized truncated SVD (HMT 2011, Alg. 4.4 with re-orthonormalisation between iterations).
///
/// Working memory is O((rows + cols) · (k + p) + rows · block): the source is read block by block, so a
/// matrix larger than memory (a Dome-I BTF of 512² texels is 72 GB as float) compresses as long as the
/// factors fit. Products are formed in double. Ω's entries depend only on (seed, column), so the result
/// does not depend on the block size: streamed and in-memory runs agree for the same seed.
struct randomized_svd {
  template <class Source>
  static svd_factors compress(const Source& src, const compression_params& p) {
    BTFX_CHECK_COLUMN_SOURCE(Source);
    const index_t rows = src.rows(), cols = src.cols();
    if (rows < 1 || cols < 1) detail::fail(errc::invalid_argument, "randomized_svd: empty matrix ", rows, "x", cols);
    if (p.components < 1 || p.oversampling < 0 || p.power_iterations < 0 || p.block_columns < 1)
      detail::fail(errc::invalid_argument, "randomized_svd: need k ≥ 1, p ≥ 0, q ≥ 0, block ≥ 1 (got k = ", p.components,
                   ", p = ", p.oversampling, ", q = ", p.power_iterations, ", block = ", p.block_columns, ")");
    const index_t k = std::min({p.components, rows, cols});
    const index_t l = std::min({k + p.oversampling, rows, cols});
    const int passes = 2 + 2 * p.power_iterations;
    int pass = 0;
    auto done_pass = [&] {
      if (p.progress) p.progress(++pass, passes);
    };

    Eigen::MatrixXd block(rows, std::min(p.block_columns, cols));
    // Y = S Ω, with Ω (cols × l) generated per column.
    Eigen::MatrixXd y = Eigen::MatrixXd::Zero(rows, l);
    Eigen::MatrixXd omega_block(block.cols(), l);
    for_blocks(src, p, block, [&](index_t c0, index_t n, const Eigen::Ref<const Eigen::MatrixXd>& b) {
      for (index_t j = 0; j < n; ++j)
        for (index_t i = 0; i < l; ++i)
          omega_block(j, i) = normal01(p.seed, std::uint64_t(c0 + j) * std::uint64_t(l) + std::uint64_t(i));
      y.noalias() += b * omega_block.topRows(n);
    });
    done_pass();
    Eigen::MatrixXd q = orthonormal_basis(y);

    Eigen::MatrixXd z(cols, l);
    for (int it = 0; it < p.power_iterations; ++it) {
      multiply_transposed(src, p, block, q, z);  // Z = Sᵀ Q
      done_pass();
      z = orthonormal_basis(z);
      y.setZero();  // Y = S Z
      for_blocks(src, p, block, [&](index_t c0, index_t n, const Eigen::Ref<const Eigen::MatrixXd>& b) {
        y.noalias() += b * z.middleRows(c0, n);
      });
      done_pass();
      q = orthonormal_basis(y);
    }
    // Bᵀ = Sᵀ Q; Bᵀ = Q_b R_b; R_bᵀ = W Σ Xᵀ  ⇒  S ≈ (Q W) Σ (Q_b X)ᵀ.
    multiply_transposed(src, p, block, q, z);
    done_pass();
    Eigen::HouseholderQR<Eigen::MatrixXd> qr(z);
    const Eigen::MatrixXd qb = qr.householderQ() * Eigen::MatrixXd::Identity(cols, l);
    const Eigen::MatrixXd rt = qr.matrixQR().topRows(l).template triangularView<Eigen::Upper>().transpose();
    Eigen::JacobiSVD<Eigen::MatrixXd> svd(rt, Eigen::ComputeFullU | Eigen::ComputeFullV);
    svd_factors f{q * svd.matrixU().leftCols(k), svd.singularValues().head(k), qb * svd.matrixV().leftCols(k)};
    detail::normalise_signs(f);
    return f;
  }

 private:
  template <class Source, class F>
  static void for_blocks(const Source& src, const compression_params& p, Eigen::MatrixXd& block, F&& f) {
    for (index_t c0 = 0; c0 < src.cols(); c0 += p.block_columns) {
      const index_t n = std::min(p.block_columns, src.cols() - c0);
      src.read_columns(c0, n, block.leftCols(n));
      if (!detail::all_finite(block.leftCols(n)))
        detail::fail(errc::invalid_input, "randomized_svd: texel columns ", c0, "…", c0 + n - 1,
                     " of the measurement matrix have non-finite values");
      f(c0, n, block.leftCols(n));
    }
  }
  template <class Source>
  static void multiply_transposed(const Source& src, const compression_params& p, Eigen::MatrixXd& block,
                                  const Eigen::MatrixXd& q, Eigen::MatrixXd& z) {
    for_blocks(src, p, block, [&](index_t c0, index_t n, const Eigen::Ref<const Eigen::MatrixXd>& b) {
      z.middleRows(c0, n).noalias() = b.transpose() * q;
    });
  }
  /// Thin Q of a Householder QR: orthonormal columns even when the input is rank-deficient.
  static Eigen::MatrixXd orthonormal_basis(const Eigen::MatrixXd& a) {
    Eigen::HouseholderQR<Eigen::MatrixXd> qr(a);
    return qr.householderQ() * Eigen::MatrixXd::Identity(a.rows(), a.cols());
  }
};

BTFX_END_NAMESPACE
