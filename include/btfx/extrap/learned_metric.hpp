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
/// ‖(c − c') A S‖: the data and the queries are mapped by T = A S, and the inner policy searches there. T keeps
/// the leading min(d, k, `dimensions`) singular directions (16 by default): the rest carry little of the metric
/// (at R = 1 on the photograph set of docs/fidelity.md the 16th singular value is an eighth of the first or
/// less), and an exact search in more than 24 dimensions falls back to comparing every pair.
///
/// Regulariser: W = (CᵀC + λ I)⁻¹ CᵀY on centred C and Y, λ by 5-fold cross-validation on the sample
/// (`detail::cross_validated_ridge`, extrap/detail/ridge_regression.hpp); λ > 0 keeps it defined for duplicate
/// or constant features, and constraint vectors that do not vary at all leave the plain Euclidean metric.
/// Everything is serial Eigen in double: deterministic for any thread count.

#include <btfx/extrap/default_search.hpp>
#include <btfx/extrap/detail/ridge_regression.hpp>
#include <btfx/extrap/search.hpp>

#include <Eigen/SVD>

#include <algorithm>
#include <memory>
#include <utility>

BTFX_BEGIN_NAMESPACE

/// A ridge regression from constraint vectors to eigen-texture rows, and the metric it induces.
struct ridge_metric {
  Eigen::RowVectorXd mean;    ///< c̄ of the sample's constraint vectors
  Eigen::MatrixXd transform;  ///< T = A S (d × min(d, k, dimensions)); identity when the vectors do not vary
  double lambda = 0;          ///< the cross-validated λ
  double held_out_error = 0;  ///< its 5-fold mean squared error per texel, in squared row units
};

namespace detail {
/// Fits `ridge_metric` of `c` (n × d) onto `y` (n × k), rows paired, keeping at most `dimensions` directions of
/// the map (0: all); see learned_metric.hpp.
template <class = void>
ridge_metric fit_ridge_metric(const constraint_matrix& c, const Eigen::MatrixXd& y, index_t dimensions = 0) {
  const index_t d = c.cols();
  ridge_metric m;
  m.mean = c.cast<double>().colwise().mean();
  const ridge_fit fit = cross_validated_ridge(c.cast<double>().rowwise() - m.mean, y.rowwise() - y.colwise().mean());
  m.transform = Eigen::MatrixXd::Identity(d, d);  // nothing to learn from: Euclidean
  if (fit.w.size() == 0) return m;
  m.lambda = fit.lambda;
  m.held_out_error = fit.held_out_error;
  Eigen::JacobiSVD<Eigen::MatrixXd> svd(fit.w, Eigen::ComputeThinU);
  const Eigen::Index keep =
      dimensions > 0 ? std::min<Eigen::Index>(dimensions, svd.singularValues().size()) : svd.singularValues().size();
  if (keep > 0 && svd.singularValues()(0) > 0)
    m.transform = svd.matrixU().leftCols(keep) * svd.singularValues().head(keep).asDiagonal();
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
  /// \param dimensions the most directions of the learned map kept (0: all)
  template <class Rows>
  explicit learned_metric(const Rows& rows, Search inner = {}, index_t dimensions = 16)
      : rows_(std::make_shared<const Eigen::MatrixXd>(rows.template cast<double>())),
        inner_(std::move(inner)),
        dimensions_(dimensions) {
    if (dimensions < 0) detail::fail(errc::invalid_argument, "learned_metric: dimensions = ", dimensions, " < 0");
  }

  /// The index refers to `data` (see SearchPolicy in search.hpp): a temporary would leave it dangling.
  void build(const constraint_matrix&&) = delete;
  void build(const constraint_matrix& data) {
    detail::check_data(data, "learned_metric");
    if (data.rows() != rows_->rows())
      detail::fail(errc::invalid_argument, "learned_metric: ", data.rows(), " constraint vectors for ", rows_->rows(),
                   " eigen-texture rows (one per sample texel, in the same order)");
    auto s = std::make_shared<state>();
    s->metric = detail::fit_ridge_metric(data, *rows_, dimensions_);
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
  /// (c − c̄) T in double, `detail::product_rows` rows at a time: one reused buffer, not a double copy of all of c,
  /// and each row's arithmetic independent of the rows that come with it (tiles map as the whole does).
  static constraint_matrix map(const constraint_matrix& c, const ridge_metric& m) {
    constexpr index_t block = detail::product_rows;
    constraint_matrix out(c.rows(), m.transform.cols());
    Eigen::MatrixXd centred = Eigen::MatrixXd::Zero(block, c.cols()), mapped;
    for (index_t r0 = 0; r0 < c.rows(); r0 += block) {
      const index_t n = std::min(block, c.rows() - r0);
      centred.topRows(n) = c.middleRows(r0, n).cast<double>().rowwise() - m.mean;
      centred.bottomRows(block - n).setZero();
      mapped.noalias() = centred * m.transform;
      out.middleRows(r0, n) = mapped.topRows(n).template cast<float>();
    }
    return out;
  }
  constraint_matrix mapped_queries(const constraint_matrix& queries) const {
    if (!state_) detail::fail(errc::invalid_argument, "learned_metric: query before build");
    detail::check_queries(*state_->data, queries, "learned_metric");
    return map(queries, state_->metric);
  }

  std::shared_ptr<const Eigen::MatrixXd> rows_;
  Search inner_;
  index_t dimensions_;
  std::shared_ptr<const state> state_;
};

BTFX_END_NAMESPACE
