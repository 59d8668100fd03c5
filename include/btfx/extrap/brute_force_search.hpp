#pragma once
/// \file
/// \brief Search policy `brute_force_search`: exact Eq. 6 by blocked GEMM over centred data.

#include <btfx/core/parallel.hpp>
#include <btfx/extrap/search.hpp>

#include <Eigen/Core>

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

BTFX_BEGIN_NAMESPACE

/// \brief Exact nearest neighbours for high-dimensional constraint vectors (R ≥ 1), where KD-trees degrade.
///
/// Data and queries are centred on the sample mean (double) so that ‖a‖² − 2a·b + ‖b‖² is formed from
/// small numbers; a float GEMM screens every pair, all candidates within the GEMM's rounding bound of the
/// best are re-measured directly in double, and the nearest (lowest index on ties) wins. The result equals
/// `naive_search` for any thread count.
class brute_force_search {
 public:
  brute_force_search() = default;
  /// \param query_block queries per GEMM block; \param data_block sample texels per GEMM block
  brute_force_search(index_t query_block, index_t data_block) : query_block_(query_block), data_block_(data_block) {}

  void build(const constraint_matrix& data) {
    if (data.rows() < 1) detail::fail(errc::invalid_argument, "brute_force_search: no sample constraint vectors");
    if (!data.allFinite()) detail::fail(errc::invalid_input, "brute_force_search: a sample constraint vector is not finite");
    data_ = &data;
    mean_ = data.cast<double>().colwise().mean();
    centred_ = (data.cast<double>().rowwise() - mean_).cast<float>();
    norms_ = centred_.rowwise().squaredNorm();
    max_norm_ = norms_.maxCoeff();
  }

  void query(const constraint_matrix& q, const search_params& p, match_result& out) const {
    detail::check_queries(*data_, q, "brute_force_search");
    out.index.assign(size_t(q.rows()), 0);
    out.distance.assign(size_t(q.rows()), 0.0);
    const index_t blocks = (q.rows() + query_block_ - 1) / query_block_;
    parallel_for(blocks, p.threads, [&](index_t b0, index_t b1) {
      Eigen::MatrixXf screen;  // #sample × query block: column r holds query r's screened distances
      for (index_t b = b0; b < b1; ++b) {
        const index_t j0 = b * query_block_, m = std::min(query_block_, q.rows() - j0);
        const Eigen::MatrixXf qc = (q.middleRows(j0, m).cast<double>().rowwise() - mean_).cast<float>().transpose();
        const Eigen::RowVectorXf qn = qc.colwise().squaredNorm();
        screen.resize(centred_.rows(), m);
        for (index_t i0 = 0; i0 < centred_.rows(); i0 += data_block_) {
          const index_t n = std::min(data_block_, centred_.rows() - i0);
          auto part = screen.middleRows(i0, n);
          part.noalias() = centred_.middleRows(i0, n) * qc;
          part = ((-2.f * part).colwise() + norms_.segment(i0, n)).rowwise() + qn;
        }
        for (index_t r = 0; r < m; ++r) pick(q.row(j0 + r), qn(r), screen.col(r), out, j0 + r);
      }
    });
  }

 private:
  /// Re-measures in double every candidate whose screened distance is within the rounding bound of the best.
  template <class Query, class Row>
  void pick(const Query& query, float qn, const Row& screen, match_result& out, index_t j) const {
    const float best = screen.minCoeff();
    // |fl(‖a‖² − 2a·b + ‖b‖²) − exact| ≲ d·u·(‖a‖² + ‖b‖²) per pair; 8× margin.
    const float bound = best + 8.f * float(centred_.cols() + 2) * std::numeric_limits<float>::epsilon() *
                                   (qn + float(max_norm_)) + std::numeric_limits<float>::min();
    auto nearest = detail::make_nearest_candidate(*data_, query);
    for (index_t i = 0; i < screen.size(); ++i)
      if (screen(i) <= bound) nearest.consider(i);
    nearest.store(out, j);
  }

  index_t query_block_ = 256, data_block_ = 4096;
  const constraint_matrix* data_ = nullptr;
  Eigen::RowVectorXd mean_;
  constraint_matrix centred_;
  Eigen::VectorXf norms_;
  double max_norm_ = 0;
};

BTFX_END_NAMESPACE
