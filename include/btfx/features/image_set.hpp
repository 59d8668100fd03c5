#pragma once
/// \file
/// \brief `image_set`: the four differently lit images I_{0°}, I_{90°}, I_{180°}, I_{270°} of Sec. 3.2.

#include <btfx/core/image.hpp>

#include <array>
#include <string>

BTFX_BEGIN_NAMESPACE

/// Four RGB images of one surface, lit from φ = 0°, 90°, 180°, 270° (docs/conventions.md).
using image_set = std::array<image<float>, 4>;

/// Throws a `btfx::error` unless the four images have one size, the same channel count and finite pixels.
inline void validate_image_set(const image_set& s, const std::string& what) {
  for (size_t o = 0; o < 4; ++o) {
    const auto& im = s[o];
    if (im.empty()) detail::fail(errc::invalid_input, what, " image ", o * 90, "° is empty");
    if (im.width() != s[0].width() || im.height() != s[0].height() || im.channels() != s[0].channels())
      detail::fail(errc::invalid_input, what, " image ", o * 90, "° is ", im.width(), "x", im.height(), "x",
                   im.channels(), " but image 0° is ", s[0].width(), "x", s[0].height(), "x", s[0].channels(),
                   ": the four images must be registered to one grid");
    require_finite(im, what + " image " + std::to_string(o * 90) + "°");
  }
}

BTFX_END_NAMESPACE
