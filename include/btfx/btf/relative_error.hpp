#pragma once
/// \file
/// \brief The relative error e of Sec. 4.1, e = 100 · ‖S' − S_rec‖_F / ‖S'‖_F, computed in the compressed domain.

#include <btfx/core/finite.hpp>
#include <btfx/btf/tsvd_btf.hpp>

#include <Eigen/QR>

#include <algorithm>
#include <cmath>
#include <string>

BTFX_BEGIN_NAMESPACE

/// e and how it was obtained.
struct relative_error_result {
  double percent = 0;          ///< e (Sec. 4.1)
  double reference_norm = 0;   ///< ‖S'‖_F
  double difference_norm = 0;  ///< ‖S' − S_rec‖_F
  std::string path;            ///< "compressed-shared-U" or "compressed-QR"
};

namespace detail {
/// Frobenius norm of (A · Bᵀ) for B given texel block by texel block, accumulated in double.
template <class MatB>
double norm_of_product(const Eigen::MatrixXd& a, const MatB& b) {
  double sum = 0;
  constexpr index_t block = 4096;
  for (index_t t = 0; t < b.rows(); t += block) {
    const index_t n = std::min(block, b.rows() - t);
    sum += (a * b.middleRows(t, n).template cast<double>().transpose()).squaredNorm();
  }
  return std::sqrt(sum);
}
template <class Real>
bool same_u(const tsvd_btf<Real>& a, const tsvd_btf<Real>& b) {
  return &a.eigen_abrdfs() == &b.eigen_abrdfs() ||
         (a.eigen_abrdfs().rows() == b.eigen_abrdfs().rows() && a.eigen_abrdfs().cols() == b.eigen_abrdfs().cols() &&
          a.eigen_abrdfs() == b.eigen_abrdfs());
}
}  // namespace detail

/// \brief e between a reference and a reconstruction of the same layout, never decompressing either.
///
/// S' − S_rec = [U₁ U₂] [W₁ −W₂]ᵀ with W = VΣ. A QR of [U₁ U₂] = Q R turns the norm into that of the
/// 2k × #texels matrix R [W₁ −W₂]ᵀ, formed in double per texel block, so nothing cancels as it would in
/// ‖S₁‖² + ‖S₂‖² − 2⟨S₁, S₂⟩. With a shared U (the extrapolation output and its sample) it is
/// ‖R_U (W₁ − W₂)ᵀ‖: identical inputs give exactly 0.
template <class Real>
relative_error_result relative_error(const tsvd_btf<Real>& reference, const tsvd_btf<Real>& test) {
  if (reference.rows() != test.rows() || reference.texels() != test.texels())
    detail::fail(errc::invalid_argument, "relative_error: layouts differ (reference ", reference.rows(), " rows × ",
                 reference.width(), "x", reference.height(), " texels, test ", test.rows(), " rows × ", test.width(),
                 "x", test.height(), ")");
  if (!detail::all_finite(reference.eigen_abrdfs()) || !detail::all_finite(reference.eigen_textures()) ||
      !detail::all_finite(test.eigen_abrdfs()) || !detail::all_finite(test.eigen_textures()))
    detail::fail(errc::invalid_input, "relative_error: a BTF factor has non-finite values");
  relative_error_result r;
  const index_t k1 = reference.components(), k2 = test.components();
  if (detail::same_u(reference, test)) {
    r.path = "compressed-shared-U";
    Eigen::HouseholderQR<Eigen::MatrixXd> qr(reference.eigen_abrdfs().template cast<double>());
    const index_t m = std::min(k1, reference.rows());
    const Eigen::MatrixXd rr = qr.matrixQR().topRows(m).template triangularView<Eigen::Upper>();
    r.reference_norm = detail::norm_of_product(rr, reference.eigen_textures());
    const Eigen::MatrixXd diff =
        reference.eigen_textures().template cast<double>() - test.eigen_textures().template cast<double>();
    r.difference_norm = detail::norm_of_product(rr, diff);
  } else {
    r.path = "compressed-QR";
    Eigen::MatrixXd uu(reference.rows(), k1 + k2);
    uu << reference.eigen_abrdfs().template cast<double>(), test.eigen_abrdfs().template cast<double>();
    Eigen::HouseholderQR<Eigen::MatrixXd> qr(uu);
    const index_t m = std::min(k1 + k2, reference.rows());
    const Eigen::MatrixXd rr = qr.matrixQR().topRows(m).template triangularView<Eigen::Upper>();
    const Eigen::MatrixXd r1 = rr.leftCols(k1), r2 = rr.rightCols(k2);
    r.reference_norm = detail::norm_of_product(r1, reference.eigen_textures());
    double sum = 0;
    constexpr index_t block = 4096;
    for (index_t t = 0; t < reference.texels(); t += block) {
      const index_t n = std::min(block, reference.texels() - t);
      sum += (r1 * reference.eigen_textures().middleRows(t, n).template cast<double>().transpose() -
              r2 * test.eigen_textures().middleRows(t, n).template cast<double>().transpose())
                 .squaredNorm();
    }
    r.difference_norm = std::sqrt(sum);
  }
  if (!(r.reference_norm > 0)) {
    if (r.difference_norm == 0) return r;  // both zero: identical
    detail::fail(errc::invalid_input, "relative_error: the reference BTF is zero, so a relative error is undefined");
  }
  r.percent = 100.0 * r.difference_norm / r.reference_norm;
  return r;
}

BTFX_END_NAMESPACE
