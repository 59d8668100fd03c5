#pragma once
/// \file
/// \brief `knn_regression_extrapolator`: Eq. 6 with the K nearest sample texels instead of one, their
/// eigen-texture rows averaged with distance weights (docs/fidelity.md#k-nearest-regression).
///
/// In a TSVD the ABRDF of a texel is U · (its VΣ row), linear in the row: the weighted mean of K rows is
/// exactly the weighted mean of the K ABRDFs, with no re-compression and no spatial filtering (each output
/// texel still depends only on its own constraint vector). `knn_regression_params::residual` adds a linear
/// correction learned on the sample (`residual_model.hpp`), linear in the rows as well.

#include <btfx/extrap/pixel_extrapolator.hpp>
#include <btfx/extrap/residual_model.hpp>

#include <algorithm>
#include <cmath>
#include <vector>

BTFX_BEGIN_NAMESPACE

/// How the K nearest sample texels are combined.
struct knn_regression_params {
  index_t neighbours = 4;  ///< K (K = 1 is Eq. 6; 4 had the lowest e on the photograph set, docs/fidelity.md)
  /// Kernel width: w_r = exp(−(d_r² − d_0²) / (2 h²)) for the r-th nearest at constraint distance d_r, with
  /// h² = bandwidth² · mean_r(d_r² − d_0²). 0 keeps the nearest alone (Eq. 6), large values approach the
  /// plain mean. Relative to the neighbours' own spread, so it needs no tuning per feature scale.
  double bandwidth = 1.0;
  /// Adds the residual model learned on the sample (`residual_model.hpp`): ȳ + (c − c̄) W. Off: the weighted
  /// mean alone (K = 1 is then Eq. 6 bit for bit).
  bool residual = false;
};

namespace detail {
/// The weights of one query's K neighbours (distances ascending); they sum to 1 and are finite. The kernel is
/// invariant to the distances' scale, so they are divided by the largest first: no square can overflow.
inline void knn_weights(const double* d, index_t k, double bandwidth, std::vector<double>& w) {
  w.assign(size_t(k), 0.0);
  const double far = d[k - 1];
  double spread = 0;
  if (far > 0 && std::isfinite(far))
    for (index_t r = 0; r < k; ++r) spread += (d[r] / far) * (d[r] / far) - (d[0] / far) * (d[0] / far);
  spread /= double(k);
  const double h2 = bandwidth * bandwidth * spread;
  if (!(h2 > 1e-300) || !std::isfinite(h2)) {
    // All equally near (or bandwidth 0): the tied nearest share equally, as Eq. 6's tie rule would pick any.
    index_t ties = 1;
    while (ties < k && bandwidth > 0 && d[ties] == d[0]) ++ties;
    for (index_t r = 0; r < ties; ++r) w[size_t(r)] = 1.0 / double(ties);
    return;
  }
  double sum = 0;
  for (index_t r = 0; r < k; ++r) {
    const double excess = (d[r] / far) * (d[r] / far) - (d[0] / far) * (d[0] / far);
    sum += w[size_t(r)] = std::exp(-excess / (2 * h2));
  }
  for (double& x : w) x /= sum;  // sum ≥ 1: the nearest has weight exp(0)
}
}  // namespace detail

/// \brief K-nearest regression of eigen-texture rows: row j of Ṽ Σ is Σ_r w_r · VΣ(i_r(j)) over the K sample
/// texels nearest to C^S(j) (weights as in `knn_regression_params`). The statistics, features and tiles are
/// those of `pixel_extrapolator<Features, Search>` (Eq. 1–5); results do not depend on the thread count.
/// \tparam Search a KnnSearchPolicy (`default_search`, `kd_search`, `naive_search`)
template <class Features = features<surface_descriptor, colour>, class Search = default_search>
class knn_regression_extrapolator {
  static_assert(is_knn_search_policy_v<Search>,
                "btfx: knn_regression_extrapolator needs a KnnSearchPolicy (query_knn)");

 public:
  explicit knn_regression_extrapolator(knn_regression_params kp = {}, Search search = {})
      : kp_(kp), ex_(std::move(search)) {
    if (kp.neighbours < 1 || kp.neighbours > 4096 || !(kp.bandwidth >= 0) || !std::isfinite(kp.bandwidth))
      detail::fail(errc::invalid_argument, "knn_regression: neighbours = ", kp.neighbours,
                   " must be in [1, 4096] and bandwidth = ", kp.bandwidth, " a finite number ≥ 0");
  }

  /// \param sample the measured small sample (TSVD)
  /// \param scans four linear images of the large sample on the BTF's texel grid, lit from 0°, 90°, 180°, 270°
  template <class Real>
  extrapolation_result<Real> run(const tsvd_btf<Real>& sample, const image_set& scans,
                                 const extrapolation_params& p = {}) {
    extrapolation_result<Real> r;
    const auto& stats = ex_.prepare(sample, scans, p);
    const index_t w = stats.width, k = sample.components();
    typename tsvd_btf<Real>::matrix vs(w * stats.height, k);
    r.matches.index.resize(size_t(vs.rows()));
    r.matches.distance.resize(size_t(vs.rows()));
    const auto& rows = sample.eigen_textures();
    const auto weigh = [&](const double* d, index_t count, std::vector<double>& out) {
      detail::knn_weights(d, count, kp_.bandwidth, out);
    };
    model_ = kp_.residual ? detail::fit_residual_model(ex_.search(), ex_.sample_constraints(), rows, kp_.neighbours,
                                                       weigh, p.search)
                          : residual_model{};
    const constraint_matrix& cb = ex_.sample_constraints();
    const tile_grid grid = ex_.grid(p);
    std::vector<double> weight;
    // The model's term (c − c̄) W as products of `block` texels, zeros padding the last (detail::product_rows).
    constexpr index_t block = detail::product_rows;
    using row_major = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;  // filled by rows
    row_major mixed(block, k), diff = row_major::Zero(model_.empty() ? 0 : block, cb.cols()), low;
    constraint_matrix cs;  // the tile's C^S, for the residual model
    for (index_t g = 0; g < grid.size(); ++g) {
      const tile t = grid[g];
      const knn_result m = ex_.match_knn(scans, t, kp_.neighbours, p, model_.empty() ? nullptr : &cs);
      for (index_t j0 = 0; j0 < t.texels(); j0 += block) {
        const index_t n_block = std::min(block, t.texels() - j0);
        mixed.setZero();
        if (!model_.empty()) diff.setZero();
        for (index_t b = 0; b < n_block; ++b) {
          const index_t j = j0 + b;
          const size_t first = size_t(j * m.k);
          weigh(m.distance.data() + first, m.k, weight);
          if (!model_.empty()) diff.row(b) = cs.row(j).cast<double>();
          for (index_t n = 0; n < m.k; ++n)
            if (weight[size_t(n)] > 0) {
              const index_t i = m.index[first + size_t(n)];
              mixed.row(b) += weight[size_t(n)] * rows.row(i).template cast<double>();
              if (!model_.empty()) diff.row(b) -= weight[size_t(n)] * cb.row(i).cast<double>();
            }
        }
        if (!model_.empty()) {
          low.noalias() = diff * model_.a;
          mixed.noalias() += low * model_.b;
        }
        for (index_t b = 0; b < n_block; ++b) {
          const index_t j = j0 + b, at = t.texel_of(j, w);
          vs.row(at) = mixed.row(b).template cast<typename tsvd_btf<Real>::matrix::Scalar>();
          r.matches.index[size_t(at)] = m.index[size_t(j * m.k)];
          r.matches.distance[size_t(at)] = m.distance[size_t(j * m.k)];
        }
      }
    }
    r.alignment = stats.alignment;
    r.dimensions = stats.dimensions;
    r.stage_seconds = ex_.stage_seconds();
    r.topview = ex_.topview();
    r.btf = sample.with_eigen_textures(std::move(vs), w, stats.height);
    return r;
  }

  const knn_regression_params& params() const noexcept { return kp_; }
  /// The residual model of the last `run` (empty unless `knn_regression_params::residual`).
  const residual_model& model() const noexcept { return model_; }

 private:
  knn_regression_params kp_;
  residual_model model_;
  pixel_extrapolator<Features, Search> ex_;
};

BTFX_END_NAMESPACE
