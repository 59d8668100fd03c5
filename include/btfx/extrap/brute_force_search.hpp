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
/// Data and queries are centred on the sample mean (double) and scaled by a power of two that brings the
/// largest centred value into [1, 2), so that ‖a‖² − 2a·b + ‖b‖² is formed from small numbers and neither
/// overflows nor underflows float whatever the data's scale (1e-30 … 1e30); a float GEMM screens every
/// pair, all candidates within the GEMM's rounding bound of the best are re-measured directly in double, and the
/// nearest (lowest index on ties) wins. A query so far outside the sample that its scaled values could overflow the
/// screen (beyond 2^32) is compared with every sample vector in double instead. The result equals `naive_search` for
/// any thread count.
class brute_force_search {
 public:
  brute_force_search() = default;
  /// \param query_block queries per GEMM block; \param data_block sample texels per GEMM block
  brute_force_search(index_t query_block, index_t data_block) : query_block_(query_block), data_block_(data_block) {}

  /// The index refers to `data` (see SearchPolicy in search.hpp): a temporary would leave it dangling.
  void build(const constraint_matrix&&) = delete;
  template <class = void>
  void build(const constraint_matrix& data) {
    detail::check_data(data, "brute_force_search");
    data_ = &data;
    mean_ = data.cast<double>().colwise().mean();
    const Eigen::MatrixXd centred = data.cast<double>().rowwise() - mean_;
    scale_ = detail::power_of_two_scale(centred.cwiseAbs().maxCoeff());
    centred_ = (centred * scale_).cast<float>();
    norms_ = centred_.rowwise().squaredNorm();
    max_norm_ = norms_.maxCoeff();
  }

  template <class = void>
  void query(const constraint_matrix& q, const search_params& p, match_result& out) const {
    if (!data_) detail::fail(errc::invalid_argument, "brute_force_search: query() before build()");
    detail::check_queries(*data_, q, "brute_force_search");
    detail::check_search_params(p, "brute_force_search");
    out.index.assign(size_t(q.rows()), 0);
    out.distance.assign(size_t(q.rows()), 0.0);
    const index_t blocks = (q.rows() + query_block_ - 1) / query_block_;
    parallel_for(blocks, p.threads, [&](index_t b0, index_t b1) {
      Eigen::MatrixXf screen;  // #sample × query block: column r holds query r's screened distances
      std::vector<bool> far;
      for (index_t b = b0; b < b1; ++b) {
        const index_t j0 = b * query_block_, m = std::min(query_block_, q.rows() - j0);
        Eigen::MatrixXd qd = (q.middleRows(j0, m).cast<double>().rowwise() - mean_) * scale_;
        far.assign(size_t(m), false);
        for (index_t r = 0; r < m; ++r)
          if (qd.row(r).cwiseAbs().maxCoeff() > far_limit) far[size_t(r)] = true, qd.row(r).setZero();
        const Eigen::MatrixXf qc = qd.cast<float>().transpose();
        const Eigen::RowVectorXf qn = qc.colwise().squaredNorm();
        screen.resize(centred_.rows(), m);
        for (index_t i0 = 0; i0 < centred_.rows(); i0 += data_block_) {
          const index_t n = std::min(data_block_, centred_.rows() - i0);
          auto part = screen.middleRows(i0, n);
          part.noalias() = centred_.middleRows(i0, n) * qc;
          part = ((-2.f * part).colwise() + norms_.segment(i0, n)).rowwise() + qn;
        }
        for (index_t r = 0; r < m; ++r) pick(q.row(j0 + r), qn(r), screen.col(r), far[size_t(r)], out, j0 + r);
      }
    });
  }

 private:
  /// Re-measures in double every candidate whose screened distance is within the rounding bound of the best
  /// (every sample vector for a query too far out for the screen).
  template <class Query, class Row>
  void pick(const Query& query, float qn, const Row& screen, bool far, match_result& out, index_t j) const {
    auto nearest = detail::make_nearest_candidate(*data_, query);
    if (far) {
      nearest.consider_all();
      return nearest.store(out, j);
    }
    const float best = screen.minCoeff();
    // |fl(‖a‖² − 2a·b + ‖b‖²) − exact| ≲ d·u·(‖a‖² + ‖b‖²) per pair; 8× margin.
    const float bound =
        best + 8.f * float(centred_.cols() + 2) * std::numeric_limits<float>::epsilon() * (qn + float(max_norm_)) +
        std::numeric_limits<float>::min();
    for (index_t i = 0; i < screen.size(); ++i)
      if (screen(i) <= bound) nearest.consider(i);
    nearest.store(out, j);
  }

  /// Scaled query values beyond this could overflow the float screen (‖q‖² of 350 dimensions < 2^73).
  static constexpr double far_limit = 4294967296.0;  // 2^32
  index_t query_block_ = 256, data_block_ = 4096;
  const constraint_matrix* data_ = nullptr;
  Eigen::RowVectorXd mean_;
  double scale_ = 1;  ///< power of two: centred values × scale_ lie in (−2, 2)
  constraint_matrix centred_;
  Eigen::VectorXf norms_;
  double max_norm_ = 0;
};

BTFX_END_NAMESPACE
