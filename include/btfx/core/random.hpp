#pragma once
/// \file
/// \brief Counter-based random numbers: a value depends only on (seed, counter), never on call order,
/// so streamed, tiled and threaded computations give identical results.

#include <btfx/core/config.hpp>

#include <cmath>
#include <cstdint>

BTFX_BEGIN_NAMESPACE

/// SplitMix64 finaliser: a well-mixed 64-bit hash.
inline constexpr std::uint64_t mix64(std::uint64_t z) noexcept {
  z += 0x9e3779b97f4a7c15ull;
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ull;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebull;
  return z ^ (z >> 31);
}
inline constexpr std::uint64_t hash_combine(std::uint64_t seed, std::uint64_t v) noexcept {
  return mix64(seed ^ mix64(v));
}

/// Uniform in (0, 1), from 53 random bits; never exactly 0 or 1.
inline double uniform01(std::uint64_t seed, std::uint64_t counter) noexcept {
  return (double(hash_combine(seed, counter) >> 11) + 0.5) * (1.0 / 9007199254740992.0);
}

/// Standard normal deviate (Box–Muller on two counter-based uniforms).
inline double normal01(std::uint64_t seed, std::uint64_t counter) noexcept {
  const double u1 = uniform01(seed, 2 * counter), u2 = uniform01(seed, 2 * counter + 1);
  return std::sqrt(-2.0 * std::log(u1)) * std::cos(6.283185307179586 * u2);
}

BTFX_END_NAMESPACE
