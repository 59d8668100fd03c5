#pragma once
/// \file
/// \brief Laying images out for a picture: `side_by_side`, `one_above_another` and `enlarge` (whole-pixel
/// magnification).

#include <btfx/core/error.hpp>
#include <btfx/core/image.hpp>

#include <algorithm>
#include <vector>

BTFX_BEGIN_NAMESPACE

namespace detail {
/// `parts` in a row (`across`) or a column, separated by `gap` pixels of `fill`.
inline image<float> stack_images(const std::vector<image<float>>& parts, index_t gap, float fill, bool across) {
  if (parts.empty()) return {};
  index_t along = gap * index_t(parts.size() - 1), thick = 0;
  for (const auto& p : parts)
    along += across ? p.width() : p.height(), thick = std::max(thick, across ? p.height() : p.width());
  image<float> out(across ? along : thick, across ? thick : along, parts[0].channels(), fill);
  index_t at = 0;
  for (const auto& p : parts) {
    for (index_t y = 0; y < p.height(); ++y)
      for (index_t x = 0; x < p.width(); ++x)
        for (index_t c = 0; c < std::min(p.channels(), out.channels()); ++c)
          out(across ? at + x : x, across ? y : at + y, c) = p(x, y, c);
    at += (across ? p.width() : p.height()) + gap;
  }
  return out;
}
}  // namespace detail

/// Places images side by side (same channels), separated by `gap` pixels of `fill`.
inline image<float> side_by_side(const std::vector<image<float>>& parts, index_t gap = 4, float fill = 1.f) {
  return detail::stack_images(parts, gap, fill, true);
}

/// Places images one above another (same channels), separated by `gap` rows of `fill`.
inline image<float> one_above_another(const std::vector<image<float>>& parts, index_t gap = 4, float fill = 1.f) {
  return detail::stack_images(parts, gap, fill, false);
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
