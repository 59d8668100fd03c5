#pragma once
/// \file
/// \brief Distributed compression: `mpi::column_split`, the SplitPolicy of `randomized_svd` for a matrix whose
/// texel columns are split across ranks, and `mpi::randomized_svd` over each rank's share of a ColumnSource.
///
/// Each rank streams only its own columns. Per pass the ranks exchange the rows × l product Y = S Ω (or S Z),
/// summed in a fixed tree (`communicator::sum`), and the l × l triangles of a tall-skinny QR (TSQR) of Z = Sᵀ Q:
/// per rank and pass O(rows · l + ranks · l²) doubles; memory per rank O((rows + its columns) · l).

#include <btfx/btf/column_source.hpp>
#include <btfx/btf/randomized_svd.hpp>
#include <btfx/mpi/communicator.hpp>

#include <Eigen/QR>

#include <algorithm>
#include <utility>
#include <vector>

BTFX_BEGIN_NAMESPACE
namespace mpi {

/// Columns [first, first + count) of `cols` that rank `rank` of `ranks` holds: consecutive, as equal as possible.
struct column_share {
  index_t first = 0, count = 0;
};
inline column_share share_of(index_t cols, int rank, int ranks) noexcept {
  const texel_share s{rank, ranks};
  return {s.first(cols), s.count(cols)};
}

/// \brief SplitPolicy of `randomized_svd` (btf/randomized_svd.hpp): this rank holds columns
/// [first, first + count) of a matrix of `total` columns, the others the rest.
class column_split {
 public:
  column_split(communicator c, column_share mine, index_t total) : comm_(c), mine_(mine), total_(total) {}
  index_t first_column() const noexcept { return mine_.first; }
  index_t total_columns(index_t local) const {
    if (local != mine_.count)
      btfx::fail(errc::invalid_argument, "mpi::column_split: the source has ", local, " columns, the share ",
                 mine_.count);
    return total_;
  }
  void sum(Eigen::MatrixXd& m) const { comm_.sum(m); }
  /// TSQR: a Householder QR of this rank's rows, then one of every rank's R stacked in rank order (the same on
  /// every rank); Q's rows here are Q_local · (the stacked Q's block of this rank).
  template <class = void>
  void tall_qr(const Eigen::MatrixXd& z, Eigen::MatrixXd& q, Eigen::MatrixXd* r) const {
    const index_t n = z.rows(), l = z.cols(), m = std::min(n, l);
    Eigen::MatrixXd q1(n, m), r1(m, l);
    if (n > 0) {
      Eigen::HouseholderQR<Eigen::MatrixXd> qr(z);
      q1 = qr.householderQ() * Eigen::MatrixXd::Identity(n, m);
      r1 = qr.matrixQR().topRows(m).template triangularView<Eigen::Upper>();
    }
    const std::vector<double> mine(r1.data(), r1.data() + r1.size());
    const std::vector<double> all = comm_.all_gather(mine);
    const std::vector<long long> heights = comm_.all_gather(std::vector<long long>{(long long)m});
    index_t stacked_rows = 0, at = 0;
    for (std::size_t k = 0; k < heights.size(); ++k) {
      if (int(k) == comm_.rank()) at = stacked_rows;
      stacked_rows += index_t(heights[k]);
    }
    if (stacked_rows < l)
      btfx::fail(errc::invalid_argument, "mpi::column_split: ", stacked_rows, " columns in all for l = ", l);
    Eigen::MatrixXd stacked(stacked_rows, l);
    std::size_t offset = 0;
    index_t row = 0;
    for (long long h : heights) {
      stacked.middleRows(row, index_t(h)) = Eigen::Map<const Eigen::MatrixXd>(all.data() + offset, index_t(h), l);
      offset += std::size_t(h) * std::size_t(l), row += index_t(h);
    }
    Eigen::HouseholderQR<Eigen::MatrixXd> qr2(stacked);
    const Eigen::MatrixXd q2 = qr2.householderQ() * Eigen::MatrixXd::Identity(stacked_rows, l);
    q = q1 * q2.middleRows(at, m);
    if (r) *r = qr2.matrixQR().topRows(l).template triangularView<Eigen::Upper>();
  }

 private:
  communicator comm_;
  column_share mine_;
  index_t total_;
};

/// \brief `randomized_svd` of the whole `src` with its texel columns split across the ranks of `comm`
/// (`share_of`): each rank reads only its own columns. Returns U and Σ of the whole matrix on every rank and V's
/// rows of this rank's columns (`share_of(src.cols(), rank, size)`); equal to the one-process `randomized_svd`
/// with the same parameters to rounding, for any number of ranks (Ω is addressed by (seed, column)).
template <class Source>
svd_factors randomized_svd(const communicator& comm, const Source& src, const compression_params& p) {
  BTFX_CHECK_COLUMN_SOURCE(Source);
  const column_share mine = share_of(src.cols(), comm.rank(), comm.size());
  const column_range<Source> local(src, mine.first, mine.count);
  return btfx::randomized_svd::compress(local, p, column_split(comm, mine, src.cols()));
}

}  // namespace mpi
BTFX_END_NAMESPACE
