#pragma once
/// \file
/// \brief Search policy `naive_search`: the reference for Eq. 6, every pair compared in double.

#include <btfx/core/parallel.hpp>
#include <btfx/extrap/search.hpp>

#include <cmath>

BTFX_BEGIN_NAMESPACE

/// \brief O(#sample · #queries · d) exact search; ties go to the lower index. For tests and small jobs.
class naive_search {
 public:
  /// The index refers to `data` (see SearchPolicy in search.hpp): a temporary would leave it dangling.
  void build(const constraint_matrix&&) = delete;
  void build(const constraint_matrix& data) { data_ = &data; }
  template <class = void>
  void query(const constraint_matrix& q, const search_params& p, match_result& out) const {
    if (!data_) detail::fail(errc::invalid_argument, "naive_search: query() before build()");
    detail::check_queries(*data_, q, "naive_search");
    detail::check_search_params(p, "naive_search");
    out.index.assign(size_t(q.rows()), 0);
    out.distance.assign(size_t(q.rows()), 0.0);
    parallel_for(q.rows(), p.threads, [&](index_t b, index_t e) {
      for (index_t j = b; j < e; ++j) {
        auto nearest = detail::make_nearest_candidate(*data_, q.row(j));
        nearest.consider_all();
        nearest.store(out, j);
      }
    });
  }
  /// The k nearest of each query (KnnSearchPolicy), every pair compared in double.
  template <class = void>
  void query_knn(const constraint_matrix& q, index_t k, const search_params& p, knn_result& out) const {
    if (!data_) detail::fail(errc::invalid_argument, "naive_search: query_knn() before build()");
    detail::check_queries(*data_, q, "naive_search");
    k = detail::prepare_knn(*data_, q, k, out, "naive_search");
    parallel_for(q.rows(), p.threads, [&](index_t b, index_t e) {
      for (index_t j = b; j < e; ++j) {
        auto nearest = detail::make_nearest_k(*data_, q.row(j), k);
        nearest.consider_all();
        nearest.store(out, j);
      }
    });
  }

 private:
  const constraint_matrix* data_ = nullptr;
};

BTFX_END_NAMESPACE
