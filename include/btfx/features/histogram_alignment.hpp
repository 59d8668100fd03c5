#pragma once
/// \file
/// \brief Histogram alignment (Eq. 1–2): scale each scan channel so its mean over all four scans equals
/// the mean of the BTF's topview images, I^S = f_c · I^{S_cc} with f_c = μ(I^B, c) / μ(I^{S_cc}, c).

#include <btfx/core/image_set.hpp>

#include <cmath>
#include <limits>
#include <vector>

BTFX_BEGIN_NAMESPACE

/// Per-channel means over all four images, accumulated in double.
/// \throws btfx::error `errc::invalid_input` when the images are empty or differ in their channel counts.
inline std::vector<double> channel_means(const image_set& s) {
  for (const auto& im : s) {
    if (im.empty()) detail::fail(errc::invalid_input, "histogram alignment: an image of the set is empty");
    if (im.channels() != s[0].channels())
      detail::fail(errc::invalid_input, "histogram alignment: the images of one set have ", s[0].channels(), " and ",
                   im.channels(), " channels");
  }
  std::vector<double> mean(size_t(s[0].channels()), 0.0);
  double n = 0;
  for (const auto& im : s) {
    for (index_t c = 0; c < im.channels(); ++c) mean[size_t(c)] += im.plane(c).template cast<double>().sum();
    n += double(im.texels());
  }
  for (double& m : mean) m /= n;
  return mean;
}

/// \brief The factors f_c of Eq. 2.
/// A scan channel whose mean is not positive (black or missing) cannot be scaled to match: its factor is
/// 1 (the channel then carries no colour information either way) — documented in docs/features.md. So is a
/// channel whose mean is not finite (NaN or Inf pixels: `validate_image_set` refuses those before matching),
/// and one whose factor would exceed 1e12 (a practically black scan channel against a bright sample).
inline std::vector<double> histogram_alignment_factors(const image_set& btf_images, const image_set& scans) {
  const auto mb = channel_means(btf_images), ms = channel_means(scans);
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
