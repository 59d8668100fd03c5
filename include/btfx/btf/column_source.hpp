#pragma once
/// \file
/// \brief The ColumnSource concept: a measurement matrix S read in blocks of texel columns (ABRDFs).
///
/// Compression only needs products with S and Sᵀ, so a source never has to hold S in memory
/// (the dome simulator renders blocks on demand; a file reader could stream them).

#include <btfx/core/config.hpp>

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

#define BTFX_CHECK_COLUMN_SOURCE(S)                                                                      \
  static_assert(::btfx::is_column_source_v<S>,                                                          \
                "btfx: the type is not a ColumnSource: it needs `index_t rows() const`, `index_t cols() " \
                "const` and `void read_columns(index_t first, index_t count, Eigen::Ref<Eigen::MatrixXd> "  \
                "out) const` (docs/concepts.md#columnsource)")

/// \brief A ColumnSource over a matrix held in memory (any Eigen dense expression type).
template <class Matrix>
class matrix_source {
 public:
  explicit matrix_source(const Matrix& m) : m_(m) {}
  index_t rows() const noexcept { return m_.rows(); }
  index_t cols() const noexcept { return m_.cols(); }
  void read_columns(index_t first, index_t count, Eigen::Ref<Eigen::MatrixXd> out) const {
    out = m_.middleCols(first, count).template cast<double>();
  }

 private:
  const Matrix& m_;
};
template <class Derived>
matrix_source<Derived> make_matrix_source(const Eigen::MatrixBase<Derived>& m) {
  return matrix_source<Derived>(m.derived());
}

BTFX_END_NAMESPACE
