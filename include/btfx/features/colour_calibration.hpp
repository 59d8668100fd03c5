#pragma once
/// \file
/// \brief Colour calibration of Sec. 3.2.1 / Table 1b: per channel offset o, multiplier m and gamma γ of the
/// correction linear = m · max(raw − o, 0)^γ, fitted to a ColorChecker's six grey patches (Table 1a), and
/// its application to raw scans.
///
/// The fit works in the raw domain, where the scanner's noise is: raw = o + a · ρ^(1/γ) with a = m^(−1/γ)
/// is linear in (o, a) for a fixed γ, so each γ has a closed-form least-squares (o, a) and the fit is a 1-D
/// search over γ (a log-spaced grid, then golden-section refinement), all in double. Patches whose pixels
/// are clipped at the top or bottom code are left out (docs/calibration.md).

#include <btfx/features/colour_checker_chart.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <string>
#include <vector>

BTFX_BEGIN_NAMESPACE

/// \brief The correction of Table 1b: linear = m · max(raw − o, 0)^γ per channel.
struct colour_correction {
  std::array<double, 3> offset{0, 0, 0};      ///< o
  std::array<double, 3> multiplier{1, 1, 1};  ///< m
  std::array<double, 3> gamma{1, 1, 1};       ///< γ

  /// Linear value of raw sample `raw` of channel c (c ≥ 3 uses channel 2's curve).
  double linear(index_t c, double raw) const noexcept {
    const size_t k = size_t(std::min<index_t>(c, 2));
    return multiplier[k] * std::pow(std::max(raw - offset[k], 0.0), gamma[k]);
  }
  /// \brief Linearises a raw scan in place; non-finite pixels are an error (naming `what`).
  void apply(image<float>& scan, const std::string& what = "scan") const {
    require_finite(scan, what);
    check();
    for (index_t c = 0; c < scan.channels(); ++c)
      for (index_t t = 0; t < scan.texels(); ++t) scan.planes()(t, c) = float(linear(c, scan.planes()(t, c)));
  }
  /// Throws unless every o is finite and every m, γ finite and positive.
  void check() const {
    for (size_t c = 0; c < 3; ++c)
      if (!std::isfinite(offset[c]) || !std::isfinite(multiplier[c]) || !std::isfinite(gamma[c]) ||
          !(multiplier[c] > 0) || !(gamma[c] > 0))
        detail::fail(errc::invalid_argument, "colour correction channel ", c, ": o = ", offset[c],
                     ", m = ", multiplier[c], ", γ = ", gamma[c], " must be finite with m, γ > 0");
  }
};

/// \brief `colour_correction` tabulated at the 2^16 codes of a 16-bit scan (v = code / 65535), one pow per code
/// instead of per sample: the rows of a scan far larger than memory are linearised as they are read
/// (`read_scans`). A value that is not a 16-bit code goes through `colour_correction::linear`.
class tabulated_correction {
 public:
  explicit tabulated_correction(const colour_correction& c) : c_(c) {
    c.check();
    for (size_t k = 0; k < 3; ++k) {
      table_[k].resize(65536);
      for (unsigned v = 0; v <= 65535; ++v)  // the value as read (a float), so rows equal `colour_correction::apply`
        table_[k][v] = float(c.linear(index_t(k), double(float(double(v) / 65535.0))));
    }
  }
  /// Linearises `pixels` interleaved pixels of `channels` values in place.
  void apply(float* values, index_t pixels, index_t channels) const {
    for (index_t i = 0; i < pixels; ++i)
      for (index_t ch = 0; ch < channels; ++ch) {
        float& v = values[i * channels + ch];
        const double code = double(v) * 65535.0;
        const double k = std::nearbyint(code);
        v = k >= 0 && k <= 65535 && float(k / 65535.0) == v ? table_[size_t(std::min<index_t>(ch, 2))][size_t(k)]
                                                            : float(c_.linear(ch, double(v)));
      }
  }

 private:
  colour_correction c_;
  std::array<std::vector<float>, 3> table_;
};

/// Knobs of the fit.
struct colour_calibration_params {
  double gamma_min = 0.25, gamma_max = 5.0;  ///< search range of γ
  double max_clipped = 0.01;                 ///< a patch channel with more clipped pixels than this is left out
  colour_checker_find_params find;
};

/// What `calibrate_colour` fitted and measured.
struct colour_calibration {
  colour_correction correction;
  colour_checker_patches patches;                   ///< the chart as found
  std::array<std::array<bool, 6>, 3> used{};        ///< [channel][grey step black … white]: entered the fit
  std::array<double, 3> rms_raw{0, 0, 0};           ///< RMS residual of the fit, raw units
  std::array<double, 3> max_linear_error{0, 0, 0};  ///< largest |corrected grey − reflectance|
};

namespace detail {
/// Closed-form o, a of raw ≈ o + a · ρ^(1/γ) over the used points; returns the sum of squared residuals.
template <class = void>
double fit_offset_scale(const std::array<double, 6>& raw, const std::array<double, 6>& rho,
                        const std::array<bool, 6>& used, double gamma, double& o, double& a) {
  double n = 0, sx = 0, sy = 0, sxx = 0, sxy = 0;
  for (size_t i = 0; i < 6; ++i)
    if (used[i]) {
      const double x = std::pow(rho[i], 1.0 / gamma);
      n += 1, sx += x, sy += raw[i], sxx += x * x, sxy += x * raw[i];
    }
  const double det = n * sxx - sx * sx;
  if (!(det > 1e-300 * std::max(1.0, n * sxx))) {
    o = 0, a = 0;
    return HUGE_VAL;
  }
  a = (n * sxy - sx * sy) / det;
  o = (sy - a * sx) / n;
  double ss = 0;
  for (size_t i = 0; i < 6; ++i)
    if (used[i]) {
      const double e = raw[i] - o - a * std::pow(rho[i], 1.0 / gamma);
      ss += e * e;
    }
  return ss;
}
}  // namespace detail

/// \brief Fits o, m, γ of one channel to raw grey values (black … white) and their reflectances.
/// \throws btfx::error when fewer than 3 patches are usable or the greys do not increase with reflectance.
template <class = void>
void fit_colour_channel(const std::array<double, 6>& raw, const std::array<double, 6>& rho,
                        const std::array<bool, 6>& used, const colour_calibration_params& p, double& o, double& m,
                        double& gamma, double& rms, index_t channel = 0) {
  index_t n = 0;
  for (size_t i = 0; i < 6; ++i) {
    if (used[i] && (!std::isfinite(raw[i]) || !std::isfinite(rho[i]) || !(rho[i] > 0)))
      detail::fail(errc::invalid_input, "colour calibration channel ", channel, ": grey ", i, " raw ", raw[i],
                   " reflectance ", rho[i], " is not usable");
    n += used[i] ? 1 : 0;
  }
  if (n < 3)
    detail::fail(errc::invalid_input, "colour calibration channel ", channel, ": only ", n,
                 " grey patches are unclipped; 3 are needed to fit offset, gain and gamma (lower the exposure)");
  if (!(p.gamma_min > 0 && p.gamma_max > p.gamma_min) || !std::isfinite(p.gamma_max))
    detail::fail(errc::invalid_argument, "colour calibration: γ range [", p.gamma_min, ", ", p.gamma_max, "] is empty");
  auto cost = [&](double g) {
    double oo, aa;
    const double ss = detail::fit_offset_scale(raw, rho, used, g, oo, aa);
    return aa > 0 ? ss : HUGE_VAL;  // the raw values must rise with reflectance
  };
  constexpr int grid = 240;
  const double l0 = std::log(p.gamma_min), l1 = std::log(p.gamma_max);
  int best = -1;
  double best_cost = HUGE_VAL;
  for (int i = 0; i <= grid; ++i) {
    const double c = cost(std::exp(l0 + (l1 - l0) * i / grid));
    if (c < best_cost) best_cost = c, best = i;
  }
  if (best < 0)
    detail::fail(errc::invalid_input, "colour calibration channel ", channel,
                 ": the grey patches do not get brighter with reflectance (is this a ColorChecker, the right way up?)");
  // Golden section on log γ inside the bracketing grid cells.
  double a = l0 + (l1 - l0) * std::max(best - 1, 0) / grid, b = l0 + (l1 - l0) * std::min(best + 1, grid) / grid;
  const double phi = 0.5 * (std::sqrt(5.0) - 1);
  double x1 = b - phi * (b - a), x2 = a + phi * (b - a), f1 = cost(std::exp(x1)), f2 = cost(std::exp(x2));
  for (int it = 0; it < 80 && b - a > 1e-12; ++it) {
    if (f1 < f2) b = x2, x2 = x1, f2 = f1, x1 = b - phi * (b - a), f1 = cost(std::exp(x1));
    else a = x1, x1 = x2, f1 = f2, x2 = a + phi * (b - a), f2 = cost(std::exp(x2));
  }
  gamma = std::exp(0.5 * (a + b));
  double scale;
  const double ss = detail::fit_offset_scale(raw, rho, used, gamma, o, scale);
  if (!(scale > 0) || !std::isfinite(ss))
    detail::fail(errc::numerical, "colour calibration channel ", channel, ": the fit did not converge");
  m = std::pow(scale, -gamma);  // a = m^(−1/γ)
  rms = std::sqrt(ss / double(n));
}

/// \brief Finds the chart in a raw scan and fits the correction of Table 1b per channel (see the file comment).
template <class = void>
colour_calibration calibrate_colour(const image<float>& chart_scan, const colour_calibration_params& p = {}) {
  colour_calibration r;
  r.patches = find_colour_checker(chart_scan, p.find);
  for (index_t c = 0; c < 3; ++c) {
    std::array<double, 6> raw{};
    auto& used = r.used[size_t(c)];
    for (index_t s = 0; s < 6; ++s) {
      raw[size_t(s)] = r.patches.grey(s)[size_t(c)];
      used[size_t(s)] = r.patches.grey_clipped(s)[size_t(c)] <= p.max_clipped;
    }
    fit_colour_channel(raw, colour_checker_grey_reflectance, used, p, r.correction.offset[size_t(c)],
                       r.correction.multiplier[size_t(c)], r.correction.gamma[size_t(c)], r.rms_raw[size_t(c)], c);
    for (size_t s = 0; s < 6; ++s)
      if (used[s])
        r.max_linear_error[size_t(c)] =
            std::max(r.max_linear_error[size_t(c)],
                     std::abs(r.correction.linear(c, raw[s]) - colour_checker_grey_reflectance[s]));
  }
  return r;
}

BTFX_END_NAMESPACE
