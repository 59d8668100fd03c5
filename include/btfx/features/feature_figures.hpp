#pragma once
/// \file
/// \brief Pictures of the constraint pipeline: `histogram_figure` (Fig. 2: one channel's histogram of the BTF
/// images, of the scans before and after histogram alignment) and `descriptor_figure` (Fig. 3: a scan and its
/// surface descriptors n₁, n₂). Both return linear images in [0, 1] (white background), ready for
/// `write_png_srgb8`.

#include <btfx/core/image_montage.hpp>
#include <btfx/core/image_set.hpp>
#include <btfx/features/surface_descriptor.hpp>

#include <algorithm>
#include <cmath>
#include <initializer_list>
#include <vector>

BTFX_BEGIN_NAMESPACE

/// Knobs of `histogram_figure`.
struct histogram_figure_params {
  index_t channel = 0;     ///< the colour channel shown (Fig. 2 shows red)
  index_t bins = 128;      ///< bars per panel; every panel shares the value range
  index_t bin_width = 2;   ///< pixels per bar
  index_t height = 120;    ///< panel height, pixels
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

inline image<float> histogram_panel(const image_set& s, const histogram_figure_params& p, double hi) {
  std::vector<double> count(size_t(p.bins), 0.0);
  for (const auto& im : s)
    if (p.channel < im.channels())
      for (index_t t = 0; t < im.texels(); ++t) {
        const double v = im.planes()(t, p.channel);
        if (!std::isfinite(v) || v < 0 || v > hi) continue;
        count[size_t(std::min<index_t>(p.bins - 1, index_t(v / hi * double(p.bins))))] += 1;
      }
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

/// \brief Fig. 2: histograms of channel `p.channel` over the four BTF images, the scans before and the scans
/// after histogram alignment (Eq. 1–2), side by side on one value axis [0, the largest 99.5 % quantile].
/// Non-finite and negative values are not counted.
inline image<float> histogram_figure(const image_set& btf_images, const image_set& scans_before, const image_set& scans_after,
                                     const histogram_figure_params& p = {}) {
  if (p.channel < 0 || p.bins < 2 || p.bin_width < 1 || p.height < 8)
    detail::fail(errc::invalid_argument, "histogram_figure: channel ", p.channel, ", ", p.bins, " bins of ", p.bin_width,
                 " px, height ", p.height, " (channel ≥ 0, ≥ 2 bins, ≥ 1 px, height ≥ 8)");
  double hi = 0;
  for (const image_set* s : {&btf_images, &scans_before, &scans_after})
    hi = std::max(hi, detail::channel_quantile({&(*s)[0], &(*s)[1], &(*s)[2], &(*s)[3]}, p.channel, 0.995));
  if (!(hi > 0)) hi = 1;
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

BTFX_END_NAMESPACE
