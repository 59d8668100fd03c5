#pragma once
/// \file
/// \brief `texel_relative_error`: per texel ‖ABRDF_ref − ABRDF_test‖ / ‖ABRDF_ref‖ of two TSVD or DFMF BTFs, from
/// the factors where the encoding is linear, never decompressing either BTF whole (the picture of where e of
/// Sec. 4.1 comes from).
///
/// An ABRDF is U w with w a row of VΣ. With A = [U_ref U_test] and its (k₁ + k₂)² Gram matrix G = AᵀA (double),
/// ‖U_ref w_ref − U_test w_test‖² = aᵀ G a for a = (w_ref, −w_test), and ‖U_ref w_ref‖² = w_refᵀ G₁₁ w_ref: k × k work
/// per texel instead of one per measurement row. When both share U, the difference is (w_ref − w_test)ᵀ G₁₁ (w_ref −
/// w_test), so identical inputs give exactly 0.

#include <btfx/core/finite.hpp>
#include <btfx/btf/column_source.hpp>
#include <btfx/btf/dfmf_btf.hpp>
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

namespace detail {
/// Per texel of two BTFs: ‖ABRDF_ref − ABRDF_test‖² and ‖ABRDF_ref‖², summed over what is added (channels).
struct texel_error_terms {
  Eigen::VectorXd difference2, reference2;
  explicit texel_error_terms(index_t texels)
      : difference2(Eigen::VectorXd::Zero(texels)), reference2(Eigen::VectorXd::Zero(texels)) {}
};

template <class Ref, class Test>
void check_texel_error_layouts(const Ref& reference, const Test& test, index_t ref_rows, index_t test_rows) {
  if (ref_rows != test_rows || reference.width() != test.width() || reference.height() != test.height())
    fail(errc::invalid_argument, "texel_relative_error: layouts differ (reference ", ref_rows, " rows × ",
         reference.width(), "x", reference.height(), ", test ", test_rows, " rows × ", test.width(), "x", test.height(),
         ")");
}

/// Adds the terms of two TSVD BTFs from their factors (the file comment's Gram matrices).
template <class Real>
void add_factor_terms(const tsvd_btf<Real>& reference, const tsvd_btf<Real>& test, unsigned threads,
                      texel_error_terms& terms) {
  if (!all_finite(reference.eigen_abrdfs()) || !all_finite(reference.eigen_textures()) ||
      !all_finite(test.eigen_abrdfs()) || !all_finite(test.eigen_textures()))
    fail(errc::invalid_input, "texel_relative_error: a BTF factor has non-finite values");
  const bool shared = same_u(reference, test);
  const index_t k1 = reference.components(), k2 = shared ? 0 : test.components(), n = reference.texels();
  Eigen::MatrixXd a(reference.rows(), k1 + k2);
  a.leftCols(k1) = reference.eigen_abrdfs().template cast<double>();
  if (!shared) a.rightCols(k2) = test.eigen_abrdfs().template cast<double>();
  const Eigen::MatrixXd g = a.transpose() * a;
  const Eigen::MatrixXd g11 = g.topLeftCorner(k1, k1);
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
      terms.difference2(t) += std::max(0.0, w.dot((shared ? g11 : g) * w));  // rounding can make a tiny norm² < 0
      terms.reference2(t) += std::max(0.0, wr.dot(g11 * wr));
    }
  });
}

/// Adds the terms of two ColumnSources of decoded values (same layout), a block of texel columns at a time
/// (each of the two block matrices about 2^23 values).
template <class RefSource, class TestSource>
void add_decoded_terms(const RefSource& reference, const TestSource& test, unsigned threads, texel_error_terms& terms) {
  BTFX_CHECK_COLUMN_SOURCE(RefSource);
  BTFX_CHECK_COLUMN_SOURCE(TestSource);
  const index_t rows = reference.rows(), cols = reference.cols();
  const index_t block = std::max<index_t>(1, std::min(cols, (index_t(1) << 23) / std::max<index_t>(rows, 1)));
  Eigen::MatrixXd a(rows, block), b(rows, block);
  for (index_t c0 = 0; c0 < cols; c0 += block) {
    const index_t n = std::min(block, cols - c0);
    reference.read_columns(c0, n, a.leftCols(n));
    test.read_columns(c0, n, b.leftCols(n));
    if (!all_finite(a.leftCols(n)) || !all_finite(b.leftCols(n)))
      fail(errc::invalid_input, "texel_relative_error: texels ", c0, "…", c0 + n - 1, " decode to non-finite values");
    parallel_for(n, threads, [&](index_t first, index_t last) {
      for (index_t t = first; t < last; ++t) {
        terms.difference2(c0 + t) += (a.col(t) - b.col(t)).squaredNorm();
        terms.reference2(c0 + t) += a.col(t).squaredNorm();
      }
    });
  }
}

/// √(difference² / reference²) per texel as a `width` × `height` image, guarded and capped (see
/// `texel_relative_error`).
template <class = void>
image<float> texel_error_image(const texel_error_terms& terms, index_t width, index_t height) {
  const index_t n = terms.reference2.size();
  const double floor = std::max(1e-12 * (n > 0 ? terms.reference2.mean() : 0.0), 2.2250738585072014e-308);
  image<float> out(width, height, 1);
  for (index_t t = 0; t < n; ++t)
    out.planes()(t, 0) =
        float(std::min(texel_error_cap, std::sqrt(terms.difference2(t) / std::max(terms.reference2(t), floor))));
  return out;
}
}  // namespace detail

/// \brief Relative error of each texel's ABRDF (a fraction: 0.1 = 10 %), as a width × height single-channel image.
///
/// Division by 0 is guarded: the denominator is at least 10⁻¹² of the mean squared reference norm (and the smallest
/// normal double), and the result is capped at `texel_error_cap`, so every value is finite. Two TSVD BTFs are
/// compared from their factors, or on decoded values when either has the FMF12 dynamic-range flag (as
/// `relative_error_any`).
/// \throws btfx::error `errc::invalid_argument` if the layouts differ, `errc::invalid_input` for non-finite factors.
template <class Real>
image<float> texel_relative_error(const tsvd_btf<Real>& reference, const tsvd_btf<Real>& test, unsigned threads = 0) {
  detail::check_texel_error_layouts(reference, test, reference.rows(), test.rows());
  detail::texel_error_terms terms(reference.texels());
  if (reference.metadata().dynamic_range_log || test.metadata().dynamic_range_log)
    detail::add_decoded_terms(tsvd_linear_source<Real>(reference), tsvd_linear_source<Real>(test), threads, terms);
  else detail::add_factor_terms(reference, test, threads, terms);
  return detail::texel_error_image(terms, reference.width(), reference.height());
}

/// \brief The same for two DFMF BTFs (no conversion): both RGB with the same channels, from each channel's
/// factors, the squared norms summed over the channels; otherwise on the values decoded to linear RGB (YUV and
/// log models, as `dfmf_column_source` decodes them), a block of texels at a time.
template <class Real>
image<float> texel_relative_error(const dfmf_btf<Real>& reference, const dfmf_btf<Real>& test, unsigned threads = 0) {
  detail::check_texel_error_layouts(reference, test, reference.channels() * reference.rows(),
                                    test.channels() * test.rows());
  detail::texel_error_terms terms(reference.texels());
  if (reference.colour().model == colour_model::rgb && test.colour().model == colour_model::rgb) {
    for (index_t c = 0; c < reference.channels(); ++c)
      detail::add_factor_terms(reference.channel(c), test.channel(c), threads, terms);
  } else {
    detail::add_decoded_terms(dfmf_column_source<Real>(reference), dfmf_column_source<Real>(test), threads, terms);
  }
  return detail::texel_error_image(terms, reference.width(), reference.height());
}

/// \brief A TSVD against a DFMF BTF (either order), on the decoded linear values (`tsvd_linear_source`,
/// `dfmf_column_source`).
template <class Real>
image<float> texel_relative_error(const tsvd_btf<Real>& reference, const dfmf_btf<Real>& test, unsigned threads = 0) {
  detail::check_texel_error_layouts(reference, test, reference.rows(), test.channels() * test.rows());
  detail::texel_error_terms terms(reference.texels());
  detail::add_decoded_terms(tsvd_linear_source<Real>(reference), dfmf_column_source<Real>(test), threads, terms);
  return detail::texel_error_image(terms, reference.width(), reference.height());
}
template <class Real>
image<float> texel_relative_error(const dfmf_btf<Real>& reference, const tsvd_btf<Real>& test, unsigned threads = 0) {
  detail::check_texel_error_layouts(reference, test, reference.channels() * reference.rows(), test.rows());
  detail::texel_error_terms terms(reference.texels());
  detail::add_decoded_terms(dfmf_column_source<Real>(reference), tsvd_linear_source<Real>(test), threads, terms);
  return detail::texel_error_image(terms, reference.width(), reference.height());
}

BTFX_END_NAMESPACE
