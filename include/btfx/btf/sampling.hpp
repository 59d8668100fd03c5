#pragma once
/// \file
/// \brief `btf_sampler`: importance sampling of the light direction ω_i for a view ω_o, with its pdf, for
/// path tracers (Mitsuba 3's `BSDF::sample / pdf`, pbrt-v4's `BxDF::Sample_f / PDF`).
///
/// The proposal is the texture-averaged ABRDF. Because the TSVD is linear, the mean over texels of the
/// values, Σ_t U·(VΣ)_tᵀ / T, is U·m with m the column means of VΣ: one extra "texel" evaluated through the
/// evaluator's own angular policy. From it, per measured view, a piecewise-constant density on n × n cells of
/// an equal-area map of the hemisphere (the discrete light table made continuous by interpolating it at 2 × 2
/// points per cell, so a cell's mass is the mean of f·cos over the cell), mixed with cosine sampling so the
/// support is the whole hemisphere:
///
///   pdf(ω_i | ω_o) = c · cos θ_i / π + (1 − c) · Σ_v w_v(ω_o) · p_v(ω_i),
///
/// with c = `sampling_params::cosine_fraction` and w_v the view weights of the evaluator's angular policy
/// (one view for `nearest_direction`, a continuous blend for the others). p_v is a table lookup (the map's
/// Jacobian is the constant 2π), so `pdf` costs an inverse map and 1–9 reads; `sample` inverts 1D CDFs.
/// The pdf does not depend on (u, v); the signatures take them so a texture-dependent proposal can follow.

#include <btfx/btf/detail/direction_table.hpp>
#include <btfx/btf/detail/equal_area_hemisphere.hpp>
#include <btfx/btf/detail/piecewise_constant_2d.hpp>
#include <btfx/core/error.hpp>

#include <Eigen/Core>

#include <algorithm>
#include <cmath>
#include <vector>

BTFX_BEGIN_NAMESPACE

/// How `btf_sampler` builds its proposal.
struct sampling_params {
  int resolution = 32;           ///< n: n × n equal-area cells per measured view (32: ~4.5° cells)
  double cosine_fraction = 0.2;  ///< c: the share of cosine-weighted samples; 1 = cosine sampling only
};

/// One sampled light direction (`btf_sampler::sample`).
struct bsdf_sample {
  Eigen::Vector3d wi{0, 0, 1};     ///< unit, local frame, z > 0 … or the normal when pdf = 0
  Eigen::Array3f weight{0, 0, 0};  ///< eval_cos(u, v, ω_i, ω_o) / pdf: f·cos / pdf
  double pdf = 0;                  ///< solid-angle density of ω_i; 0 = no sample (weight 0)
};

/// \brief Importance sampling for a `btf_evaluator` or `dfmf_evaluator` (kept by reference: it must outlive
/// the sampler). For a DFMF with a non-linear colour model the proposal decodes the mean of the stored
/// values (not the mean of the linear ones): still a valid proposal, only a less exact one.
///
/// Construction evaluates n² · 4 directions per measured view on the texture-mean row (~0.3 s for Dome I at
/// k = 100) and keeps (2n² + 2n + 1) floats and n² + n 16-bit search guides per view (1.6 MB for Dome I at
/// n = 32). `sample` and `pdf` are `noexcept`, allocation-free and thread-safe.
/// \throws btfx::error `errc::invalid_argument` for n outside 2 … 256 or c outside [0, 1]
template <class Evaluator>
class btf_sampler {
 public:
  explicit btf_sampler(const Evaluator& ev, sampling_params p = {}) : ev_(&ev), p_(p) {
    if (p.resolution < 2 || p.resolution > 256)
      detail::fail(errc::invalid_argument, "btf_sampler: resolution ", p.resolution, " must be 2 … 256");
    if (!(p.cosine_fraction >= 0 && p.cosine_fraction <= 1))
      detail::fail(errc::invalid_argument, "btf_sampler: cosine fraction ", p.cosine_fraction, " must be in [0, 1]");
    if (p.cosine_fraction < 1) build_tables();
  }
  explicit btf_sampler(const Evaluator&&, sampling_params = {}) = delete;

  /// Solid-angle density of sampling ω_i for the view ω_o (any length; 0 when either is at or below the
  /// horizon or not finite).
  double pdf(double /*u*/, double /*v*/, const Eigen::Vector3d& wi, const Eigen::Vector3d& wo) const noexcept {
    if (!detail::above_horizon(wi) || !detail::above_horizon(wo)) return 0;
    const Eigen::Vector3d w = detail::upper_unit(wi);
    return pdf_at(p_.cosine_fraction < 1 ? detail::hemisphere_to_square(w) : Eigen::Vector2d(0, 0), w.z(),
                  ev_->view_table().weigh(wo));
  }

  /// ω_i for the view ω_o from uniform (ξ₁, ξ₂) ∈ [0, 1)², with weight = f·cos / pdf (`eval_cos`) and its pdf.
  /// ξ₁ picks the strategy (cosine, or view v of the blend) and is reused, rescaled, for the table's row.
  bsdf_sample sample(double u, double v, const Eigen::Vector3d& wo, double xi1, double xi2) const noexcept {
    bsdf_sample r;
    if (!detail::above_horizon(wo)) return r;
    xi1 = std::isfinite(xi1) ? std::clamp(xi1, 0.0, 0x1.fffffffffffffp-1) : 0.0;  // [0, 1)
    xi2 = std::isfinite(xi2) ? std::clamp(xi2, 0.0, 1.0) : 0.0;
    const auto vw = ev_->view_table().weigh(wo);
    const double c = p_.cosine_fraction;
    Eigen::Vector3d wi;
    Eigen::Vector2d st(0, 0);  // ω_i's point of the equal-area square, where the tables are read (c < 1)
    if (xi1 < c) {
      wi = detail::square_to_cosine_hemisphere(xi1 / c, xi2);
      if (c < 1) st = detail::hemisphere_to_square(wi);
    } else {
      double x = (xi1 - c) / (1 - c), at = 0;
      int a = 0;  // the view whose segment [at, at + w) of ξ holds x
      while (a + 1 < vw.used && x >= at + double(vw.w[size_t(a)])) at += double(vw.w[size_t(a)]), ++a;
      x = std::clamp((x - at) / double(vw.w[size_t(a)]), 0.0, 1.0);
      tables_[size_t(vw.idx[size_t(a)])].sample(x, xi2, st.x(), st.y());
      wi = detail::square_to_hemisphere(st.x(), st.y());  // its inverse map would give st back: not recomputed
    }
    if (!(wi.z() > 0)) return r;  // on the horizon: f·cos = 0
    r.pdf = pdf_at(st, wi.z(), vw);
    if (!(r.pdf > 0)) return bsdf_sample{};
    r.wi = wi;
    r.weight = (ev_->eval_cos(u, v, wi, wo, vw).template cast<double>() / r.pdf).template cast<float>();
    return r;
  }

  const Evaluator& evaluator() const noexcept { return *ev_; }
  const sampling_params& params() const noexcept { return p_; }

 private:
  /// The pdf at the direction with equal-area point st and cos θ_i = z.
  template <class Weights>
  double pdf_at(const Eigen::Vector2d& st, double z, const Weights& vw) const noexcept {
    const double c = p_.cosine_fraction;
    double tab = 0;
    if (c < 1)
      for (int a = 0; a < vw.used; ++a)
        tab += double(vw.w[size_t(a)]) * double(tables_[size_t(vw.idx[size_t(a)])].density(st.x(), st.y()));
    return c * z / pi + (1 - c) * tab / (2 * pi);
  }

  /// Per measured view, the texture-mean f·cos (`eval_mean`, sum of the first three channels, negatives as 0)
  /// on 2 × 2 points per cell.
  void build_tables() {
    const bool times_cos = !ev_->cosine_included();
    const int n = p_.resolution;
    std::vector<double> cells(static_cast<size_t>(n * n));
    for (const direction& view : ev_->btf().sampling().views) {
      const Eigen::Vector3d wo = view.vector();
      for (int t = 0; t < n; ++t)
        for (int s = 0; s < n; ++s) {
          double sum = 0;
          for (int j = 0; j < 2; ++j)
            for (int i = 0; i < 2; ++i) {
              const Eigen::Vector3d wi =
                  detail::square_to_hemisphere((s + 0.25 + 0.5 * i) / n, (t + 0.25 + 0.5 * j) / n);
              sum += std::max(0.0, double(ev_->eval_mean(wi, wo).sum())) * (times_cos ? wi.z() : 1.0);
            }
          cells[size_t(t * n + s)] = sum;
        }
      tables_.emplace_back(cells, n);
    }
  }

  const Evaluator* ev_;
  sampling_params p_;
  std::vector<detail::piecewise_constant_2d> tables_;  ///< one per measured view
};

BTFX_END_NAMESPACE
