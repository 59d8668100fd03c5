#pragma once
/// \file
/// \brief `sim::colour_checker_scan`: a simulated flatbed scan of a ColorChecker Classic chart (4 × 6 patches,
/// the greys of Table 1a in the bottom row) on the scanner lid, placed with an offset and a small rotation and
/// rendered through the simulated scanner's sensor noise, colour response and quantisation (scanner_effects.hpp).
///
/// The chart is flat and lit evenly: the linear value of a patch is `illumination` × its reflectance, so with
/// `illumination` = 1 a correction fitted to the scan must reproduce the scanner's Table 1b parameters.

#include <btfx/device/scanner_effects.hpp>
#include <btfx/features/colour_checker_chart.hpp>

#include <cmath>
#include <cstdint>

BTFX_BEGIN_NAMESPACE
namespace sim {

/// Layout, placement and scanner settings of a simulated chart scan (sizes in pixels of the scan).
struct colour_checker_params {
  index_t patch_px = 20;                  ///< side of a patch
  index_t gap_px = 4;                     ///< black card between patches and around them
  index_t margin_px = 24;                 ///< lid visible around the chart (before rotation and shift)
  double rotation_deg = 0;                ///< chart turned on the glass, towards +y (image rows down)
  double shift_x_px = 0, shift_y_px = 0;  ///< chart centre off the image centre
  bool upside_down = false;               ///< turned by a further 180°
  double background = 0.75;               ///< linear reflectance of the lid
  double card = 0.03;                     ///< linear reflectance of the black card
  double illumination = 1.0;              ///< linear value of a perfect white (> 1 saturates the bright patches)
  int supersampling = 4;                  ///< per axis, for the patch edges
  bool noise = true;                      ///< apply `sensor_noise`
  sensor_noise::params noise_params;
  colour_response::params response;  ///< Table 1b by default
  int depth = 16;                    ///< quantisation
  std::uint64_t seed = 1;
};

/// The chart's card size in pixels: 6 × 4 patches with gaps between and around them.
inline index_t colour_checker_card_width(const colour_checker_params& p) { return 6 * p.patch_px + 7 * p.gap_px; }
inline index_t colour_checker_card_height(const colour_checker_params& p) { return 4 * p.patch_px + 5 * p.gap_px; }

/// \brief Linear reflectance seen at chart-frame position (u, v) pixels from the card's top-left corner.
inline std::array<double, 3> colour_checker_reflectance_at(const colour_checker_params& p, double u, double v) {
  const double cw = double(colour_checker_card_width(p)), ch = double(colour_checker_card_height(p));
  if (u < 0 || v < 0 || u >= cw || v >= ch) return {p.background, p.background, p.background};
  const double pitch = double(p.patch_px + p.gap_px);
  const double gu = u - double(p.gap_px), gv = v - double(p.gap_px);
  const index_t col = index_t(std::floor(gu / pitch)), row = index_t(std::floor(gv / pitch));
  const bool inside = gu >= 0 && gv >= 0 && col < colour_checker_cols && row < colour_checker_rows &&
                      gu - double(col) * pitch < double(p.patch_px) && gv - double(row) * pitch < double(p.patch_px);
  if (!inside) return {p.card, p.card, p.card};
  return colour_checker_patch(row, col);
}

/// \brief A raw RGB scan of the chart (values in [0, 1] after quantisation).
inline image<float> colour_checker_scan(const colour_checker_params& p = {}) {
  if (p.patch_px < 2 || p.gap_px < 1 || p.margin_px < 2 || p.supersampling < 1 || !std::isfinite(p.rotation_deg) ||
      !std::isfinite(p.shift_x_px) || !std::isfinite(p.shift_y_px) || !(p.illumination >= 0) ||
      !std::isfinite(p.illumination))
    btfx::detail::fail(errc::invalid_argument, "colour_checker_scan: patch ", p.patch_px, " px, gap ", p.gap_px,
                       " px, margin ", p.margin_px, " px, supersampling ", p.supersampling, ", illumination ",
                       p.illumination, " must be positive (patch ≥ 2, margin ≥ 2) and finite");
  const index_t cw = colour_checker_card_width(p), ch = colour_checker_card_height(p);
  const index_t w = cw + 2 * p.margin_px, h = ch + 2 * p.margin_px;
  const double turn = (p.rotation_deg + (p.upside_down ? 180.0 : 0.0)) * 3.14159265358979323846 / 180;
  const double cs = std::cos(turn), sn = std::sin(turn);
  const double cx = 0.5 * double(w) + p.shift_x_px, cy = 0.5 * double(h) + p.shift_y_px;
  image<float> img(w, h, 3);
  const int n = p.supersampling;
  for (index_t y = 0; y < h; ++y)
    for (index_t x = 0; x < w; ++x) {
      std::array<double, 3> sum{0, 0, 0};
      for (int j = 0; j < n; ++j)
        for (int i = 0; i < n; ++i) {
          const double dx = double(x) + (i + 0.5) / n - cx, dy = double(y) + (j + 0.5) / n - cy;
          // Image → chart frame: undo the rotation about the chart centre.
          const double u = cs * dx + sn * dy + 0.5 * double(cw), v = -sn * dx + cs * dy + 0.5 * double(ch);
          const auto rho = colour_checker_reflectance_at(p, u, v);
          for (size_t c = 0; c < 3; ++c) sum[c] += rho[c];
        }
      for (index_t c = 0; c < 3; ++c) img(x, y, c) = float(p.illumination * sum[size_t(c)] / double(n * n));
    }
  glass_frame g;
  g.scan_seed = hash_combine(p.seed, 0xc4a27);
  if (p.noise) sensor_noise::apply(p.noise_params, g, img);
  colour_response::apply(p.response, g, img);
  quantisation::apply({}, g, img, p.depth);
  return img;
}

}  // namespace sim
BTFX_END_NAMESPACE
