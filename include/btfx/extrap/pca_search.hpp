#pragma once
/// \file
/// \brief Search policy `pca_search`: nearest neighbours in a PCA-reduced space, re-ranked in the full dimension.

#include <btfx/core/parallel.hpp>
#include <btfx/extrap/detail/nanoflann_compat.hpp>
#include <btfx/extrap/search.hpp>

#include <Eigen/Eigenvalues>

#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>
#include <vector>

BTFX_BEGIN_NAMESPACE

/// Runtime knobs of `pca_search`.
struct pca_params {
  index_t components = 16;  ///< principal components kept (clamped to the dimension)
  index_t candidates = 8;   ///< nearest neighbours in the reduced space that are re-ranked in full
  bool exact = false;       ///< certify: also re-rank every point the reduced distance cannot rule out
};

/// \brief Approximate Eq. 6 for long constraint vectors (R ≥ 1): project the centred vectors on the
/// sample's leading principal components (covariance in double), find `candidates` neighbours with a
/// KD-tree there, and re-rank them by their full-dimensional distance in double (lowest index on ties).
/// Keeping all components gives the exact result up to near-ties beyond the candidate list.
///
/// With `exact`, the result is certified: a projection never lengthens a vector, so the reduced distance
/// is a lower bound of the full one, and after re-ranking a radius search in the reduced space (radius =
/// the best full distance, with a rounding margin) finds every point that could still be nearer. The
/// result then equals `naive_search` for any number of components; fewer components only cost time.
class pca_search {
 public:
  pca_search() = default;
  explicit pca_search(pca_params p) : params_(p) {}

  void build(const constraint_matrix& data) {
    if (data.rows() < 1) detail::fail(errc::invalid_argument, "pca_search: no sample constraint vectors");
    if (!data.allFinite()) detail::fail(errc::invalid_input, "pca_search: a sample constraint vector is not finite");
    if (params_.components < 1 || params_.candidates < 1)
      detail::fail(errc::invalid_argument, "pca_search: components (", params_.components, ") and candidates (",
                   params_.candidates, ") must be ≥ 1");
    data_ = &data;
    mean_ = data.cast<double>().colwise().mean();
    const Eigen::MatrixXd centred = data.cast<double>().rowwise() - mean_;
    const Eigen::MatrixXd cov = centred.transpose() * centred / double(std::max<index_t>(1, data.rows()));
    Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(cov);
    const index_t p = std::min(params_.components, data.cols());
    basis_ = eig.eigenvectors().rightCols(p).rowwise().reverse();  // leading components first
    reduced_ = (centred * basis_).cast<float>();
    cloud_.m = &reduced_;
    tree_ = std::make_unique<detail::kd_tree>(int(p), cloud_, detail::kd_tree_params(16));
    tree_->buildIndex();
  }

  /// Number of principal components kept (after the last build).
  index_t components() const noexcept { return basis_.cols(); }

  void query(const constraint_matrix& q, const search_params& sp, match_result& out) const {
    detail::check_queries(*data_, q, "pca_search");
    out.index.assign(size_t(q.rows()), 0);
    out.distance.assign(size_t(q.rows()), 0.0);
    const size_t c = size_t(std::min<index_t>(params_.candidates, data_->rows()));
    parallel_for(q.rows(), sp.threads, [&](index_t b, index_t e) {
      std::vector<std::uint32_t> idx(c);
      std::vector<float> dist(c);
      std::vector<std::pair<std::uint32_t, float>> within;
      Eigen::RowVectorXf reduced(basis_.cols());
      for (index_t j = b; j < e; ++j) {
        reduced = ((q.row(j).cast<double>() - mean_) * basis_).cast<float>();
        nanoflann::KNNResultSet<float, std::uint32_t> rs(c);
        rs.init(idx.data(), dist.data());
        detail::find_neighbours(*tree_, rs, reduced.data(), float(sp.eps));
        auto nearest = detail::make_nearest_candidate(*data_, q.row(j));
        for (size_t k = 0; k < rs.size(); ++k) nearest.consider(index_t(idx[k]));
        if (params_.exact) {
          detail::radius_search(*tree_, reduced.data(), float(nearest.squared() * (1 + 1e-4)) + 1e-30f, within);
          for (const auto& w : within) nearest.consider(index_t(w.first));
        }
        nearest.store(out, j);
      }
    });
  }

 private:
  pca_params params_;
  const constraint_matrix* data_ = nullptr;
  Eigen::RowVectorXd mean_;
  Eigen::MatrixXd basis_;  ///< d × p
  constraint_matrix reduced_;
  detail::constraint_cloud cloud_;
  std::unique_ptr<detail::kd_tree> tree_;
};

BTFX_END_NAMESPACE
