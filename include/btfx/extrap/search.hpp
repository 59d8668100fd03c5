#pragma once
/// \file
/// \brief The SearchPolicy concept behind Eq. 6, its params and its result (index and distance per query).

#include <btfx/core/finite.hpp>
#include <btfx/features/feature_params.hpp>

#include <Eigen/Core>

#include <algorithm>
#include <cmath>
#include <limits>
#include <type_traits>
#include <utility>
#include <vector>

BTFX_BEGIN_NAMESPACE

/// Runtime knobs of a search.
struct search_params {
  unsigned threads = 0;  ///< 0 = all hardware threads; results do not depend on it
  double eps = 0.0;      ///< approximate search: accept a neighbour within (1 + eps) of the nearest
  /// The output texel of each query when the queries are a tile of the output (null: query j is texel j).
  /// Position-addressed policies (`random_search`) use it, so a tiled run assigns what an untiled one does.
  const std::vector<index_t>* texels = nullptr;
};

/// For each query j: i(j) of Eq. 6 and the Euclidean distance ‖C^B(i) − C^S(j)‖, computed in double.
struct match_result {
  std::vector<index_t> index;
  std::vector<double> distance;
};

/// For each query j its K nearest sample vectors, nearest first (ties: the lower index first), with the
/// Euclidean distances computed in double.
struct knn_result {
  index_t k = 0;                 ///< neighbours per query (at most the number of sample vectors)
  std::vector<index_t> index;    ///< index[k·j + r]: the r-th nearest sample vector of query j
  std::vector<double> distance;  ///< distance[k·j + r]
};

/// \brief Requirements of a SearchPolicy `S` (docs/concepts.md#searchpolicy):
/// - `void S::build(const constraint_matrix& data)` — index the sample's constraint vectors. A policy that keeps
///   `data` by reference (all of btfx's) also declares `void build(const constraint_matrix&&) = delete;`, so
///   building on a temporary does not compile; `data` must outlive the index (pixel_extrapolator shares it);
/// - `void S::query(const constraint_matrix& queries, const search_params&, match_result& out) const` —
///   thread-safe; exact policies return the lowest index among equally near points.
template <class S, class = void>
struct is_search_policy : std::false_type {};
template <class S>
struct is_search_policy<S, std::void_t<decltype(std::declval<S&>().build(std::declval<const constraint_matrix&>())),
                                       decltype(std::declval<const S&>().query(std::declval<const constraint_matrix&>(),
                                                                               std::declval<const search_params&>(),
                                                                               std::declval<match_result&>()))>>
    : std::true_type {};
template <class S>
inline constexpr bool is_search_policy_v = is_search_policy<S>::value;
#ifdef __cpp_concepts
template <class S>
concept search_policy = is_search_policy_v<S>;
#endif

/// \brief A KnnSearchPolicy is a SearchPolicy that also has
/// `void S::query_knn(const constraint_matrix& queries, index_t k, const search_params&, knn_result& out) const`:
/// the k nearest (exact policies: equal to `naive_search`'s, ties to the lower index), for K-nearest
/// regression (`knn_regression.hpp`).
template <class S, class = void>
struct is_knn_search_policy : std::false_type {};
template <class S>
struct is_knn_search_policy<S, std::void_t<decltype(std::declval<const S&>().query_knn(
                                   std::declval<const constraint_matrix&>(), index_t(1),
                                   std::declval<const search_params&>(), std::declval<knn_result&>()))>>
    : is_search_policy<S> {};
template <class S>
inline constexpr bool is_knn_search_policy_v = is_knn_search_policy<S>::value;

namespace detail {
/// ‖a − b‖² in double, the distance every policy reports.
template <class A, class B>
double squared_distance(const A& a, const B& b) noexcept {
  double s = 0;
  for (index_t d = 0; d < a.size(); ++d) {
    const double t = double(a(d)) - double(b(d));
    s += t * t;
  }
  return s;
}
/// The nearest of the candidates offered, by squared distance in double; ties go to the lower index
/// whatever order the candidates come in (the rule every exact policy follows).
template <class Query>
class nearest_candidate {
 public:
  nearest_candidate(const constraint_matrix& data, Query query) noexcept : data_(data), query_(std::move(query)) {}
  void consider(index_t i) noexcept {
    const double d = squared_distance(data_.row(i), query_);
    if (d < best_ || (d == best_ && i < index_)) best_ = d, index_ = i;
  }
  /// Every sample vector: the direct scan of `naive_search`, and the fallback of the others.
  void consider_all() noexcept {
    for (index_t i = 0; i < data_.rows(); ++i) consider(i);
  }
  double squared() const noexcept { return best_; }
  /// Stores the winner as match j of `out`.
  void store(match_result& out, index_t j) const noexcept {
    out.index[size_t(j)] = index_;
    out.distance[size_t(j)] = std::sqrt(best_);
  }

 private:
  const constraint_matrix& data_;
  Query query_;  // by value: an Eigen row expression is a view, cheap to copy, and often a temporary
  double best_ = std::numeric_limits<double>::max();
  index_t index_ = -1;
};
template <class Query>
nearest_candidate<Query> make_nearest_candidate(const constraint_matrix& data, const Query& query) noexcept {
  return nearest_candidate<Query>(data, query);  // copies the view, not the data
}

/// The k nearest of the candidates offered, by squared distance in double, kept sorted by (distance, index):
/// the same k whatever order the candidates come in.
template <class Query>
class nearest_k {
 public:
  nearest_k(const constraint_matrix& data, Query query, index_t k)
      : data_(data), query_(std::move(query)), k_(size_t(k)) {
    best_.reserve(k_ + 1);
  }
  void consider(index_t i) {
    const std::pair<double, index_t> c(squared_distance(data_.row(i), query_), i);
    if (best_.size() == k_ && !(c < best_.back())) return;
    best_.insert(std::upper_bound(best_.begin(), best_.end(), c), c);
    if (best_.size() > k_) best_.pop_back();
  }
  void consider_all() {
    for (index_t i = 0; i < data_.rows(); ++i) consider(i);
  }
  /// Stores the k winners as query j of `out` (out.k must be k).
  void store(knn_result& out, index_t j) const noexcept {
    for (size_t r = 0; r < best_.size(); ++r) {
      out.index[size_t(j) * k_ + r] = best_[r].second;
      out.distance[size_t(j) * k_ + r] = std::sqrt(best_[r].first);
    }
  }

 private:
  const constraint_matrix& data_;
  Query query_;
  size_t k_;
  std::vector<std::pair<double, index_t>> best_;
};
template <class Query>
nearest_k<Query> make_nearest_k(const constraint_matrix& data, const Query& query, index_t k) {
  return nearest_k<Query>(data, query, k);
}
/// Checks k (≥ 1) and sizes `out` for `queries` rows of min(k, #sample vectors) neighbours; returns that k.
inline index_t prepare_knn(const constraint_matrix& data, const constraint_matrix& queries, index_t k, knn_result& out,
                           const char* who) {
  if (k < 1) fail(errc::invalid_argument, who, ": k = ", k, " nearest neighbours asked for; k must be at least 1");
  out.k = std::min<index_t>(k, data.rows());
  out.index.assign(size_t(queries.rows() * out.k), 0);
  out.distance.assign(out.index.size(), 0.0);
  return out.k;
}

/// The sample's constraint vectors: at least one, of at least one dimension, all finite.
inline void check_data(const constraint_matrix& data, const char* who) {
  if (data.rows() < 1) detail::fail(errc::invalid_argument, who, ": no sample constraint vectors to search");
  if (data.cols() < 1) detail::fail(errc::invalid_argument, who, ": the constraint vectors have no dimensions");
  if (!all_finite(data))
    detail::fail(errc::invalid_input, who, ": a sample constraint vector is not finite (NaN or Inf in the features)");
}
inline void check_queries(const constraint_matrix& data, const constraint_matrix& queries, const char* who) {
  check_data(data, who);
  if (queries.cols() != data.cols())
    detail::fail(errc::invalid_argument, who, ": queries have ", queries.cols(), " dimensions, the sample ",
                 data.cols());
  for (index_t j = 0; j < queries.rows(); ++j)
    if (!all_finite(queries.row(j)))
      detail::fail(errc::invalid_input, who, ": query constraint vector ", j,
                   " is not finite (NaN or Inf in the scans)");
}
/// eps must lie in [0, 1e30] (it becomes a float factor of distances inside nanoflann).
inline void check_search_params(const search_params& p, const char* who) {
  if (!std::isfinite(p.eps) || p.eps < 0 || p.eps > 1e30)
    detail::fail(errc::invalid_argument, who, ": eps = ", p.eps, " must be a number in [0, 1e30]");
}
/// The power of two that brings `peak` (> 0, finite) into [1, 2): scaling by it is exact in float.
inline double power_of_two_scale(double peak) noexcept { return peak > 0 ? std::ldexp(1.0, -std::ilogb(peak)) : 1.0; }
}  // namespace detail

BTFX_END_NAMESPACE
