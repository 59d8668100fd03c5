#pragma once
/// \file
/// \brief `residual_model`: a linear correction of K-nearest regression, learned on the sample leave-one-out
/// (docs/fidelity.md#residual-model).
///
/// K-nearest regression writes the weighted mean ȳ = Σ_r w_r y_r of the K nearest sample texels' eigen-texture
/// rows. Their constraint vectors' mean c̄ = Σ_r w_r c_r is not the query's c, and c − c̄ tells in which way the
/// texel differs from its neighbours. The model writes ȳ + (c − c̄) W, with W a ridge regression of y_i − ȳ_i
/// on c_i − c̄_i over the sample's own texels, each with its K nearest *other* sample texels (leave-one-out, so
/// the fit sees neighbours as far away as a query's), λ by cross-validation (`detail::cross_validated_ridge`).
/// It stays linear in the rows, so it is exact in the TSVD's linear domain, and it filters nothing spatially:
/// each output texel depends on its own constraint vector and its K matches only.

#include <btfx/extrap/detail/ridge_regression.hpp>
#include <btfx/extrap/search.hpp>

#include <Eigen/Core>
#include <Eigen/SVD>

#include <algorithm>
#include <vector>

BTFX_BEGIN_NAMESPACE

/// The learned correction of K-nearest regression: W = A B, its leading `residual_rank` singular directions
/// (the rest change e by 0.5 % on the photograph set, and cost 3.5× the arithmetic at R = 1, k = 100).
struct residual_model {
  Eigen::MatrixXd a;          ///< d × r (constraint dimensions × rank); empty: no correction
  Eigen::MatrixXd b;          ///< r × k (rank × components)
  double lambda = 0;          ///< the cross-validated λ
  double held_out_error = 0;  ///< its 5-fold mean squared error per sample texel, in squared row units

  bool empty() const noexcept { return a.size() == 0; }
};
/// The rank kept of the residual model's W.
inline constexpr index_t residual_rank = 16;

namespace detail {
/// \brief Fits `residual_model` on the sample: `search` is built over `cb` (C^B, n × d), `rows` the sample's VΣ
/// (n × k, rows paired with cb's), `k` the neighbours, `weigh(distances, count, weights)` the regression's
/// kernel. Each texel's own entry is left out of its neighbours; with exact duplicates ranked before it the
/// farthest is dropped instead. Fewer than 10 texels or no variance: an empty model.
template <class Search, class Rows, class Weigh>
residual_model fit_residual_model(const Search& search, const constraint_matrix& cb, const Rows& rows, index_t k,
                                  Weigh&& weigh, const search_params& sp) {
  const index_t n = cb.rows(), d = cb.cols();
  residual_model m;
  if (n < 10 || k < 1) return m;
  search_params own = sp;
  own.texels = nullptr;  // the sample's own texels, not the output's
  knn_result nn;
  search.query_knn(cb, std::min(k + 1, n), own, nn);
  using row_major = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;
  row_major dy(n, rows.cols()), dc(n, d);  // filled row by row
  std::vector<index_t> idx;
  std::vector<double> dist, w;
  for (index_t i = 0; i < n; ++i) {
    idx.clear(), dist.clear();
    for (index_t r = 0; r < nn.k && index_t(idx.size()) < std::min(k, nn.k - 1); ++r) {
      const size_t at = size_t(i * nn.k + r);
      if (nn.index[at] == i) continue;
      idx.push_back(nn.index[at]), dist.push_back(nn.distance[at]);
    }
    weigh(dist.data(), index_t(idx.size()), w);
    dy.row(i) = rows.row(i).template cast<double>();
    dc.row(i) = cb.row(i).cast<double>();
    for (size_t r = 0; r < idx.size(); ++r) {
      dy.row(i) -= w[r] * rows.row(idx[r]).template cast<double>();
      dc.row(i) -= w[r] * cb.row(idx[r]).cast<double>();
    }
  }
  const ridge_fit fit = cross_validated_ridge(dc, dy);
  if (fit.w.size() == 0) return m;
  Eigen::JacobiSVD<Eigen::MatrixXd> svd(fit.w, Eigen::ComputeThinU | Eigen::ComputeThinV);
  const Eigen::Index r = std::min<Eigen::Index>(residual_rank, svd.singularValues().size());
  m.a = svd.matrixU().leftCols(r) * svd.singularValues().head(r).asDiagonal();
  m.b = svd.matrixV().leftCols(r).transpose();
  m.lambda = fit.lambda;
  m.held_out_error = fit.held_out_error;
  return m;
}
}  // namespace detail

BTFX_END_NAMESPACE
