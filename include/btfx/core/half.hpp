#pragma once
/// \file
/// \brief `btfx::half`: IEEE binary16 as a storage type (Eigen's `Eigen::half`, so Eigen matrices of it
/// cast to float, vectorised where the CPU converts f16 in hardware).

#include <btfx/core/config.hpp>

#include <Eigen/Core>

#include <type_traits>

BTFX_BEGIN_NAMESPACE

/// IEEE binary16 (±65504, 11-bit significand). Storage only: compute in float.
using half = Eigen::half;

/// True for the element types a btfx container may store: float, double and `half`.
template <class T>
inline constexpr bool is_storage_scalar_v =
    std::is_same_v<T, float> || std::is_same_v<T, double> || std::is_same_v<T, half>;

BTFX_END_NAMESPACE
