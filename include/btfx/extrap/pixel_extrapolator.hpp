#pragma once
/// \file
/// \brief `pixel_extrapolator<Features, Search>`: the pixel-wise extrapolation of Sec. 3.3 (Eq. 6).

#include <btfx/btf/topview.hpp>
#include <btfx/btf/tsvd_btf.hpp>
#include <btfx/extrap/default_search.hpp>
#include <btfx/extrap/search.hpp>
#include <btfx/features/colour.hpp>
#include <btfx/features/features.hpp>
#include <btfx/features/histogram_alignment.hpp>
#include <btfx/features/surface_descriptor.hpp>

#include <chrono>
#include <string>
#include <utility>
#include <vector>

BTFX_BEGIN_NAMESPACE

/// Runtime knobs of an extrapolation.
struct extrapolation_params {
  feature_params features;
  search_params search;
  double topview_theta_deg = 22.0;  ///< θ_i of the scans (Sec. 3.2.2)
};

/// What matching the scans against the sample's topview images measured.
struct match_report {
  match_result matches;                 ///< i(j) and its constraint distance, per output texel
  std::vector<double> alignment;        ///< f_c of Eq. 2
  index_t dimensions = 0;               ///< length of the constraint vectors searched
  std::vector<std::pair<std::string, double>> stage_seconds;  ///< wall time of each stage
};

/// The extrapolated BTF and what the run measured.
template <class Real>
struct extrapolation_result : match_report {
  tsvd_btf<Real> btf;                   ///< U Σ Ṽᵀ: the sample's U, Σ, with copied eigen-texture rows
  topview_selection topview;            ///< the sample directions paired with the scans
};

/// Ṽ Σ of Sec. 3.3: row j is row i(j) of the sample's VΣ.
template <class Real>
typename tsvd_btf<Real>::matrix copy_eigen_texture_rows(const typename tsvd_btf<Real>::matrix& sample_rows,
                                                         const match_result& m) {
  typename tsvd_btf<Real>::matrix vs(index_t(m.index.size()), sample_rows.cols());
  for (index_t j = 0; j < vs.rows(); ++j) vs.row(j) = sample_rows.row(m.index[size_t(j)]);
  return vs;
}

/// The constraint vectors of both sides (Eq. 1–5 and the neighbourhood of Sec. 3.2.4).
struct constraint_vectors {
  constraint_matrix sample;       ///< C^B: one row per sample texel
  constraint_matrix scans;        ///< C^S: one row per scan (output) texel
  std::vector<double> alignment;  ///< f_c of Eq. 2, applied to the scans
};

/// \brief Checks both image sets, aligns the scans' histograms to the sample's (Eq. 1–2) and computes
/// C^B and C^S with `Features` (Eq. 3–5, radius `p.radius`). Shared by every extrapolator.
template <class Features>
constraint_vectors compute_constraint_vectors(const image_set& sample_topviews, image_set scans, const feature_params& p) {
  validate_image_set(scans, "scan");
  validate_image_set(sample_topviews, "sample topview");
  if (scans[0].channels() != sample_topviews[0].channels())
    detail::fail(errc::invalid_input, "the scans have ", scans[0].channels(), " channels, the sample BTF ",
                 sample_topviews[0].channels());
  constraint_vectors c;
  c.alignment = histogram_alignment_factors(sample_topviews, scans);
  apply_histogram_alignment(scans, c.alignment);
  c.sample = Features::compute(sample_topviews, p);
  c.scans = Features::compute(scans, p);
  return c;
}

/// \brief For every texel j of the scans, copies row i(j) = argmin_i ‖C^B(i) − C^S(j)‖ of the sample's VΣ
/// (Eq. 6), where C are the constraint vectors of `Features` over the sample's topview images and the
/// histogram-aligned scans.
/// \tparam Features e.g. `features<surface_descriptor, colour>` (the order of Eq. 5)
/// \tparam Search a SearchPolicy; `default_search` picks an exact one by dimension
template <class Features = features<surface_descriptor, colour>, class Search = default_search>
class pixel_extrapolator {
  static_assert(is_search_policy_v<Search>,
                "btfx: the Search type is not a SearchPolicy: it needs `void build(const constraint_matrix&)` and "
                "`void query(const constraint_matrix&, const search_params&, match_result&) const` "
                "(docs/concepts.md#searchpolicy)");

 public:
  explicit pixel_extrapolator(Search search = {}) : search_(std::move(search)) {}

  /// \brief Eq. 1–6 on images: i(j) for every scan texel, given the sample's four topview images.
  /// Works for any BTF representation that can produce its topview images (TSVD, DFMF, …).
  match_report match(const image_set& sample_topviews, image_set scans, const extrapolation_params& p = {}) {
    using clock = std::chrono::steady_clock;
    match_report r;
    auto t0 = clock::now();
    auto stage = [&](const char* name) {
      const auto t1 = clock::now();
      r.stage_seconds.emplace_back(name, std::chrono::duration<double>(t1 - t0).count());
      t0 = t1;
    };
    const constraint_vectors c = compute_constraint_vectors<Features>(sample_topviews, std::move(scans), p.features);
    r.alignment = c.alignment;
    r.dimensions = c.sample.cols();
    stage("features");
    search_.build(c.sample);
    stage("index");
    search_.query(c.scans, p.search, r.matches);
    stage("search");
    return r;
  }

  /// \param sample the measured small sample
  /// \param scans four linear images of the large sample on the BTF's texel grid, lit from 0°, 90°, 180°, 270°
  template <class Real>
  extrapolation_result<Real> run(const tsvd_btf<Real>& sample, image_set scans, const extrapolation_params& p = {}) {
    const auto t0 = std::chrono::steady_clock::now();
    extrapolation_result<Real> r;
    r.topview = find_topview(sample.sampling(), p.topview_theta_deg);
    const image_set topviews = topview_images(sample, r.topview);
    const auto t1 = std::chrono::steady_clock::now();
    const index_t w = scans[0].width(), h = scans[0].height();
    static_cast<match_report&>(r) = match(topviews, std::move(scans), p);
    r.stage_seconds.insert(r.stage_seconds.begin(), {"topview", std::chrono::duration<double>(t1 - t0).count()});
    const auto t2 = std::chrono::steady_clock::now();
    r.btf = sample.with_eigen_textures(copy_eigen_texture_rows<Real>(sample.eigen_textures(), r.matches), w, h);
    r.stage_seconds.emplace_back("copy", std::chrono::duration<double>(std::chrono::steady_clock::now() - t2).count());
    return r;
  }

 private:
  Search search_;
};

BTFX_END_NAMESPACE
