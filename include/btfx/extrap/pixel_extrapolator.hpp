#pragma once
/// \file
/// \brief `pixel_extrapolator<Features, Search>`: the pixel-wise extrapolation of Sec. 3.3 (Eq. 6).

#include <btfx/btf/dfmf_btf.hpp>
#include <btfx/btf/topview.hpp>
#include <btfx/btf/tsvd_btf.hpp>
#include <btfx/extrap/default_search.hpp>
#include <btfx/extrap/global_statistics.hpp>
#include <btfx/extrap/search.hpp>
#include <btfx/extrap/tile.hpp>
#include <btfx/features/colour.hpp>
#include <btfx/features/features.hpp>
#include <btfx/features/histogram_alignment.hpp>
#include <btfx/features/surface_descriptor.hpp>

#include <chrono>
#include <memory>
#include <string>
#include <utility>
#include <vector>

BTFX_BEGIN_NAMESPACE

/// Runtime knobs of an extrapolation.
struct extrapolation_params {
  feature_params features;
  search_params search;
  double topview_theta_deg = 22.0;  ///< θ_i of the scans (Sec. 3.2.2)
  /// The output is matched in tiles of at most this size: working memory is O(tile · dimensions), not
  /// O(output · dimensions). Results do not depend on it for exact and position-addressed search policies.
  index_t tile_width = 256, tile_height = 256;
};

/// What matching the scans against the sample's topview images measured.
struct match_report {
  match_result matches;                                       ///< i(j) and its constraint distance, per output texel
  std::vector<double> alignment;                              ///< f_c of Eq. 2
  index_t dimensions = 0;                                     ///< length of the constraint vectors searched
  std::vector<std::pair<std::string, double>> stage_seconds;  ///< wall time of each stage
};

/// The extrapolated BTF and what the run measured.
template <class Real>
struct extrapolation_result : match_report {
  tsvd_btf<Real> btf;         ///< U Σ Ṽᵀ: the sample's U, Σ, with copied eigen-texture rows
  topview_selection topview;  ///< the sample directions paired with the scans
};

/// The extrapolated DFMF BTF (every channel copies the same texel's rows) and what the run measured.
template <class Real>
struct dfmf_extrapolation_result : match_report {
  dfmf_btf<Real> btf;         ///< U_c Σ_c Ṽ_cᵀ per channel, the sample's colour model
  topview_selection topview;  ///< the sample directions paired with the scans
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
constraint_vectors compute_constraint_vectors(const image_set& sample_topviews, image_set scans,
                                              const feature_params& p) {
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
///
/// Tiles: `prepare` does the global part once — `global_statistics` of the whole output (f_c of Eq. 2, μ and
/// σ of Eq. 4), C^B and the search index over it (the PCA basis of `pca_search`); `match(scans, tile, p)` and
/// `run(sample, scans, tile, p)` then do any tile of the output, reading an R-texel halo, with exactly the
/// values an untiled run computes. Tiles are independent: they may run in any order, in other processes;
/// `match_tiles` runs a range of them on `p.search.threads` threads, handing results over in order. The
/// whole-output `match` and `run` go through it (`extrapolation_params::tile_width/height`).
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

  /// \brief The global part on images: statistics of the whole output from `scans`, C^B of the sample's
  /// topview images, and the search index over C^B. Stage times go to `stage_seconds()`.
  const global_statistics<Features>& prepare(const image_set& sample_topviews, const image_set& scans,
                                             const extrapolation_params& p = {}) {
    const auto t0 = std::chrono::steady_clock::now();
    global_statistics<Features> g =
        measure_global_statistics<Features>(sample_topviews, scans, p.features, p.search.threads);
    return prepare(sample_topviews, std::move(g), p, t0);
  }
  /// \brief `prepare` with the statistics of the whole output measured elsewhere (each rank of an MPI job
  /// holds only a row share of the scans and the ranks measure them together: btfx/mpi).
  const global_statistics<Features>& prepare(
      const image_set& sample_topviews, global_statistics<Features> g, const extrapolation_params& p,
      std::chrono::steady_clock::time_point t0 = std::chrono::steady_clock::now()) {
    stages_.clear();
    stats_ = std::move(g);
    auto sample = std::make_shared<constraint_matrix>(Features::compute(sample_topviews, p.features));
    stage("features", t0);
    search_.build(*sample);
    sample_ = std::move(sample);  // held by pointer: the index refers to it, also in copies of *this
    stage("index", t0);
    return stats_;
  }
  /// \brief `prepare` for a TSVD sample: finds the topview directions (Sec. 3.2.2) and decodes their images.
  template <class Real>
  const global_statistics<Features>& prepare(const tsvd_btf<Real>& sample, const image_set& scans,
                                             const extrapolation_params& p = {}) {
    return prepare_decoded(sample, scans, p);
  }

  /// \brief `prepare` for a DFMF sample: its topview images are decoded from every channel (no re-compression).
  template <class Real>
  const global_statistics<Features>& prepare(const dfmf_btf<Real>& sample, const image_set& scans,
                                             const extrapolation_params& p = {}) {
    return prepare_decoded(sample, scans, p);
  }

  /// The statistics of the last `prepare`.
  const global_statistics<Features>& statistics() const noexcept { return stats_; }
  /// The topview directions of the last `prepare` from a TSVD sample.
  const topview_selection& topview() const noexcept { return topview_; }
  /// Wall time of each stage of the last `prepare` (and of the whole-output `match` / `run`).
  const std::vector<std::pair<std::string, double>>& stage_seconds() const noexcept { return stages_; }

  /// \brief i(j) and its distance for the texels of tile `t` (raster order in the tile), after `prepare` on
  /// these `scans`. Thread-safe (const): tiles may run concurrently.
  /// \throws btfx::error errc::invalid_argument before `prepare`, or for a tile outside the output.
  match_result match(const image_set& scans, const tile& t, const extrapolation_params& p) const {
    match_result m;
    query_tile(scans, t, p, [&](const constraint_matrix& c, const search_params& sp) { search_.query(c, sp, m); });
    return m;
  }

  /// \brief The `k` nearest sample texels of every texel of tile `t` (raster order), for K-nearest regression
  /// (`knn_regression.hpp`), and the tile's C^S into `constraints` when it is not null; `Search` must be a
  /// KnnSearchPolicy. Thread-safe (const).
  template <class S = Search>
  knn_result match_knn(const image_set& scans, const tile& t, index_t k, const extrapolation_params& p,
                       constraint_matrix* constraints = nullptr) const {
    static_assert(is_knn_search_policy_v<S>,
                  "btfx: match_knn needs a Search with query_knn (a KnnSearchPolicy: "
                  "default_search, kd_search, naive_search)");
    knn_result m;
    query_tile(scans, t, p, [&](constraint_matrix& c, const search_params& sp) {
      search_.query_knn(c, k, sp, m);
      if (constraints) *constraints = std::move(c);  // the search is done with it
    });
    return m;
  }

  /// C^B of the last `prepare` (one row per sample texel), which the search policy indexes.
  const constraint_matrix& sample_constraints() const {
    if (!sample_) detail::fail(errc::invalid_argument, "pixel_extrapolator: sample_constraints() before prepare()");
    return *sample_;
  }
  /// The search policy, built over `sample_constraints()` by `prepare`.
  const Search& search() const noexcept { return search_; }

  /// \brief The tiles of the output after `prepare`: `p.tile_width` × `p.tile_height`, or one tile when
  /// `Features` does not state its footprint (it is then computed on the whole output).
  tile_grid grid(const extrapolation_params& p) const {
    const bool whole = detail::tiled_features<Features>::footprint < 0;
    return tile_grid(stats_.width, stats_.height, whole ? stats_.width : p.tile_width,
                     whole ? stats_.height : p.tile_height);
  }

  /// \brief `match` for tiles [first, last) of `grid(p)`, `p.search.threads` tiles at a time (`run_tiles`):
  /// `sink(tile, match_result)` gets them in tile order on the calling thread, while the next tiles are
  /// matched. The results equal one tile at a time for any thread count.
  template <class Sink>
  void match_tiles(const image_set& scans, index_t first, index_t last, const extrapolation_params& p,
                   Sink&& sink) const {
    run_tiles(
        grid(p), first, last, p.search.threads,
        [&](const tile& t, unsigned inner) {
          extrapolation_params q = p;
          q.search.threads = inner;
          return match(scans, t, q);
        },
        sink);
  }

  /// \brief Eq. 1–6 on images: i(j) for every scan texel, given the sample's four topview images.
  /// Works for any BTF representation that can produce its topview images (TSVD, DFMF, …).
  match_report match(const image_set& sample_topviews, const image_set& scans, const extrapolation_params& p = {}) {
    match_report r;
    prepare(sample_topviews, scans, p);
    const index_t w = stats_.width;
    r.matches.index.resize(size_t(w * stats_.height));
    r.matches.distance.resize(r.matches.index.size());
    for_each_tile(scans, p, [&](const tile& t, const match_result& m) {
      for (index_t j = 0; j < t.texels(); ++j) {
        const auto at = size_t(t.texel_of(j, w));
        r.matches.index[at] = m.index[size_t(j)];
        r.matches.distance[at] = m.distance[size_t(j)];
      }
    });
    finish(r);
    return r;
  }

  /// \brief The extrapolated BTF of tile `t` alone (t.width × t.height texels, the sample's U and Σ), after
  /// `prepare(sample, scans, p)`: what a tiled or distributed run writes for that part of the output.
  template <class Real>
  extrapolation_result<Real> run(const tsvd_btf<Real>& sample, const image_set& scans, const tile& t,
                                 const extrapolation_params& p) const {
    extrapolation_result<Real> r;
    r.matches = match(scans, t, p);
    r.alignment = stats_.alignment;
    r.dimensions = stats_.dimensions;
    r.topview = topview_;
    r.btf = sample.with_eigen_textures(copy_eigen_texture_rows<Real>(sample.eigen_textures(), r.matches), t.width,
                                       t.height);
    return r;
  }

  /// \param sample the measured small sample
  /// \param scans four linear images of the large sample on the BTF's texel grid, lit from 0°, 90°, 180°, 270°
  template <class Real>
  extrapolation_result<Real> run(const tsvd_btf<Real>& sample, const image_set& scans,
                                 const extrapolation_params& p = {}) {
    extrapolation_result<Real> r;
    prepare(sample, scans, p);
    auto vs = match_and_copy<Real>({&sample.eigen_textures()}, scans, p, r);
    r.topview = topview_;
    r.btf = sample.with_eigen_textures(std::move(vs[0]), stats_.width, stats_.height);
    return r;
  }

  /// \brief `run` for a DFMF sample: matches on its decoded topview images and copies row i(j) of every
  /// channel's VΣ_c, so the output keeps the sample's colour model and components (no re-compression).
  template <class Real>
  dfmf_extrapolation_result<Real> run(const dfmf_btf<Real>& sample, const image_set& scans,
                                      const extrapolation_params& p = {}) {
    dfmf_extrapolation_result<Real> r;
    prepare(sample, scans, p);
    std::vector<const typename tsvd_btf<Real>::matrix*> rows;
    for (const auto& plane : sample.planes()) rows.push_back(&plane.eigen_textures());
    r.topview = topview_;
    r.btf = sample.with_eigen_textures(match_and_copy<Real>(rows, scans, p, r), stats_.width, stats_.height);
    return r;
  }

 private:
  /// C^S of tile `t` and the search params addressed to its texels, handed to `query` (which may keep C^S).
  template <class Query>
  void query_tile(const image_set& scans, const tile& t, const extrapolation_params& p, Query&& query) const {
    if (!sample_) detail::fail(errc::invalid_argument, "pixel_extrapolator: match or run of a tile before prepare()");
    constraint_matrix c = tile_constraint_vectors(scans, stats_, p.features, t);
    std::vector<index_t> texels(size_t(t.texels()));
    for (index_t y = 0; y < t.height; ++y)
      for (index_t x = 0; x < t.width; ++x) texels[size_t(x + t.width * y)] = t.x + x + stats_.width * (t.y + y);
    search_params sp = p.search;
    sp.texels = &texels;
    query(c, sp);
  }
  void stage(const char* name, std::chrono::steady_clock::time_point& t0) {
    const auto t1 = std::chrono::steady_clock::now();
    stages_.emplace_back(name, std::chrono::duration<double>(t1 - t0).count());
    t0 = t1;
  }
  /// Every tile of the output; the time goes to the stage "search" (features of a tile included).
  template <class Sink>
  void for_each_tile(const image_set& scans, const extrapolation_params& p, Sink&& sink) {
    auto t0 = std::chrono::steady_clock::now();
    match_tiles(scans, 0, grid(p).size(), p, sink);
    stage("search", t0);
  }
  /// `prepare` on the topview images decoded from a TSVD or DFMF sample.
  template <class Btf>
  const global_statistics<Features>& prepare_decoded(const Btf& sample, const image_set& scans,
                                                     const extrapolation_params& p) {
    const auto t0 = std::chrono::steady_clock::now();
    topview_ = find_topview(sample.sampling(), p.topview_theta_deg);
    const image_set topviews = topview_images(sample, topview_);
    const double topview_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    prepare(topviews, scans, p);
    stages_.insert(stages_.begin(), {"topview", topview_s});
    return stats_;
  }
  /// Every tile after `prepare`: i(j) and distances into `r`, and row i(j) of each of `sample_rows` (VΣ per
  /// channel) into the returned Ṽ Σ per channel.
  template <class Real>
  std::vector<typename tsvd_btf<Real>::matrix> match_and_copy(
      const std::vector<const typename tsvd_btf<Real>::matrix*>& sample_rows, const image_set& scans,
      const extrapolation_params& p, match_report& r) {
    const index_t w = stats_.width, h = stats_.height;
    r.matches.index.resize(size_t(w * h));
    r.matches.distance.resize(r.matches.index.size());
    std::vector<typename tsvd_btf<Real>::matrix> vs;
    for (const auto* rows : sample_rows) vs.emplace_back(w * h, rows->cols());
    for_each_tile(scans, p, [&](const tile& t, const match_result& m) {
      for (index_t j = 0; j < t.texels(); ++j) {
        const index_t at = t.texel_of(j, w);
        r.matches.index[size_t(at)] = m.index[size_t(j)];
        r.matches.distance[size_t(at)] = m.distance[size_t(j)];
        for (size_t c = 0; c < vs.size(); ++c) vs[c].row(at) = sample_rows[c]->row(m.index[size_t(j)]);
      }
    });
    finish(r);
    return vs;
  }
  void finish(match_report& r) const {
    r.alignment = stats_.alignment;
    r.dimensions = stats_.dimensions;
    r.stage_seconds = stages_;
  }

  Search search_;
  std::shared_ptr<const constraint_matrix> sample_;  ///< C^B, indexed by search_
  global_statistics<Features> stats_;
  topview_selection topview_;
  std::vector<std::pair<std::string, double>> stages_;
};

BTFX_END_NAMESPACE
