#pragma once
/// \file
/// \brief The relative error e of Sec. 4.1 for non-linearly encoded BTFs (FMF with the dynamic-range flag,
/// DFMF with a colour model other than RGB): both matrices decoded texel block by texel block and compared,
/// never held whole. Linear pairs use the compressed-domain `relative_error` instead.

#include <btfx/core/finite.hpp>
#include <btfx/btf/column_source.hpp>
#include <btfx/btf/dfmf_btf.hpp>
#include <btfx/btf/relative_error.hpp>

#include <algorithm>
#include <cmath>

BTFX_BEGIN_NAMESPACE

/// \brief e = 100 · ‖S' − S_rec‖_F / ‖S'‖_F between two ColumnSources of linear values with the same layout,
/// streamed in blocks of texel columns (sums in double). Working memory is two rows × block matrices with
/// the block sized to about 2^23 values each (`block_columns` caps it); path "decoded-stream".
/// \throws btfx::error errc::invalid_argument for different layouts, errc::invalid_input for non-finite values
///         or a zero reference with a non-zero difference.
template <class RefSource, class TestSource>
relative_error_result decoded_relative_error(const RefSource& reference, const TestSource& test,
                                             index_t block_columns = 1024) {
  BTFX_CHECK_COLUMN_SOURCE(RefSource);
  BTFX_CHECK_COLUMN_SOURCE(TestSource);
  if (reference.rows() != test.rows() || reference.cols() != test.cols())
    detail::fail(errc::invalid_argument, "relative_error: layouts differ (reference ", reference.rows(), " rows × ",
                 reference.cols(), " texels, test ", test.rows(), " rows × ", test.cols(), " texels)");
  if (block_columns < 1)
    detail::fail(errc::invalid_argument, "relative_error: block_columns = ", block_columns, " must be ≥ 1");
  const index_t rows = reference.rows(), cols = reference.cols();
  const index_t block =
      std::max<index_t>(1, std::min({block_columns, cols, (index_t(1) << 23) / std::max<index_t>(rows, 1)}));
  Eigen::MatrixXd a(rows, block), b(rows, block);
  double ref2 = 0, diff2 = 0;
  for (index_t c0 = 0; c0 < cols; c0 += block) {
    const index_t n = std::min(block, cols - c0);
    reference.read_columns(c0, n, a.leftCols(n));
    test.read_columns(c0, n, b.leftCols(n));
    if (!detail::all_finite(a.leftCols(n)) || !detail::all_finite(b.leftCols(n)))
      detail::fail(errc::invalid_input, "relative_error: texels ", c0, "…", c0 + n - 1, " decode to non-finite values");
    ref2 += a.leftCols(n).squaredNorm();
    diff2 += (a.leftCols(n) - b.leftCols(n)).squaredNorm();
  }
  relative_error_result r;
  r.path = "decoded-stream";
  r.reference_norm = std::sqrt(ref2);
  r.difference_norm = std::sqrt(diff2);
  if (!(r.reference_norm > 0)) {
    if (r.difference_norm == 0) return r;
    detail::fail(errc::invalid_input, "relative_error: the reference BTF is zero, so a relative error is undefined");
  }
  r.percent = 100.0 * r.difference_norm / r.reference_norm;
  return r;
}

/// \brief e between two DFMF BTFs. Both RGB with the same layout: in the compressed domain, channel by
/// channel (‖·‖² summed over channels; path "compressed-per-channel"); otherwise decoded as a stream.
template <class Real>
relative_error_result relative_error(const dfmf_btf<Real>& reference, const dfmf_btf<Real>& test) {
  if (reference.colour().model != colour_model::rgb || test.colour().model != colour_model::rgb ||
      reference.channels() != test.channels())
    return decoded_relative_error(dfmf_column_source<Real>(reference), dfmf_column_source<Real>(test));
  double ref2 = 0, diff2 = 0;
  for (index_t c = 0; c < reference.channels(); ++c) {
    const auto e = relative_error(reference.channel(c), test.channel(c));
    ref2 += e.reference_norm * e.reference_norm;
    diff2 += e.difference_norm * e.difference_norm;
  }
  relative_error_result r;
  r.path = "compressed-per-channel";
  r.reference_norm = std::sqrt(ref2);
  r.difference_norm = std::sqrt(diff2);
  if (r.reference_norm > 0) r.percent = 100.0 * r.difference_norm / r.reference_norm;
  return r;
}

/// \brief e between a TSVD and a DFMF BTF (either order), always as a decoded stream.
template <class Real>
relative_error_result relative_error(const tsvd_btf<Real>& reference, const dfmf_btf<Real>& test) {
  return decoded_relative_error(tsvd_linear_source<Real>(reference), dfmf_column_source<Real>(test));
}
template <class Real>
relative_error_result relative_error(const dfmf_btf<Real>& reference, const tsvd_btf<Real>& test) {
  return decoded_relative_error(dfmf_column_source<Real>(reference), tsvd_linear_source<Real>(test));
}

/// \brief e between two TSVD BTFs whatever their encoding: `relative_error` in the compressed domain when
/// both are linear, a decoded stream when either has the FMF12 dynamic-range flag.
template <class Real>
relative_error_result relative_error_any(const tsvd_btf<Real>& reference, const tsvd_btf<Real>& test) {
  if (!reference.metadata().dynamic_range_log && !test.metadata().dynamic_range_log)
    return relative_error(reference, test);
  return decoded_relative_error(tsvd_linear_source<Real>(reference), tsvd_linear_source<Real>(test));
}
/// \brief e between BTFs of which one or both are DFMF: `relative_error` (it picks the path), so that code holding
/// either kind calls one name.
template <class Real>
relative_error_result relative_error_any(const dfmf_btf<Real>& reference, const dfmf_btf<Real>& test) {
  return relative_error(reference, test);
}
template <class Real>
relative_error_result relative_error_any(const tsvd_btf<Real>& reference, const dfmf_btf<Real>& test) {
  return relative_error(reference, test);
}
template <class Real>
relative_error_result relative_error_any(const dfmf_btf<Real>& reference, const tsvd_btf<Real>& test) {
  return relative_error(reference, test);
}

BTFX_END_NAMESPACE
