#pragma once
/// \file
/// \brief The four scan orientations α ∈ {0, 90, 180, 270}° and `to_sample_frame`: a scan taken on the glass at
/// orientation α, turned losslessly into the sample's frame (docs/conventions.md), is lit from φ = α, the
/// pairing Eq. 3 expects. Shared by the devices that take the scans and the registration that aligns them.

#include <btfx/core/error.hpp>
#include <btfx/core/image.hpp>

#include <array>
#include <cmath>
#include <utility>

BTFX_BEGIN_NAMESPACE

/// The four scan orientations, in the order used everywhere in btfx.
inline constexpr std::array<double, 4> scan_orientations_deg{0.0, 90.0, 180.0, 270.0};

/// The lamp's azimuth on the glass, in the frame of docs/conventions.md (light from the top of the image).
inline constexpr double scanner_lamp_phi_deg = 90.0;

namespace detail {
/// Counter-clockwise quarter turns (y up) that bring a scan taken at `orientation_deg` into the sample frame.
inline long long sample_frame_turns(double orientation_deg) {
  const double q = (orientation_deg - scanner_lamp_phi_deg) / 90.0;
  if (!std::isfinite(q) || q != std::round(q))
    btfx::detail::fail(errc::invalid_argument, "to_sample_frame: orientation ", orientation_deg,
                       "° is not a multiple of 90°");
  return ((std::llround(q) % 4) + 4) % 4;
}
}  // namespace detail

/// The width and height of a `width` × `height` scan taken at orientation α once turned into the sample frame.
inline std::pair<index_t, index_t> sample_frame_size(index_t width, index_t height, double orientation_deg) {
  return detail::sample_frame_turns(orientation_deg) % 2 ? std::pair{height, width} : std::pair{width, height};
}

/// \brief The `w` × `h` pixels from (x0, y0) of `scan` (taken at orientation α, a multiple of 90°) turned losslessly
/// from the glass into the sample frame, where it is lit from φ = α: the turn and a cut in one pass, so a large
/// scan is copied once.
/// \throws btfx::error `errc::invalid_argument` for another orientation or a region outside the turned scan.
inline image<float> to_sample_frame(const image<float>& scan, double orientation_deg, index_t x0, index_t y0, index_t w,
                                    index_t h) {
  const long long k = detail::sample_frame_turns(orientation_deg);
  const index_t sw = scan.width(), sh = scan.height();
  const auto [tw, th] = sample_frame_size(sw, sh, orientation_deg);
  if (x0 < 0 || y0 < 0 || w < 0 || h < 0 || x0 + w > tw || y0 + h > th)
    btfx::detail::fail(errc::invalid_argument, "to_sample_frame: pixels ", w, "x", h, " from (", x0, ", ", y0,
                       ") of a ", tw, "x", th, " turned scan");
  image<float> out(w, h, scan.channels());
  for (index_t c = 0; c < scan.channels(); ++c)
    for (index_t y = y0; y < y0 + h; ++y)
      for (index_t x = x0; x < x0 + w; ++x) {
        // The inverse of (c, r) → (r, w−1−c) for one counter-clockwise turn, and so on.
        index_t ix = x, iy = y;
        if (k == 1) ix = sw - 1 - y, iy = x;
        if (k == 2) ix = sw - 1 - x, iy = sh - 1 - y;
        if (k == 3) ix = y, iy = sh - 1 - x;
        out(x - x0, y - y0, c) = scan(ix, iy, c);
      }
  return out;
}

/// \brief Rotates a scan taken at orientation α (degrees, a multiple of 90) from the glass into the sample frame,
/// losslessly: afterwards the scan is lit from φ = α.
inline image<float> to_sample_frame(const image<float>& scan, double orientation_deg) {
  const auto [w, h] = sample_frame_size(scan.width(), scan.height(), orientation_deg);
  return to_sample_frame(scan, orientation_deg, 0, 0, w, h);
}

BTFX_END_NAMESPACE
