#pragma once
/// \file
/// \brief `image_set`: the four differently lit images I_{0°}, I_{90°}, I_{180°}, I_{270°} of Sec. 3.2, and
/// optionally their lightness L̃ computed elsewhere (at the scans' resolution, before downsampling: Sec. 4.2).

#include <btfx/core/image.hpp>

#include <array>
#include <string>
#include <utility>

BTFX_BEGIN_NAMESPACE

/// \brief Four RGB images of one surface, lit from φ = 0°, 90°, 180°, 270° (docs/conventions.md).
///
/// `lightness` is empty unless the L̃ of Eq. 3 was computed elsewhere: the paper computed the cloth scans'
/// surface descriptors before downsampling them (Sec. 4.2; `fine_lightness`). Then it holds one single-channel
/// CIELAB L* image per orientation on the images' grid, of the histogram-aligned images (Eq. 1), and
/// `surface_descriptor` uses it instead of the L* of the images; histogram alignment leaves it as it is.
struct image_set : std::array<image<float>, 4> {
  image_set() = default;
  image_set(std::array<image<float>, 4> images)
      : std::array<image<float>, 4>(std::move(images)) {}  // NOLINT: implicit by design
  std::array<image<float>, 4> lightness;                   ///< L̃ per orientation, or four empty images
  /// \brief A row share (one rank's part of an MPI job, btfx/mpi): the images hold rows `first_row` … of an output
  /// of `whole_rows` rows (0: the images are the whole output).
  index_t first_row = 0, whole_rows = 0;
  bool has_lightness() const noexcept { return !lightness[0].empty(); }
  /// The rows of the whole output.
  index_t output_rows() const noexcept { return whole_rows > 0 ? whole_rows : (*this)[0].height(); }
};

/// Throws a `btfx::error` unless the four images have one size, the same channel count and finite pixels, and
/// the lightness images, if any, are single-channel, finite and on the same grid.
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
  if (!s.has_lightness()) {
    for (size_t o = 1; o < 4; ++o)
      if (!s.lightness[o].empty())
        detail::fail(errc::invalid_input, what, " lightness ", o * 90,
                     "° is given but lightness 0° is not: give all four or none");
    return;
  }
  for (size_t o = 0; o < 4; ++o) {
    const auto& l = s.lightness[o];
    if (l.width() != s[0].width() || l.height() != s[0].height() || l.channels() != 1)
      detail::fail(errc::invalid_input, what, " lightness ", o * 90, "° is ", l.width(), "x", l.height(), "x",
                   l.channels(), " but must be ", s[0].width(), "x", s[0].height(),
                   "x1 (one L* value per texel of the images)");
    require_finite(l, what + " lightness " + std::to_string(o * 90) + "°");
  }
}

BTFX_END_NAMESPACE
