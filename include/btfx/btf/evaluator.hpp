#pragma once
/// \file
/// \brief `btf_evaluator`: per-sample evaluation of a TSVD BTF for renderers, eval(u, v, ω_i, ω_o) → RGB.
///
/// Angular interpolation policies: `nearest_direction` and `knn_directions<K>` (modified Shepard weights,
/// continuous, exact at measured directions). Spatial policies: `nearest_texel` and `bilinear_texels`,
/// both wrapping. Evaluation is `noexcept`, allocation-free and thread-safe: all tables are built once in
/// the constructor. The cost per sample is about (4 + pairs · channels) · k multiply-adds: the eigen-texture
/// rows are blended first, then dotted with the blended eigen-ABRDF rows.

#include <btfx/btf/tsvd_btf.hpp>

#include <Eigen/Core>

#include <algorithm>
#include <array>
#include <cmath>
#include <vector>

BTFX_BEGIN_NAMESPACE

/// Angular policy: the measured light and view nearest to ω_i and ω_o.
struct nearest_direction {
  static constexpr int count = 1;
};
/// Angular policy: the K nearest measured lights × the K nearest views, weighted by modified Shepard
/// weights w = ((r − d) / (r · d))² with r the distance of the (K + 1)-th neighbour, so weights reach 0
/// before a neighbour leaves the set (continuous) and a measured direction reproduces its value exactly.
template <int K = 3>
struct knn_directions {
  static_assert(K >= 1 && K <= 8, "knn_directions<K>: K must be 1 … 8");
  static constexpr int count = K;
};
/// Spatial policy: the texel containing (u, v).
struct nearest_texel {};
/// Spatial policy: bilinear over the four surrounding texel centres, wrapping at the borders.
struct bilinear_texels {};

namespace detail {

/// Measured directions with a lookup grid in parabolic coordinates (x/(1+z), y/(1+z)): each cell lists the
/// measured directions nearest its centre, so a query compares against a handful instead of all.
class direction_table {
 public:
  static constexpr int grid = 48, per_cell = 12;

  direction_table() = default;
  explicit direction_table(const std::vector<direction>& dirs) {
    for (const auto& d : dirs) vec_.push_back(d.vector().cast<float>());
    const int n = int(vec_.size()), keep = std::min(per_cell, n);
    cells_.assign(size_t(grid * grid * per_cell), -1);
    std::vector<std::pair<float, int>> order(static_cast<size_t>(n));
    for (int cy = 0; cy < grid; ++cy)
      for (int cx = 0; cx < grid; ++cx) {
        const Eigen::Vector3f c = from_parabolic((float(cx) + 0.5f) / grid * 2 - 1, (float(cy) + 0.5f) / grid * 2 - 1);
        for (int i = 0; i < n; ++i) order[size_t(i)] = {-c.dot(vec_[size_t(i)]), i};
        std::partial_sort(order.begin(), order.begin() + keep, order.end());
        for (int k = 0; k < keep; ++k) cells_[size_t((cy * grid + cx) * per_cell + k)] = order[size_t(k)].second;
      }
  }

  /// The `count` nearest measured directions to unit vector w (any w: below the horizon it is clamped to
  /// it) with distances (angles, radians), nearest first; returns how many were found.
  template <int N>
  int nearest(const Eigen::Vector3f& w_in, std::array<int, N>& idx, std::array<float, N>& ang) const noexcept {
    Eigen::Vector3f w(w_in.x(), w_in.y(), std::max(w_in.z(), 0.f));
    const float len = w.norm();
    w = len > 0 ? Eigen::Vector3f(w / len) : Eigen::Vector3f(0, 0, 1);
    const float px = w.x() / (1 + w.z()), py = w.y() / (1 + w.z());
    const int cx = std::clamp(int((px + 1) * 0.5f * grid), 0, grid - 1), cy = std::clamp(int((py + 1) * 0.5f * grid), 0, grid - 1);
    int found = 0;
    for (int k = 0; k < per_cell; ++k) {
      const int i = cells_[size_t((cy * grid + cx) * per_cell + k)];
      if (i < 0) break;
      const float a = 2 * std::asin(std::min(1.f, 0.5f * (w - vec_[size_t(i)]).norm()));  // exact near 0
      int pos = std::min(found, N);
      while (pos > 0 && (ang[size_t(pos - 1)] > a || (ang[size_t(pos - 1)] == a && idx[size_t(pos - 1)] > i))) {
        if (pos < N) ang[size_t(pos)] = ang[size_t(pos - 1)], idx[size_t(pos)] = idx[size_t(pos - 1)];
        --pos;
      }
      if (pos < N) ang[size_t(pos)] = a, idx[size_t(pos)] = i;
      found = std::min(found + 1, N);
    }
    return found;
  }

 private:
  static Eigen::Vector3f from_parabolic(float x, float y) noexcept {
    const float r2 = std::min(1.f, x * x + y * y);
    return Eigen::Vector3f(2 * x, 2 * y, 1 - r2) / (1 + r2);
  }
  std::vector<Eigen::Vector3f> vec_;
  std::vector<int> cells_;
};

/// Angular weights of a policy: indices and weights summing to 1.
template <class Angular>
struct angular_weights {
  static constexpr int n = Angular::count;
  std::array<int, n> idx{};
  std::array<float, n> w{};
  int used = 0;
};

template <class Angular>
angular_weights<Angular> weigh(const direction_table& t, const Eigen::Vector3f& w) noexcept {
  angular_weights<Angular> r;
  constexpr int n = Angular::count;
  std::array<int, n + 1> idx{};
  std::array<float, n + 1> ang{};
  const int found = t.nearest<n + 1>(w, idx, ang);
  if (n == 1 || found <= 1 || ang[0] < 1e-6f) {  // nearest, or exactly on a measured direction
    r.idx[0] = idx[0];
    r.w[0] = 1;
    r.used = 1;
    return r;
  }
  const int m = std::min(found - 1, n);
  const float radius = found > n ? ang[size_t(n)] : ang[size_t(found - 1)] * 1.0001f + 1e-6f;
  float sum = 0;
  for (int k = 0; k < m; ++k) {
    const float s = std::max(0.f, radius - ang[size_t(k)]) / (radius * ang[size_t(k)]);
    r.idx[size_t(k)] = idx[size_t(k)];
    r.w[size_t(k)] = s * s;
    sum += s * s;
  }
  r.used = m;
  if (!(sum > 0)) {
    r.w[0] = 1, r.used = 1;
    return r;
  }
  for (int k = 0; k < m; ++k) r.w[size_t(k)] /= sum;
  return r;
}

}  // namespace detail

/// One evaluation request (for `eval_batch`).
struct eval_sample {
  double u = 0, v = 0;                 ///< texture coordinates, wrapping; texel x = u · width − ½
  Eigen::Vector3d wi{0, 0, 1}, wo{0, 0, 1};  ///< light and view in the local frame (z = normal)
};

/// \brief Renderer-facing evaluation of a `tsvd_btf` (kept by reference: it must outlive the evaluator).
/// \tparam Angular `nearest_direction` or `knn_directions<K>`
/// \tparam Spatial `nearest_texel` or `bilinear_texels`
template <class Real = float, class Angular = nearest_direction, class Spatial = bilinear_texels>
class btf_evaluator {
 public:
  explicit btf_evaluator(const tsvd_btf<Real>& btf)
      : btf_(&btf), lights_(btf.sampling().lights), views_(btf.sampling().views) {
    if (btf.texels() < 1 || btf.components() < 1)
      detail::fail(errc::invalid_argument, "btf_evaluator: the BTF is empty");
    if (btf.channels() > 4) detail::fail(errc::invalid_argument, "btf_evaluator: at most 4 channels, got ", btf.channels());
  }

  /// Linear RGB (first three channels; missing ones are 0) at (u, v) for light ω_i and view ω_o.
  Eigen::Array3f eval(double u, double v, const Eigen::Vector3d& wi, const Eigen::Vector3d& wo) const noexcept {
    // Spatial taps (texel, weight).
    std::array<index_t, 4> tex{};
    std::array<float, 4> tw{};
    int taps = 0;
    const index_t w = btf_->width(), h = btf_->height();
    const double fu = u - std::floor(u), fv = v - std::floor(v);  // wrap
    if constexpr (std::is_same_v<Spatial, nearest_texel>) {
      const index_t x = std::min<index_t>(w - 1, index_t(fu * double(w))), y = std::min<index_t>(h - 1, index_t(fv * double(h)));
      tex[0] = x + w * y, tw[0] = 1, taps = 1;
    } else {
      const double x = fu * double(w) - 0.5, y = fv * double(h) - 0.5;
      const double x0 = std::floor(x), y0 = std::floor(y);
      const float ax = float(x - x0), ay = float(y - y0);
      const index_t xi = wrap(index_t(x0), w), yi = wrap(index_t(y0), h);
      const index_t xj = wrap(xi + 1, w), yj = wrap(yi + 1, h);
      tex = {xi + w * yi, xj + w * yi, xi + w * yj, xj + w * yj};
      tw = {(1 - ax) * (1 - ay), ax * (1 - ay), (1 - ax) * ay, ax * ay};
      taps = 4;
    }
    const auto lw = detail::weigh<Angular>(lights_, wi.cast<float>());
    const auto vw = detail::weigh<Angular>(views_, wo.cast<float>());
    // Measurement rows and their weights for every (light, view) pair and channel.
    constexpr int max_pairs = Angular::count * Angular::count;
    std::array<const Real*, max_pairs * 4> rows{};
    std::array<float, max_pairs> pw{};
    int pairs = 0;
    const index_t nc = std::min<index_t>(btf_->channels(), 3);
    for (int a = 0; a < lw.used; ++a)
      for (int b = 0; b < vw.used; ++b, ++pairs) {
        pw[size_t(pairs)] = lw.w[size_t(a)] * vw.w[size_t(b)];
        for (index_t c = 0; c < nc; ++c)
          rows[size_t(pairs * 4 + c)] = btf_->eigen_abrdfs().row(btf_->row(c, lw.idx[size_t(a)], vw.idx[size_t(b)])).data();
      }
    std::array<const Real*, 4> vs{};
    for (int t = 0; t < taps; ++t) vs[size_t(t)] = btf_->eigen_textures().row(tex[size_t(t)]).data();
    std::array<float, 3> acc{0, 0, 0};
    const index_t k = btf_->components();
    for (index_t j = 0; j < k; ++j) {
      float blend = 0;  // VΣ row blended over the spatial taps
      for (int t = 0; t < taps; ++t) blend += tw[size_t(t)] * float(vs[size_t(t)][j]);
      for (int p = 0; p < pairs; ++p)
        for (index_t c = 0; c < nc; ++c) acc[size_t(c)] += pw[size_t(p)] * float(rows[size_t(p * 4 + c)][j]) * blend;
    }
    return {acc[0], acc[1], acc[2]};
  }

  /// `out[i] = eval(samples[i])` for n samples.
  void eval_batch(const eval_sample* samples, std::size_t n, Eigen::Array3f* out) const noexcept {
    for (std::size_t i = 0; i < n; ++i) out[i] = eval(samples[i].u, samples[i].v, samples[i].wi, samples[i].wo);
  }

  const tsvd_btf<Real>& btf() const noexcept { return *btf_; }

 private:
  static index_t wrap(index_t i, index_t n) noexcept { return ((i % n) + n) % n; }
  const tsvd_btf<Real>* btf_;
  detail::direction_table lights_, views_;
};

BTFX_END_NAMESPACE
