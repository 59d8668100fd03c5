#pragma once
/// \file
/// \brief Measured directions with an O(1) lookup grid in parabolic coordinates, for the evaluator's
/// angular policies (internal).

#include <btfx/core/direction.hpp>

#include <Eigen/Core>

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <utility>
#include <vector>

BTFX_BEGIN_NAMESPACE
namespace detail {

/// Parabolic coordinates (x/(1+z), y/(1+z)) of a unit vector with z ≥ 0: the unit disk, conformal.
template <class Real>
Eigen::Matrix<Real, 2, 1> to_parabolic(const Eigen::Matrix<Real, 3, 1>& w) noexcept {
  return {w.x() / (1 + w.z()), w.y() / (1 + w.z())};
}
/// The inverse of `to_parabolic`; points outside the unit disk are pulled onto its rim (the horizon).
template <class Real>
Eigen::Matrix<Real, 3, 1> from_parabolic(Eigen::Matrix<Real, 2, 1> p) noexcept {
  const Real r2 = p.squaredNorm();
  if (r2 > 1) p /= std::sqrt(r2);
  const Real s = std::min(Real(1), r2);
  return Eigen::Matrix<Real, 3, 1>(2 * p.x(), 2 * p.y(), 1 - s) / (1 + s);
}

/// Whether w is a usable direction strictly above the horizon: finite (tested first, so no comparison
/// with NaN raises FE_INVALID) and z > 0.
inline bool above_horizon(const Eigen::Vector3d& w) noexcept {
  return std::isfinite(w.x()) && std::isfinite(w.y()) && std::isfinite(w.z()) && w.z() > 0;
}

/// `upper_unit` for a vector that is not already a unit vector above the horizon.
template <class Real>
Eigen::Matrix<Real, 3, 1> upper_unit_general(const Eigen::Matrix<Real, 3, 1>& w_in) noexcept {
  if (!std::isfinite(w_in.x()) || !std::isfinite(w_in.y()) || !std::isfinite(w_in.z())) return {0, 0, 1};
  Eigen::Matrix<Real, 3, 1> w(w_in.x(), w_in.y(), std::max(w_in.z(), Real(0)));
  const Real m = w.cwiseAbs().maxCoeff();  // scaled first: |w|² of 1e±200 would over- or underflow
  if (!(m > 0)) return {0, 0, 1};
  // A unit vector's largest |coordinate| is in [1/√3, 1], where |w|² cannot over- or underflow.
  if (m >= Real(0.5) && m <= Real(1) && std::abs(w.squaredNorm() - 1) <= 8 * std::numeric_limits<Real>::epsilon())
    return w;
  w /= m;
  return w / w.norm();
}

/// Any direction as a unit vector on or above the horizon: z < 0 is clamped to 0, non-finite or zero
/// vectors become the normal, any finite length works (no overflow). Deterministic, so a measured direction maps to the
/// same bits every time. A vector already of unit length to a few ulps (what a renderer passes) with z ≥ 0 is
/// returned as is: that skips four divisions and a square root per call, and makes the map idempotent. The test
/// for that case is small enough to inline: coordinates in [−1, 1] first, by quiet comparisons (a NaN fails them
/// without raising FE_INVALID), so |w|² cannot overflow.
template <class Real>
inline Eigen::Matrix<Real, 3, 1> upper_unit(const Eigen::Matrix<Real, 3, 1>& w) noexcept {
  const Real x = w.x(), y = w.y(), z = w.z();
  if (std::islessequal(Real(0), z) && std::islessequal(z, Real(1)) && std::islessequal(std::abs(x), Real(1)) &&
      std::islessequal(std::abs(y), Real(1)) &&
      std::abs(x * x + y * y + z * z - 1) <= 8 * std::numeric_limits<Real>::epsilon())
    return w;
  return upper_unit_general(w);
}

/// \brief The measured directions and, per cell of a grid over the parabolic disk, every direction that can
/// be among the N nearest (chord distance) of some point of the cell.
///
/// A cell keeps direction i when |c − d_i| ≤ d_N(c) + 2r, with c the cell centre, d_N(c) its N-th nearest
/// distance and r the cell's radius on the sphere: by the triangle inequality no other direction can be
/// among the N nearest of a point within r of c. So the search is exact and touches a handful of directions.
///
/// Real is the scalar of the stored directions and of a lookup, Geometry that of the grid's construction.
/// Both are template parameters, so that none of the class's Eigen arithmetic is compiled before first use.
template <class Real = float, class Geometry = double>
class direction_table {
  using vector3 = Eigen::Matrix<Real, 3, 1>;
  using point = Eigen::Matrix<Geometry, 2, 1>;
  using geometry_vector3 = Eigen::Matrix<Geometry, 3, 1>;

 public:
  static constexpr int grid = 64;

  direction_table() = default;
  direction_table(const std::vector<direction>& dirs, int n_nearest) {
    for (const auto& d : dirs) vec_.push_back(upper_unit(d.vector().template cast<Geometry>()).template cast<Real>());
    const int n = int(vec_.size()), need = std::max(1, std::min(n_nearest, n));
    offsets_.assign(size_t(grid * grid + 1), 0);
    std::vector<Real> dist(static_cast<size_t>(n)), sorted(dist.size());
    const Geometry h = Geometry(2) / grid;
    for (int cy = 0; cy < grid; ++cy)
      for (int cx = 0; cx < grid; ++cx) {
        const point pc(-1 + (cx + Geometry(0.5)) * h, -1 + (cy + Geometry(0.5)) * h);
        const geometry_vector3 c = from_parabolic(pc);
        Geometry r = 0;  // the cell's radius: corners and edge midpoints, with a margin for the curvature
        for (int i = -1; i <= 1; ++i)
          for (int j = -1; j <= 1; ++j)
            r = std::max(r, (from_parabolic<Geometry>(pc + Geometry(0.5) * h * point(i, j)) - c).norm());
        r = Geometry(1.25) * r + Geometry(1e-6);
        for (int i = 0; i < n; ++i) dist[size_t(i)] = Real((c - vec_[size_t(i)].template cast<Geometry>()).norm());
        sorted = dist;
        std::nth_element(sorted.begin(), sorted.begin() + (need - 1), sorted.end());
        const Geometry limit = Geometry(sorted[size_t(need - 1)]) + 2 * r + Geometry(1e-6);
        for (int i = 0; i < n; ++i)
          if (Geometry(dist[size_t(i)]) <= limit) cells_.push_back(i);
        offsets_[size_t(cy * grid + cx + 1)] = int(cells_.size());
      }
    if (need == 1) build_quads();
  }

  int size() const noexcept { return int(vec_.size()); }
  const vector3& at(int i) const noexcept { return vec_[size_t(i)]; }

  /// The up to N nearest measured directions to the unit vector w (z ≥ 0) by chord distance, nearest
  /// first, ties to the lower index; returns how many were found (min(N, size())). `dist` gets the chord
  /// distances, or their squares when `Squared` (a caller that needs only the order skips the square roots).
  template <int N, bool Squared = false>
  int nearest(const vector3& w, std::array<int, N>& idx, std::array<Real, N>& dist) const noexcept {
    const Real s = 1 / (1 + w.z()), px = w.x() * s, py = w.y() * s;
    const int cx = std::clamp(int((px + 1) * Real(0.5) * grid), 0, grid - 1),
              cy = std::clamp(int((py + 1) * Real(0.5) * grid), 0, grid - 1);
    const int cell = cy * grid + cx;
    if constexpr (N == 1) {  // the nearest alone: a running minimum (strictly less, so ties keep the lower index)
      if (!quads_.empty() && quads_[size_t(cell)].idx[0] >= 0) {
        const quad& q = quads_[size_t(cell)];
        int best = 0;
        Real bd = (w - q.v[0]).squaredNorm();
        for (size_t j = 1; j < 4; ++j) {  // selects, not branches: random queries would mispredict the latter
          const Real d = (w - q.v[j]).squaredNorm();
          const bool less = d < bd;
          best = less ? int(j) : best;
          bd = less ? d : bd;
        }
        idx[0] = q.idx[size_t(best)], dist[0] = Squared ? bd : std::sqrt(bd);
        return 1;
      }
    }
    const int first = offsets_[size_t(cell)], last = offsets_[size_t(cell + 1)];
    if constexpr (N == 1) {
      if (first == last) return 0;
      int best = cells_[size_t(first)];
      Real bd = (w - vec_[size_t(best)]).squaredNorm();
      for (int k = first + 1; k < last; ++k) {
        const int i = cells_[size_t(k)];
        const Real d = (w - vec_[size_t(i)]).squaredNorm();
        if (d < bd) bd = d, best = i;
      }
      idx[0] = best, dist[0] = Squared ? bd : std::sqrt(bd);
      return 1;
    }
    int found = 0;
    for (int k = first; k < last; ++k) {
      const int i = cells_[size_t(k)];
      const Real d = (w - vec_[size_t(i)]).squaredNorm();
      if (found == N && !(d < dist[size_t(N - 1)])) continue;  // candidates come in index order: ties keep the lower
      int pos = std::min(found, N - 1);
      while (pos > 0 && dist[size_t(pos - 1)] > d) {
        dist[size_t(pos)] = dist[size_t(pos - 1)], idx[size_t(pos)] = idx[size_t(pos - 1)];
        --pos;
      }
      dist[size_t(pos)] = d, idx[size_t(pos)] = i;
      found = std::min(found + 1, N);
    }
    if constexpr (!Squared)
      for (int k = 0; k < found; ++k) dist[size_t(k)] = std::sqrt(dist[size_t(k)]);
    return found;
  }

 private:
  /// A cell's up to four candidates with their vectors, the last repeated to fill four (a repeat cannot win
  /// a strict minimum): the nearest alone is then a fixed four-way minimum on one cache line, where the
  /// list's variable length would cost random queries a mispredicted branch or two (32 → 14 ns per lookup
  /// of uniformly random directions; cells of Dome I's lights: 98 % have at most four).
  struct alignas(16 * sizeof(Real)) quad {
    std::array<vector3, 4> v;
    std::array<int, 4> idx;  ///< idx[0] = −1: more than four candidates, search the list
  };
  void build_quads() {
    quads_.resize(size_t(grid * grid));
    for (int c = 0; c < grid * grid; ++c) {
      const int first = offsets_[size_t(c)], count = offsets_[size_t(c + 1)] - first;
      quad& q = quads_[size_t(c)];
      q.idx.fill(-1);
      if (count < 1 || count > 4) continue;
      for (size_t j = 0; j < 4; ++j) {
        q.idx[j] = cells_[size_t(first + std::min(int(j), count - 1))];
        q.v[j] = vec_[size_t(q.idx[j])];
      }
    }
  }

  std::vector<vector3> vec_;
  std::vector<int> offsets_, cells_;  // cell c lists cells_[offsets_[c] … offsets_[c + 1])
  std::vector<quad> quads_;           // per cell, for tables of the nearest alone
};

}  // namespace detail
BTFX_END_NAMESPACE
