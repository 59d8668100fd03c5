#pragma once
/// \file
/// \brief `prepare_scans`: from four raw flatbed scans to the constraint images of the extrapolation (Sec. 3.2.1,
/// Sec. 4.2), in the one order that works — calibrate, register (or resample), repair defocus, fine
/// descriptors, repair their lightness — refusing combinations that cannot work, and recording what it did.

#include <btfx/extrap/kd_search.hpp>
#include <btfx/extrap/defocus_repair.hpp>
#include <btfx/features/fine_lightness.hpp>
#include <btfx/features/histogram_alignment.hpp>
#include <btfx/features/registration.hpp>
#include <btfx/core/resample.hpp>
#include <btfx/io/btf_file.hpp>
#include <btfx/pipeline/pipeline_params.hpp>

#include <array>
#include <chrono>
#include <cmath>
#include <optional>
#include <string>
#include <utility>
#include <vector>

BTFX_BEGIN_NAMESPACE

/// Four scans as read, 0°, 90°, 180°, 270°, and the files they came from (may be empty for scans in memory).
struct raw_scans {
  image_set images;
  std::vector<std::string> files;
  /// Binned by this factor as they were read (`read_scans`): their dpi is `scan_preparation_params::scan_dpi` / it.
  index_t binned = 1;
  bool calibrated = false;  ///< `scan_preparation_params::calibration` was applied as they were read
  /// Per scan, the fraction of raw pixels saturated, counted as they were read; negative: `prepare_scans` counts.
  std::array<double, 4> saturated{-1, -1, -1, -1};
};

/// The constraint images and what `prepare_scans` did to make them.
struct prepared_scans {
  image_set images;                 ///< on the texel grid: the scans of Eq. 1–5 (with L̃ after fine descriptors)
  std::vector<std::string> inputs;  ///< files read: the scans, the calibration
  double texel_dpi = 0;             ///< the texel pitch the scans were brought to
  std::optional<double> scan_dpi;   ///< the scans' own resolution, when given
  index_t binned = 1;               ///< the scans were binned by this factor as they were read (`read_scans`)
  std::optional<registration_result> registration;  ///< with register_scans (its images moved to `images`)
  std::optional<defocus_map> defocus;               ///< with repair_defocus: `blurred[o]` texels repaired in scan o
  bool fine_descriptors = false;                    ///< L̃ came from the scans before downsampling
  topview_selection topview;                        ///< the sample directions paired with the scans (Sec. 3.2.2)
  std::optional<image_set> sample_topviews;         ///< decoded when a step needed them; reused by the extrapolation
  double topview_seconds = 0;                       ///< decoding them
  std::vector<std::pair<std::string, double>> stage_seconds;  ///< calibrate, register / resample, defocus, fine
  double seconds = 0;                                         ///< the whole preparation, wall time
};

/// The texel pitch `prepare_scans` brings the scans to: `s.texel_dpi`, else the sample's ppmm, else 300 dpi.
inline double scan_texel_dpi(const scan_preparation_params& s, const btf_file& sample) {
  const double ppmm = double(sample.metadata().ppmm);
  return s.texel_dpi ? *s.texel_dpi : ppmm > 0 && std::isfinite(ppmm) ? ppmm * 25.4 : 300.0;
}

/// \brief The sample's four topview images for `prepared.topview`, decoded on first use and kept in `prepared`.
template <class = void>
const image_set& sample_topviews(const btf_file& sample, prepared_scans& prepared) {
  if (!prepared.sample_topviews) {
    const auto t0 = std::chrono::steady_clock::now();
    prepared.sample_topviews = image_set(sample.topview_images(prepared.topview));
    prepared.topview_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  }
  return *prepared.sample_topviews;
}

namespace detail {
/// The rules of `prepare_scans`; each message names the CLI option and the parameter.
template <class = void>
void check_scan_preparation(const scan_preparation_params& s, const feature_params& f) {
  if (s.texel_dpi && !(*s.texel_dpi > 0 && std::isfinite(*s.texel_dpi)))
    fail(errc::invalid_argument, "--texel-dpi must be positive, got ", *s.texel_dpi,
         " (scan_preparation_params::texel_dpi)");
  if (s.scan_dpi && !(*s.scan_dpi > 0 && std::isfinite(*s.scan_dpi)))
    fail(errc::invalid_argument, "--scan-dpi must be positive, got ", *s.scan_dpi,
         " (scan_preparation_params::scan_dpi)");
  if (s.register_scans && !s.scan_dpi)
    fail(errc::invalid_argument,
         "--register needs --scan-dpi N, the scans' resolution (register_scans needs scan_dpi)");
  if (s.max_shift_mm && !s.register_scans)
    fail(errc::invalid_argument, "--max-shift needs --register: it bounds the registration's search (max_shift_mm ",
         "needs register_scans)");
  if (s.max_shift_mm && !(*s.max_shift_mm > 0 && std::isfinite(*s.max_shift_mm)))
    fail(errc::invalid_argument, "--max-shift must be a positive number of mm, got ", *s.max_shift_mm,
         " (scan_preparation_params::max_shift_mm)");
  if (s.same_light && !s.register_scans)
    fail(errc::invalid_argument, "--same-light needs --register: it chooses a registration cue (same_light needs ",
         "register_scans)");
  if (s.repair_defocus && !s.register_scans)
    fail(errc::invalid_argument,
         "--repair-defocus needs --register: it compares the aligned scans (repair_defocus needs register_scans)");
  if (s.fine_descriptors && !s.scan_dpi)
    fail(errc::invalid_argument,
         "--fine-descriptors needs --scan-dpi N, scans finer than the texels (fine_descriptors needs scan_dpi)");
  if (s.fine_descriptors && !(f.w_s > 0))
    fail(errc::invalid_argument,
         "--fine-descriptors needs --ws > 0: with w_s = 0 the surface descriptor is left out "
         "(fine_descriptors needs features.w_s > 0)");
}
/// `mm` on the glass as `registration_params::max_shift`, a fraction of the scans' shorter side.
/// \throws btfx::error errc::invalid_argument when it is half that side or more (the search cannot tell a
/// shift of more than half the image from its complement).
inline double max_shift_fraction(double mm, double scan_dpi, const image_set& scans) {
  const index_t side = std::min(scans[0].width(), scans[0].height());
  const double fraction = mm * scan_dpi / 25.4 / double(std::max<index_t>(1, side));
  if (!(fraction < 0.5))
    fail(errc::invalid_argument, "--max-shift ", mm, " mm is at least half the scans' shorter side (",
         double(side) * 25.4 / scan_dpi, " mm at ", scan_dpi, " dpi); give less");
  return fraction;
}
/// The fraction of pixels of `scan` with some channel at the top code (1 after reading).
inline double saturated_fraction(const image<float>& scan) {
  const auto& px = scan.planes();
  index_t clipped = 0;
  for (index_t t = 0; t < px.rows(); ++t) clipped += px.row(t).maxCoeff() >= 1.0f - 0.5f / 65535.0f;
  return double(clipped) / double(std::max<index_t>(1, px.rows()));
}
/// \brief Refuses raw scans with more than `max_fraction` of their pixels saturated (`saturated_fraction`, or
/// `raw.saturated` where it was counted as they were read): there the colour the constraints are built from is
/// lost, and no calibration gets it back. A few clipped highlights pass.
inline void check_saturation(const raw_scans& raw, double max_fraction = 0.01) {
  for (size_t o = 0; o < 4; ++o) {
    const double fraction = raw.saturated[o] >= 0 ? raw.saturated[o] : saturated_fraction(raw.images[o]);
    if (fraction > max_fraction)
      fail(errc::invalid_input, "scan ", o < raw.files.size() ? raw.files[o] : std::to_string(o * 90) + "°", ": ",
           fraction * 100, " % of its pixels are saturated (a channel at the scanner's maximum), more than ",
           max_fraction * 100, " %: its colour is lost there; scan again with less brightness or exposure");
  }
}

/// Wall time since `t0` as stage `name`; restarts `t0`.
inline void record_stage(std::vector<std::pair<std::string, double>>& stages, const char* name,
                         std::chrono::steady_clock::time_point& t0) {
  const auto t1 = std::chrono::steady_clock::now();
  stages.emplace_back(name, std::chrono::duration<double>(t1 - t0).count());
  t0 = t1;
}
}  // namespace detail

/// \brief The constraint images from `raw` (Sec. 3.2.1): calibrate with `p.preparation.calibration`; with a
/// scan dpi, register (`register_scans`) or resample to the texel pitch — `texel_dpi`, else the sample's ppmm,
/// else 300 dpi; repair defocus against the sample's topview images; fine descriptors' L̃ from the scans before
/// downsampling (Sec. 4.2, the colour aligned by Eq. 1–2), repaired where defocus was. Without a scan dpi the
/// scans are taken to be on the texel grid already.
/// \throws btfx::error errc::invalid_argument for a combination that cannot work (e.g. repair_defocus without
/// register_scans), before any work; whatever the steps throw for unusable scans.
template <class = void>
prepared_scans prepare_scans(raw_scans raw, const btf_file& sample, const pipeline_params& p) {
  const scan_preparation_params& s = p.preparation;
  detail::check_scan_preparation(s, p.extrapolation.features);
  const auto start = std::chrono::steady_clock::now();
  auto t0 = start;
  prepared_scans r;
  r.inputs = raw.files;
  if (!s.calibration_file.empty()) r.inputs.push_back(s.calibration_file);
  r.scan_dpi = s.scan_dpi;
  r.fine_descriptors = s.fine_descriptors;
  r.topview = find_topview(sample.sampling(), p.extrapolation.topview_theta_deg);
  if (s.calibration || s.register_scans) detail::check_saturation(raw);  // raw scanner output
  image_set& scans = r.images;
  scans = std::move(raw.images);
  r.binned = raw.binned;
  if (s.calibration && !raw.calibrated) {
    for (size_t o = 0; o < 4; ++o)
      s.calibration->apply(scans[o], "scan " + (o < raw.files.size() ? raw.files[o] : std::to_string(o * 90) + "°"));
    detail::record_stage(r.stage_seconds, "calibrate", t0);
  }
  r.texel_dpi = scan_texel_dpi(s, sample);
  if (!s.scan_dpi) {
    r.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    return r;
  }
  const double scan_dpi = *s.scan_dpi / double(raw.binned);
  const image_set unsampled = s.fine_descriptors ? scans : image_set{};  // at the scans' resolution, for L̃
  if (s.register_scans) {
    registration_params rp;
    rp.threads = p.extrapolation.search.threads;
    if (s.max_shift_mm) rp.max_shift = detail::max_shift_fraction(*s.max_shift_mm, scan_dpi, scans);
    if (s.same_light) rp.same_light = *s.same_light;
    r.registration = register_scans(scans, scan_dpi, r.texel_dpi, rp);
    scans = std::move(r.registration->images);
    r.registration->images = image_set{};
    detail::record_stage(r.stage_seconds, "register", t0);
    if (s.repair_defocus) {  // opt-in: cast shadows (cobblestones) can look like defocus spots
      r.defocus = repair_defocus<kd_search>(scans, sample_topviews(sample, r));
      detail::record_stage(r.stage_seconds, "defocus", t0);
    }
  } else {
    for (auto& scan : scans) scan = resample(scan, scan_dpi, r.texel_dpi);
    detail::record_stage(r.stage_seconds, "resample", t0);
  }
  if (s.fine_descriptors) {  // Sec. 4.2: the surface descriptor's L̃ of the aligned colour (Eq. 1–2)
    const std::vector<double> f = histogram_alignment_factors(sample_topviews(sample, r), scans);
    scans.lightness = r.registration ? fine_lightness(unsampled, *r.registration, f)
                                     : fine_lightness(unsampled, scan_dpi, r.texel_dpi, f);
    if (r.defocus) repair_lightness(scans, *r.defocus, f);
    detail::record_stage(r.stage_seconds, "fine_descriptors", t0);
  }
  r.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return r;
}

#ifdef BTFX_EXTERN_PIPELINE  // opt-in: instantiated once, in the TU that includes <btfx/pipeline/instances.hpp>
extern template prepared_scans prepare_scans<>(raw_scans, const btf_file&, const pipeline_params&);
#endif

BTFX_END_NAMESPACE
