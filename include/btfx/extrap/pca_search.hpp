#pragma once
/// \file
/// \brief Search policy `pca_search`: Eq. 6 screened by a blocked GEMM in a PCA-reduced space, re-ranked in
/// the full dimension; approximate (top candidates) or certified exact.

#include <btfx/core/parallel.hpp>
#include <btfx/extrap/search.hpp>
#include <btfx/features/principal_components.hpp>

#include <Eigen/Core>

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

BTFX_BEGIN_NAMESPACE

/// Runtime knobs of `pca_search`.
struct pca_params {
  index_t components = 16;   ///< principal components kept (clamped to the dimension)
  index_t candidates = 8;    ///< smallest lower bounds re-ranked by their full distance
  bool exact = false;        ///< certify: also re-rank every point the lower bound cannot rule out
  index_t query_block = 32;  ///< queries per GEMM block: #sample × block floats of screen (2 MB at 16 384 texels)
};

/// \brief Eq. 6 for long constraint vectors (R ≥ 1), through a contraction to p + 1 dimensions.
///
/// Centred vectors c are mapped to ĉ = [Pᵀc, ‖c − PPᵀc‖] with P the sample's p leading principal axes
/// (`fit_principal_components`, double covariance). Pythagoras and the reverse triangle inequality on
/// the residual give ‖â − b̂‖ ≤ ‖a − b‖, and the bound is tight when the residuals are small. A float
/// GEMM screens every (sample, query) pair with this bound (‖â‖² + ‖b̂‖² − 2â·b̂, norms from the full
/// centred vectors in double); the `candidates` smallest bounds are re-measured in full in double
/// (`nearest_candidate`: lowest index on ties). With `exact`, every point whose bound, less the GEMM's
/// rounding margin, does not exceed the best full distance is re-measured too, so the result equals
/// `naive_search` for any number of components and threads; fewer components only cost time.
/// `search_params::eps` is not used.
class pca_search {
 public:
  pca_search() = default;
  explicit pca_search(pca_params p) : params_(p) {}

  void build(const constraint_matrix& data) {
    detail::check_data(data, "pca_search");
    if (params_.components < 1 || params_.candidates < 1 || params_.query_block < 1)
      detail::fail(errc::invalid_argument, "pca_search: components (", params_.components, "), candidates (",
                   params_.candidates, ") and query_block (", params_.query_block, ") must be ≥ 1");
    data_ = &data;
    pc_ = fit_principal_components(data, params_.components);
    const Eigen::MatrixXd centred = data.cast<double>().rowwise() - pc_.mean;
    const Eigen::VectorXd full = centred.rowwise().squaredNorm();
    // A power of two brings the largest embedded norm to ~1: exact in float, and no overflow in the GEMM.
    const double max_full = full.maxCoeff();
    scale_ = detail::power_of_two_scale(std::sqrt(max_full));
    embedded_.resize(data.rows(), components() + 1);
    norms_.resize(data.rows());
    embed(centred, full, embedded_, norms_);
    max_norm_ = norms_.maxCoeff();
  }

  /// Number of principal components kept (after the last build).
  index_t components() const noexcept { return pc_.components(); }
  /// The PCA basis of the last build.
  const principal_components& basis() const noexcept { return pc_; }

  void query(const constraint_matrix& q, const search_params& sp, match_result& out) const {
    if (!data_) detail::fail(errc::invalid_argument, "pca_search: query() before build()");
    detail::check_queries(*data_, q, "pca_search");
    detail::check_search_params(sp, "pca_search");
    out.index.assign(size_t(q.rows()), 0);
    out.distance.assign(size_t(q.rows()), 0.0);
    const index_t qb = params_.query_block, blocks = (q.rows() + qb - 1) / qb;
    parallel_for(blocks, sp.threads, [&](index_t b0, index_t b1) {
      screen_state s(data_->rows(), std::min(params_.candidates, data_->rows()));
      for (index_t b = b0; b < b1; ++b) {
        const index_t j0 = b * qb, m = std::min(qb, q.rows() - j0);
        const Eigen::MatrixXd centred = q.middleRows(j0, m).cast<double>().rowwise() - pc_.mean;
        const Eigen::VectorXd full = centred.rowwise().squaredNorm();
        s.queries.resize(m, components() + 1);
        s.query_norms.resize(m);
        embed(centred, full, s.queries, s.query_norms);
        s.screen.resize(data_->rows(), m);
        s.screen.noalias() = embedded_ * s.queries.transpose();
        for (index_t r = 0; r < m; ++r) pick(q.row(j0 + r), r, s, out, j0 + r);
      }
    });
  }

 private:
  /// Per-thread buffers, reused across query blocks.
  struct screen_state {
    screen_state(index_t n, index_t c) : lb(n), best_bound(size_t(c)), best_index(size_t(c)) {}
    Eigen::Matrix<float, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor> queries;
    Eigen::VectorXf query_norms;
    Eigen::MatrixXf screen;  ///< #sample × block: column r holds â·b̂ for query r
    Eigen::VectorXf lb;      ///< the lower bounds of one query
    std::vector<float> best_bound;
    std::vector<index_t> best_index;
    std::vector<index_t> candidates;  ///< of one query: the best bounds, then the survivors
    std::vector<double> fast;         ///< their squared full distances
    Eigen::RowVectorXd query;
  };

  /// Rows of `centred` → [Pᵀc, residual] · scale in float, and their full squared norms · scale².
  template <class Out>
  void embed(const Eigen::MatrixXd& centred, const Eigen::VectorXd& full, Out& e, Eigen::VectorXf& norms) const {
    const Eigen::MatrixXd reduced = centred * pc_.basis;
    const index_t p = components();
    for (index_t i = 0; i < centred.rows(); ++i) {
      const double in_plane = reduced.row(i).squaredNorm();
      const double scaled_norm = full(i) * scale_ * scale_;
      // A query far outside the sample's range would overflow float: leave it to the direct scan.
      if (!(scaled_norm < 1e30)) {
        e.row(i).setZero();
        norms(i) = std::numeric_limits<float>::infinity();
        continue;
      }
      e.row(i).head(p) = (reduced.row(i) * scale_).cast<float>();
      e(i, p) = float(std::sqrt(std::max(0.0, full(i) - in_plane)) * scale_);
      norms(i) = float(scaled_norm);
    }
  }

  /// The `candidates` smallest bounds (ties to the lower index), re-measured in full; with `exact`, also
  /// every point the bound cannot rule out.
  template <class Query>
  void pick(const Query& query, index_t r, screen_state& s, match_result& out, index_t j) const {
    auto nearest = detail::make_nearest_candidate(*data_, query);
    const float qn = s.query_norms(r);
    const index_t n = data_->rows();
    if (!std::isfinite(qn)) {  // out of float range: measure every point directly
      for (index_t i = 0; i < n; ++i) nearest.consider(i);
      nearest.store(out, j);
      return;
    }
    s.lb = (norms_.array() + qn) - 2.f * s.screen.col(r).array();
    const size_t c = s.best_bound.size();
    std::fill(s.best_bound.begin(), s.best_bound.end(), std::numeric_limits<float>::max());
    float worst = std::numeric_limits<float>::max();
    for (index_t i0 = 0; i0 < n; i0 += chunk) {
      const index_t len = std::min(chunk, n - i0);
      if (!(s.lb.segment(i0, len).minCoeff() < worst)) continue;  // vectorised: most chunks stop here
      for (index_t i = i0; i < i0 + len; ++i) {
        const float v = s.lb(i);
        if (!(v < worst)) continue;  // strict: an equal bound later keeps the lower index
        size_t k = c - 1;
        for (; k > 0 && s.best_bound[k - 1] > v; --k)
          s.best_bound[k] = s.best_bound[k - 1], s.best_index[k] = s.best_index[k - 1];
        s.best_bound[k] = v;
        s.best_index[k] = i;
        worst = s.best_bound[c - 1];
      }
    }
    s.query = query.template cast<double>();
    s.candidates.clear();
    for (size_t k = 0; k < c; ++k)
      if (s.best_bound[k] < std::numeric_limits<float>::max()) s.candidates.push_back(s.best_index[k]);
    double best = measure(s, 0);
    if (params_.exact) {
      // |fl(bound) − bound| ≲ (p + 8)·u·(‖â‖² + ‖b̂‖²) from rounding the embedding and the GEMM; 8× margin.
      const double margin = 8.0 * double(components() + 8) * double(std::numeric_limits<float>::epsilon()) *
                            (double(qn) + double(max_norm_));
      const double limit = best * (1 + near_tie) * scale_ * scale_ + margin + double(std::numeric_limits<float>::min());
      const size_t first = s.candidates.size();
      for (index_t i0 = 0; i0 < n; i0 += chunk) {
        const index_t len = std::min(chunk, n - i0);
        if (!(double(s.lb.segment(i0, len).minCoeff()) <= limit)) continue;
        for (index_t i = i0; i < i0 + len; ++i)
          if (double(s.lb(i)) <= limit) s.candidates.push_back(i);
      }
      best = std::min(best, measure(s, first));
    }
    // Only the candidates within the fast sum's rounding of the best decide, by the shared double rule.
    for (size_t k = 0; k < s.candidates.size(); ++k)
      if (s.fast[k] <= best * (1 + near_tie)) nearest.consider(s.candidates[k]);
    nearest.store(out, j);
  }

  /// Squared full distances of candidates `first`… by a vectorised double sum: it differs from the
  /// sequential sum of `nearest_candidate` by at most d·u relative (all terms ≥ 0), far below `near_tie`.
  double measure(screen_state& s, size_t first) const {
    s.fast.resize(s.candidates.size());
    double best = std::numeric_limits<double>::max();
    for (size_t k = first; k < s.candidates.size(); ++k) {
      s.fast[k] = unordered_squared_distance(data_->row(s.candidates[k]).data(), s.query.data(), s.query.size());
      best = std::min(best, s.fast[k]);
    }
    return best;
  }

  /// ‖a − q‖² in double with eight partial sums, which the compiler vectorises (Eigen 3.4 does not for a
  /// float → double cast inside a reduction).
  static double unordered_squared_distance(const float* a, const double* q, index_t d) noexcept {
    constexpr index_t lanes = 8;
    double acc[lanes] = {};
    index_t i = 0;
    for (; i + lanes <= d; i += lanes)
      for (index_t t = 0; t < lanes; ++t) {
        const double x = double(a[i + t]) - q[i + t];
        acc[t] += x * x;
      }
    for (; i < d; ++i) {
      const double x = double(a[i]) - q[i];
      acc[0] += x * x;
    }
    double sum = 0;
    for (double v : acc) sum += v;
    return sum;
  }

  static constexpr index_t chunk = 64;
  static constexpr double near_tie = 1e-9;

  pca_params params_;
  const constraint_matrix* data_ = nullptr;
  principal_components pc_;
  double scale_ = 1;
  Eigen::Matrix<float, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor> embedded_;  ///< #sample × (p + 1)
  Eigen::VectorXf norms_;
  float max_norm_ = 0;
};

BTFX_END_NAMESPACE
