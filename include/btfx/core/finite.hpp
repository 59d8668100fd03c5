#pragma once
/// \file
/// \brief `detail::all_finite`: the finiteness screen every entry point runs before ordered comparisons.

#include <btfx/core/config.hpp>

#include <Eigen/Core>

BTFX_BEGIN_NAMESPACE
namespace detail {

/// True when every entry is finite, tested element by element: Eigen's allFinite() subtracts m − m, which
/// raises FE_INVALID on an infinity (a trap in the tests) before it can answer.
template <class Derived>
bool all_finite(const Eigen::DenseBase<Derived>& m) noexcept {
  return m.derived().array().isFinite().all();
}

}  // namespace detail
BTFX_END_NAMESPACE
