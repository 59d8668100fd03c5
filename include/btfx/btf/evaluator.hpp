#pragma once
/// \file
/// \brief `btf_evaluator`: per-sample evaluation of a TSVD BTF for renderers, eval(u, v, ω_i, ω_o) → RGB.
///
/// Angular interpolation policies: `nearest_direction`, `knn_directions<K>` (modified Shepard weights) and
/// `barycentric_directions` (Delaunay triangulation of the measured directions in parabolic coordinates,
/// the 3 × 3 light–view vertex pairs). Spatial policies: `nearest_texel` and `bilinear_texels`, both
/// wrapping. Evaluation is `noexcept`, allocation-free and thread-safe: every table is built once in the
/// constructor. Per sample the eigen-texture rows of the spatial taps are blended first (taps · k
/// multiply-adds), then dotted with the U rows of every (light, view, channel) (pairs · channels · k), all
/// over contiguous rows with Eigen's vectorised kernels, in chunks on the stack.

#include <btfx/btf/detail/delaunay.hpp>
#include <btfx/btf/detail/direction_table.hpp>
#include <btfx/btf/tsvd_btf.hpp>
#include <btfx/core/config.hpp>

#include <Eigen/Core>

#include <algorithm>
#include <array>
#include <cmath>
#include <type_traits>
#include <vector>
#ifdef __F16C__
#include <immintrin.h>
#endif

BTFX_BEGIN_NAMESPACE

namespace detail {
/// out[c] += Σ_p w_p · (a_p + c·stride)·b over n entries, for c < NC and the `count` rows a_p = rows[p] + offset.
/// The pairs' products accumulate in the same W lanes per channel, so each channel is reduced once, not once per
/// pair (9 pairs for barycentric lookups); the last n mod W entries run on 4-lane blocks, then one by one.
/// Fixed-size Eigen arrays: vectorised for SSE, AVX or AVX-512 alike.
template <int NC, class Real>
BTFX_NOINLINE void accumulate_pairs(const Real* const* rows, const Real* w, int count, index_t offset, index_t stride,
                                    const Real* b, index_t n, std::array<Real, 3>& out) noexcept {
  constexpr index_t W = 16;
  using lanes = Eigen::Array<Real, W, 1>;
  using quad = Eigen::Array<Real, 4, 1>;
  std::array<lanes, NC> s;
  std::array<quad, NC> q;
  for (int c = 0; c < NC; ++c) s[size_t(c)].setZero(), q[size_t(c)].setZero();
  index_t j = 0;
  for (; j + W <= n; j += W) {
    const lanes bj = Eigen::Map<const lanes>(b + j);
    for (int p = 0; p < count; ++p) {
      const lanes wb = w[p] * bj;
      const Real* a = rows[p] + offset + j;
      for (int c = 0; c < NC; ++c) s[size_t(c)] += Eigen::Map<const lanes>(a + c * stride) * wb;
    }
  }
  for (; j + 4 <= n; j += 4) {
    const quad bj = Eigen::Map<const quad>(b + j);
    for (int p = 0; p < count; ++p) {
      const quad wb = w[p] * bj;
      const Real* a = rows[p] + offset + j;
      for (int c = 0; c < NC; ++c) q[size_t(c)] += Eigen::Map<const quad>(a + c * stride) * wb;
    }
  }
  std::array<Real, NC> t;
  for (int c = 0; c < NC; ++c) t[size_t(c)] = s[size_t(c)].sum() + q[size_t(c)].sum();
  for (; j < n; ++j)
    for (int p = 0; p < count; ++p)
      for (int c = 0; c < NC; ++c) t[size_t(c)] += rows[p][offset + j + c * stride] * (w[p] * b[j]);
  for (int c = 0; c < NC; ++c) out[size_t(c)] += t[size_t(c)];
}
/// `accumulate_pairs` for nc = 1, 2 or 3 channels.
template <class Real>
inline void accumulate_pairs(index_t nc, const Real* const* rows, const Real* w, int count, index_t offset,
                             index_t stride, const Real* b, index_t n, std::array<Real, 3>& out) noexcept {
  if (nc >= 3) accumulate_pairs<3>(rows, w, count, offset, stride, b, n, out);
  else if (nc == 2) accumulate_pairs<2>(rows, w, count, offset, stride, b, n, out);
  else accumulate_pairs<1>(rows, w, count, offset, stride, b, n, out);
}

/// dst[0 … n) = src[0 … n) as Real. f16 → float uses F16C's 8-wide conversion when the compiler targets it
/// (Eigen 3.4's cast of a half expression converts one value at a time); everything else converts per value.
template <class Real, class Storage>
inline void widen(const Storage* src, index_t n, Real* dst) noexcept {
  index_t j = 0;
#ifdef __F16C__
  if constexpr (std::is_same_v<Storage, half> && std::is_same_v<Real, float>) {
    static_assert(sizeof(half) == 2, "Eigen::half is the 16 bits of a binary16");
    for (; j + 8 <= n; j += 8)
      _mm256_storeu_ps(dst + j, _mm256_cvtph_ps(_mm_loadu_si128(reinterpret_cast<const __m128i*>(src + j))));
  }
#endif
  for (; j < n; ++j) dst[j] = Real(src[j]);
}

/// Measured directions and their weights (summing to 1) chosen by an angular policy for one direction.
template <int N>
struct angular_weights {
  std::array<int, N> idx{};
  std::array<float, N> w{};
  int used = 0;
};
}  // namespace detail

/// \brief Angular policy: the measured light and view nearest to ω_i and ω_o (chord distance on the unit
/// sphere, ties to the lower index).
struct nearest_direction {
  static constexpr int count = 1;  ///< measured directions per query direction
  /// Built once from the measured directions; `weigh` is the per-sample lookup.
  class table {
   public:
    template <class = void>
    explicit table(const std::vector<direction>& dirs) : t_(dirs, 1) {}
    template <class = void>
    detail::angular_weights<1> weigh(const Eigen::Vector3d& w) const noexcept {
      detail::angular_weights<1> r;
      std::array<float, 1> dist{};  // squared: only the index is used
      t_.nearest<1, true>(detail::upper_unit(w).cast<float>(), r.idx, dist);
      r.w[0] = 1, r.used = 1;
      return r;
    }

   private:
    detail::direction_table<> t_;
  };
};

/// \brief Angular policy: the K nearest measured lights × the K nearest views, weighted by modified
/// Shepard weights w = ((r − d) / (r · d))² with d the chord distance and r that of the (K + 1)-th
/// neighbour, so weights reach 0 before a neighbour leaves the set (continuous) and a measured direction
/// reproduces its value exactly.
template <int K = 3>
struct knn_directions {
  static_assert(K >= 1 && K <= 8, "knn_directions<K>: K must be 1 … 8");
  static constexpr int count = K;
  class table {
   public:
    explicit table(const std::vector<direction>& dirs) : t_(dirs, K + 1) {}
    detail::angular_weights<K> weigh(const Eigen::Vector3d& w) const noexcept {
      detail::angular_weights<K> r;
      std::array<int, K + 1> idx{};
      std::array<float, K + 1> d{};
      const int found = t_.nearest<K + 1>(detail::upper_unit(w).cast<float>(), idx, d);
      if (K == 1 || found <= 1 || d[0] < 1e-6f) {  // nearest, or on a measured direction
        r.idx[0] = idx[0], r.w[0] = 1, r.used = 1;
        return r;
      }
      const int m = std::min(found - 1, K);
      const float radius = found > K ? d[size_t(K)] : d[size_t(found - 1)] * 1.0001f + 1e-6f;
      float sum = 0;
      for (int i = 0; i < m; ++i) {
        const float s = std::max(0.f, radius - d[size_t(i)]) / (radius * d[size_t(i)]);
        r.idx[size_t(i)] = idx[size_t(i)], r.w[size_t(i)] = s * s, sum += s * s;
      }
      r.used = m;
      if (!(sum > 0)) {  // all K at the same distance as the (K + 1)-th: fall back to the nearest
        r.w[0] = 1, r.used = 1;
        return r;
      }
      for (int i = 0; i < m; ++i) r.w[size_t(i)] /= sum;
      return r;
    }

   private:
    detail::direction_table<> t_;
  };
};

/// \brief Angular policy: barycentric weights in the Delaunay triangle (parabolic coordinates
/// x/(1+z), y/(1+z)) that contains ω; 3 lights × 3 views = 9 pairs.
///
/// Exact at measured directions, continuous everywhere (neighbouring triangles share their edge's
/// weights). Outside the hull of the measured directions (e.g. beyond Dome I's 75° ring) ω is clamped to
/// the nearest point of the hull boundary (the evaluator then fades a light below the lowest ring:
/// `btf_evaluator::grazing_fade`). The walk that finds the triangle starts at the triangle a 64 × 64 grid
/// over the directions keeps for ω's cell, so it takes a step or none.
struct barycentric_directions {
  static constexpr int count = 3;
  class table {
   public:
    template <class = void>
    explicit table(const std::vector<direction>& dirs) : mesh_(parabolic(dirs)) {
      for (const auto& d : dirs) vec_.push_back(detail::upper_unit(d.vector()).cast<float>());
    }
    template <class = void>
    detail::angular_weights<3> weigh(const Eigen::Vector3d& w_in) const noexcept {
      detail::angular_weights<3> r;
      const Eigen::Vector3d w = detail::upper_unit(w_in);
      const detail::simplex_weights s = mesh_.locate(detail::to_parabolic(w));
      // Within 1e-7 of a measured direction (one of the simplex's vertices, the nearest of them): its value,
      // bit for bit.
      const Eigen::Vector3f wf = w.cast<float>();
      int on = -1;
      float nearest = 0;
      for (int i = 0; i < s.used; ++i) {
        const int v = s.v[size_t(i)];
        const float d = (wf - vec_[size_t(v)]).squaredNorm();
        if (on < 0 || d < nearest || (d == nearest && v < on)) nearest = d, on = v;
      }
      if (on >= 0 && std::sqrt(nearest) < 1e-7f) {
        r.idx[0] = on, r.w[0] = 1, r.used = 1;
        return r;
      }
      for (int i = 0; i < s.used; ++i) r.idx[size_t(i)] = s.v[size_t(i)], r.w[size_t(i)] = float(s.w[size_t(i)]);
      r.used = s.used;
      return r;
    }
    /// The triangulation (for tests and pictures).
    const detail::planar_delaunay<>& mesh() const noexcept { return mesh_; }

   private:
    template <class = void>
    static std::vector<Eigen::Vector2d> parabolic(const std::vector<direction>& dirs) {
      std::vector<Eigen::Vector2d> p;
      for (const auto& d : dirs) p.push_back(detail::to_parabolic(detail::upper_unit(d.vector())));
      return p;
    }
    std::vector<Eigen::Vector3f> vec_;  ///< the measured directions as `direction_table` keeps them
    detail::planar_delaunay<> mesh_;
  };
};

/// Spatial policy: the texel containing (u, v).
struct nearest_texel {};
/// Spatial policy: bilinear over the four surrounding texel centres, wrapping at the borders.
struct bilinear_texels {};

/// One evaluation request (for `eval_batch`).
struct eval_sample {
  double u = 0, v = 0;                       ///< texture coordinates, wrapping; texel x = u · width − ½
  Eigen::Vector3d wi{0, 0, 1}, wo{0, 0, 1};  ///< light and view in the local frame (z = normal)
};

/// \brief Renderer-facing evaluation of a `tsvd_btf` (kept by reference: it must outlive the evaluator).
///
/// The constructor throws `errc::invalid_argument` for an empty BTF or more than 4 channels and
/// `errc::invalid_input` when U or VΣ hold a non-finite value (naming the row and component).
/// \tparam Real the BTF's computation type (float or double)
/// \tparam Angular `nearest_direction`, `knn_directions<K>` or `barycentric_directions`
/// \tparam Spatial `nearest_texel` or `bilinear_texels`
/// \tparam Storage the BTF's storage type (`Real` or `half`). With `half` the evaluator widens U to `Real`
/// once, in the constructor (rows × k values: 27 MB for Dome I at k = 100 as float), because a sample
/// reads up to 27 U rows but only 1–4 eigen-texture rows; VΣ, the part that grows with the texture, stays
/// half and its taps are widened per sample.
template <class Real = float, class Angular = nearest_direction, class Spatial = bilinear_texels, class Storage = Real>
class btf_evaluator {
  static constexpr int pairs_max = Angular::count * Angular::count;
  static constexpr index_t chunk = 128;  // components per stack chunk
  using real_map = Eigen::Map<const Eigen::Matrix<Real, Eigen::Dynamic, 1>>;

 public:
  using btf_type = tsvd_btf<Real, Storage>;

  /// The angular part of a sample, `directions(ω_i, ω_o)`: compute it once for many samples that share
  /// their light and view (a plane under a distant light and an orthographic camera). Points into the
  /// evaluator's U (valid while the evaluator lives).
  struct direction_pairs {
    std::array<const Real*, pairs_max> rows{};  ///< U row of channel 0 (widened to Real); channel c is rows[p] + c·k
    std::array<Real, pairs_max> w{};
    int count = 0;
  };

  explicit btf_evaluator(const btf_type& btf) : btf_evaluator(btf, btf.metadata().cosine_included) {}
  /// With the cosine flag given instead of read from the BTF (the channel planes of a DFMF carry no flag).
  btf_evaluator(const btf_type& btf, bool cosine_included)
      : btf_(&btf),
        lights_(btf.sampling().lights),
        views_(btf.sampling().views),
        cosine_included_(cosine_included),
        fade_below_(grazing_limit(btf, cosine_included)) {
    if (btf.texels() < 1 || btf.components() < 1)
      detail::fail(errc::invalid_argument, "btf_evaluator: the BTF is empty");
    if (btf.channels() > 4)
      detail::fail(errc::invalid_argument, "btf_evaluator: at most 4 channels, got ", btf.channels());
    // Once here, so eval() stays branch-free and its outputs finite (one pass over the factors).
    require_finite(btf.eigen_abrdfs(), "U (eigen-ABRDFs)", "measurement row");
    require_finite(btf.eigen_textures(), "VΣ (eigen-textures)", "texel");
    if constexpr (!std::is_same_v<Storage, Real>) widened_u_ = btf.eigen_abrdfs().template cast<Real>();
    Eigen::VectorXd mean = Eigen::VectorXd::Zero(btf.components());
    for (index_t t = 0; t < btf.texels(); ++t) mean += btf.eigen_textures().row(t).transpose().template cast<double>();
    mean_row_ = (mean / double(btf.texels())).template cast<Real>();
  }
  /// The BTF is kept by reference: a temporary would dangle.
  explicit btf_evaluator(const btf_type&&) = delete;

  /// The measured (light, view) pairs and weights the angular policy picks for ω_i, ω_o, times the grazing
  /// fade (see `grazing_fade`).
  direction_pairs directions(const Eigen::Vector3d& wi, const Eigen::Vector3d& wo) const noexcept {
    return angular_pairs(wi, wo, Real(grazing_fade(wi)));
  }
  /// The pairs of `directions` with their weights times `scale` (1: without the fade, for non-linear decoding).
  direction_pairs angular_pairs(const Eigen::Vector3d& wi, const Eigen::Vector3d& wo, Real scale = 1) const noexcept {
    return pairs_of(lights_.weigh(wi), views_.weigh(wo), scale);
  }
  /// \brief `angular_pairs` from lookups the caller made: `lw` = `light_table().weigh(ω_i)`, `vw` =
  /// `view_table().weigh(ω_o)`, of this or another evaluator of the same sampling (a DFMF's channel planes share
  /// them; a sampler weighs its view once for the table and the value).
  template <class LightWeights, class ViewWeights>
  direction_pairs pairs_of(const LightWeights& lw, const ViewWeights& vw, Real scale = 1) const noexcept {
    const Real fade = scale;
    direction_pairs d;
    const index_t k = btf_->components();
    const Real* u = u_data();
    for (int a = 0; a < lw.used; ++a)
      for (int b = 0; b < vw.used; ++b, ++d.count) {
        d.w[size_t(d.count)] = Real(lw.w[size_t(a)]) * Real(vw.w[size_t(b)]) * fade;
        d.rows[size_t(d.count)] = u + btf_->row(0, lw.idx[size_t(a)], vw.idx[size_t(b)]) * k;
      }
    return d;
  }

  /// \brief Linear RGB (first three channels; missing ones are 0) at (u, v) for light ω_i and view ω_o: the
  /// BTF's own quantity, i.e. ABRDF · cos θ_i when the FMF cosine flag is set (btfx's files, Bonn data), the
  /// ABRDF alone when it is clear (`eval_cos` gives f·cos either way). Non-finite inputs give the value at
  /// (0, 0) and the normal.
  Eigen::Array3f eval(double u, double v, const Eigen::Vector3d& wi, const Eigen::Vector3d& wo) const noexcept {
    return eval(directions(wi, wo), u, v);
  }

  /// `eval` with the angular part computed beforehand by `directions`.
  Eigen::Array3f eval(const direction_pairs& d, double u, double v) const noexcept {
    std::array<const Storage*, 4> tex{};
    std::array<Real, 4> tw{};
    spatial_taps(u, v, tex, tw);
    const index_t k = btf_->components(), nc = std::min<index_t>(btf_->channels(), 3);
    std::array<Real, 3> acc{0, 0, 0};
    alignas(64) Real blend[chunk];
    for (index_t j0 = 0; j0 < k; j0 += chunk) {
      const index_t n = std::min(chunk, k - j0);
      const Real* b = blend;  // the VΣ rows of the taps, blended
      Eigen::Map<Eigen::Matrix<Real, Eigen::Dynamic, 1>> bm(blend, n);
      if constexpr (std::is_same_v<Spatial, nearest_texel>) {
        if constexpr (std::is_same_v<Storage, Real>) b = tex[0] + j0;
        else detail::widen(tex[0] + j0, n, blend);
      } else if constexpr (std::is_same_v<Storage, Real>) {
        bm = tw[0] * real_map(tex[0] + j0, n) + tw[1] * real_map(tex[1] + j0, n) + tw[2] * real_map(tex[2] + j0, n) +
             tw[3] * real_map(tex[3] + j0, n);
      } else {  // widen the four taps first, so the blend runs on vectorised Real arithmetic
        alignas(64) Real taps[4][chunk];
        for (size_t t = 0; t < 4; ++t) detail::widen(tex[t] + j0, n, taps[t]);
        bm = tw[0] * real_map(taps[0], n) + tw[1] * real_map(taps[1], n) + tw[2] * real_map(taps[2], n) +
             tw[3] * real_map(taps[3], n);
      }
      detail::accumulate_pairs(nc, d.rows.data(), d.w.data(), d.count, j0, k, b, n, acc);
    }
    return {float(acc[0]), float(acc[1]), float(acc[2])};
  }

  /// \brief f·cos θ_i, the quantity a renderer integrates against incident radiance (Mitsuba's `eval`, pbrt's
  /// `f · |cos θ_i|`): `eval` as is when the BTF's values include the cosine (the FMF cosine flag,
  /// `btf_metadata::cosine_included`, set in btfx's files), `eval` · cos θ_i when the flag is clear; 0 when ω_i
  /// or ω_o is at or below the horizon (a one-sided surface: a renderer mirrors the frame for the back side).
  Eigen::Array3f eval_cos(double u, double v, const Eigen::Vector3d& wi, const Eigen::Vector3d& wo) const noexcept {
    return eval_cos(u, v, wi, wo, views_.weigh(wo));
  }
  /// `eval_cos` with the view already weighed: `vw` = `view_table().weigh(ω_o)` (what `btf_sampler` has).
  template <class ViewWeights>
  Eigen::Array3f eval_cos(double u, double v, const Eigen::Vector3d& wi, const Eigen::Vector3d& wo,
                          const ViewWeights& vw) const noexcept {
    if (!detail::above_horizon(wi) || !detail::above_horizon(wo)) return {0, 0, 0};
    const Eigen::Array3f f = eval(pairs_of(lights_.weigh(wi), vw, Real(grazing_fade(wi))), u, v);
    return cosine_included_ ? f : Eigen::Array3f(f * float(detail::upper_unit(wi).z()));
  }

  /// \brief The factor on a light below every measured light: cos θ_i / cos θ_lowest when the values include
  /// the cosine (flag set), the BTF has at least 3 lights and θ_i is lower than the lowest of them, else 1.
  ///
  /// Beyond the measured lights the policies extrapolate by clamping (the hull boundary, or the nearest
  /// lights), which keeps the measured cos θ_lowest inside the value: a lit sphere showed a bright rim and a
  /// line where the clamp began. Dividing that cosine out and multiplying the true one in keeps the ABRDF
  /// clamped and fades f·cos to 0 at the horizon, continuously (the factor is 1 at θ_lowest). Values that
  /// exclude the cosine need no fade: `eval_cos` multiplies cos θ_i in.
  double grazing_fade(const Eigen::Vector3d& wi) const noexcept {
    const double z = detail::upper_unit(wi).z();
    return z < fade_below_ ? z / fade_below_ : 1.0;
  }
  /// Whether `eval` includes cos θ_i (the BTF's cosine flag, read at construction).
  bool cosine_included() const noexcept { return cosine_included_; }

  /// The texture-mean value (the mean over texels, exact for the linear TSVD: U · column means of VΣ) for
  /// ω_i, ω_o, faded like `eval`: the sampler's proposal.
  Eigen::Array3f eval_mean(const Eigen::Vector3d& wi, const Eigen::Vector3d& wo) const noexcept {
    return eval_row(directions(wi, wo), mean_row_.data());
  }

  /// The column means of VΣ (k values).
  const Real* mean_row() const noexcept { return mean_row_.data(); }

  /// The value for an eigen-texture row given as k values of `Real` (e.g. the texture-mean row):
  /// `eval` with the spatial lookup replaced by `row`.
  Eigen::Array3f eval_row(const direction_pairs& d, const Real* row) const noexcept {
    const index_t k = btf_->components(), nc = std::min<index_t>(btf_->channels(), 3);
    std::array<Real, 3> acc{0, 0, 0};
    detail::accumulate_pairs(nc, d.rows.data(), d.w.data(), d.count, 0, k, row, k, acc);
    return {float(acc[0]), float(acc[1]), float(acc[2])};
  }

  /// `out[i] = eval(samples[i])` for n samples; consecutive samples with the same ω_i, ω_o share one
  /// direction lookup.
  void eval_batch(const eval_sample* samples, std::size_t n, Eigen::Array3f* out) const noexcept {
    direction_pairs d;
    for (std::size_t i = 0; i < n; ++i) {
      if (i == 0 || samples[i].wi != samples[i - 1].wi || samples[i].wo != samples[i - 1].wo)
        d = directions(samples[i].wi, samples[i].wo);
      out[i] = eval(d, samples[i].u, samples[i].v);
    }
  }

  /// Texel indices and weights of the spatial policy at (u, v), wrapping (nearest: one texel of weight 1,
  /// the other three the same texel with weight 0). Non-finite (u, v) read as (0, 0).
  struct texel_taps {
    std::array<index_t, 4> texel{};
    std::array<Real, 4> w{};
  };
  texel_taps taps(double u, double v) const noexcept {
    const index_t w = btf_->width(), h = btf_->height();
    texel_taps r;
    if (!std::isfinite(u) || !std::isfinite(v)) u = v = 0;
    const double fu = u - std::floor(u), fv = v - std::floor(v);  // [0, 1)
    if constexpr (std::is_same_v<Spatial, nearest_texel>) {
      const index_t x = std::min<index_t>(w - 1, index_t(fu * double(w))),
                    y = std::min<index_t>(h - 1, index_t(fv * double(h)));
      r.texel = {x + w * y, x + w * y, x + w * y, x + w * y}, r.w = {1, 0, 0, 0};
    } else {
      const double x = fu * double(w) - 0.5, y = fv * double(h) - 0.5;  // in [−½, n − ½]
      const double x0 = std::floor(x), y0 = std::floor(y);
      const Real ax = Real(x - x0), ay = Real(y - y0);
      const index_t xi = x0 < 0 ? w - 1 : std::min(index_t(x0), w - 1),
                    yi = y0 < 0 ? h - 1 : std::min(index_t(y0), h - 1);
      const index_t xj = xi + 1 == w ? 0 : xi + 1, yj = yi + 1 == h ? 0 : yi + 1;
      r.texel = {xi + w * yi, xj + w * yi, xi + w * yj, xj + w * yj};
      r.w = {(1 - ax) * (1 - ay), ax * (1 - ay), (1 - ax) * ay, ax * ay};
    }
    return r;
  }

  const btf_type& btf() const noexcept { return *btf_; }
  const typename Angular::table& light_table() const noexcept { return lights_; }
  const typename Angular::table& view_table() const noexcept { return views_; }

 private:
  /// cos θ of the lowest measured light when the fade applies (flag set, at least 3 lights so there is a hull
  /// to extrapolate beyond, lowest light above the horizon), else 0. With 1 or 2 lights every query is
  /// extrapolation and keeps the measured value, as documented for 1-direction BTFs.
  static double grazing_limit(const btf_type& btf, bool cosine_included) noexcept {
    if (!cosine_included || btf.sampling().lights.size() < 3) return 0;
    double lowest = 1;
    for (const direction& l : btf.sampling().lights) lowest = std::min(lowest, detail::upper_unit(l.vector()).z());
    return lowest > 1e-6 ? lowest : 0;
  }
  static void require_finite(const typename btf_type::matrix& m, const char* what, const char* row_name) {
    for (index_t r = 0; r < m.rows(); ++r)
      for (index_t j = 0; j < m.cols(); ++j)
        if (!std::isfinite(float(m(r, j))))
          detail::fail(errc::invalid_input, "btf_evaluator: ", what, " has a non-finite value at ", row_name, " ", r,
                       ", component ", j, "; the BTF cannot be evaluated");
  }
  /// U as Real, row-major: the BTF's own data, or its widened copy.
  const Real* u_data() const noexcept {
    if constexpr (std::is_same_v<Storage, Real>) return btf_->eigen_abrdfs().data();
    else return widened_u_.data();
  }
  /// Texel rows and weights of the spatial policy at (u, v), wrapping.
  void spatial_taps(double u, double v, std::array<const Storage*, 4>& tex, std::array<Real, 4>& tw) const noexcept {
    const texel_taps t = taps(u, v);
    for (size_t i = 0; i < 4; ++i) tex[i] = btf_->eigen_textures().data() + t.texel[i] * btf_->components();
    tw = t.w;
  }

  const btf_type* btf_;
  typename Angular::table lights_, views_;
  Eigen::Matrix<Real, Eigen::Dynamic, 1> mean_row_;  ///< column means of VΣ (`eval_mean`)
  bool cosine_included_;
  double fade_below_;  ///< cos θ of the lowest measured light, or 0 (no fade)
  /// U widened to Real (half storage only; empty otherwise).
  Eigen::Matrix<Real, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor> widened_u_;
};

BTFX_END_NAMESPACE
