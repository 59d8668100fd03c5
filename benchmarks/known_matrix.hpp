// The test matrices of the compression benchmarks (compression.cpp, mpi.cpp): S = Q1 diag(σ) Q2ᵀ with random
// orthonormal Q1, Q2 and a slowly decaying BTF-like spectrum, so the optimal rank-k error is known exactly.
#pragma once

#include <btfx/btf/svd_factors.hpp>
#include <btfx/core/random.hpp>

#include <Eigen/QR>

#include <algorithm>
#include <cmath>
#include <cstdint>

namespace bench {
using btfx::index_t;

/// Orthonormal columns: thin Q of a Gaussian matrix.
inline Eigen::MatrixXd random_orthonormal(index_t rows, index_t cols, std::uint64_t seed) {
  Eigen::MatrixXd g(rows, cols);
  for (index_t j = 0; j < cols; ++j)
    for (index_t i = 0; i < rows; ++i) g(i, j) = btfx::normal01(seed, std::uint64_t(i + rows * j));
  Eigen::HouseholderQR<Eigen::MatrixXd> qr(g);
  return qr.householderQ() * Eigen::MatrixXd::Identity(rows, cols);
}

/// A BTF-like spectrum: σ_i = (1 + i/8)^-1.2, slow decay, no gap at k.
inline Eigen::VectorXd btf_like_spectrum(index_t r) {
  Eigen::VectorXd s(r);
  for (index_t i = 0; i < r; ++i) s(i) = std::pow(1 + double(i) / 8, -1.2);
  return s;
}

struct known_matrix {
  Eigen::MatrixXd q1, q2, s;
  Eigen::VectorXd sigma;
  known_matrix(index_t rows, index_t cols, index_t rank, std::uint64_t seed)
      : q1(random_orthonormal(rows, rank, seed)),
        q2(random_orthonormal(cols, rank, seed + 1)),
        sigma(btf_like_spectrum(rank)) {
    s.noalias() = q1 * sigma.asDiagonal() * q2.transpose();
  }
  /// e = ‖S − U Σ Vᵀ‖ / ‖S‖ in percent, from k×k products (U, V orthonormal): ‖S‖² − 2 tr(Σ UᵀSV) + ‖Σ‖².
  double error_percent(const btfx::svd_factors& f) const {
    const Eigen::MatrixXd m = (f.u.transpose() * q1) * sigma.asDiagonal() * (q2.transpose() * f.v);
    const double s2 = sigma.squaredNorm();
    const double e2 = s2 - 2 * f.sigma.dot(m.diagonal()) + f.sigma.squaredNorm();
    return 100 * std::sqrt(std::max(0.0, e2) / s2);
  }
  double optimal_percent(index_t k) const {
    return 100 * std::sqrt(sigma.tail(sigma.size() - k).squaredNorm() / sigma.squaredNorm());
  }
};

}  // namespace bench
