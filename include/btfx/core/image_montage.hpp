#pragma once
/// \file
/// \brief Laying images out for a picture: `side_by_side` and `enlarge` (whole-pixel magnification).

#include <btfx/core/error.hpp>
#include <btfx/core/image.hpp>

#include <algorithm>
#include <vector>

BTFX_BEGIN_NAMESPACE

/// Places images side by side (same height and channels), separated by `gap` pixels of `fill`.
inline image<float> side_by_side(const std::vector<image<float>>& parts, index_t gap = 4, float fill = 1.f) {
  if (parts.empty()) return {};
  index_t w = 0, h = 0;
  for (const auto& p : parts) w += p.width(), h = std::max(h, p.height());
  w += gap * index_t(parts.size() - 1);
  image<float> out(w, h, parts[0].channels(), fill);
  index_t x0 = 0;
  for (const auto& p : parts) {
    for (index_t y = 0; y < p.height(); ++y)
      for (index_t x = 0; x < p.width(); ++x)
        for (index_t c = 0; c < std::min(p.channels(), out.channels()); ++c) out(x0 + x, y, c) = p(x, y, c);
    x0 += p.width() + gap;
  }
  return out;
}

/// \brief Enlarges `img` by whole pixels (nearest), so a small BTF is not a thumbnail and texels stay visible.
inline image<float> enlarge(const image<float>& img, index_t factor) {
  if (factor < 1 || factor > 4096)
    detail::fail(errc::invalid_argument, "enlarge: factor ", factor, " must be 1 … 4096");
  image<float> big(img.width() * factor, img.height() * factor, img.channels());
  for (index_t y = 0; y < big.height(); ++y)
    for (index_t x = 0; x < big.width(); ++x)
      for (index_t c = 0; c < img.channels(); ++c) big(x, y, c) = img(x / factor, y / factor, c);
  return big;
}

BTFX_END_NAMESPACE
