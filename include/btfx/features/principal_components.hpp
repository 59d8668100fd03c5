#pragma once
/// \file
/// \brief `principal_components`: the leading principal axes of a set of constraint vectors, from their
/// covariance accumulated in double — the PCA reduction shared by the search policies and by the
/// constraint vectors' optional reduction (`pca_reduced`).

#include <btfx/core/error.hpp>
#include <btfx/features/feature_params.hpp>

#include <Eigen/Core>
#include <Eigen/Eigenvalues>

#include <algorithm>
#include <cmath>

BTFX_BEGIN_NAMESPACE

/// \brief The mean and the `p` leading principal axes of a point set (rows), ordered by variance.
///
/// The basis is orthonormal (in double), so projecting centred vectors on it never lengthens a
/// difference: ‖Pᵀ(a − b)‖ ≤ ‖a − b‖, the lower bound a certified search relies on.
struct principal_components {
  Eigen::RowVectorXd mean;   ///< 1 × d: the mean of the rows
  Eigen::MatrixXd basis;     ///< d × p: leading axes first, orthonormal columns
  Eigen::VectorXd variance;  ///< p: the variance along each axis (eigenvalues of the covariance)

  index_t dimensions() const noexcept { return basis.rows(); }
  index_t components() const noexcept { return basis.cols(); }

  /// \brief Coordinates of `rows` (n × d) on the axes: (rows − mean) · basis, n × p, in double.
  template <class Derived>
  Eigen::MatrixXd project(const Eigen::MatrixBase<Derived>& rows) const {
    return (rows.template cast<double>().rowwise() - mean) * basis;
  }
};

/// \brief Fits `components` principal axes (clamped to the dimension) to the rows of `data`
/// (#points × d). The covariance is formed in double from the centred data, so a large common offset
/// does not cancel. \throws btfx::error for empty or non-finite data, or components < 1.
template <class Derived>
principal_components fit_principal_components(const Eigen::MatrixBase<Derived>& data, index_t components) {
  if (data.rows() < 1 || data.cols() < 1)
    detail::fail(errc::invalid_argument, "principal components: no data (", data.rows(), " × ", data.cols(), ")");
  if (components < 1)
    detail::fail(errc::invalid_argument, "principal components: components = ", components, " must be ≥ 1");
  if (!data.array().isFinite().all())  // not allFinite(): its m − m traps on an infinity
    detail::fail(errc::invalid_input, "principal components: a data value is not finite");
  principal_components pc;
  pc.mean = data.template cast<double>().colwise().mean();
  const Eigen::MatrixXd centred = data.template cast<double>().rowwise() - pc.mean;
  Eigen::MatrixXd cov = Eigen::MatrixXd::Zero(data.cols(), data.cols());
  cov.selfadjointView<Eigen::Lower>().rankUpdate(centred.transpose(), 1.0 / double(data.rows()));
  const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(cov);
  const index_t p = std::min<index_t>(components, data.cols());
  pc.basis = eig.eigenvectors().rightCols(p).rowwise().reverse();  // ascending eigenvalues: leading last
  pc.variance = eig.eigenvalues().tail(p).reverse().cwiseMax(0.0);
  return pc;
}

BTFX_END_NAMESPACE
