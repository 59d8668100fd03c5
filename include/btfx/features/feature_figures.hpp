#pragma once
/// \file
/// \brief Pictures of the constraint pipeline: `histogram_figure` (Fig. 2: one channel's histogram of the BTF
/// images, of the scans before and after histogram alignment) and `descriptor_figure` (Fig. 3: a scan and its
/// surface descriptors n₁, n₂) and `registration_figure` (the registered scans over each other and against their
/// same-light predictions). All return linear images in [0, 1] (white background), ready for `write_png_srgb8`.
/// `histogram_plot` is Fig. 2 as a chart with titled axes and a legend (core/plot.hpp).

#include <btfx/core/image_montage.hpp>
#include <btfx/core/image_set.hpp>
#include <btfx/features/surface_descriptor.hpp>
#include <btfx/core/plot.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <initializer_list>
#include <string>
#include <utility>
#include <vector>

BTFX_BEGIN_NAMESPACE

/// Knobs of `histogram_figure`.
struct histogram_figure_params {
  index_t channel = 0;    ///< the colour channel shown (Fig. 2 shows red)
  index_t bins = 128;     ///< bars per panel; every panel shares the value range
  index_t bin_width = 2;  ///< pixels per bar
  index_t height = 120;   ///< panel height, pixels
};

namespace detail {
/// `q`-quantile of the finite values of channel c over the images (0 when there are none).
inline double channel_quantile(std::initializer_list<const image<float>*> images, index_t c, double q) {
  std::vector<float> v;
  for (const image<float>* im_ptr : images)
    if (const auto& im = *im_ptr; c < im.channels())
      for (index_t t = 0; t < im.texels(); ++t)
        if (std::isfinite(im.planes()(t, c))) v.push_back(im.planes()(t, c));
  if (v.empty()) return 0;
  const size_t at = std::min(v.size() - 1, size_t(q * double(v.size())));
  std::nth_element(v.begin(), v.begin() + std::ptrdiff_t(at), v.end());
  return v[at];
}

/// Pixels of channel `c` in each of `bins` equal bins over [0, hi] (non-finite, negative and larger values not
/// counted).
inline std::vector<double> histogram_counts(const image_set& s, index_t c, index_t bins, double hi) {
  std::vector<double> count(size_t(bins), 0.0);
  for (const auto& im : s)
    if (c < im.channels())
      for (index_t t = 0; t < im.texels(); ++t) {
        const double v = im.planes()(t, c);
        if (!std::isfinite(v) || v < 0 || v > hi) continue;
        count[size_t(std::min<index_t>(bins - 1, index_t(v / hi * double(bins))))] += 1;
      }
  return count;
}

inline image<float> histogram_panel(const image_set& s, const histogram_figure_params& p, double hi) {
  const std::vector<double> count = histogram_counts(s, p.channel, p.bins, hi);
  const double peak = *std::max_element(count.begin(), count.end());
  image<float> panel(p.bins * p.bin_width, p.height, 3, 1.f);
  const float colour[3] = {p.channel == 0 ? 0.8f : 0.15f, p.channel == 1 ? 0.7f : 0.15f, p.channel == 2 ? 0.8f : 0.15f};
  for (index_t b = 0; b < p.bins; ++b) {
    const index_t bar = peak > 0 ? index_t(std::lround(count[size_t(b)] / peak * double(p.height - 1))) : 0;
    for (index_t y = p.height - bar; y < p.height; ++y)
      for (index_t x = b * p.bin_width; x < (b + 1) * p.bin_width; ++x)
        for (index_t c = 0; c < 3; ++c) panel(x, y, c) = colour[c];
  }
  for (index_t x = 0; x < panel.width(); ++x)
    for (index_t c = 0; c < 3; ++c) panel(x, p.height - 1, c) = 0.f;  // the axis
  return panel;
}
}  // namespace detail

namespace detail {
inline void check_histogram_params(const histogram_figure_params& p) {
  if (p.channel < 0 || p.bins < 2 || p.bin_width < 1 || p.height < 8)
    fail(errc::invalid_argument, "histogram_figure: channel ", p.channel, ", ", p.bins, " bins of ", p.bin_width,
         " px, height ", p.height, " (channel ≥ 0, ≥ 2 bins, ≥ 1 px, height ≥ 8)");
}
/// The common value range of Fig. 2: [0, the largest 99.5 % quantile of the three sets] (1 when all are dark).
inline double histogram_range(const image_set& a, const image_set& b, const image_set& c, index_t channel) {
  double hi = 0;
  for (const image_set* s : {&a, &b, &c})
    hi = std::max(hi, channel_quantile({&(*s)[0], &(*s)[1], &(*s)[2], &(*s)[3]}, channel, 0.995));
  return hi > 0 ? hi : 1;
}
}  // namespace detail

/// \brief Fig. 2 as a chart to read: the histograms of channel `p.channel` of the BTF's topview images, the scans
/// before and the scans after histogram alignment (Eq. 1–2) as outlines on one value axis, each bin's share of the
/// set's pixels in %, titled axes and a legend. Write it with `plot_svg` and `plot_image` (core/plot.hpp).
inline plot histogram_plot(const image_set& btf_images, const image_set& scans_before, const image_set& scans_after,
                           const histogram_figure_params& p = {}) {
  detail::check_histogram_params(p);
  const double hi = detail::histogram_range(btf_images, scans_before, scans_after, p.channel);
  const char name = p.channel < 3 ? "RGB"[p.channel] : '?';
  plot out;
  out.title = std::string("Fig. 2, channel ") + name + ": histogram alignment (Eq. 1-2)";
  out.x.title = std::string("linear value of channel ") + name + " (reflectance units)";
  out.y.title = "share of the pixels per bin (%)";
  out.y.lo = 0;
  const std::array<float, 3> tint{p.channel == 0 ? 0.8f : 0.15f, p.channel == 1 ? 0.6f : 0.15f,
                                  p.channel == 2 ? 0.8f : 0.15f};
  const std::pair<const image_set*, const char*> sets[3] = {{&btf_images, "BTF topview images"},
                                                            {&scans_before, "scans before alignment"},
                                                            {&scans_after, "scans after alignment"}};
  const std::array<float, 3> colours[3] = {{0, 0, 0}, {0.6f, 0.6f, 0.6f}, tint};
  for (int i = 0; i < 3; ++i) {
    plot_series s;
    s.name = sets[i].second, s.kind = plot_series::style::steps, s.colour = colours[i];
    const std::vector<double> count = detail::histogram_counts(*sets[i].first, p.channel, p.bins, hi);
    double total = 0;
    for (const double c : count) total += c;
    for (index_t b = 0; b <= p.bins; ++b) s.x.push_back(hi * double(b) / double(p.bins));
    for (const double c : count) s.y.push_back(total > 0 ? 100 * c / total : 0.0);
    out.series.push_back(std::move(s));
  }
  return out;
}

/// \brief Fig. 2: histograms of channel `p.channel` over the four BTF images, the scans before and the scans
/// after histogram alignment (Eq. 1–2), side by side on one value axis [0, the largest 99.5 % quantile].
/// Non-finite and negative values are not counted.
inline image<float> histogram_figure(const image_set& btf_images, const image_set& scans_before,
                                     const image_set& scans_after, const histogram_figure_params& p = {}) {
  detail::check_histogram_params(p);
  const double hi = detail::histogram_range(btf_images, scans_before, scans_after, p.channel);
  return side_by_side({detail::histogram_panel(btf_images, p, hi), detail::histogram_panel(scans_before, p, hi),
                       detail::histogram_panel(scans_after, p, hi)},
                      8, 1.f);
}

/// \brief Fig. 3: image I_{0°} (scaled so its 99th percentile is 0.9) beside the surface descriptors n₁, n₂
/// (Eq. 3–4) shown as grey, 0.5 ± n / 6 (±3σ spans black to white).
inline image<float> descriptor_figure(const image_set& images) {
  validate_image_set(images, "descriptor figure");
  const index_t w = images[0].width(), h = images[0].height(), nc = images[0].channels();
  constraint_matrix n(images[0].texels(), 2);
  surface_descriptor::compute(images, n);
  double p99 = 0;
  for (index_t c = 0; c < nc; ++c) p99 = std::max(p99, detail::channel_quantile({&images[0]}, c, 0.99));
  const double scale = p99 > 0 ? 0.9 / p99 : 1.0;
  image<float> scan(w, h, 3), n1(w, h, 3), n2(w, h, 3);
  for (index_t t = 0; t < images[0].texels(); ++t)
    for (index_t c = 0; c < 3; ++c) {
      scan.planes()(t, c) = float(std::clamp(double(images[0].planes()(t, std::min(c, nc - 1))) * scale, 0.0, 1.0));
      n1.planes()(t, c) = float(std::clamp(0.5 + double(n(t, 0)) / 6, 0.0, 1.0));
      n2.planes()(t, c) = float(std::clamp(0.5 + double(n(t, 1)) / 6, 0.0, 1.0));
    }
  return side_by_side({scan, n1, n2}, 4, 1.f);
}

/// \brief I_o − P_o for registered scans: P_o = I_{o+90°} + I_{o−90°} − I_{o+180°}, scan o's prediction under its own
/// light from the other three (docs/calibration.md#same-light), zero for Lambertian shading where the four are
/// registered; a misregistered scan leaves the relief's edges in it.
inline image<float> same_light_residual(const image_set& registered, size_t o) {
  validate_image_set(registered, "same-light residual");
  if (o > 3) detail::fail(errc::invalid_argument, "same-light residual: scan ", o, " of 4");
  image<float> r = registered[o];
  r.planes() += registered[(o + 2) % 4].planes() - registered[(o + 1) % 4].planes() - registered[(o + 3) % 4].planes();
  return r;
}

/// \brief What registration found, to check by eye: a row per scan o of the registered set (at the texel pitch,
/// magnified to ≥ 128 px) — scan 0 and scan o in a checkerboard of `cell`-texel squares, each scaled by its own
/// mean so the light's brightness does not hide the edges (row 0: scan 0 alone); scan o; its same-light
/// prediction P_o; and I_o − P_o as grey, 0.5 ± 2 (I_o − P_o) on the scale of the scans (`same_light_residual`).
/// A misplaced scan shows as edges that break at the checkerboard's squares and as relief in the residual.
inline image<float> registration_figure(const image_set& registered, index_t cell = 8) {
  validate_image_set(registered, "registration figure");
  if (cell < 1) detail::fail(errc::invalid_argument, "registration figure: checkerboard squares of ", cell, " texels");
  const index_t w = registered[0].width(), h = registered[0].height(), nc = registered[0].channels();
  double p99 = 0;
  std::array<double, 4> mean{};
  for (size_t o = 0; o < 4; ++o) {
    for (index_t c = 0; c < nc; ++c) p99 = std::max(p99, detail::channel_quantile({&registered[o]}, c, 0.99));
    mean[o] = registered[o].planes().template cast<double>().mean();
  }
  const double scale = p99 > 0 ? 0.9 / p99 : 1.0;
  auto grey_or_rgb = [&](auto&& value) {  // value(t, c) in scan units → a 3-channel panel
    image<float> panel(w, h, 3);
    for (index_t t = 0; t < w * h; ++t)
      for (index_t c = 0; c < 3; ++c) panel.planes()(t, c) = float(std::clamp(value(t, std::min(c, nc - 1)), 0.0, 1.0));
    return panel;
  };
  const index_t magnify = std::max<index_t>(1, (128 + std::min(w, h) - 1) / std::max<index_t>(1, std::min(w, h)));
  std::vector<image<float>> rows;
  for (size_t o = 0; o < 4; ++o) {
    const image<float> residual = same_light_residual(registered, o);
    // Both scans of the checkerboard at scan 0's mean brightness.
    const double k0 = scale, ko = mean[o] > 0 ? scale * mean[0] / mean[o] : scale;
    const image<float> checker = grey_or_rgb([&](index_t t, index_t c) {
      const bool other = ((t % w) / cell + (t / w) / cell) % 2 == 1;
      return other ? ko * double(registered[o].planes()(t, c)) : k0 * double(registered[0].planes()(t, c));
    });
    const image<float> scan =
        grey_or_rgb([&](index_t t, index_t c) { return scale * double(registered[o].planes()(t, c)); });
    const image<float> prediction = grey_or_rgb(
        [&](index_t t, index_t c) { return scale * double(registered[o].planes()(t, c) - residual.planes()(t, c)); });
    const image<float> difference =
        grey_or_rgb([&](index_t t, index_t c) { return 0.5 + 2 * scale * double(residual.planes()(t, c)); });
    rows.push_back(side_by_side(
        {enlarge(checker, magnify), enlarge(scan, magnify), enlarge(prediction, magnify), enlarge(difference, magnify)},
        4, 1.f));
  }
  return one_above_another(rows, 4, 1.f);
}

BTFX_END_NAMESPACE
