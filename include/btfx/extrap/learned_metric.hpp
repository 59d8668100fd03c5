#pragma once
/// \file
/// \brief `learned_metric<Search>`: Eq. 6 in a metric learned on the sample itself — a ridge regression from the
/// sample's constraint vectors C^B(i) to its own eigen-texture rows VΣ(i), fitted once per job, and any
/// SearchPolicy matching in the regression's output space (docs/fidelity.md#learned-metric).
///
/// The constraint vectors of Eq. 5 weigh every dimension alike, though some say much more about a texel's ABRDF
/// than others. The regression ŷ = (c − c̄) W predicts a row from a constraint vector; distances between
/// predictions, ‖(c − c')W‖, are ABRDF distances as far as the constraints can tell them (U is orthonormal),
/// so nearest in that space is nearest in predicted appearance. With W = A S Bᵀ (thin SVD) that distance is
/// ‖(c − c') A S‖: the data and the queries are mapped by T = A S, min(d, k) dimensions, and the inner policy
/// searches there.
///
/// Regulariser: W = (CᵀC + λ I)⁻¹ CᵀY on centred C and Y, λ chosen from a fixed grid (multiples of the mean
/// eigenvalue of CᵀC / n) by 5-fold cross-validation on the sample (texel i in fold i mod 5), lowest held-out
/// squared error, ties to the larger λ. The eigen-decomposition of CᵀC makes every λ a diagonal solve, and
/// λ > 0 keeps it defined for duplicate or constant features; constraint vectors that do not vary at all
/// leave the plain Euclidean metric. Everything is serial Eigen in double: deterministic for any thread count.

#include <btfx/extrap/default_search.hpp>
#include <btfx/extrap/search.hpp>

#include <Eigen/Eigenvalues>
#include <Eigen/SVD>

#include <array>
#include <cmath>
#include <limits>
#include <memory>
#include <utility>

BTFX_BEGIN_NAMESPACE

/// A ridge regression from constraint vectors to eigen-texture rows, and the metric it induces.
struct ridge_metric {
  Eigen::RowVectorXd mean;    ///< c̄ of the sample's constraint vectors
  Eigen::MatrixXd transform;  ///< T = A S (d × min(d, k)); identity when the vectors do not vary
  double lambda = 0;          ///< the cross-validated λ
  double held_out_error = 0;  ///< its 5-fold mean squared error per texel, in squared row units
};

namespace detail {
/// Fits `ridge_metric` of `c` (n × d) onto `y` (n × k), rows paired; see learned_metric.hpp.
template <class = void>
ridge_metric fit_ridge_metric(const constraint_matrix& c, const Eigen::MatrixXd& y) {
  const index_t n = c.rows(), d = c.cols();
  ridge_metric m;
  m.mean = c.cast<double>().colwise().mean();
  const Eigen::MatrixXd x = c.cast<double>().rowwise() - m.mean;
  const Eigen::MatrixXd yc = y.rowwise() - y.colwise().mean();
  const Eigen::MatrixXd g = x.transpose() * x;
  const double scale = g.trace() / double(std::max<index_t>(1, d));
  if (!(scale > 0) || !std::isfinite(scale) || n < 10) {  // nothing to learn from: Euclidean
    m.transform = Eigen::MatrixXd::Identity(d, d);
    return m;
  }
  constexpr int folds = 5;
  constexpr std::array<double, 8> grid = {1e-4, 1e-3, 1e-2, 3e-2, 1e-1, 3e-1, 1.0, 10.0};
  // Per fold: the Gram and cross products of the training rows (all minus the held-out fold).
  std::array<Eigen::MatrixXd, folds> gf, xy;
  std::array<std::vector<index_t>, folds> held;
  for (index_t i = 0; i < n; ++i) held[size_t(i % folds)].push_back(i);
  const Eigen::MatrixXd xty = x.transpose() * yc;
  // W = (G + λI)⁻¹ B from G = Q diag(e) Qᵀ and qb = Qᵀ B, e clipped at 0 (G is a Gram matrix): one
  // decomposition serves every λ.
  using eigen_solver = Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>;
  const auto ridge_solve = [](const eigen_solver& es, const Eigen::MatrixXd& qb, double lambda) -> Eigen::MatrixXd {
    const Eigen::VectorXd inv = (es.eigenvalues().array().max(0.0) + lambda).inverse();
    return es.eigenvectors() * (inv.asDiagonal() * qb);
  };
  double best = std::numeric_limits<double>::max();
  std::array<double, grid.size()> error{};
  for (int f = 0; f < folds; ++f) {
    Eigen::MatrixXd xh(index_t(held[size_t(f)].size()), d), yh(index_t(held[size_t(f)].size()), yc.cols());
    for (index_t r = 0; r < xh.rows(); ++r)
      xh.row(r) = x.row(held[size_t(f)][size_t(r)]), yh.row(r) = yc.row(held[size_t(f)][size_t(r)]);
    const Eigen::MatrixXd gt = g - xh.transpose() * xh, bt = xty - xh.transpose() * yh;
    const eigen_solver es(gt);
    const Eigen::MatrixXd qb = es.eigenvectors().transpose() * bt;
    for (size_t l = 0; l < grid.size(); ++l) error[l] += (xh * ridge_solve(es, qb, grid[l] * scale) - yh).squaredNorm();
  }
  size_t chosen = 0;
  for (size_t l = 0; l < grid.size(); ++l)
    if (error[l] <= best) best = error[l], chosen = l;  // ties to the larger λ: the smoother fit
  m.lambda = grid[chosen] * scale;
  m.held_out_error = best / double(n);
  const eigen_solver es(g);
  const Eigen::MatrixXd w = ridge_solve(es, es.eigenvectors().transpose() * xty, m.lambda);
  Eigen::JacobiSVD<Eigen::MatrixXd> svd(w, Eigen::ComputeThinU);
  m.transform = svd.matrixU() * svd.singularValues().asDiagonal();
  if (!(svd.singularValues().size() > 0 && svd.singularValues()(0) > 0)) m.transform = Eigen::MatrixXd::Identity(d, d);
  return m;
}
}  // namespace detail

/// \brief The SearchPolicy `Search` on C^B and C^S mapped by the ridge metric fitted from C^B to `rows`, the
/// sample's eigen-texture rows in C^B's texel order. Distances are reported in the learned space. A
/// KnnSearchPolicy when `Search` is one.
template <class Search = default_search>
class learned_metric {
  static_assert(is_search_policy_v<Search>, "btfx: learned_metric<Search>: Search is not a SearchPolicy");

 public:
  /// \param rows the sample's VΣ (#texels × k), copied
  template <class Rows>
  explicit learned_metric(const Rows& rows, Search inner = {})
      : rows_(std::make_shared<const Eigen::MatrixXd>(rows.template cast<double>())), inner_(std::move(inner)) {}

  /// The index refers to `data` (see SearchPolicy in search.hpp): a temporary would leave it dangling.
  void build(const constraint_matrix&&) = delete;
  void build(const constraint_matrix& data) {
    detail::check_data(data, "learned_metric");
    if (data.rows() != rows_->rows())
      detail::fail(errc::invalid_argument, "learned_metric: ", data.rows(), " constraint vectors for ", rows_->rows(),
                   " eigen-texture rows (one per sample texel, in the same order)");
    auto s = std::make_shared<state>();
    s->metric = detail::fit_ridge_metric(data, *rows_);
    s->mapped = map(data, s->metric);
    s->data = &data;
    inner_.build(s->mapped);
    state_ = std::move(s);
  }

  void query(const constraint_matrix& queries, const search_params& sp, match_result& out) const {
    inner_.query(mapped_queries(queries), sp, out);
  }
  template <class S = Search, class = std::enable_if_t<is_knn_search_policy_v<S>>>
  void query_knn(const constraint_matrix& queries, index_t k, const search_params& sp, knn_result& out) const {
    inner_.query_knn(mapped_queries(queries), k, sp, out);
  }

  /// The metric of the last `build` (λ, held-out error, the map).
  const ridge_metric& metric() const {
    if (!state_) detail::fail(errc::invalid_argument, "learned_metric: metric() before build()");
    return state_->metric;
  }

 private:
  struct state {
    ridge_metric metric;
    constraint_matrix mapped;                 // what the inner index refers to (at a fixed address)
    const constraint_matrix* data = nullptr;  // C^B, kept by reference as every policy does
  };
  static constraint_matrix map(const constraint_matrix& c, const ridge_metric& m) {
    return ((c.cast<double>().rowwise() - m.mean) * m.transform).template cast<float>();
  }
  constraint_matrix mapped_queries(const constraint_matrix& queries) const {
    if (!state_) detail::fail(errc::invalid_argument, "learned_metric: query before build");
    detail::check_queries(*state_->data, queries, "learned_metric");
    return map(queries, state_->metric);
  }

  std::shared_ptr<const Eigen::MatrixXd> rows_;
  Search inner_;
  std::shared_ptr<const state> state_;
};

BTFX_END_NAMESPACE
