#pragma once
/// \file
/// \brief `svd_factors`: the result of a compression policy, S ≈ U diag(σ) Vᵀ, and its conversion to `tsvd_btf`.

#include <btfx/btf/tsvd_btf.hpp>

#include <Eigen/Core>

#include <algorithm>
#include <cmath>
#include <functional>

BTFX_BEGIN_NAMESPACE

/// `compression_params::oversampling` value that picks p = max(10, k / 2) (see `oversampling_for`).
inline constexpr index_t auto_oversampling = -1;

/// Runtime knobs shared by the compression policies.
struct compression_params {
  index_t components = 16;                             ///< k; clamped to min(rows, cols)
  index_t oversampling = auto_oversampling;            ///< p (randomized): ≥ 0, or `auto_oversampling`
  int power_iterations = 2;                            ///< q (randomized); 2 + 2q passes over the source
  index_t block_columns = 2048;                        ///< texel columns per streamed block
  std::uint64_t seed = 0x5eed;                         ///< for the random test matrix Ω (randomized)
  std::function<void(int pass, int passes)> progress;  ///< called after every pass over the source
};

/// \brief The oversampling p a randomized compression to k components uses: `p.oversampling` when set,
/// otherwise max(10, k / 2).
///
/// Why proportional to k: the expected Frobenius error of the range finder without power iterations is at
/// most √(1 + k / (p − 1)) times the optimal one (Halko, Martinsson & Tropp 2011, Thm. 10.5). A fixed p = 10
/// lets that factor grow with k (3.5 at k = 100); p = k / 2 holds it below √3 for every k, and the power
/// iterations shrink what is left. On BTF-like slowly decaying spectra this is what brings q = 2 within
/// 0.1 percentage points of the optimal error at k = 100 (docs/performance.md#compression). The cost is
/// l = 1.5 k columns instead of k + 10: GEMM time ∝ l, the QR steps ∝ l².
inline index_t oversampling_for(const compression_params& p, index_t k) noexcept {
  return p.oversampling >= 0 ? p.oversampling : std::max<index_t>(10, k / 2);
}

/// S ≈ U diag(σ) Vᵀ with orthonormal columns in U (#rows × k) and V (#cols × k), σ descending.
struct svd_factors {
  Eigen::MatrixXd u;
  Eigen::VectorXd sigma;
  Eigen::MatrixXd v;
};

namespace detail {
/// Makes the largest-magnitude entry of each U column positive (flipping V with it), so that
/// results do not depend on the sign choices of the SVD routine.
inline void normalise_signs(svd_factors& f) {
  for (index_t i = 0; i < f.u.cols(); ++i) {
    index_t arg = 0;
    double best = -1;
    for (index_t r = 0; r < f.u.rows(); ++r)
      if (std::abs(f.u(r, i)) > best) best = std::abs(f.u(r, i)), arg = r;
    if (f.u(arg, i) < 0) {
      f.u.col(i) *= -1.0;
      f.v.col(i) *= -1.0;
    }
  }
}
}  // namespace detail

/// Builds a `tsvd_btf` (U, Σ, VΣ) from factors of a measurement matrix of the given layout.
/// \tparam Storage element type of U and VΣ (`half` halves the memory; see `tsvd_btf`)
template <class Real = float, class Storage = Real>
tsvd_btf<Real, Storage> make_tsvd_btf(const svd_factors& f, angular_sampling sampling, index_t width, index_t height,
                                      index_t channels = 3, btf_metadata meta = {}) {
  using M = typename tsvd_btf<Real, Storage>::matrix;
  M vs = (f.v * f.sigma.asDiagonal()).template cast<Real>().template cast<Storage>();
  return tsvd_btf<Real, Storage>(M(f.u.template cast<Real>().template cast<Storage>()), f.sigma.template cast<Real>(),
                                 std::move(vs), std::move(sampling), width, height, channels, std::move(meta));
}

BTFX_END_NAMESPACE
