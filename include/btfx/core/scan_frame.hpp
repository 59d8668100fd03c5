#pragma once
/// \file
/// \brief The four scan orientations α ∈ {0, 90, 180, 270}° and `to_sample_frame`: a scan taken on the glass at
/// orientation α, turned losslessly into the sample's frame (docs/conventions.md), is lit from φ = α, the
/// pairing Eq. 3 expects. Shared by the devices that take the scans and the registration that aligns them.

#include <btfx/core/error.hpp>
#include <btfx/core/image.hpp>

#include <array>
#include <cmath>

BTFX_BEGIN_NAMESPACE

/// The four scan orientations, in the order used everywhere in btfx.
inline constexpr std::array<double, 4> scan_orientations_deg{0.0, 90.0, 180.0, 270.0};

/// The lamp's azimuth on the glass, in the frame of docs/conventions.md (light from the top of the image).
inline constexpr double scanner_lamp_phi_deg = 90.0;

/// \brief Rotates a scan taken at orientation α (degrees, a multiple of 90) from the glass into the sample's
/// frame, losslessly: afterwards the scan is lit from φ = α.
inline image<float> to_sample_frame(const image<float>& scan, double orientation_deg) {
  const double q = (orientation_deg - scanner_lamp_phi_deg) / 90.0;  // counter-clockwise quarter turns
  if (!std::isfinite(q) || q != std::round(q))
    btfx::detail::fail(errc::invalid_argument, "to_sample_frame: orientation ", orientation_deg,
                       "° is not a multiple of 90°");
  const long long k = ((std::llround(q) % 4) + 4) % 4;
  const index_t w = scan.width(), h = scan.height();
  image<float> out(k % 2 ? h : w, k % 2 ? w : h, scan.channels());
  for (index_t y = 0; y < h; ++y)
    for (index_t x = 0; x < w; ++x) {
      // Counter-clockwise (y up) by k quarter turns, in (column, row): (c, r) → (r, w−1−c) for one turn.
      index_t ox = x, oy = y;
      if (k == 1) ox = y, oy = w - 1 - x;
      if (k == 2) ox = w - 1 - x, oy = h - 1 - y;
      if (k == 3) ox = h - 1 - y, oy = x;
      for (index_t c = 0; c < scan.channels(); ++c) out(ox, oy, c) = scan(x, y, c);
    }
  return out;
}

BTFX_END_NAMESPACE
