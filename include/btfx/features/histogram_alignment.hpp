#pragma once
/// \file
/// \brief Histogram alignment (Eq. 1–2): scale each scan channel so its mean over all four scans equals
/// the mean of the BTF's topview images, I^S = f_c · I^{S_cc} with f_c = μ(I^B, c) / μ(I^{S_cc}, c).

#include <btfx/core/image_set.hpp>

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

BTFX_BEGIN_NAMESPACE

/// Rows of the output per band of Eq. 2's sums (`channel_means`, `measure_global_statistics`).
inline constexpr index_t alignment_band_rows = 64;

/// \brief The sums of each channel over the four images' rows `y` … `y + rows − 1`, in double, texel by texel:
/// a band of Eq. 2's means. The order is fixed, so a band summed in any process gives the same bits.
inline std::vector<double> band_channel_sums(const image_set& s, index_t y, index_t rows) {
  const index_t channels = s[0].channels(), w = s[0].width();
  if (y < 0 || rows < 0 || y + rows > s[0].height())
    detail::fail(errc::invalid_argument, "histogram alignment: rows ", y, " to ", y + rows, " of images of ",
                 s[0].height(), " rows");
  std::vector<double> sum(size_t(channels), 0.0);
  for (const auto& im : s)
    for (index_t c = 0; c < channels; ++c) {
      const float* p = im.planes().col(c).data() + y * w;
      double acc = 0;
      for (index_t t = 0; t < rows * w; ++t) acc += double(p[t]);
      sum[size_t(c)] += acc;
    }
  return sum;
}

/// Per-channel means over all four images, accumulated in double band by band (`alignment_band_rows`).
/// \throws btfx::error `errc::invalid_input` when the images are empty or differ in their channel counts.
inline std::vector<double> channel_means(const image_set& s) {
  for (const auto& im : s) {
    if (im.empty()) detail::fail(errc::invalid_input, "histogram alignment: an image of the set is empty");
    if (im.channels() != s[0].channels() || im.width() != s[0].width() || im.height() != s[0].height())
      detail::fail(errc::invalid_input, "histogram alignment: the images of one set are ", s[0].width(), "x",
                   s[0].height(), "x", s[0].channels(), " and ", im.width(), "x", im.height(), "x", im.channels());
  }
  std::vector<double> mean(size_t(s[0].channels()), 0.0);
  const index_t h = s[0].height();
  for (index_t y = 0; y < h; y += alignment_band_rows) {
    const std::vector<double> b = band_channel_sums(s, y, std::min(alignment_band_rows, h - y));
    for (size_t c = 0; c < mean.size(); ++c) mean[c] += b[c];
  }
  for (double& m : mean) m /= 4.0 * double(s[0].width()) * double(h);
  return mean;
}

/// \brief The factors f_c of Eq. 2 from the channel means of the BTF's topview images (`mb`) and of the scans (`ms`).
/// A scan channel whose mean is not positive (black or missing) cannot be scaled to match: its factor is
/// 1 (the channel then carries no colour information either way) — documented in docs/features.md. So is a
/// channel whose mean is not finite (NaN or Inf pixels: `validate_image_set` refuses those before matching),
/// and one whose factor would exceed 1e12 (a practically black scan channel against a bright sample).
inline std::vector<double> histogram_alignment_factors(const std::vector<double>& mb, const std::vector<double>& ms) {
  if (mb.size() != ms.size())
    detail::fail(errc::invalid_input, "histogram alignment: the BTF images have ", mb.size(), " channels, the scans ",
                 ms.size());
  std::vector<double> f(mb.size(), 1.0);
  for (size_t c = 0; c < f.size(); ++c) {
    if (!std::isfinite(mb[c]) || !std::isfinite(ms[c])) continue;  // screen before comparing (a NaN would trap)
    const double scale = std::max(std::abs(mb[c]), std::abs(ms[c]));
    if (ms[c] > 1e-12 * std::max(scale, 1e-30)) f[c] = mb[c] / ms[c];  // |f| < 1e12: cannot overflow
  }
  return f;
}
/// The factors f_c of Eq. 2 from the images (`channel_means` of both sets).
inline std::vector<double> histogram_alignment_factors(const image_set& btf_images, const image_set& scans) {
  return histogram_alignment_factors(channel_means(btf_images), channel_means(scans));
}

/// \brief Applies Eq. 1 in place (products in double; non-finite pixels are left for `validate_image_set`).
/// \throws btfx::error `errc::invalid_argument` for a factor count other than the channel count or a factor
/// that is not finite, `errc::invalid_input` when a scaled pixel would overflow a float.
inline void apply_histogram_alignment(image_set& scans, const std::vector<double>& f) {
  for (auto& im : scans) {
    if (index_t(f.size()) != im.channels())
      detail::fail(errc::invalid_argument, "histogram alignment: ", f.size(), " factors for ", im.channels(),
                   " channels");
    for (index_t c = 0; c < im.channels(); ++c) {
      const double fc = f[size_t(c)];
      if (!std::isfinite(fc)) detail::fail(errc::invalid_argument, "histogram alignment: factor ", c, " is not finite");
      for (index_t t = 0; t < im.texels(); ++t) {
        float& v = im.planes()(t, c);
        if (!std::isfinite(v)) continue;
        const double scaled = double(v) * fc;
        if (std::abs(scaled) > double(std::numeric_limits<float>::max()))
          detail::fail(errc::invalid_input, "histogram alignment: scan pixel (", t % im.width(), ", ", t / im.width(),
                       ") channel ", c, " = ", v, " times f_c = ", fc, " overflows a float");
        v = float(scaled);
      }
    }
  }
}

BTFX_END_NAMESPACE
