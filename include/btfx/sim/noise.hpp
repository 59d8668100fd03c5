#pragma once
/// \file
/// \brief Seeded, position-addressed noise (value noise, fBm, Worley cells): a material is the same at a
/// texel whether it is generated as part of the large sample or of its cut-out.

#include <btfx/core/random.hpp>

#include <algorithm>
#include <cmath>

BTFX_BEGIN_NAMESPACE
namespace sim {

/// Uniform [0, 1) value attached to an integer lattice point.
inline double lattice(std::uint64_t seed, long long ix, long long iy) noexcept {
  return uniform01(seed, std::uint64_t(ix) * 0x9E3779B1ull ^ (std::uint64_t(iy) << 32) ^ std::uint64_t(iy));
}

inline double smootherstep(double t) noexcept { return t * t * t * (t * (6 * t - 15) + 10); }

/// Hermite step from 0 at `e0` to 1 at `e1`, clamped.
inline double smoothstep(double e0, double e1, double x) noexcept {
  const double t = std::clamp((x - e0) / (e1 - e0), 0.0, 1.0);
  return t * t * (3 - 2 * t);
}

/// Value noise in [0, 1) with C² interpolation, lattice spacing 1.
inline double value_noise(std::uint64_t seed, double x, double y) noexcept {
  const double fx = std::floor(x), fy = std::floor(y);
  const long long ix = (long long)fx, iy = (long long)fy;
  const double tx = smootherstep(x - fx), ty = smootherstep(y - fy);
  const double a = lattice(seed, ix, iy), b = lattice(seed, ix + 1, iy);
  const double c = lattice(seed, ix, iy + 1), d = lattice(seed, ix + 1, iy + 1);
  return (a + (b - a) * tx) + ((c + (d - c) * tx) - (a + (b - a) * tx)) * ty;
}

/// Fractal sum of `octaves` value-noise layers, normalised to [0, 1).
inline double fbm(std::uint64_t seed, double x, double y, int octaves, double gain = 0.5) noexcept {
  double sum = 0, amp = 1, norm = 0, f = 1;
  for (int o = 0; o < octaves; ++o) {
    sum += amp * value_noise(hash_combine(seed, std::uint64_t(o)), x * f, y * f);
    norm += amp;
    amp *= gain;
    f *= 2;
  }
  return sum / norm;
}

/// Distances to the nearest and second-nearest feature point of a jittered grid (cell size 1).
struct worley_result {
  double f1, f2;
  long long cell_x, cell_y;  ///< the nearest point's cell (an id for per-cell attributes)
};
inline worley_result worley(std::uint64_t seed, double x, double y) noexcept {
  const long long cx = (long long)std::floor(x), cy = (long long)std::floor(y);
  worley_result r{1e9, 1e9, cx, cy};
  for (long long j = cy - 1; j <= cy + 1; ++j)
    for (long long i = cx - 1; i <= cx + 1; ++i) {
      const double px = double(i) + lattice(seed, i, j), py = double(j) + lattice(hash_combine(seed, 1), i, j);
      const double d = std::hypot(px - x, py - y);
      if (d < r.f1) {
        r.f2 = r.f1;
        r.f1 = d;
        r.cell_x = i;
        r.cell_y = j;
      } else if (d < r.f2) {
        r.f2 = d;
      }
    }
  return r;
}

}  // namespace sim
BTFX_END_NAMESPACE
