#pragma once
/// \file
/// \brief Ridge regression with its regulariser chosen by cross-validation (internal): what the learned metric
/// and the residual model fit on the sample.

#include <btfx/core/config.hpp>

#include <Eigen/Core>
#include <Eigen/Eigenvalues>

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <vector>

BTFX_BEGIN_NAMESPACE
namespace detail {

/// Rows per matrix product when a regression is applied: products of always this many rows (zeros pad the
/// last block) give every row the same arithmetic however many rows come with it, so tiled runs equal untiled
/// ones bit for bit. 240 is a multiple of the row blocks of Eigen's product kernels (SSE2 to AVX-512).
inline constexpr index_t product_rows = 240;

/// A fitted ridge regression ŷ = x W.
struct ridge_fit {
  Eigen::MatrixXd w;          ///< d × k; empty when there is nothing to learn (no variance or under 10 rows)
  double lambda = 0;          ///< the cross-validated λ
  double held_out_error = 0;  ///< its 5-fold mean squared error per row
};

/// \brief W = (XᵀX + λ I)⁻¹ XᵀY for rows paired in x (n × d) and y (n × k), no intercept (centre them first
/// for one). λ from {10⁻⁴, 10⁻³, 10⁻², 0.03, 0.1, 0.3, 1, 10} × trace(XᵀX)/d by 5-fold cross-validation
/// (row i in fold i mod 5), lowest held-out squared error, ties to the larger λ. One eigen-decomposition of
/// each fold's XᵀX makes every λ a diagonal solve; λ > 0 keeps it defined for duplicate or constant
/// columns. Serial Eigen in double: deterministic.
template <class = void>
ridge_fit cross_validated_ridge(const Eigen::MatrixXd& x, const Eigen::MatrixXd& y) {
  const Eigen::Index n = x.rows(), d = x.cols();
  ridge_fit r;
  const Eigen::MatrixXd g = x.transpose() * x;
  const double scale = g.trace() / double(std::max<Eigen::Index>(1, d));
  if (!(scale > 0) || !std::isfinite(scale) || n < 10) return r;
  constexpr int folds = 5;
  constexpr std::array<double, 8> grid = {1e-4, 1e-3, 1e-2, 3e-2, 1e-1, 3e-1, 1.0, 10.0};
  std::array<std::vector<Eigen::Index>, folds> held;
  for (Eigen::Index i = 0; i < n; ++i) held[size_t(i % folds)].push_back(i);
  const Eigen::MatrixXd xty = x.transpose() * y;
  // W = (G + λI)⁻¹ B from G = Q diag(e) Qᵀ and qb = Qᵀ B, e clipped at 0 (G is a Gram matrix).
  using eigen_solver = Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>;
  const auto solve = [](const eigen_solver& es, const Eigen::MatrixXd& qb, double lambda) -> Eigen::MatrixXd {
    const Eigen::VectorXd inv = (es.eigenvalues().array().max(0.0) + lambda).inverse();
    return es.eigenvectors() * (inv.asDiagonal() * qb);
  };
  std::array<double, grid.size()> error{};
  for (int f = 0; f < folds; ++f) {
    const auto& rows = held[size_t(f)];
    Eigen::MatrixXd xh(Eigen::Index(rows.size()), d), yh(Eigen::Index(rows.size()), y.cols());
    for (Eigen::Index i = 0; i < xh.rows(); ++i) xh.row(i) = x.row(rows[size_t(i)]), yh.row(i) = y.row(rows[size_t(i)]);
    const eigen_solver es(g - xh.transpose() * xh);
    const Eigen::MatrixXd qb = es.eigenvectors().transpose() * (xty - xh.transpose() * yh);
    for (size_t l = 0; l < grid.size(); ++l) error[l] += (xh * solve(es, qb, grid[l] * scale) - yh).squaredNorm();
  }
  double best = std::numeric_limits<double>::max();
  size_t chosen = 0;
  for (size_t l = 0; l < grid.size(); ++l)
    if (error[l] <= best) best = error[l], chosen = l;  // ties to the larger λ: the smoother fit
  r.lambda = grid[chosen] * scale;
  r.held_out_error = best / double(n);
  const eigen_solver es(g);
  r.w = solve(es, es.eigenvectors().transpose() * xty, r.lambda);
  return r;
}

}  // namespace detail
BTFX_END_NAMESPACE
