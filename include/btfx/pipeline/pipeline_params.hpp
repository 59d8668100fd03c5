#pragma once
/// \file
/// \brief `pipeline_params`: every setting of the whole extrapolation job (`prepare_scans`, then
/// `extrapolate_to_file`). Each field names the `btfx extrapolate` option that sets it (docs/cli.md); the
/// defaults are the CLI's.

#include <btfx/extrap/knn_regression.hpp>
#include <btfx/extrap/learned_metric.hpp>
#include <btfx/extrap/pixel_extrapolator.hpp>
#include <btfx/features/colour_calibration.hpp>
#include <btfx/features/registration.hpp>
#include <btfx/pipeline/search_choice.hpp>

#include <optional>
#include <string>

BTFX_BEGIN_NAMESPACE

/// How raw scans become the constraint images (Sec. 3.2.1), in this order: calibrate, register or resample,
/// repair defocus, fine descriptors (Sec. 4.2), repair their lightness.
struct scan_preparation_params {
  std::optional<colour_correction> calibration;  ///< --calibration: linearise each scan with the chart's correction
  std::string calibration_file;                  ///< the file it came from (the job's inputs, the report)
  std::optional<double> scan_dpi;   ///< --scan-dpi: the scans' resolution; unset = already on the texel grid
  std::optional<double> texel_dpi;  ///< --texel-dpi; unset = the sample's ppmm · 25.4, else 300
  bool register_scans = false;      ///< --register: align the four scans (needs scan_dpi)
  /// --max-shift: the largest misplacement registration searches, in mm on the scanner glass (needs
  /// register_scans); unset = 15 % of the scans' shorter side (`registration_params::max_shift`).
  std::optional<double> max_shift_mm;
  /// --same-light auto|always|never: when registration's same-light pass runs (`registration_params::same_light`;
  /// unset = auto, i.e. without_hue). `always` registers woven cloth better than its hue does, deep relief with
  /// cast shadows worse (docs/calibration.md#materials).
  std::optional<registration_params::same_light_use> same_light;
  /// `read_scans` bins a scan of more pixels than this as it reads it, to no less than twice the texel pitch (a
  /// full A4 glass at 1200 dpi, 143 Mpx, to 600 dpi for 300 dpi texels; docs/performance.md#a4).
  index_t bin_above_pixels = index_t(1) << 26;
  bool repair_defocus = false;    ///< --repair-defocus: needs register_scans
  bool fine_descriptors = false;  ///< --fine-descriptors: L̃ before downsampling (needs scan_dpi, w_s > 0)
};

/// Sec. 3.3 pixel by pixel (tiled, streamed to the file), Sec. 4.1's texture optimisation or K-nearest
/// regression (whole output, FMF; docs/fidelity.md).
enum class extrapolation_method { pixel, texture_optimisation, knn_regression };

inline const char* to_string(extrapolation_method m) noexcept {
  return m == extrapolation_method::pixel            ? "pixel"
         : m == extrapolation_method::knn_regression ? "knn"
                                                     : "texture-optimisation";
}
/// "pixel", "texture-optimisation" or "knn"; `what` names the setting in the message (e.g. "--method").
inline extrapolation_method parse_extrapolation_method(const std::string& name, const std::string& what = "method") {
  for (extrapolation_method m :
       {extrapolation_method::pixel, extrapolation_method::texture_optimisation, extrapolation_method::knn_regression})
    if (name == to_string(m)) return m;
  detail::fail(errc::invalid_argument, what, " must be pixel, texture-optimisation or knn, got '", name, "'");
}

/// The whole job's settings.
struct pipeline_params {
  extrapolation_params extrapolation;   ///< --radius, --ws, --wc, --threads, --eps, --tile-size
  scan_preparation_params preparation;  ///< --calibration, --scan-dpi, --texel-dpi, --register, …
  extrapolation_method method = extrapolation_method::pixel;  ///< --method
  knn_regression_params knn;  ///< --neighbours, --bandwidth, --residual (method knn; the CLI turns the residual on)
  /// --metric (method knn): match in the ridge metric learned on the sample (`learned_metric`, the default:
  /// the lowest e on the photograph set of docs/fidelity.md) or in plain Euclidean constraint space.
  bool knn_learned_metric = true;
  search_choice search = search_choice::default_policy;  ///< --search
  search_choice_params search_params;                    ///< --pca-components, --pca-candidates, --seed
};

BTFX_END_NAMESPACE
