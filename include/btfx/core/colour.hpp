#pragma once
/// \file
/// \brief Linear RGB (sRGB primaries, D65) → XYZ → CIELAB L*, and the sRGB transfer curve.

#include <btfx/core/config.hpp>

#include <algorithm>
#include <cmath>

BTFX_BEGIN_NAMESPACE

/// Relative luminance Y of linear sRGB (white = 1).
inline double luminance_y(double r, double g, double b) noexcept {
  return 0.2126729 * r + 0.7151522 * g + 0.0721750 * b;
}

/// \brief CIELAB L* of linear RGB with reference white Y_n = 1 (Sec. 3.2.3).
/// Defined for every finite input: Y ≤ 0 uses the linear branch, so L* is finite (negative for Y < 0).
inline double cielab_lightness(double r, double g, double b) noexcept {
  constexpr double delta = 6.0 / 29.0;
  const double y = luminance_y(r, g, b);
  const double f = y > delta * delta * delta ? std::cbrt(y) : y / (3 * delta * delta) + 4.0 / 29.0;
  return 116.0 * f - 16.0;
}

/// sRGB transfer curve (linear → display), input clamped to [0, 1].
inline double srgb_encode(double v) noexcept {
  v = std::clamp(v, 0.0, 1.0);
  return v <= 0.0031308 ? 12.92 * v : 1.055 * std::pow(v, 1.0 / 2.4) - 0.055;
}
/// Inverse sRGB transfer curve (display → linear).
inline double srgb_decode(double v) noexcept {
  v = std::clamp(v, 0.0, 1.0);
  return v <= 0.04045 ? v / 12.92 : std::pow((v + 0.055) / 1.055, 2.4);
}

BTFX_END_NAMESPACE
