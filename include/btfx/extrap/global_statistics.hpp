#pragma once
/// \file
/// \brief `global_statistics<Features>`: what the scan-side constraint vectors depend on beyond a texel's
/// neighbourhood — f_c of Eq. 2 and the μ, σ of Eq. 4 — measured once over the whole output, so every tile
/// computes exactly the values an untiled run computes (no seams). `tile_constraint_vectors` computes C^S of
/// one tile from them, reading an R-texel halo.

#include <btfx/core/parallel.hpp>
#include <btfx/extrap/tile.hpp>
#include <btfx/features/colour.hpp>
#include <btfx/features/features.hpp>
#include <btfx/features/histogram_alignment.hpp>
#include <btfx/features/surface_descriptor.hpp>

#include <Eigen/Core>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <tuple>
#include <type_traits>
#include <utility>
#include <vector>

BTFX_BEGIN_NAMESPACE

/// The four images, and their lightness if the set has one, cropped to `t` (a copy: a tile's working set). `t` is
/// in the whole output's texels; a row share (`image_set::first_row`) must hold its rows.
/// \throws btfx::error errc::invalid_argument for a rectangle outside the images.
inline image_set crop(const image_set& s, const tile& t) {
  const index_t y = t.y - s.first_row;
  if (t.x < 0 || y < 0 || t.x + t.width > s[0].width() || y + t.height > s[0].height())
    detail::fail(errc::invalid_argument, "crop: texels (", t.x, ", ", t.y, ") to (", t.x + t.width, ", ",
                 t.y + t.height, ") are not in the images' columns 0 to ", s[0].width(), " and rows ", s.first_row,
                 " to ", s.first_row + s[0].height());
  auto cut = [&](const image<float>& im) {
    image<float> out(t.width, t.height, im.channels());
    for (index_t r = 0; r < t.height; ++r)
      out.planes().middleRows(r * t.width, t.width) = im.planes().middleRows(t.x + im.width() * (y + r), t.width);
    return out;
  };
  image_set out;
  for (size_t o = 0; o < 4; ++o) {
    out[o] = cut(s[o]);
    if (s.has_lightness()) out.lightness[o] = cut(s.lightness[o]);
  }
  return out;
}

namespace detail {
template <class E, class = void>
struct declared_footprint : std::integral_constant<index_t, -1> {};
template <class E>
struct declared_footprint<E, std::void_t<decltype(E::footprint)>>
    : std::integral_constant<index_t, index_t(E::footprint)> {};
/// An extractor without statistics of the whole output, reading `Footprint` texels around each (-1: anything).
template <class Extractor, index_t Footprint>
struct without_statistics {
  struct statistics {};
  static constexpr int passes = 0;
  static constexpr index_t footprint = Footprint;
  static void accumulate(statistics&, const image_set&, int) noexcept {}
  static void merge(statistics&, const statistics&, int) noexcept {}
  static void finish(statistics&, int, double) noexcept {}
  static void compute(const image_set& crop, const statistics&, Eigen::Ref<constraint_matrix> out) {
    Extractor::compute(crop, out);
  }
};
}  // namespace detail

/// \brief How a FeatureExtractor is computed on part of the output with statistics of the whole.
///
/// The primary template covers extractors without statistics of the whole output. `footprint` is how many
/// texels beyond a texel its values read: an extractor that declares `static constexpr index_t footprint`
/// gets a tile plus that halo; one that does not (it may read anything, e.g. standardise over the image) is
/// computed on the whole output for every tile — correct, but no longer bounded by the tile (tiled runs then use
/// one tile). An extractor with statistics of the whole output specialises this template with `statistics`,
/// `passes`, `footprint`, `accumulate(statistics&, const image_set& band, int pass)`, `merge(statistics& to,
/// const statistics& band, int pass)` (adds what pass `pass` sums), `finish(statistics&, int pass, double
/// texels)` and `compute(const image_set& crop, const statistics&, Eigen::Ref<constraint_matrix>)`.
template <class Extractor>
struct tile_statistics : detail::without_statistics<Extractor, detail::declared_footprint<Extractor>::value> {};

/// `colour` reads only its own texel.
template <>
struct tile_statistics<colour> : detail::without_statistics<colour, 0> {};

/// \brief Eq. 4 over the whole output: pass 0 sums ñ₁, ñ₂ (→ μ), pass 1 sums (ñ − μ)² (→ σ), in double; a tile
/// then standardises with them by the rule of `surface_descriptor::standardise` (σ below 1e-6 of the RMS → 0).
template <>
struct tile_statistics<surface_descriptor> {
  struct statistics {
    double sum[2] = {0, 0}, squares[2] = {0, 0};
    double mu[2] = {0, 0}, sigma[2] = {0, 0};
    bool flat[2] = {false, false};  ///< no structure: the difference image becomes 0
  };
  static constexpr int passes = 2;
  static constexpr index_t footprint = 0;
  static void accumulate(statistics& st, const image_set& band, int pass) {
    Eigen::VectorXd n[2];
    surface_descriptor::differences(band, n[0], n[1]);
    for (int i = 0; i < 2; ++i)
      for (index_t t = 0; t < n[i].size(); ++t) {
        if (pass == 0) {
          st.sum[i] += n[i](t);
        } else {
          const double c = n[i](t) - st.mu[i];
          st.squares[i] += c * c;
        }
      }
  }
  static void merge(statistics& to, const statistics& from, int pass) noexcept {
    for (int i = 0; i < 2; ++i) (pass == 0 ? to.sum[i] : to.squares[i]) += pass == 0 ? from.sum[i] : from.squares[i];
  }
  static void finish(statistics& st, int pass, double texels) {
    for (int i = 0; i < 2; ++i) {
      if (pass == 0) {
        st.mu[i] = st.sum[i] / texels;
        continue;
      }
      st.sigma[i] = std::sqrt(st.squares[i] / texels);
      const double rms = std::sqrt(st.mu[i] * st.mu[i] + st.sigma[i] * st.sigma[i]);
      st.flat[i] = !(st.sigma[i] > 1e-6 * rms && st.sigma[i] > 1e-300);
    }
  }
  static void compute(const image_set& crop, const statistics& st, Eigen::Ref<constraint_matrix> out) {
    Eigen::VectorXd n[2];
    surface_descriptor::differences(crop, n[0], n[1]);
    for (int i = 0; i < 2; ++i)
      for (index_t t = 0; t < n[i].size(); ++t)
        out(t, i) = st.flat[i] ? 0.f : float((n[i](t) - st.mu[i]) / st.sigma[i]);
  }
};

namespace detail {
template <class Features>
struct tiled_features {
  static_assert(sizeof(Features) == 0,
                "btfx: tiled extrapolation needs Features = btfx::features<Extractors...>, whose extractors say "
                "through tile_statistics<E> what they need of the whole output (extrap/global_statistics.hpp)");
};
template <class... Extractors>
struct tiled_features<features<Extractors...>> {
  using type = features<Extractors...>;
  using statistics = std::tuple<typename tile_statistics<Extractors>::statistics...>;
  using indices = std::index_sequence_for<Extractors...>;
  /// The texels beyond a texel that C_0 reads; -1 when an extractor does not say (the whole output).
  static constexpr index_t footprint = std::min({tile_statistics<Extractors>::footprint...}) < 0
                                           ? -1
                                           : std::max({tile_statistics<Extractors>::footprint...});
  template <size_t I>
  using traits = tile_statistics<std::tuple_element_t<I, std::tuple<Extractors...>>>;

  /// Passes the extractors with weight ≠ 0 need (an extractor left out of C_0 measures nothing).
  static int passes_for(const feature_params& p) {
    return std::max({(Extractors::weight(p) != 0.0 ? tile_statistics<Extractors>::passes : 0)...});
  }
  static void accumulate(statistics& s, const image_set& band, int pass) { accumulate(s, band, pass, indices{}); }
  static void merge(statistics& to, const statistics& from, int pass) { merge(to, from, pass, indices{}); }
  static void finish(statistics& s, int pass, double texels) { finish(s, pass, texels, indices{}); }
  /// C_0 of a crop (Eq. 5): each extractor with weight ≠ 0, weighted, in the listed order (as `features::base`).
  static void base(const image_set& crop, const statistics& s, const feature_params& p, constraint_matrix& c0) {
    index_t col = 0;
    base(crop, s, p, c0, col, indices{});
  }

 private:
  template <size_t... I>
  static void accumulate(statistics& s, const image_set& band, int pass, std::index_sequence<I...>) {
    ((pass < traits<I>::passes ? traits<I>::accumulate(std::get<I>(s), band, pass) : void()), ...);
  }
  template <size_t... I>
  static void merge(statistics& to, const statistics& from, int pass, std::index_sequence<I...>) {
    ((pass < traits<I>::passes ? traits<I>::merge(std::get<I>(to), std::get<I>(from), pass) : void()), ...);
  }
  template <size_t... I>
  static void finish(statistics& s, int pass, double texels, std::index_sequence<I...>) {
    ((pass < traits<I>::passes ? traits<I>::finish(std::get<I>(s), pass, texels) : void()), ...);
  }
  template <size_t... I>
  static void base(const image_set& crop, const statistics& s, const feature_params& p, constraint_matrix& c0,
                   index_t& col, std::index_sequence<I...>) {
    (append<I, Extractors>(crop, std::get<I>(s), p, c0, col), ...);
  }
  template <size_t I, class E>
  static void append(const image_set& crop, const typename traits<I>::statistics& s, const feature_params& p,
                     constraint_matrix& c0, index_t& col) {
    const double w = E::weight(p);
    if (w == 0.0) return;
    const index_t d = E::dimensions(crop);
    constraint_matrix part(c0.rows(), d);
    traits<I>::compute(crop, s, part);
    c0.middleCols(col, d) = part * float(w);
    col += d;
  }
};
}  // namespace detail

/// \brief What a tile needs of the whole output besides its own halo: f_c (Eq. 2) and the statistics of every
/// extractor of `Features` (μ, σ of Eq. 4 for `surface_descriptor`). The PCA basis of `pca_search` is
/// computed from the sample's C^B, which is global already (the extrapolator builds its index once).
template <class Features>
struct global_statistics {
  index_t width = 0, height = 0;                                   ///< the output (= the scans) in texels
  index_t dimensions = 0;                                          ///< length of C_R
  std::vector<double> alignment;                                   ///< f_c of Eq. 2
  typename detail::tiled_features<Features>::statistics features;  ///< per extractor, in the order of Features
};

/// \brief Which bands of rows the process measures and how every band's partial sums reach it, in band order
/// (`measure_global_statistics`): here all bands, in one process. `mpi::band_split` (btfx/mpi) is one rank's
/// share; since every process merges all bands' sums in band order, the statistics are the same bits either way.
struct all_bands {
  std::pair<index_t, index_t> range(index_t bands) const noexcept { return {0, bands}; }
  std::vector<unsigned char> exchange(std::vector<unsigned char> mine) const { return mine; }
};

namespace detail {
template <class T>
void append_bytes(std::vector<unsigned char>& out, const T& v) {
  static_assert(std::is_trivially_copyable_v<T>, "band sums travel as bytes");
  const auto* p = reinterpret_cast<const unsigned char*>(&v);
  out.insert(out.end(), p, p + sizeof(T));
}
template <class T>
const unsigned char* take_bytes(const unsigned char* p, T& v) {
  static_assert(std::is_trivially_copyable_v<T>, "band sums travel as bytes");
  std::memcpy(&v, p, sizeof(T));
  return p + sizeof(T);
}
template <class Tuple, size_t... I>
void append_tuple(std::vector<unsigned char>& out, const Tuple& t, std::index_sequence<I...>) {
  (append_bytes(out, std::get<I>(t)), ...);
}
template <class Tuple, size_t... I>
const unsigned char* take_tuple(const unsigned char* p, Tuple& t, std::index_sequence<I...>) {
  ((p = take_bytes(p, std::get<I>(t))), ...);
  return p;
}
}  // namespace detail

/// \brief Measures `global_statistics` of the scans against the sample's topview images (Eq. 2, then every
/// extractor's passes over bands of `band_rows` rows of the aligned scans, `threads` at a time). Every band's
/// sums are combined in band order: the result does not depend on the thread count, nor on how `bands` splits
/// the bands between processes (each measuring its bands on its row share of the scans).
/// \throws btfx::error as `validate_image_set` and `histogram_alignment_factors`, and for mismatched channels.
template <class Features, class Bands = all_bands>
global_statistics<Features> measure_global_statistics(const image_set& sample_topviews, const image_set& scans,
                                                      const feature_params& p, unsigned threads = 0,
                                                      index_t band_rows = 64, const Bands& bands = {}) {
  using tf = detail::tiled_features<Features>;
  validate_image_set(scans, "scan");
  validate_image_set(sample_topviews, "sample topview");
  if (scans[0].channels() != sample_topviews[0].channels())
    detail::fail(errc::invalid_input, "the scans have ", scans[0].channels(), " channels, the sample BTF ",
                 sample_topviews[0].channels());
  Features::check(p);
  global_statistics<Features> g;
  g.width = scans[0].width();
  g.height = scans.output_rows();
  g.dimensions = Features::dimensions(scans, p);
  // Eq. 2: the scans' channel sums band by band (`alignment_band_rows`, as `channel_means`), added in band order.
  const tile_grid sum_grid(g.width, g.height, g.width, alignment_band_rows);
  const auto [s0, s1] = bands.range(sum_grid.size());
  const index_t channels = scans[0].channels();
  std::vector<unsigned char> bytes;
  for (index_t b = s0; b < s1; ++b)
    for (double v : band_channel_sums(scans, sum_grid[b].y - scans.first_row, sum_grid[b].height))
      detail::append_bytes(bytes, v);
  bytes = bands.exchange(std::move(bytes));
  if (bytes.size() != size_t(sum_grid.size() * channels) * sizeof(double))
    detail::fail(errc::invalid_argument, "measure_global_statistics: the bands' sums do not cover the ",
                 sum_grid.size(), " bands");
  std::vector<double> mean(size_t(channels), 0.0);
  const unsigned char* at = bytes.data();
  for (index_t b = 0; b < sum_grid.size(); ++b)
    for (index_t c = 0; c < channels; ++c) {
      double v = 0;
      at = detail::take_bytes(at, v);
      mean[size_t(c)] += v;
    }
  for (double& m : mean) m /= 4.0 * double(g.width) * double(g.height);
  g.alignment = histogram_alignment_factors(channel_means(sample_topviews), mean);
  // Every extractor's passes over bands of `band_rows` rows of the aligned scans.
  const tile_grid grid(g.width, g.height, g.width, std::max<index_t>(1, band_rows));
  // Not a structured binding: the lambda below captures b0, which C++17 (and clang 14) do not allow.
  const std::pair<index_t, index_t> band_range = bands.range(grid.size());
  const index_t b0 = band_range.first, b1 = band_range.second;
  for (int pass = 0; pass < tf::passes_for(p); ++pass) {
    std::vector<typename tf::statistics> part(size_t(b1 - b0), g.features);
    parallel_for(b1 - b0, threads, [&](index_t i0, index_t i1) {
      for (index_t i = i0; i < i1; ++i) {
        image_set band = crop(scans, grid[b0 + i]);
        apply_histogram_alignment(band, g.alignment);
        tf::accumulate(part[size_t(i)], band, pass);
      }
    });
    bytes.clear();
    for (const auto& pb : part) detail::append_tuple(bytes, pb, typename tf::indices{});
    bytes = bands.exchange(std::move(bytes));
    typename tf::statistics band_sums = g.features;
    std::vector<unsigned char> one;
    detail::append_tuple(one, band_sums, typename tf::indices{});
    if (bytes.size() != one.size() * size_t(grid.size()))
      detail::fail(errc::invalid_argument, "measure_global_statistics: the bands' statistics do not cover the ",
                   grid.size(), " bands");
    at = bytes.data();
    for (index_t b = 0; b < grid.size(); ++b) {
      at = detail::take_tuple(at, band_sums, typename tf::indices{});
      tf::merge(g.features, band_sums, pass);
    }
    tf::finish(g.features, pass, double(g.width) * double(g.height));
  }
  return g;
}

/// \brief C^S of the texels of `t` (t.texels() × dimensions, raster order in the tile): C_0 (Eq. 5) of `t` and
/// a halo of R plus the extractors' footprint from the aligned scans and `g`, then the (2R + 1)² neighbourhood of
/// Sec. 3.2.4 with texels beyond the output's border repeating its edge texel — exactly what the whole output computes
/// for these texels.
template <class Features>
constraint_matrix tile_constraint_vectors(const image_set& scans, const global_statistics<Features>& g,
                                          const feature_params& p, const tile& t) {
  if (t.empty() || t.x < 0 || t.y < 0 || t.x + t.width > g.width || t.y + t.height > g.height)
    detail::fail(errc::invalid_argument, "tile at (", t.x, ", ", t.y, ") of ", t.width, "x", t.height,
                 " is not a non-empty part of the ", g.width, "x", g.height, " output");
  if (scans[0].width() != g.width || scans.output_rows() != g.height)
    detail::fail(errc::invalid_argument, "the scans are ", scans[0].width(), "x", scans.output_rows(),
                 " but the global statistics were measured on ", g.width, "x", g.height);
  const index_t r = p.radius, f = detail::tiled_features<Features>::footprint;
  const tile h = f < 0 ? tile{0, 0, g.width, g.height} : t.halo(r + f, g.width, g.height);
  image_set in = crop(scans, h);
  apply_histogram_alignment(in, g.alignment);
  constraint_matrix c0(h.texels(), Features::base_dimensions(in, p));
  detail::tiled_features<Features>::base(in, g.features, p, c0);
  if (r == 0 && h == t) return c0;
  const index_t d = c0.cols();
  constraint_matrix cr(t.texels(), g.dimensions);
  for (index_t y = 0; y < t.height; ++y)
    for (index_t x = 0; x < t.width; ++x) {
      index_t c = 0;
      for (index_t dy = -r; dy <= r; ++dy)
        for (index_t dx = -r; dx <= r; ++dx, c += d) {
          const index_t xx = std::clamp<index_t>(t.x + x + dx, 0, g.width - 1) - h.x;
          const index_t yy = std::clamp<index_t>(t.y + y + dy, 0, g.height - 1) - h.y;
          cr.row(x + t.width * y).segment(c, d) = c0.row(xx + h.width * yy);
        }
    }
  return cr;
}

BTFX_END_NAMESPACE
