#pragma once
/// \file
/// \brief `texel_relative_error`: per texel ‖ABRDF_ref − ABRDF_test‖ / ‖ABRDF_ref‖ from the factors, never
/// decompressing either BTF (the picture of where e of Sec. 4.1 comes from).
///
/// An ABRDF is U w with w a row of VΣ. With A = [U_ref U_test] and its (k₁ + k₂)² Gram matrix G = AᵀA (double),
/// ‖U_ref w_ref − U_test w_test‖² = aᵀ G a for a = (w_ref, −w_test), and ‖U_ref w_ref‖² = w_refᵀ G₁₁ w_ref: k × k work
/// per texel instead of one per measurement row. When both share U, the difference is (w_ref − w_test)ᵀ G₁₁ (w_ref −
/// w_test), so identical inputs give exactly 0.

#include <btfx/core/finite.hpp>
#include <btfx/btf/relative_error.hpp>
#include <btfx/btf/tsvd_btf.hpp>
#include <btfx/core/image.hpp>
#include <btfx/core/parallel.hpp>

#include <Eigen/Core>

#include <algorithm>
#include <cmath>

BTFX_BEGIN_NAMESPACE

/// Largest value `texel_relative_error` reports (a texel whose reference ABRDF is 0 but whose test is not).
inline constexpr double texel_error_cap = 1e6;

/// \brief Relative error of each texel's ABRDF (a fraction: 0.1 = 10 %), as a width × height single-channel image.
///
/// Division by 0 is guarded: the denominator is at least 10⁻¹² of the mean squared reference norm (and the smallest
/// normal double), and the result is capped at `texel_error_cap`, so every value is finite.
/// \throws btfx::error `errc::invalid_argument` if the layouts differ, `errc::invalid_input` for non-finite factors.
template <class Real>
image<float> texel_relative_error(const tsvd_btf<Real>& reference, const tsvd_btf<Real>& test, unsigned threads = 0) {
  if (reference.rows() != test.rows() || reference.width() != test.width() || reference.height() != test.height())
    detail::fail(errc::invalid_argument, "texel_relative_error: layouts differ (reference ", reference.rows(),
                 " rows × ", reference.width(), "x", reference.height(), ", test ", test.rows(), " rows × ",
                 test.width(), "x", test.height(), ")");
  if (!detail::all_finite(reference.eigen_abrdfs()) || !detail::all_finite(reference.eigen_textures()) ||
      !detail::all_finite(test.eigen_abrdfs()) || !detail::all_finite(test.eigen_textures()))
    detail::fail(errc::invalid_input, "texel_relative_error: a BTF factor has non-finite values");
  const bool shared = detail::same_u(reference, test);
  const index_t k1 = reference.components(), k2 = shared ? 0 : test.components(), n = reference.texels();
  Eigen::MatrixXd a(reference.rows(), k1 + k2);
  a.leftCols(k1) = reference.eigen_abrdfs().template cast<double>();
  if (!shared) a.rightCols(k2) = test.eigen_abrdfs().template cast<double>();
  const Eigen::MatrixXd g = a.transpose() * a;
  const Eigen::MatrixXd g11 = g.topLeftCorner(k1, k1);
  Eigen::VectorXd num2(n), den2(n);
  parallel_for(n, threads, [&](index_t b, index_t e) {
    Eigen::VectorXd w(k1 + k2);
    for (index_t t = b; t < e; ++t) {
      const Eigen::VectorXd wr = reference.eigen_textures().row(t).template cast<double>().transpose();
      if (shared) {
        w = wr - test.eigen_textures().row(t).template cast<double>().transpose();
      } else {
        w.head(k1) = wr;
        w.tail(k2) = -test.eigen_textures().row(t).template cast<double>().transpose();
      }
      num2(t) = std::max(0.0, w.dot((shared ? g11 : g) * w));  // rounding can make a tiny norm² negative
      den2(t) = std::max(0.0, wr.dot(g11 * wr));
    }
  });
  const double floor = std::max(1e-12 * (n > 0 ? den2.mean() : 0.0), 2.2250738585072014e-308);
  image<float> out(reference.width(), reference.height(), 1);
  for (index_t t = 0; t < n; ++t)
    out.planes()(t, 0) = float(std::min(texel_error_cap, std::sqrt(num2(t) / std::max(den2(t), floor))));
  return out;
}

BTFX_END_NAMESPACE
