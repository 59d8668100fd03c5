#pragma once
/// \file
/// \brief Out-of-focus spots in registered scans (the sample lifts off the glass there): detection, and repair
/// of the blurred observations from the sharp ones and the sample's topview images.
///
/// The glass stays put while the sample is turned, so a spot blurs a different part of the sample in each of
/// the four scans, and a texel is rarely blurred in more than one. A blurred value is an average over the
/// neighbourhood: it matches the wrong kind of texel (on leather, a defocus spot of σ = 0.12 mm raised the
/// cross-device error from 11 % to 19.5 %). Detection compares local detail across the four scans: the high-pass
/// energy of L* in a window, each scan normalised by its median, against the median of the four at that texel.
/// Repair: for a texel with blurred scans, the sample texel nearest on the sharp scans' colours (Eq. 1–2
/// aligned) gives the blurred scans' values (its topview colours, scaled back). Texels with more than
/// `max_blurred` blurred scans are left as they are.

#include <btfx/core/colour.hpp>
#include <btfx/core/detail/separable_filter.hpp>
#include <btfx/core/image_set.hpp>
#include <btfx/extrap/search.hpp>
#include <btfx/features/histogram_alignment.hpp>
#include <btfx/features/surface_descriptor.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <vector>

BTFX_BEGIN_NAMESPACE

/// Knobs of `detect_defocus` and `repair_defocus`.
struct defocus_params {
  double detail_sigma = 1.0;  ///< the high-pass removes a Gaussian of this σ (texels) from L*
  double window_sigma = 2.0;  ///< σ (texels) of the window the high-pass energy is averaged over
  double threshold = 0.3;     ///< blurred where the energy is below this fraction of the four scans' median
  index_t grow = 1;           ///< the blurred mask is grown by this many texels (the spot's feathered rim)
  int max_blurred = 2;        ///< texels with more blurred scans than this are not repaired
};

/// Which scans are blurred at each texel: bit o of `mask[t]` for scan o.
struct defocus_map {
  index_t width = 0, height = 0;
  std::vector<unsigned char> mask;
  std::array<index_t, 4> blurred{};  ///< texels blurred in scan o
};

namespace detail {
/// How many scans a `defocus_map::mask` entry marks blurred.
inline int blurred_count(unsigned mask) noexcept {
  return int((mask & 1u) + ((mask >> 1) & 1u) + ((mask >> 2) & 1u) + ((mask >> 3) & 1u));
}
}  // namespace detail

/// \brief Finds out-of-focus areas of four registered scans (same grid, finite values).
inline defocus_map detect_defocus(const image_set& scans, const defocus_params& p = {}) {
  validate_image_set(scans, "defocus detection: scan");
  if (!(p.detail_sigma > 0) || !(p.window_sigma > 0) || !std::isfinite(p.detail_sigma) ||
      !std::isfinite(p.window_sigma) || !(p.threshold >= 0 && p.threshold < 1) || p.grow < 0 || p.max_blurred < 0 ||
      p.max_blurred > 3)
    detail::fail(errc::invalid_argument, "defocus: σ ", p.detail_sigma, " and ", p.window_sigma,
                 " must be finite and positive, threshold ", p.threshold, " in [0, 1), grow ", p.grow,
                 " ≥ 0, max blurred ", p.max_blurred, " in 0 … 3");
  const index_t w = scans[0].width(), h = scans[0].height(), n = w * h;
  detail::planar_map energy(n, 4);
  for (size_t o = 0; o < 4; ++o) {
    const image<float>& im = scans[o];
    const detail::planar_map l = lightness_image(im).planes();
    detail::planar_map smooth = l;
    detail::separable_filter(smooth, w, h, detail::gaussian_taps(p.detail_sigma));
    detail::planar_map e = (l - smooth).array().square().matrix();
    detail::separable_filter(e, w, h, detail::gaussian_taps(p.window_sigma));
    std::vector<float> sorted(e.data(), e.data() + n);
    std::nth_element(sorted.begin(), sorted.begin() + n / 2, sorted.end());
    const double median = sorted[size_t(n / 2)];
    energy.col(index_t(o)) = median > 0 ? (e.array() / float(median)).matrix() : e;
  }
  defocus_map d;
  d.width = w;
  d.height = h;
  std::vector<unsigned char> raw(size_t(n), 0);
  for (index_t t = 0; t < n; ++t) {
    std::array<float, 4> e{energy(t, 0), energy(t, 1), energy(t, 2), energy(t, 3)};
    std::array<float, 4> s = e;
    std::sort(s.begin(), s.end());
    const double mid = 0.5 * (double(s[1]) + double(s[2]));
    for (size_t o = 0; o < 4; ++o)
      if (double(e[o]) < p.threshold * mid) raw[size_t(t)] |= static_cast<unsigned char>(1u << o);
  }
  d.mask = raw;
  for (index_t y = 0; y < h; ++y)
    for (index_t x = 0; x < w; ++x)
      for (index_t dy = -p.grow; dy <= p.grow; ++dy)
        for (index_t dx = -p.grow; dx <= p.grow; ++dx) {
          const index_t xx = std::clamp<index_t>(x + dx, 0, w - 1), yy = std::clamp<index_t>(y + dy, 0, h - 1);
          d.mask[size_t(x + w * y)] |= raw[size_t(xx + w * yy)];
        }
  for (index_t t = 0; t < n; ++t)
    for (size_t o = 0; o < 4; ++o)
      if (d.mask[size_t(t)] & (1u << o)) ++d.blurred[o];
  return d;
}

/// \brief Replaces the blurred observations of `scans` (found by `detect_defocus`) from the sharp ones: per
/// pattern of blurred scans, a `Search` over the sample's topview colours of the sharp orientations.
/// \tparam Search a SearchPolicy (extrap/search.hpp), e.g. `kd_search`
/// \returns the map of what was found (texels repaired: those with 1 … `max_blurred` blurred scans)
template <class Search>
defocus_map repair_defocus(image_set& scans, const image_set& sample_topviews, const defocus_params& p = {},
                           Search search = {}) {
  validate_image_set(sample_topviews, "defocus repair: sample topview");
  const defocus_map d = detect_defocus(scans, p);
  const index_t nc = scans[0].channels(), ns = sample_topviews[0].texels();
  if (sample_topviews[0].channels() != nc)
    detail::fail(errc::invalid_input, "defocus repair: the scans have ", nc, " channels, the sample ",
                 sample_topviews[0].channels());
  std::vector<double> f = histogram_alignment_factors(sample_topviews, scans);  // Eq. 2: scan → sample units
  for (double& fc : f)
    if (!(fc > 0)) fc = 1;  // a black sample channel: nothing to scale
  for (unsigned pattern = 1; pattern < 15; ++pattern) {
    const int blurred = detail::blurred_count(pattern);
    if (blurred > p.max_blurred) continue;
    std::vector<index_t> texels;
    for (index_t t = 0; t < index_t(d.mask.size()); ++t)
      if (d.mask[size_t(t)] == pattern) texels.push_back(t);
    if (texels.empty()) continue;
    const index_t dims = (4 - blurred) * nc;
    constraint_matrix sample(ns, dims), query(index_t(texels.size()), dims);
    index_t col = 0;
    for (unsigned o = 0; o < 4; ++o) {
      if ((pattern >> o) & 1u) continue;
      for (index_t c = 0; c < nc; ++c, ++col) {
        sample.col(col) = sample_topviews[o].plane(c);
        for (size_t j = 0; j < texels.size(); ++j)
          query(index_t(j), col) = float(f[size_t(c)] * double(scans[o].planes()(texels[j], c)));
      }
    }
    search.build(sample);
    match_result m;
    search.query(query, search_params{}, m);
    for (size_t j = 0; j < texels.size(); ++j)
      for (unsigned o = 0; o < 4; ++o)
        if ((pattern >> o) & 1u)
          for (index_t c = 0; c < nc; ++c)
            scans[o].planes()(texels[j], c) = float(double(sample_topviews[o].planes()(m.index[j], c)) / f[size_t(c)]);
  }
  return d;
}

/// \brief After `repair_defocus`, for a set whose `lightness` was computed before downsampling from the blurred
/// scans (`fine_lightness`): each repaired observation's L̃ becomes the L* of its repaired colour scaled by
/// `factors` (f_c of Eq. 2, those the lightness was computed with). Unrepaired texels keep their fine L̃.
inline void repair_lightness(image_set& scans, const defocus_map& d, const std::vector<double>& factors,
                             const defocus_params& p = {}) {
  validate_image_set(scans, "defocus repair: scan");
  if (!scans.has_lightness())
    detail::fail(errc::invalid_argument, "defocus repair: the scans have no lightness to repair");
  if (d.width != scans[0].width() || d.height != scans[0].height())
    detail::fail(errc::invalid_argument, "defocus repair: a ", d.width, "x", d.height, " defocus map for ",
                 scans[0].width(), "x", scans[0].height(), " scans");
  for (size_t o = 0; o < 4; ++o) {
    const image<float> l = lightness_image(scans[o], &factors);
    for (index_t t = 0; t < l.texels(); ++t) {
      const unsigned m = d.mask[size_t(t)];
      if (((m >> o) & 1u) && detail::blurred_count(m) <= p.max_blurred)
        scans.lightness[o].planes()(t, 0) = l.planes()(t, 0);
    }
  }
}

BTFX_END_NAMESPACE
