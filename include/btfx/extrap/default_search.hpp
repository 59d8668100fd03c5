#pragma once
/// \file
/// \brief Search policy `default_search`: exact, choosing the KD-tree or the certified PCA screen by dimension.

#include <btfx/extrap/kd_search.hpp>
#include <btfx/extrap/naive_search.hpp>
#include <btfx/extrap/pca_search.hpp>

BTFX_BEGIN_NAMESPACE

/// \brief Exact Eq. 6 by `kd_search` up to `kd_max_dimensions` dimensions (R = 0: 12 or 14) and by the
/// certified `pca_search` above, where a KD-tree visits most leaves anyway (R = 1: 126, R = 2: 350) and the
/// reduced GEMM screen beats the full brute force (docs/performance.md, "Eq. 6 search").
class default_search {
 public:
  static constexpr index_t kd_max_dimensions = 24;
  /// Principal components of the certified screen: the measured optimum at R = 1 and R = 2.
  static constexpr index_t pca_components = 24;

  /// The index refers to `data` (see SearchPolicy in search.hpp): a temporary would leave it dangling.
  void build(const constraint_matrix&&) = delete;
  template <class = void>
  void build(const constraint_matrix& data) {
    data_ = &data;
    use_kd_ = data.cols() <= kd_max_dimensions;
    if (use_kd_) {
      kd_.build(data);
    } else {
      pca_params p;
      p.components = pca_components;
      p.exact = true;
      pca_ = pca_search(p);
      pca_.build(data);
    }
  }
  template <class = void>
  void query(const constraint_matrix& q, const search_params& p, match_result& out) const {
    if (use_kd_) kd_.query(q, p, out);
    else pca_.query(q, p, out);
  }
  /// The k nearest (KnnSearchPolicy): by the KD-tree, or above `kd_max_dimensions` by `naive_search`'s
  /// direct comparison (the certified PCA screen finds one neighbour).
  template <class = void>
  void query_knn(const constraint_matrix& q, index_t k, const search_params& p, knn_result& out) const {
    if (use_kd_) return kd_.query_knn(q, k, p, out);
    naive_search direct;
    direct.build(*data_);
    direct.query_knn(q, k, p, out);
  }
  /// "kd_search" or "pca_search (certified)": what the last build chose.
  const char* chosen() const noexcept { return use_kd_ ? "kd_search" : "pca_search (certified)"; }

 private:
  const constraint_matrix* data_ = nullptr;
  bool use_kd_ = true;
  kd_search kd_;
  pca_search pca_;
};

BTFX_END_NAMESPACE
