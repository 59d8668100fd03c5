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
  index_t components = 16;      ///< principal components kept (clamped to the dimension)
  index_t candidates = 8;       ///< smallest lower bounds re-ranked by their full distance
  bool exact = false;           ///< certify: also re-rank every point the lower bound cannot rule out
  index_t query_block = 32;     ///< queries per GEMM block
  index_t sample_block = 1024;  ///< sample texels per GEMM block: a sample_block × query_block screen stays in cache
};

/// \brief Eq. 6 for long constraint vectors (R ≥ 1), through a contraction to p + 1 dimensions.
///
/// Centred vectors c are mapped to ĉ = [Pᵀc, ‖c − PPᵀc‖] with P the sample's p leading principal axes
/// (`fit_principal_components`, double covariance). Pythagoras and the reverse triangle inequality on
/// the residual give ‖â − b̂‖ ≤ ‖a − b‖, and the bound is tight when the residuals are small. A float
/// GEMM screens every (sample, query) pair with this bound less the query's constant ‖b̂‖²: the sample
/// side is stored as [â, ‖â‖²] and the query side as [−2b̂, 1], so the GEMM's output is ‖â‖² − 2â·b̂ itself
/// and is ranked while its block is in cache (norms from the full centred vectors in double). The
/// `candidates` smallest bounds are re-measured in full in double
/// (`nearest_candidate`: lowest index on ties). With `exact`, every point whose bound, less the GEMM's
/// rounding margin, does not exceed the best full distance is re-measured too, so the result equals
/// `naive_search` for any number of components and threads; fewer components only cost time.
/// `search_params::eps` is not used.
class pca_search {
 public:
  pca_search() = default;
  explicit pca_search(pca_params p) : params_(p) {}

  /// The index refers to `data` (see SearchPolicy in search.hpp): a temporary would leave it dangling.
  void build(const constraint_matrix&&) = delete;
  template <class = void>
  void build(const constraint_matrix& data) {
    detail::check_data(data, "pca_search");
    if (params_.components < 1 || params_.candidates < 1 || params_.query_block < 1 || params_.sample_block < 1)
      detail::fail(errc::invalid_argument, "pca_search: components (", params_.components, "), candidates (",
                   params_.candidates, "), query_block (", params_.query_block, ") and sample_block (",
                   params_.sample_block, ") must be ≥ 1");
    data_ = &data;
    pc_ = fit_principal_components(data, params_.components);
    const Eigen::MatrixXd centred = data.cast<double>().rowwise() - pc_.mean;
    const Eigen::VectorXd full = centred.rowwise().squaredNorm();
    // A power of two brings the largest embedded norm to ~1: exact in float, and no overflow in the GEMM.
    const double max_full = full.maxCoeff();
    scale_ = detail::power_of_two_scale(std::sqrt(max_full));
    embedded_.resize(data.rows(), components() + 2);
    Eigen::VectorXf norms(data.rows());
    embed(centred, full, embedded_, norms);
    embedded_.col(components() + 1) = norms;
    max_norm_ = norms.maxCoeff();
  }

  /// Number of principal components kept (after the last build).
  index_t components() const noexcept { return pc_.components(); }
  /// The PCA basis of the last build.
  const principal_components& basis() const noexcept { return pc_; }

  template <class = void>
  void query(const constraint_matrix& q, const search_params& sp, match_result& out) const {
    if (!data_) detail::fail(errc::invalid_argument, "pca_search: query() before build()");
    detail::check_queries(*data_, q, "pca_search");
    detail::check_search_params(sp, "pca_search");
    out.index.assign(size_t(q.rows()), 0);
    out.distance.assign(size_t(q.rows()), 0.0);
    const index_t qb = params_.query_block, blocks = (q.rows() + qb - 1) / qb;
    const index_t n = data_->rows(), p = components();
    parallel_for(blocks, sp.threads, [&](index_t b0, index_t b1) {
      screen_state s(qb, std::min(params_.candidates, n));
      if (!params_.exact) s.screen.resize(std::min(params_.sample_block, n), qb);
      for (index_t b = b0; b < b1; ++b) {
        const index_t j0 = b * qb, m = std::min(qb, q.rows() - j0);
        const Eigen::MatrixXd centred = q.middleRows(j0, m).cast<double>().rowwise() - pc_.mean;
        const Eigen::VectorXd full = centred.rowwise().squaredNorm();
        s.queries.resize(m, p + 2);
        s.query_norms.resize(m);
        embed(centred, full, s.queries, s.query_norms);
        s.queries.leftCols(p + 1) *= -2.f;  // exact in float
        s.queries.col(p + 1).setOnes();
        s.reset(m);
        // The exact mode keeps every bound for its second pass; the approximate one only a cache-sized block.
        if (params_.exact) s.all.resize(n, m);
        for (index_t i0 = 0; i0 < n; i0 += params_.sample_block) {
          const index_t len = std::min(params_.sample_block, n - i0);
          if (params_.exact) {
            s.all.middleRows(i0, len).noalias() = embedded_.middleRows(i0, len) * s.queries.transpose();
          } else {
            s.screen.topLeftCorner(len, m).noalias() = embedded_.middleRows(i0, len) * s.queries.transpose();
          }
          for (index_t r = 0; r < m; ++r)
            keep_smallest(params_.exact ? s.all.col(r).data() + i0 : s.screen.col(r).data(), i0, len, s, r);
        }
        for (index_t r = 0; r < m; ++r) pick(q.row(j0 + r), r, s, out, j0 + r);
      }
    });
  }

 private:
  using row_major = Eigen::Matrix<float, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;

  /// Per-thread buffers, reused across query blocks.
  struct screen_state {
    screen_state(index_t block, index_t kept)
        : c(size_t(kept)), best_bound(size_t(block) * c), best_index(best_bound.size()), worst(size_t(block)) {}
    /// Forget the best bounds of the m queries of a new block.
    void reset(index_t m) {
      std::fill(best_bound.begin(), best_bound.begin() + std::ptrdiff_t(size_t(m) * c),
                std::numeric_limits<float>::max());
      std::fill(worst.begin(), worst.begin() + m, std::numeric_limits<float>::max());
    }
    size_t c;           ///< candidates kept per query
    row_major queries;  ///< [−2b̂, 1] per query of the block
    Eigen::VectorXf query_norms;
    Eigen::MatrixXf screen;         ///< sample_block × block: column r holds ‖â‖² − 2â·b̂ for query r
    Eigen::MatrixXf all;            ///< the same for every sample texel (exact mode)
    std::vector<float> best_bound;  ///< per query r: its c smallest, at [r·c, (r + 1)·c)
    std::vector<index_t> best_index;
    std::vector<float> worst;         ///< per query: the largest of its kept bounds
    std::vector<index_t> candidates;  ///< of one query: the best bounds, then the survivors
    std::vector<double> fast;         ///< their squared full distances
    Eigen::RowVectorXd query;
  };

  /// Merges bounds v[0 … len) of sample texels i0 … into query r's `c` smallest (ties to the lower index:
  /// texels arrive in index order and only a strictly smaller bound displaces).
  static void keep_smallest(const float* v, index_t i0, index_t len, screen_state& s, index_t r) noexcept {
    float* bound = s.best_bound.data() + size_t(r) * s.c;
    index_t* index = s.best_index.data() + size_t(r) * s.c;
    float worst = s.worst[size_t(r)];
    for (index_t a = 0; a < len; a += chunk) {
      const index_t l = std::min(chunk, len - a);
      if (!any_below<chunk>(v + a, l, worst)) continue;  // most chunks stop here
      for (index_t g = a; g < a + l; g += group) {       // then a vectorised test per group, scalar work only in a hit
        const index_t gl = std::min(group, a + l - g);
        if (!any_below<group>(v + g, gl, worst)) continue;
        for (index_t i = g; i < g + gl; ++i) {
          const float x = v[i];
          if (!(x < worst)) continue;
          size_t k = s.c - 1;
          for (; k > 0 && bound[k - 1] > x; --k) bound[k] = bound[k - 1], index[k] = index[k - 1];
          bound[k] = x;
          index[k] = i0 + i;
          worst = bound[s.c - 1];
        }
      }
    }
    s.worst[size_t(r)] = worst;
  }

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

  /// The `candidates` smallest bounds, re-measured in full; with `exact`, also every point the bound cannot
  /// rule out.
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
    s.query = query.template cast<double>();
    s.candidates.clear();
    const float* bound = s.best_bound.data() + size_t(r) * s.c;
    for (size_t k = 0; k < s.c; ++k)
      if (bound[k] < std::numeric_limits<float>::max()) s.candidates.push_back(s.best_index[size_t(r) * s.c + k]);
    double best = measure(s, 0);
    if (params_.exact) {
      // |fl(bound) − bound| ≲ (p + 8)·u·(‖â‖² + ‖b̂‖²) from rounding the embedding and the GEMM; 8× margin.
      // The screen holds bound − ‖b̂‖², so the limit is compared less ‖b̂‖².
      const double margin = 8.0 * double(components() + 8) * double(std::numeric_limits<float>::epsilon()) *
                            (double(qn) + double(max_norm_));
      const double limit =
          best * (1 + near_tie) * scale_ * scale_ + margin + double(std::numeric_limits<float>::min()) - double(qn);
      const size_t first = s.candidates.size();
      const float* v = s.all.col(r).data();
      for (index_t i0 = 0; i0 < n; i0 += chunk) {
        const index_t len = std::min(chunk, n - i0);
        if (!(double(Eigen::Map<const Eigen::VectorXf>(v + i0, len).minCoeff()) <= limit)) continue;
        for (index_t i = i0; i < i0 + len; ++i)
          if (double(v[i]) <= limit) s.candidates.push_back(i);
      }
      best = std::min(best, measure(s, first));
    }
    // Only the candidates within the fast sum's rounding of the best decide, by the shared double rule.
    for (size_t k = 0; k < s.candidates.size(); ++k)
      if (s.fast[k] <= best * (1 + near_tie)) nearest.consider(s.candidates[k]);
    nearest.store(out, j);
  }

  /// Whether any of v[0 … l) is below t, l ≤ N. With AVX2 or wider, a branch-free compare-and-or loop the
  /// compiler vectorises is the fastest test; with SSE2 only, the vectorised minimum is (docs/performance.md,
  /// "Eq. 6 search", has the timings).
  template <index_t N>
  static bool any_below(const float* v, index_t l, float t) noexcept {
#ifdef __AVX2__
    if (l == N) {
      int any = 0;
      for (index_t i = 0; i < N; ++i) any |= v[i] < t;
      return any != 0;
    }
#endif
    return min_of<N>(v, l) < t;
  }
  /// min of v[0 … l), l ≤ N: a fixed-size, fully vectorised reduction when l == N.
  template <index_t N>
  static float min_of(const float* v, index_t l) noexcept {
    if (l == N) return Eigen::Map<const Eigen::Matrix<float, N, 1>>(v).minCoeff();
    return Eigen::Map<const Eigen::VectorXf>(v, l).minCoeff();
  }

  /// Squared full distances of candidates `first`… by a vectorised double sum: it differs from the
  /// sequential sum of `nearest_candidate` by at most d·u relative (all terms ≥ 0), far below `near_tie`.
  template <class = void>
  double measure(screen_state& s, size_t first) const {
    s.fast.resize(s.candidates.size());
    double best = std::numeric_limits<double>::max();
#if defined(__GNUC__) || defined(__clang__)
    // The candidates' rows are scattered over C^B: start fetching all of them before the first sum needs one.
    const index_t bytes = data_->cols() * index_t(sizeof(float));
    for (size_t k = first; k < s.candidates.size(); ++k)
      for (index_t b = 0; b < bytes; b += 64)
        __builtin_prefetch(reinterpret_cast<const char*>(data_->row(s.candidates[k]).data()) + b);
#endif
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

  /// Screen values per first test, then per second test within a chunk that passed (the best of 16…256 / 8…32
  /// on the R = 2 workload: docs/performance.md, "Eq. 6 search").
  static constexpr index_t chunk = 32, group = 8;
  static constexpr double near_tie = 1e-9;

  pca_params params_;
  const constraint_matrix* data_ = nullptr;
  principal_components pc_;
  double scale_ = 1;
  row_major embedded_;  ///< #sample × (p + 2): [â, ‖â‖²]
  float max_norm_ = 0;
};

BTFX_END_NAMESPACE
