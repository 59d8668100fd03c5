#pragma once
/// \file
/// \brief Histogram alignment (Eq. 1–2): scale each scan channel so its mean over all four scans equals
/// the mean of the BTF's topview images, I^S = f_c · I^{S_cc} with f_c = μ(I^B, c) / μ(I^{S_cc}, c).

#include <btfx/features/image_set.hpp>

#include <cmath>
#include <vector>

BTFX_BEGIN_NAMESPACE

/// Per-channel means over all four images, accumulated in double.
inline std::vector<double> channel_means(const image_set& s) {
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
/// 1 (the channel then carries no colour information either way) — documented in docs/features.md.
inline std::vector<double> histogram_alignment_factors(const image_set& btf_images, const image_set& scans) {
  const auto mb = channel_means(btf_images), ms = channel_means(scans);
  if (mb.size() != ms.size())
    detail::fail(errc::invalid_input, "histogram alignment: the BTF images have ", mb.size(), " channels, the scans ",
                 ms.size());
  std::vector<double> f(mb.size(), 1.0);
  for (size_t c = 0; c < f.size(); ++c) {
    const double scale = std::max(std::abs(mb[c]), std::abs(ms[c]));
    if (ms[c] > 1e-12 * std::max(scale, 1e-30) && std::isfinite(mb[c] / ms[c])) f[c] = mb[c] / ms[c];
  }
  return f;
}

/// Applies Eq. 1 in place.
inline void apply_histogram_alignment(image_set& scans, const std::vector<double>& f) {
  for (auto& im : scans)
    for (index_t c = 0; c < im.channels(); ++c) im.plane(c) *= float(f[size_t(c)]);
}

BTFX_END_NAMESPACE
