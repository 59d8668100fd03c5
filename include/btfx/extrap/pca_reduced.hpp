#pragma once
/// \file
/// \brief `pca_reduced<Search>`: Eq. 6 on the leading principal components of the constraint vectors — the
/// optional PCA reduction of the features. The basis (`principal_components`, shared with `pca_search` and
/// `kd_search`) is fitted on C^B, the sample's vectors, and applied to C^B and C^S alike, so both live in one
/// reduced space; any SearchPolicy matches there. This is where texture synthesis usually reduces its
/// neighbourhood vectors: (2R + 1)² · 14 dimensions for R = 2 become a handful a kd-tree handles well.
///
/// It sits on the search side because the basis of C^S must be C^B's: the features of one image set cannot
/// know the other's. The reported distance is the full ‖C^B(i) − C^S(j)‖ of the chosen pair (in double),
/// as every policy reports; the choice itself is nearest in the reduced space, so it is approximate unless
/// every component is kept.

#include <btfx/extrap/kd_search.hpp>
#include <btfx/extrap/search.hpp>
#include <btfx/features/principal_components.hpp>

#include <cmath>
#include <memory>
#include <utility>

BTFX_BEGIN_NAMESPACE

/// How many principal components `pca_reduced` keeps.
struct pca_reduction_params {
  index_t components = 0;  ///< this many (clamped to the dimension); 0 = as many as `variance` needs
  double variance = 0.99;  ///< with components = 0: the fewest leading axes holding this fraction of the variance
};

/// \brief The SearchPolicy `Search` on C^B and C^S projected onto C^B's leading principal axes.
template <class Search = kd_search>
class pca_reduced {
  static_assert(is_search_policy_v<Search>,
                "btfx: pca_reduced<Search>: Search is not a SearchPolicy (docs/concepts.md#searchpolicy)");

 public:
  pca_reduced() = default;
  explicit pca_reduced(pca_reduction_params p, Search inner = {}) : p_(p), inner_(std::move(inner)) {}

  /// The index refers to `data` (see SearchPolicy in search.hpp): a temporary would leave it dangling.
  void build(const constraint_matrix&&) = delete;
  void build(const constraint_matrix& data) {
    if (p_.components < 0 || !(p_.variance > 0 && p_.variance <= 1))
      detail::fail(errc::invalid_argument, "pca_reduced: components = ", p_.components,
                   " must be ≥ 0 and variance = ", p_.variance, " in (0, 1]");
    detail::check_data(data, "pca_reduced");
    principal_components pc = fit_principal_components(data, data.cols());
    const double total = pc.variance.sum();
    index_t k = p_.components > 0 ? std::min(p_.components, pc.components()) : 0;
    if (k == 0) {  // the fewest leading axes reaching the fraction (one when the data do not vary)
      double kept = 0;
      while (k < pc.components() && (k == 0 || kept < p_.variance * total)) kept += pc.variance(k++);
    }
    retained_ = total > 0 ? pc.variance.head(k).sum() / total : 1.0;
    pc.basis.conservativeResize(Eigen::NoChange, k);
    pc.variance.conservativeResize(k);
    auto reduced = std::make_shared<const constraint_matrix>(pc.project(data).template cast<float>());
    inner_.build(*reduced);
    state_ = std::make_shared<const state>(state{std::move(pc), std::move(reduced), &data});
  }

  void query(const constraint_matrix& queries, const search_params& sp, match_result& out) const {
    if (!state_) detail::fail(errc::invalid_argument, "pca_reduced: query before build");
    detail::check_queries(*state_->data, queries, "pca_reduced");
    const constraint_matrix reduced = state_->basis.project(queries).template cast<float>();
    inner_.query(reduced, sp, out);
    for (index_t j = 0; j < queries.rows(); ++j)
      out.distance[size_t(j)] =
          std::sqrt(detail::squared_distance(state_->data->row(out.index[size_t(j)]), queries.row(j)));
  }

  /// Components kept by the last `build`, and the fraction of C^B's variance they hold.
  index_t components() const noexcept { return state_ ? state_->basis.components() : 0; }
  double retained_variance() const noexcept { return retained_; }
  const Search& inner() const noexcept { return inner_; }

 private:
  struct state {
    principal_components basis;
    std::shared_ptr<const constraint_matrix> reduced;  // what the inner index refers to
    const constraint_matrix* data;                     // C^B, kept by reference as every policy does
  };
  pca_reduction_params p_{};
  Search inner_{};
  std::shared_ptr<const state> state_;  // shared: a copy after build refers to the same basis and points
  double retained_ = 0;
};

BTFX_END_NAMESPACE
