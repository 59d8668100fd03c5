#pragma once
/// \file
/// \brief sin, cos and atan on one octant, inline, to 3 ulps (internal): what the equal-area map needs.
/// The concentric map's angles are (π/4)·(ratio of two coordinates), so |θ| ≤ π/4 and |tan| ≤ 1 always. On
/// that range short series are accurate to a few ulps, and they inline where libm's sincos and atan2 are
/// calls that save and restore the floating-point environment (13 % of a sample + pdf, measured).

#include <btfx/core/config.hpp>

#include <cmath>
#include <cstddef>

BTFX_BEGIN_NAMESPACE
namespace detail {

/// Σ a_i·y^i by Horner's rule.
template <std::size_t N>
constexpr double horner(double y, const double (&a)[N]) noexcept {
  double r = a[N - 1];
  for (std::size_t i = N - 1; i-- > 0;) r = r * y + a[i];
  return r;
}

/// sin θ and cos θ for |θ| ≤ π/4: their Taylor series to θ¹⁵ and θ¹⁶, whose first omitted terms (θ¹⁷/17!,
/// θ¹⁸/18!) are below 7e-17 and 3e-18 there.
inline void sin_cos_octant(double x, double& s, double& c) noexcept {
  // clang-format off
  static constexpr double sin_series[] = {1, -1. / 6, 1. / 120, -1. / 5040, 1. / 362880, -1. / 39916800,
                                          1. / 6227020800., -1. / 1307674368000.};  // (−1)^i / (2i + 1)!
  static constexpr double cos_series[] = {1, -1. / 2, 1. / 24, -1. / 720, 1. / 40320, -1. / 3628800,
                                          1. / 479001600., -1. / 87178291200., 1. / 20922789888000.};  // (−1)^i / (2i)!
  // clang-format on
  const double y = x * x;
  s = x * horner(y, sin_series);
  c = horner(y, cos_series);
}

/// atan t for finite |t| ≤ 1. atan t = atan c_k + atan((t − c_k)/(1 + t·c_k)) with c_k = tan(kπ/16),
/// k the nearest of 0 … 4, leaves |x| ≤ tan(π/32) < 0.0985, where the series to x¹⁵ has its first omitted
/// term x¹⁷/17 below 5e-18·x. c_k are doubles and atan c_k their own arctangents, so the identity is exact.
inline double atan_octant(double t) noexcept {
  static constexpr double c[5] = {0, 0x1.975f5e0553158p-3, 0x1.a827999fcef32p-2, 0x1.561b82ab7f99p-1, 1};
  static constexpr double atan_c[5] = {0, 0x1.921fb54442d18p-3, 0x1.921fb54442d18p-2, 0x1.2d97c7f3321d2p-1,
                                       0x1.921fb54442d18p-1};
  static constexpr double atan_series[] = {1, -1. / 3, 1. / 5, -1. / 7, 1. / 9, -1. / 11, 1. / 13, -1. / 15};
  const double a = std::abs(t);
  // tan((2k + 1)π/32): the midpoints between the c_k
  const int k =
      (a > 0.098491403357164248) + (a > 0.3033466836073424) + (a > 0.53451113595079169) + (a > 0.82067879082866035);
  const double x = (a - c[k]) / (1 + a * c[k]);
  return std::copysign(atan_c[k] + x * horner(x * x, atan_series), t);
}

}  // namespace detail
BTFX_END_NAMESPACE
