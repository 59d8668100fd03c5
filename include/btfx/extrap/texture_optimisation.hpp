#pragma once
/// \file
/// \brief `texture_optimisation_extrapolator<Features, Search>`: texture optimisation (Kwatra et al. 2005)
/// of the eigen-texture rows, guided by the constraint vectors, as run in Sec. 4.1 (scales 4, 2, 1, R = 8).

#include <btfx/extrap/default_search.hpp>
#include <btfx/extrap/detail/texel_pyramid.hpp>
#include <btfx/extrap/pca_search.hpp>
#include <btfx/extrap/pixel_extrapolator.hpp>

#include <chrono>
#include <cmath>
#include <utility>
#include <vector>

BTFX_BEGIN_NAMESPACE

/// Runtime knobs of the texture optimisation. Defaults follow Sec. 4.1 and Kwatra et al.
struct texture_optimisation_params {
  std::vector<index_t> scales = {4, 2, 1};  ///< coarse to fine; each divides the previous, the last is 1
  index_t radius = 8;                       ///< patches of (2R + 1)² texels at every scale (smaller if the sample is)
  index_t stride = 4;                       ///< spacing of the output patch grid (Kwatra: about R / 2)
  index_t tap = 4;                          ///< the neighbourhood vector samples a patch every `tap` texels
  index_t texture_components = 8;           ///< leading eigen-texture columns in the neighbourhood vector
  double guidance_weight = 1.0;             ///< λ: constraint term against eigen-texture term, both normalised
  index_t iterations = 3;                   ///< E/M steps per scale (fewer when the matches stop changing)
  double irls_exponent = 0.8;               ///< r of the robust energy Σ‖·‖^r (Kwatra: 0.8)
};

/// \brief Texture optimisation of the output's eigen-texture rows Ṽ Σ (Sec. 3.3, [KEBK05]).
///
/// What is optimised, at each scale s (sample and output box-averaged over s × s texels):
///
///   E(X) = Σ_{p ∈ grid} ‖N_X(p) − N_B(z_p)‖^r,   N(p) = [ X(p + t)₁…ₘ , g · C₀(p + t) ]_{t ∈ taps}
///
/// over the output rows X and the sample patch centres z_p. The grid holds every `stride`-th output texel;
/// taps are the offsets {−R, −R + tap, …, R}²; m = `texture_components` leading columns of VΣ (which carry
/// Σ, so their distance is the BTF's own); C₀ are the constraint vectors of Eq. 5 (R = 0) of the scans and
/// of the sample's topview images, g = √(λ · var(VΣ₁…ₘ) / var(C₀)) over the sample. The guidance part
/// does not depend on X: it steers which sample patch each output patch copies. Alternating minimisation:
/// E-step, z_p = the nearest sample neighbourhood (`Search`, over the patches that lie inside the sample);
/// M-step, every texel of X becomes the IRLS-weighted mean of all k columns of the overlapping copied
/// patches, weight ‖N_X(p) − N_B(z_p)‖^{r−2}. X starts from the pixel-wise R = 0 result (Eq. 6), then
/// each scale starts from the previous one, upsampled. Every step is a function of its inputs only, so
/// the result does not depend on the thread count.
/// \tparam Features the constraint vectors (e.g. `features<surface_descriptor, colour>`)
/// \tparam Search a SearchPolicy for the neighbourhood vectors (`pca_search`: hundreds of dimensions)
template <class Features = features<surface_descriptor, colour>, class Search = pca_search>
class texture_optimisation_extrapolator {
  static_assert(is_search_policy_v<Search>,
                "btfx: the Search type is not a SearchPolicy: it needs `void build(const constraint_matrix&)` and "
                "`void query(const constraint_matrix&, const search_params&, match_result&) const` "
                "(docs/concepts.md#searchpolicy)");

 public:
  explicit texture_optimisation_extrapolator(texture_optimisation_params p = {}, Search search = {})
      : params_(std::move(p)), search_(std::move(search)) {}

  const texture_optimisation_params& params() const noexcept { return params_; }

  /// \brief The same call as `pixel_extrapolator::run`: `p.features` (w_s, w_c; the radius is not used)
  /// give the guidance C₀, `p.search.threads` the threads. `matches` reports the pixel-wise initialisation.
  template <class Real>
  extrapolation_result<Real> run(const tsvd_btf<Real>& sample, image_set scans, const extrapolation_params& p = {}) {
    check();
    using clock = std::chrono::steady_clock;
    auto t0 = clock::now();
    extrapolation_result<Real> r;
    auto stage = [&](std::string name) {
      const auto t1 = clock::now();
      r.stage_seconds.emplace_back(std::move(name), std::chrono::duration<double>(t1 - t0).count());
      t0 = t1;
    };
    r.topview = find_topview(sample.sampling(), p.topview_theta_deg);
    const image_set topviews = topview_images(sample, r.topview);
    const index_t width = scans[0].width(), height = scans[0].height();
    feature_params guidance = p.features;
    guidance.radius = 0;
    const constraint_vectors c = compute_constraint_vectors<Features>(topviews, std::move(scans), guidance);
    r.alignment = c.alignment;
    r.dimensions = c.sample.cols();
    stage("features");
    default_search pixelwise;  // the R = 0 start (Eq. 6)
    pixelwise.build(c.sample);
    pixelwise.query(c.scans, p.search, r.matches);
    using rows_t = detail::texel_rows<Real>;
    rows_t x{copy_eigen_texture_rows<Real>(sample.eigen_textures(), r.matches), width, height};
    stage("pixel-wise start");
    index_t previous = 1;
    for (size_t level = 0; level < params_.scales.size(); ++level) {
      const index_t s = params_.scales[level];
      x = level == 0 ? detail::box_downsample<Real>(x.rows, width, height, s)
                     : detail::replicate_upsample(x, (width + s - 1) / s, (height + s - 1) / s, previous / s);
      optimise_scale(sample, c, s, width, height, p.search, x);
      previous = s;
      stage("scale " + std::to_string(s));
    }
    r.btf = sample.with_eigen_textures(std::move(x.rows), width, height);
    return r;
  }

 private:
  void check() const {
    const auto& q = params_;
    if (q.scales.empty() || q.scales.back() != 1)
      detail::fail(errc::invalid_argument, "texture optimisation: the scales must end with 1 (e.g. 4, 2, 1)");
    for (size_t i = 0; i < q.scales.size(); ++i)
      if (q.scales[i] < 1 || (i > 0 && (q.scales[i] > q.scales[i - 1] || q.scales[i - 1] % q.scales[i] != 0)))
        detail::fail(errc::invalid_argument, "texture optimisation: scale ", q.scales[i],
                     " must be ≥ 1 and divide the previous one (coarse to fine)");
    if (q.radius < 1 || q.stride < 1 || q.tap < 1 || q.texture_components < 1 || q.iterations < 1)
      detail::fail(errc::invalid_argument, "texture optimisation: radius (", q.radius, "), stride (", q.stride,
                   "), tap (", q.tap, "), texture_components (", q.texture_components, ") and iterations (",
                   q.iterations, ") must be ≥ 1");
    if (!std::isfinite(q.guidance_weight) || q.guidance_weight < 0 || !std::isfinite(q.irls_exponent) ||
        q.irls_exponent <= 0 || q.irls_exponent > 2)
      detail::fail(errc::invalid_argument, "texture optimisation: guidance_weight = ", q.guidance_weight,
                   " must be finite and ≥ 0, irls_exponent = ", q.irls_exponent, " in (0, 2]");
  }

  /// Sum of the column variances (double).
  static double total_variance(const constraint_matrix& m) {
    const Eigen::MatrixXd d = m.cast<double>();
    return (d.rowwise() - d.colwise().mean()).squaredNorm() / double(std::max<index_t>(1, m.rows()));
  }

  /// E/M iterations at scale s on the output rows `x` (already at this scale).
  template <class Real>
  void optimise_scale(const tsvd_btf<Real>& sample, const constraint_vectors& c, index_t s, index_t width,
                      index_t height, const search_params& sp, detail::texel_rows<Real>& x) {
    using rows_t = detail::texel_rows<Real>;
    const rows_t v = detail::box_downsample<Real>(sample.eigen_textures(), sample.width(), sample.height(), s);
    const auto gb = detail::box_downsample<float>(c.sample, sample.width(), sample.height(), s);
    const auto gs = detail::box_downsample<float>(c.scans, width, height, s);
    const index_t radius = std::max<index_t>(0, std::min({params_.radius, (v.width - 1) / 2, (v.height - 1) / 2}));
    const index_t tap = std::max<index_t>(1, std::min(params_.tap, radius)),
                  stride =
                      std::clamp<index_t>(params_.stride * radius / params_.radius, 1, std::max<index_t>(1, radius));
    const index_t m = std::min(params_.texture_components, v.rows.cols()), dg = gb.rows.cols(),
                  taps_side = 2 * radius / tap + 1;
    const index_t dims = taps_side * taps_side * (m + dg);
    // Normalise the guidance to the eigen-texture part's variance, then weight it by λ.
    constraint_matrix head = v.rows.leftCols(m).template cast<float>();
    const double var_v = total_variance(head), var_g = total_variance(gb.rows);
    const float g = var_g > 0 ? float(std::sqrt(params_.guidance_weight * var_v / var_g)) : 0.f;
    // Sample patches that lie inside the sample, and the output patch grid (covering every texel).
    std::vector<index_t> sample_centres, out_centres, gx = grid(x.width, stride), gy = grid(x.height, stride);
    for (index_t yy = radius; yy < v.height - radius; ++yy)
      for (index_t xx = radius; xx < v.width - radius; ++xx) sample_centres.push_back(xx + v.width * yy);
    for (index_t yy : gy)
      for (index_t xx : gx) out_centres.push_back(xx + x.width * yy);
    constraint_matrix nb(index_t(sample_centres.size()), dims), ns(index_t(out_centres.size()), dims);
    detail::gather_neighbourhoods(v, m, 1.f, sample_centres, radius, tap, nb, 0, m + dg, sp.threads);
    detail::gather_neighbourhoods(gb, dg, g, sample_centres, radius, tap, nb, m, m + dg, sp.threads);
    detail::gather_neighbourhoods(gs, dg, g, out_centres, radius, tap, ns, m, m + dg, sp.threads);
    search_.build(nb);
    match_result z, previous;
    for (index_t it = 0; it < params_.iterations; ++it) {
      detail::gather_neighbourhoods(x, m, 1.f, out_centres, radius, tap, ns, 0, m + dg, sp.threads);
      search_.query(ns, sp, z);
      if (z.index == previous.index) break;  // converged: the M-step would reproduce x
      m_step(v, gb, gs, g, sample_centres, z, gx, gy, radius, sp.threads, x);
      previous = z;
    }
  }

  /// Patch centres every `stride` texels from 0, and the last texel, so every texel is covered.
  static std::vector<index_t> grid(index_t n, index_t stride) {
    std::vector<index_t> g;
    for (index_t i = 0; i < n; i += stride) g.push_back(i);
    if (g.back() != n - 1) g.push_back(n - 1);
    return g;
  }

  /// X(u) = Σ_p w_pu V(z_p + u − p) / Σ_p w_pu over the grid patches p that cover u, with the IRLS weight
  /// w_pu = (‖X(u) − V(z_p + u − p)‖² + g²‖C₀^S(u) − C₀^B(z_p + u − p)‖² + δ)^((r − 2)/2) of the texel term.
  template <class Real>
  void m_step(const detail::texel_rows<Real>& v, const detail::texel_rows<float>& gb,
              const detail::texel_rows<float>& gs, float g, const std::vector<index_t>& sample_centres,
              const match_result& z, const std::vector<index_t>& gx, const std::vector<index_t>& gy, index_t radius,
              unsigned threads, detail::texel_rows<Real>& x) const {
    // δ keeps exact copies (distance 0) finite without letting one of them outweigh the rest.
    const double delta =
        1e-4 *
            (v.rows.template cast<double>().rowwise() - v.rows.template cast<double>().colwise().mean()).squaredNorm() /
            double(v.rows.rows()) +
        1e-30;
    const double power = (params_.irls_exponent - 2) / 2, g2 = double(g) * double(g);
    const index_t gw = index_t(gx.size());
    typename detail::texel_rows<Real>::matrix next(x.rows.rows(), x.rows.cols());
    parallel_for(x.height, threads, [&](index_t y0, index_t y1) {
      Eigen::RowVectorXd acc(x.rows.cols()), here(x.rows.cols());
      for (index_t y = y0; y < y1; ++y) {
        const auto py = covering(gy, y, radius);
        for (index_t xx = 0; xx < x.width; ++xx) {
          const index_t u = xx + x.width * y;
          const auto px = covering(gx, xx, radius);
          here = x.rows.row(u).template cast<double>();
          acc.setZero();
          double wsum = 0;
          for (index_t a = py.first; a < py.second; ++a)
            for (index_t b = px.first; b < px.second; ++b) {
              const index_t zc = sample_centres[size_t(z.index[size_t(b + gw * a)])];
              const index_t src = zc % v.width + xx - gx[size_t(b)] + v.width * (zc / v.width + y - gy[size_t(a)]);
              const auto copy = v.rows.row(src).template cast<double>();
              const double d2 = (copy - here).squaredNorm() +
                                g2 * (gb.rows.row(src) - gs.rows.row(u)).template cast<double>().squaredNorm();
              const double w = std::pow(d2 + delta, power);
              acc += w * copy;
              wsum += w;
            }
          next.row(u) = (acc / wsum).template cast<Real>();
        }
      }
    });
    x.rows = std::move(next);
  }

  /// The grid indices [first, second) whose centre lies within `radius` of texel `u`.
  static std::pair<index_t, index_t> covering(const std::vector<index_t>& g, index_t u, index_t radius) {
    const auto lo = std::lower_bound(g.begin(), g.end(), u - radius),
               hi = std::upper_bound(g.begin(), g.end(), u + radius);
    return {index_t(lo - g.begin()), index_t(hi - g.begin())};
  }

  texture_optimisation_params params_;
  Search search_;
};

BTFX_END_NAMESPACE
