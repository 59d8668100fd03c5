#pragma once
/// \file
/// \brief A small Delaunay triangulation (Bowyer–Watson) of measured directions in parabolic coordinates,
/// with walking point location and clamping to the hull, for the barycentric angular policy (internal).

#include <btfx/core/config.hpp>

#include <Eigen/Core>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <map>
#include <numeric>
#include <utility>
#include <vector>

BTFX_BEGIN_NAMESPACE
namespace detail {

/// Twice the signed area of (a, b, p): > 0 when p is left of a → b.
template <class Real>
Real orient2d(const Eigen::Matrix<Real, 2, 1>& a, const Eigen::Matrix<Real, 2, 1>& b,
              const Eigen::Matrix<Real, 2, 1>& p) noexcept {
  return (b.x() - a.x()) * (p.y() - a.y()) - (b.y() - a.y()) * (p.x() - a.x());
}

/// Up to three vertices with barycentric weights (≥ 0, summing to 1).
struct simplex_weights {
  std::array<int, 3> v{};
  std::array<double, 3> w{};
  int used = 0;
};

/// \brief Delaunay triangulation of ≤ a few thousand planar points (O(n²) construction, built once).
///
/// Measured samplings are rings of constant θ, i.e. many co-circular points, where the Delaunay
/// triangulation is not unique: construction runs on copies jittered by ~1e-9 (deterministic), which picks
/// one valid triangulation; every test after that uses the exact coordinates. Duplicate points are kept
/// out (the first of equal points stands for all). Collinear sets (or fewer than three points) have no
/// triangles: location then clamps to the polyline through them.
///
/// Real is a template parameter so that none of the class's Eigen arithmetic is compiled before first use.
template <class Real = double>
class planar_delaunay {
 public:
  using point_type = Eigen::Matrix<Real, 2, 1>;

  planar_delaunay() = default;
  explicit planar_delaunay(std::vector<point_type> pts) : pts_(std::move(pts)) {
    const int n = int(pts_.size());
    if (n == 0) return;
    build_triangles();
    build_adjacency();
    if (tris_.empty()) build_polyline();
    else build_grid();
  }

  const std::vector<std::array<int, 3>>& triangles() const noexcept { return tris_; }
  const std::vector<std::array<int, 2>>& hull_edges() const noexcept { return hull_; }
  const point_type& point(int i) const noexcept { return pts_[size_t(i)]; }

  /// Barycentric weights of p (finite) in the triangle containing it, found by a walk from the triangle
  /// the location grid keeps for p's cell (a step or none); outside the hull, the nearest point of the hull
  /// boundary (two vertices).
  simplex_weights locate(const point_type& p) const noexcept {
    if (pts_.empty()) return {};
    if (tris_.empty()) return clamp(p);
    std::array<Real, 3> o{};
    int e = 0;
    const int t = walk(start_[size_t(cell_of(p))], p, o, e);
    return e < 0 ? inside(t, o, p) : clamp(p);
  }

 private:
  static constexpr int grid = 64;  ///< location grid cells per side, over the points' bounding box

  /// The edge (opposite vertex i) through which p leaves triangle t, −1 when p is inside (with a
  /// tolerance, so rounding on an edge does not bounce the walk). `o` gets the three orientations: the
  /// unnormalised barycentric weights when p is inside.
  int exit_edge(int t, const point_type& p, std::array<Real, 3>& o) const noexcept {
    const auto& v = tris_[size_t(t)];
    const Real tol = -1e-12 * area_[size_t(t)];
    int worst = -1;
    Real most = tol;
    for (int i = 0; i < 3; ++i) {
      o[size_t(i)] = orient2d(pts_[size_t(v[size_t((i + 1) % 3)])], pts_[size_t(v[size_t((i + 2) % 3)])], p);
      if (o[size_t(i)] < most) most = o[size_t(i)], worst = i;
    }
    return worst;
  }
  /// The walk from triangle t towards p: the triangle containing p (e = −1, `o` its orientations), or the
  /// hull triangle through whose edge e the walk would leave the mesh.
  int walk(int t, const point_type& p, std::array<Real, 3>& o, int& e) const noexcept {
    for (std::size_t step = 0; step <= tris_.size(); ++step) {
      e = exit_edge(t, p, o);
      if (e < 0) return t;
      const int nb = neighbours_[size_t(t)][size_t(e)];
      if (nb < 0) return t;
      t = nb;
    }
    for (int u = 0; u < int(tris_.size()); ++u)  // a walk never cycles on a Delaunay mesh; be safe anyway
      if ((e = exit_edge(u, p, o)) < 0) return u;
    e = 0;
    return t;
  }
  int cell_of(const point_type& p) const noexcept {  // clamped before the conversion, which could overflow
    const Real fx = std::clamp((p.x() - lo_.x()) * scale_.x(), Real(0), Real(grid - 1)),
               fy = std::clamp((p.y() - lo_.y()) * scale_.y(), Real(0), Real(grid - 1));
    return int(fy) * grid + int(fx);
  }
  /// Per cell of a grid over the points' bounding box, the triangle a walk to the cell centre ends in.
  void build_grid() {
    lo_ = pts_[0];
    point_type hi = pts_[0];
    for (const auto& p : pts_) lo_ = lo_.cwiseMin(p), hi = hi.cwiseMax(p);
    const point_type size = (hi - lo_).cwiseMax(point_type::Constant(Real(1e-300)));
    scale_ = point_type(grid / size.x(), grid / size.y());
    start_.assign(size_t(grid * grid), 0);
    std::array<Real, 3> o{};
    int e = 0, t = 0;
    for (int cy = 0; cy < grid; ++cy)
      for (int cx = 0; cx < grid; ++cx) {  // each walk starts where the previous one ended: a step or two
        const point_type c(lo_.x() + (cx + Real(0.5)) * size.x() / grid, lo_.y() + (cy + Real(0.5)) * size.y() / grid);
        t = walk(t, c, o, e);
        start_[size_t(cy * grid + cx)] = t;
      }
  }
  /// The weights in triangle t from the orientations `exit_edge` gave (p for the clamp fallback).
  simplex_weights inside(int t, const std::array<Real, 3>& o, const point_type& p) const noexcept {
    simplex_weights r;
    const auto& v = tris_[size_t(t)];
    double sum = 0;
    for (int i = 0; i < 3; ++i) {
      r.v[size_t(i)] = v[size_t(i)];
      r.w[size_t(i)] = std::max(0.0, double(o[size_t(i)]));
      sum += r.w[size_t(i)];
    }
    if (!(sum > 0)) return clamp(p);
    for (double& w : r.w) w /= sum;
    r.used = 3;
    return r;
  }
  /// The nearest point of the boundary (hull edges, or the polyline of a degenerate set): weights on
  /// its two end points, ties to the lower edge.
  simplex_weights clamp(const point_type& p) const noexcept {
    simplex_weights r;
    r.v[0] = 0, r.w[0] = 1, r.used = 1;
    double best = 1e300;
    for (const auto& e : hull_) {
      const point_type a = pts_[size_t(e[0])], d = pts_[size_t(e[1])] - a;
      const double len2 = d.squaredNorm();
      const double s = len2 > 0 ? std::clamp((p - a).dot(d) / len2, 0.0, 1.0) : 0.0;
      const double dist = (a + s * d - p).squaredNorm();
      if (dist < best) {
        best = dist;
        r.v = {e[0], e[1], 0};
        r.w = {1 - s, s, 0};
        r.used = 2;
      }
    }
    return r;
  }

  void build_triangles() {
    const int n = int(pts_.size());
    // Jittered copies (deterministic hash) and a super-triangle far outside.
    std::vector<point_type> q(size_t(n) + 3);
    point_type lo = pts_[0], hi = pts_[0];
    for (const auto& p : pts_) lo = lo.cwiseMin(p), hi = hi.cwiseMax(p);
    const point_type mid = 0.5 * (lo + hi);
    const double extent = std::max(1e-3, (hi - lo).norm());
    for (int i = 0; i < n; ++i) {
      std::uint64_t h = std::uint64_t(i) * 0x9e3779b97f4a7c15ull + 0x632be59bd9b4e019ull;
      h ^= h >> 31, h *= 0xbf58476d1ce4e5b9ull, h ^= h >> 29;
      const double jx = double(h & 0xffff) / 65535.0 - 0.5, jy = double((h >> 16) & 0xffff) / 65535.0 - 0.5;
      q[size_t(i)] = pts_[size_t(i)] + 2e-9 * extent * point_type(jx, jy);
    }
    q[size_t(n)] = mid + 10 * extent * point_type(-10, -10);
    q[size_t(n) + 1] = mid + 10 * extent * point_type(10, -10);
    q[size_t(n) + 2] = mid + 10 * extent * point_type(0, 10);
    std::vector<std::array<int, 3>> tris{{n, n + 1, n + 2}};
    std::vector<char> is_dup(size_t(n), 0);
    for (int i = 0; i < n; ++i) {
      for (int j = 0; j < i && !is_dup[size_t(i)]; ++j)
        if (!is_dup[size_t(j)] && pts_[size_t(j)] == pts_[size_t(i)]) is_dup[size_t(i)] = 1;
      if (is_dup[size_t(i)]) continue;
      const point_type& p = q[size_t(i)];
      std::map<std::pair<int, int>, int> edges;  // cavity boundary: directed edges seen once
      std::vector<std::array<int, 3>> keep;
      for (const auto& t : tris) {
        if (in_circle(q[size_t(t[0])], q[size_t(t[1])], q[size_t(t[2])], p)) {
          for (int e = 0; e < 3; ++e) {
            const int a = t[size_t(e)], b = t[size_t((e + 1) % 3)];
            auto rev = edges.find({b, a});
            if (rev != edges.end()) edges.erase(rev);
            else edges[{a, b}] = 1;
          }
        } else {
          keep.push_back(t);
        }
      }
      for (const auto& e : edges) keep.push_back({e.first.first, e.first.second, i});
      tris.swap(keep);
    }
    for (const auto& t : tris)
      if (t[0] < n && t[1] < n && t[2] < n) {
        const double a = orient2d(pts_[size_t(t[0])], pts_[size_t(t[1])], pts_[size_t(t[2])]);
        if (a > 1e-14 * extent * extent) tris_.push_back(t), area_.push_back(a);  // drops slivers of collinear points
      }
  }
  static bool in_circle(const point_type& a, const point_type& b, const point_type& c, const point_type& p) noexcept {
    const point_type ad = a - p, bd = b - p, cd = c - p;
    const double det = ad.squaredNorm() * (bd.x() * cd.y() - cd.x() * bd.y()) -
                       bd.squaredNorm() * (ad.x() * cd.y() - cd.x() * ad.y()) +
                       cd.squaredNorm() * (ad.x() * bd.y() - bd.x() * ad.y());
    return det > 0;  // (a, b, c) counter-clockwise
  }
  void build_adjacency() {
    std::map<std::pair<int, int>, std::pair<int, int>> owner;  // directed edge → (triangle, opposite vertex slot)
    neighbours_.assign(tris_.size(), {-1, -1, -1});
    for (int t = 0; t < int(tris_.size()); ++t)
      for (int i = 0; i < 3; ++i) {
        const auto& v = tris_[size_t(t)];
        owner[{v[size_t((i + 1) % 3)], v[size_t((i + 2) % 3)]}] = {t, i};
      }
    for (const auto& [edge, slot] : owner) {
      const auto twin = owner.find({edge.second, edge.first});
      if (twin != owner.end()) neighbours_[size_t(slot.first)][size_t(slot.second)] = twin->second.first;
      else hull_.push_back({edge.first, edge.second});
    }
  }
  /// No triangles: the points are (nearly) collinear, so order them along their spread and link neighbours.
  void build_polyline() {
    const int n = int(pts_.size());
    if (n < 2) return;
    point_type axis(0, 0);  // from point 0 to the point furthest from it: along the line
    for (const auto& p : pts_)
      if ((p - pts_[0]).squaredNorm() > axis.squaredNorm()) axis = p - pts_[0];
    if (!(axis.squaredNorm() > 0)) return;  // all points equal: clamp gives vertex 0
    std::vector<int> order(static_cast<size_t>(n));
    std::iota(order.begin(), order.end(), 0);
    std::stable_sort(order.begin(), order.end(),
                     [&](int a, int b) { return pts_[size_t(a)].dot(axis) < pts_[size_t(b)].dot(axis); });
    for (int i = 0; i + 1 < n; ++i) hull_.push_back({order[size_t(i)], order[size_t(i + 1)]});
  }

  std::vector<point_type> pts_;
  std::vector<std::array<int, 3>> tris_;
  std::vector<double> area_;
  std::vector<std::array<int, 3>> neighbours_;  // across the edge opposite vertex slot i, −1 on the hull
  std::vector<int> start_;                      // per location-grid cell: where walks start
  point_type lo_{0, 0}, scale_{0, 0};           // the grid's lower corner and cells per unit
  std::vector<std::array<int, 2>> hull_;
};

}  // namespace detail
BTFX_END_NAMESPACE
