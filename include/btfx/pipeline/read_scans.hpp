#pragma once
/// \file
/// \brief `read_scans`: the four scan files as `prepare_scans` takes them. Scans far larger than the texel grid
/// needs (a full A4 glass at 1200 dpi: 10 205 × 14 031 pixels, 1.7 GB each as float RGB) are binned as they are read,
/// to no less than twice the texel pitch, after the steps that must see the raw values: counting saturated pixels
/// and the colour correction (not linear, so it cannot follow the binning). Four float copies at full resolution
/// never exist (docs/performance.md#a4).
///
/// Part of btfx::image_io (reads image files).

#include <btfx/core/parallel.hpp>
#include <btfx/features/colour_calibration.hpp>
#include <btfx/io/binned_image.hpp>
#include <btfx/io/btf_file.hpp>
#include <btfx/pipeline/scan_preparation.hpp>

#include <cmath>
#include <string>
#include <vector>

BTFX_BEGIN_NAMESPACE

/// \brief The binning `read_scans` applies to a `width` × `height` scan: 1 below `s.bin_above_pixels` or without a
/// scan dpi, else the largest b that keeps scan dpi / b at least twice the texel pitch `texel_dpi`.
inline index_t scan_binning(index_t width, index_t height, const scan_preparation_params& s, double texel_dpi) {
  if (!s.scan_dpi || double(width) * double(height) <= double(s.bin_above_pixels)) return 1;
  return std::max<index_t>(1, index_t(std::floor(*s.scan_dpi / (2 * texel_dpi) + 1e-9)));
}

/// \brief Reads the four scans `files` (0°, 90°, 180°, 270°) for `prepare_scans(…, sample, p)`: whole, or, above
/// `bin_above_pixels`, binned as they are read (`scan_binning`), each raw row counted for saturation and, with
/// `p.preparation.calibration`, linearised before it is summed; the scans on `p.extrapolation.search.threads`. The
/// result records what was done, so `prepare_scans` does not do it twice and takes the scans' dpi as scan dpi /
/// binning. \throws btfx::error as `read_image`; `errc::invalid_input` for a non-finite pixel of a binned scan.
template <class = void>
raw_scans read_scans(const std::vector<std::string>& files, const btf_file& sample, const pipeline_params& p) {
  if (files.size() != 4)
    detail::fail(errc::invalid_argument, "read_scans: ", files.size(), " scan files; give four, 0°, 90°, 180°, 270°");
  const scan_preparation_params& s = p.preparation;
  raw_scans raw;
  raw.files = files;
  const double texel_dpi = scan_texel_dpi(s, sample);
  const image_shape shape = read_image_shape(files[0]);
  raw.binned = scan_binning(shape.width, shape.height, s, texel_dpi);
  if (raw.binned == 1) {
    for (size_t o = 0; o < 4; ++o) raw.images[o] = read_image(files[o]);
    return raw;
  }
  const std::optional<tabulated_correction> linearise =
      s.calibration ? std::optional<tabulated_correction>(*s.calibration) : std::nullopt;
  auto read_one = [&](size_t o) {
    index_t saturated = 0, pixels = 0;
    raw.images[o] = read_binned_image(files[o], raw.binned, [&](index_t y, float* v, index_t w, index_t nc) {
      for (index_t x = 0; x < w; ++x) {
        float top = 0;
        for (index_t c = 0; c < nc; ++c) {
          if (!std::isfinite(v[x * nc + c]))
            detail::fail(errc::invalid_input, "scan ", files[o], ": pixel (", x, ", ", y, ") channel ", c,
                         " is not finite");
          top = std::max(top, v[x * nc + c]);
        }
        saturated += top >= 1.0f - 0.5f / 65535.0f;
      }
      pixels += w;
      if (linearise) linearise->apply(v, w, nc);
    });
    raw.saturated[o] = double(saturated) / double(std::max<index_t>(1, pixels));
  };
  parallel_for(4, p.extrapolation.search.threads, [&](index_t o0, index_t o1) {
    for (index_t o = o0; o < o1; ++o) read_one(size_t(o));
  });
  raw.calibrated = bool(linearise);
  return raw;
}

BTFX_END_NAMESPACE
