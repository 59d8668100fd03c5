#pragma once
/// \file
/// \brief The ColumnSource concept: a measurement matrix S read in blocks of texel columns (ABRDFs).
///
/// Compression only needs products with S and Sᵀ, so a source never has to hold S in memory
/// (the dome simulator renders blocks on demand; a file reader could stream them).

#include <btfx/core/config.hpp>
#include <btfx/core/error.hpp>

#include <Eigen/Core>

#include <type_traits>
#include <utility>

BTFX_BEGIN_NAMESPACE

/// \brief Requirements of a ColumnSource `S` (docs/concepts.md#columnsource):
/// - `index_t S::rows() const` — #(channel, light, view) rows;
/// - `index_t S::cols() const` — #texels;
/// - `void S::read_columns(index_t first, index_t count, Eigen::Ref<Eigen::MatrixXd> out) const` —
///   fills `out` (rows × count) with columns first … first + count − 1. Must be deterministic.
template <class S, class = void>
struct is_column_source : std::false_type {};
template <class S>
struct is_column_source<S, std::void_t<decltype(index_t(std::declval<const S&>().rows())),
                                       decltype(index_t(std::declval<const S&>().cols())),
                                       decltype(std::declval<const S&>().read_columns(
                                           index_t(0), index_t(0), std::declval<Eigen::Ref<Eigen::MatrixXd>>()))>>
    : std::true_type {};
template <class S>
inline constexpr bool is_column_source_v = is_column_source<S>::value;
#ifdef __cpp_concepts
template <class S>
concept column_source = is_column_source_v<S>;
#endif

/// \brief Share `part` (0 … parts − 1) of n texel columns: [n·part/parts, n·(part + 1)/parts), consecutive and as
/// equal as possible; the columns one process of a distributed job holds (btfx/mpi). The default is all of them.
struct texel_share {
  int part = 0, parts = 1;
  index_t first(index_t n) const noexcept { return n * part / parts; }
  index_t count(index_t n) const noexcept { return n * (part + 1) / parts - first(n); }
  bool whole() const noexcept { return parts == 1; }
  /// \throws btfx::error errc::invalid_argument naming `what` unless 0 ≤ part < parts.
  void check(const char* what) const {
    if (parts < 1 || part < 0 || part >= parts)
      detail::fail(errc::invalid_argument, what, ": texel share ", part, " of ", parts);
  }
};

/// \brief Optional ColumnSource member of a source held in memory as double:
/// `Eigen::Ref<const Eigen::MatrixXd> S::columns(index_t first, index_t count) const` — the columns where they
/// lie, without a copy. Compression then multiplies the whole matrix in one GEMM per pass (as a plain
/// in-memory implementation would) instead of copying it block by block into a buffer.
template <class S, class = void>
struct has_column_view : std::false_type {};
template <class S>
struct has_column_view<S, std::void_t<decltype(std::declval<const S&>().columns(index_t(0), index_t(0)))>>
    : std::is_same<decltype(std::declval<const S&>().columns(index_t(0), index_t(0))),
                   Eigen::Ref<const Eigen::MatrixXd>> {};
template <class S>
inline constexpr bool has_column_view_v = has_column_view<S>::value;

#define BTFX_CHECK_COLUMN_SOURCE(S)                                                                        \
  static_assert(::btfx::is_column_source_v<S>,                                                             \
                "btfx: the type is not a ColumnSource: it needs `index_t rows() const`, `index_t cols() "  \
                "const` and `void read_columns(index_t first, index_t count, Eigen::Ref<Eigen::MatrixXd> " \
                "out) const` (docs/concepts.md#columnsource)")

/// \brief A ColumnSource over a matrix held in memory (any Eigen dense expression type; kept by reference).
///
/// A column-major double matrix (`MatrixXd` or a `Map` of one) also has the zero-copy `columns` view.
template <class Matrix>
class matrix_source {
  static constexpr bool viewable = std::is_same_v<Matrix, Eigen::MatrixXd> ||
                                   std::is_same_v<Matrix, Eigen::Map<Eigen::MatrixXd>> ||
                                   std::is_same_v<Matrix, Eigen::Map<const Eigen::MatrixXd>>;

 public:
  explicit matrix_source(const Matrix& m) : m_(m) {}
  index_t rows() const noexcept { return m_.rows(); }
  index_t cols() const noexcept { return m_.cols(); }
  void read_columns(index_t first, index_t count, Eigen::Ref<Eigen::MatrixXd> out) const {
    out = m_.middleCols(first, count).template cast<double>();
  }
  /// Columns first … first + count − 1 in place (see `has_column_view`).
  template <class M = Matrix, std::enable_if_t<std::is_same_v<M, Matrix> && viewable, int> = 0>
  Eigen::Ref<const Eigen::MatrixXd> columns(index_t first, index_t count) const noexcept {
    return m_.middleCols(first, count);
  }

 private:
  const Matrix& m_;
};
template <class Derived>
matrix_source<Derived> make_matrix_source(const Eigen::MatrixBase<Derived>& m) {
  return matrix_source<Derived>(m.derived());
}

/// \brief A ColumnSource seen only through `read_columns` (its `columns` view hidden), so a matrix in memory
/// is read block by block, as a streamed source is (tests and benchmarks compare the two paths). Keeps
/// `src` by reference.
template <class Source>
class streamed_source {
 public:
  explicit streamed_source(const Source& src) : src_(src) { BTFX_CHECK_COLUMN_SOURCE(Source); }
  index_t rows() const { return src_.rows(); }
  index_t cols() const { return src_.cols(); }
  void read_columns(index_t first, index_t count, Eigen::Ref<Eigen::MatrixXd> out) const {
    src_.read_columns(first, count, out);
  }

 private:
  const Source& src_;
};
template <class Source>
streamed_source<Source> as_streamed(const Source& src) {
  return streamed_source<Source>(src);
}

/// \brief Columns [first, first + count) of a ColumnSource as a ColumnSource of `count` columns (one process's
/// share of a matrix split by texels, btfx/mpi). Keeps `src` by reference.
template <class Source>
class column_range {
 public:
  column_range(const Source& src, index_t first, index_t count) : src_(src), first_(first), count_(count) {
    BTFX_CHECK_COLUMN_SOURCE(Source);
    if (first < 0 || count < 0 || first > src.cols() - count)
      detail::fail(errc::invalid_argument, "column_range: columns [", first, ", ", first + count, ") of ", src.cols());
  }
  index_t rows() const { return src_.rows(); }
  index_t cols() const noexcept { return count_; }
  index_t first() const noexcept { return first_; }
  void read_columns(index_t first, index_t count, Eigen::Ref<Eigen::MatrixXd> out) const {
    src_.read_columns(first_ + first, count, out);
  }

 private:
  const Source& src_;
  index_t first_, count_;
};

BTFX_END_NAMESPACE
