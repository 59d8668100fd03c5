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
#include <cmath>

BTFX_BEGIN_NAMESPACE

/// \brief Randomized truncated SVD (HMT 2011, Alg. 4.4 with re-orthonormalisation between iterations).
///
/// Working memory is O((rows + cols) · (k + p) + rows · block): the source is read block by block, so a
/// matrix larger than memory (a Dome-I BTF of 512² texels is 72 GB as float) compresses as long as the
/// factors fit. A source with a `columns` view (`has_column_view_v`: a `MatrixXd` in memory) is read in
/// place instead, one GEMM over the whole matrix per pass and no block buffer. Products are formed in
/// double. Ω's entries depend only on (seed, column), so the result does not depend on the block size:
/// streamed and in-memory runs agree for the same seed (to rounding). p defaults to max(10, k / 2)
/// (`oversampling_for`).
/// \brief The texel columns of S that one process holds (the SplitPolicy of `randomized_svd`): `whole_matrix` is
/// all of them; `mpi::column_split` (btfx/mpi) one rank's share, whose small products are summed across ranks.
/// - `index_t first_column() const`: the first of the source's columns in the whole S (Ω is addressed by it);
/// - `index_t total_columns(index_t local) const`: the columns of the whole S;
/// - `void sum(Eigen::MatrixXd& m) const`: m summed over the processes, the same on each;
/// - `void tall_qr(const Eigen::MatrixXd& z, Eigen::MatrixXd& q, Eigen::MatrixXd* r) const`: thin QR of the
///   matrix whose rows are split like the columns of S (this process's rows `z`): its rows of Q, and R (l × l,
///   the same on each process) when `r` is set.
struct whole_matrix {
  index_t first_column() const noexcept { return 0; }
  index_t total_columns(index_t local) const noexcept { return local; }
  void sum(Eigen::MatrixXd&) const noexcept {}
  template <class = void>
  void tall_qr(const Eigen::MatrixXd& z, Eigen::MatrixXd& q, Eigen::MatrixXd* r) const {
    Eigen::HouseholderQR<Eigen::MatrixXd> qr(z);
    q = qr.householderQ() * Eigen::MatrixXd::Identity(z.rows(), z.cols());
    if (r) *r = qr.matrixQR().topRows(z.cols()).template triangularView<Eigen::Upper>();
  }
};

struct randomized_svd {
  template <class Source>
  static svd_factors compress(const Source& src, const compression_params& p) {
    return compress(src, p, whole_matrix{});
  }
  /// \brief The same over the share `src` of a matrix split by texel columns (`split`, a SplitPolicy): U and Σ
  /// of the whole S on every process, and the rows of V of the source's columns. With `whole_matrix` this is
  /// the overload above; with `mpi::column_split` the result equals it to rounding for any number of ranks.
  template <class Source, class Split>
  static svd_factors compress(const Source& src, const compression_params& p, const Split& split) {
    BTFX_CHECK_COLUMN_SOURCE(Source);
    const index_t rows = src.rows(), local = src.cols(), cols = split.total_columns(local);
    const index_t c_first = split.first_column();
    if (rows < 1 || cols < 1) detail::fail(errc::invalid_argument, "randomized_svd: empty matrix ", rows, "x", cols);
    if (p.components < 1 || (p.oversampling < 0 && p.oversampling != auto_oversampling) || p.power_iterations < 0 ||
        p.block_columns < 1)
      detail::fail(errc::invalid_argument,
                   "randomized_svd: need k ≥ 1, p ≥ 0 (or auto_oversampling), q ≥ 0, block ≥ 1 (got k = ", p.components,
                   ", p = ", p.oversampling, ", q = ", p.power_iterations, ", block = ", p.block_columns, ")");
    const index_t k = std::min({p.components, rows, cols});
    const index_t l = std::min({k + oversampling_for(p, k), rows, cols});
    const int passes = 2 + 2 * p.power_iterations;
    int pass = 0;
    auto done_pass = [&] {
      if (p.progress) p.progress(++pass, passes);
    };

    // Ω (cols × l) lives in Z's storage until the first Sᵀ Q overwrites it; its entries depend only on
    // (seed, column, i), so streamed, in-memory and split runs agree for the same seed. Z holds this process's
    // rows (its columns of S).
    Eigen::MatrixXd z(local, l);
    Eigen::MatrixXd y = Eigen::MatrixXd::Zero(rows, l);
    Eigen::MatrixXd buf;  // rows × block, for a streamed source only
    sweep(
        src, p, buf, true,
        [&](index_t c0, index_t n, const Eigen::Ref<const Eigen::MatrixXd>& b) {
          for (index_t i = 0; i < l; ++i)
            for (index_t j = c0; j < c0 + n; ++j)
              z(j, i) = normal01(p.seed, std::uint64_t(c_first + j) * std::uint64_t(l) + std::uint64_t(i));
          y.noalias() += b * z.middleRows(c0, n);  // Y = S Ω
        },
        c_first);
    split.sum(y);
    done_pass();
    Eigen::MatrixXd q = orthonormal_basis(y);

    Eigen::MatrixXd zq;
    for (int it = 0; it < p.power_iterations; ++it) {
      multiply_transposed(src, p, buf, q, z);  // Z = Sᵀ Q
      done_pass();
      split.tall_qr(z, zq, nullptr);
      z.swap(zq);
      y.setZero();  // Y = S Z
      sweep(src, p, buf, false, [&](index_t c0, index_t n, const Eigen::Ref<const Eigen::MatrixXd>& b) {
        y.noalias() += b * z.middleRows(c0, n);
      });
      split.sum(y);
      done_pass();
      q = orthonormal_basis(y);
    }
    // Bᵀ = Sᵀ Q; Bᵀ = Q_b R_b; R_bᵀ = W Σ Xᵀ  ⇒  S ≈ (Q W) Σ (Q_b X)ᵀ.
    multiply_transposed(src, p, buf, q, z);
    done_pass();
    Eigen::MatrixXd qb, rb;
    split.tall_qr(z, qb, &rb);
    Eigen::JacobiSVD<Eigen::MatrixXd> svd(rb.transpose(), Eigen::ComputeFullU | Eigen::ComputeFullV);
    svd_factors f{q * svd.matrixU().leftCols(k), svd.singularValues().head(k), qb * svd.matrixV().leftCols(k)};
    detail::normalise_signs(f);
    return f;
  }

 private:
  /// One pass over S: f(c0, n, S[:, c0 … c0 + n − 1]) for consecutive column blocks of the source (`c_first`:
  /// where they start in the whole S, for messages). A source with a
  /// `columns` view (held in memory) is one block read where it lies, so each pass is the single GEMM of a
  /// plain in-memory implementation, screened for non-finite values once (`screen`, the first pass: its
  /// data cannot change). A streamed source is copied block by block and screened on every pass, since
  /// nothing but its contract keeps a later pass from reading other values.
  template <class Source, class F>
  static void sweep(const Source& src, const compression_params& p, Eigen::MatrixXd& buf, bool screen, F&& f,
                    index_t c_first = 0) {
    if constexpr (has_column_view_v<Source>) {
      const Eigen::Ref<const Eigen::MatrixXd> s = src.columns(0, src.cols());
      if (screen) require_finite(s, c_first);
      f(index_t(0), src.cols(), s);
    } else {
      if (buf.size() == 0) buf.resize(src.rows(), std::min(p.block_columns, src.cols()));
      for (index_t c0 = 0; c0 < src.cols(); c0 += p.block_columns) {
        const index_t n = std::min(p.block_columns, src.cols() - c0);
        src.read_columns(c0, n, buf.leftCols(n));
        require_finite(buf.leftCols(n), c_first + c0);
        f(c0, n, buf.leftCols(n));
      }
    }
  }
  /// Throws for a non-finite entry of the columns c0 … of S held in `b` (c0 counted in the whole S), naming the
  /// first one.
  template <class = void>
  static void require_finite(const Eigen::Ref<const Eigen::MatrixXd>& b, index_t c0) {
    if (detail::all_finite(b)) return;
    for (index_t j = 0; j < b.cols(); ++j)
      for (index_t r = 0; r < b.rows(); ++r)
        if (!std::isfinite(b(r, j)))
          detail::fail(errc::invalid_input, "randomized_svd: the measurement matrix has a non-finite value at row ", r,
                       ", texel column ", c0 + j, "; screen or repair the input before compressing");
  }
  template <class Source>
  static void multiply_transposed(const Source& src, const compression_params& p, Eigen::MatrixXd& buf,
                                  const Eigen::MatrixXd& q, Eigen::MatrixXd& z) {
    sweep(src, p, buf, false, [&](index_t c0, index_t n, const Eigen::Ref<const Eigen::MatrixXd>& b) {
      z.middleRows(c0, n).noalias() = b.transpose() * q;
    });
  }
  /// Thin Q of a Householder QR: orthonormal columns even when the input is rank-deficient.
  template <class = void>
  static Eigen::MatrixXd orthonormal_basis(const Eigen::MatrixXd& a) {
    Eigen::MatrixXd q;
    whole_matrix{}.tall_qr(a, q, nullptr);
    return q;
  }
};

BTFX_END_NAMESPACE
