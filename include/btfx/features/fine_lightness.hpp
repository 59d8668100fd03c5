#pragma once
/// \file
/// \brief `fine_lightness`: the L̃ of Eq. 3 computed before downsampling, as the paper did for its cloth scans
/// (Sec. 4.2: "surface descriptor generation took place before image downsampling to achieve a higher amount
/// of detail").
///
/// L* is a cube root of luminance, so the mean L* over a texel's scan pixels is not the L* of their mean colour:
/// where a texel holds sub-texel contrast (a weave's threads and the gaps between them, shading inside a
/// crease) the fine value is lower, by as much as the contrast; where the texel is uniform both agree. The
/// fine L̃ is taken of the histogram-aligned scans (f_c of Eq. 2, which the caller measures on the texel
/// images), so `surface_descriptor` sees it as it would see the L* of the aligned images.

#include <btfx/core/image_set.hpp>
#include <btfx/core/resample.hpp>
#include <btfx/core/scan_frame.hpp>
#include <btfx/features/registration.hpp>
#include <btfx/features/surface_descriptor.hpp>

#include <array>
#include <cmath>
#include <string>
#include <vector>

BTFX_BEGIN_NAMESPACE

namespace detail {
inline void check_alignment_factors(const image_set& scans, const std::vector<double>& factors) {
  if (index_t(factors.size()) != scans[0].channels())
    fail(errc::invalid_argument, "fine lightness: ", factors.size(), " alignment factors for scans of ",
         scans[0].channels(), " channels");
  for (size_t c = 0; c < factors.size(); ++c)
    if (!std::isfinite(factors[c]) || !(factors[c] > 0))
      fail(errc::invalid_argument, "fine lightness: alignment factor f_", c, " = ", factors[c],
           " must be finite and positive");
  for (size_t o = 0; o < 4; ++o) {
    if (scans[o].empty()) fail(errc::invalid_input, "fine lightness: scan ", o * 90, "° is empty");
    require_finite(scans[o], "fine lightness: scan " + std::to_string(o * 90) + "°");
  }
}
}  // namespace detail

/// \brief L̃ of the four scans `register_scans` registered into `r` (the same scans, `glass_frame` as there):
/// CIELAB L* of every scan pixel with channel c scaled by `factors`[c], then low-passed and resampled onto the
/// registered grid like the colour (`resample_registered`). Assign it to `image_set::lightness` of `r.images`.
/// \throws btfx::error for factors that are not one positive finite value per channel, non-finite scans, or
/// scans of another size than those registered.
inline std::array<image<float>, 4> fine_lightness(const image_set& scans, const registration_result& r,
                                                  const std::vector<double>& factors, bool glass_frame = true) {
  detail::check_alignment_factors(scans, factors);
  std::array<image<float>, 4> out;
  for (size_t o = 0; o < 4; ++o) {
    const image<float> l = lightness_image(scans[o], &factors);
    const image<float> framed = glass_frame ? to_sample_frame(l, double(o) * 90.0) : l;
    if (double(framed.width()) < double(r.crop_x + r.width) * r.factor - 1e-6 ||
        double(framed.height()) < double(r.crop_y + r.height) * r.factor - 1e-6)
      detail::fail(errc::invalid_input, "fine lightness: scan ", o * 90, "° is ", framed.width(), "x", framed.height(),
                   " pixels in the sample frame, too small for the registered ", r.width, "x", r.height, " texels at ",
                   r.factor, " pixels per texel: not the scans that were registered");
    out[o] = resample_registered(framed, o, r);
  }
  return out;
}

/// \brief L̃ of four scans already on one grid, resampled from `from_dpi` to `to_dpi` (as `resample`): the
/// L* of every scan pixel with channel c scaled by `factors`[c], then resampled.
inline std::array<image<float>, 4> fine_lightness(const image_set& scans, double from_dpi, double to_dpi,
                                                  const std::vector<double>& factors, const resample_params& p = {}) {
  detail::check_alignment_factors(scans, factors);
  std::array<image<float>, 4> out;
  for (size_t o = 0; o < 4; ++o) out[o] = resample(lightness_image(scans[o], &factors), from_dpi, to_dpi, p);
  return out;
}

BTFX_END_NAMESPACE
