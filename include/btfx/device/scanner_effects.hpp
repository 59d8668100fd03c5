#pragma once
/// \file
/// \brief Scanner-side effects of `simulated_scanner`, as policy classes: the device colour response
/// (inverse of the correction of Table 1b), sensor noise (shot + read), 16-bit quantisation and clipping,
/// illumination falloff across the glass, misplacement of each scan, and a defocus region (Sec. 4.1).
///
/// Each effect has a `params` aggregate (held by the scanner only when the effect is listed) and a `stage`;
/// the scanner applies the stages in the order of `scanner_stage` and, within a stage, in the order listed.

#include <btfx/core/colour.hpp>
#include <btfx/core/detail/separable_filter.hpp>
#include <btfx/core/error.hpp>
#include <btfx/core/image.hpp>
#include <btfx/core/random.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>

BTFX_BEGIN_NAMESPACE

/// Where an effect acts in the scanner's chain, in this order.
enum class scanner_stage {
  placement,  ///< where the sample lies on the glass (misplacement)
  optics,     ///< on the linear image formed on the sensor (falloff, defocus)
  sensor,     ///< photon and read noise, in linear sensor units
  encoding,   ///< the device's transfer curve (colour response)
  output      ///< quantisation and clipping to the requested depth
};

/// Geometry of one acquisition: pixel (x, y) covers the glass from (x0_mm + x·pitch_mm, y0_mm + y·pitch_mm).
struct glass_frame {
  double x0_mm = 0, y0_mm = 0, pitch_mm = 25.4 / 1200;
  double glass_width_mm = 216, glass_height_mm = 297;  ///< A4 glass (Epson V550)
  std::uint64_t scan_seed = 0;                         ///< differs per scan: seeds the noise
};

/// Rigid placement error of one scan, in the sample frame.
struct sample_placement {
  double rotation_deg = 0, dx_mm = 0, dy_mm = 0;
};

/// \brief The device colour response: raw = o + (linear / m)^(1/γ) per channel, the inverse of the correction
/// linear = m · max(raw − o, 0)^γ whose values the paper lists in Table 1b (device gamma ≈ 1.8).
struct colour_response {
  static constexpr scanner_stage stage = scanner_stage::encoding;
  static const char* name() noexcept { return "colour_response"; }
  struct params {
    std::array<double, 3> offset{0.01, 0.01, 0.00};      ///< o, Table 1b
    std::array<double, 3> multiplier{1.18, 1.14, 1.10};  ///< m
    std::array<double, 3> gamma{1.71, 1.83, 1.89};       ///< γ
  };
  /// Device encoding of a linear value of channel c (negative light encodes as o).
  static double encode(const params& p, index_t c, double linear) noexcept {
    return p.offset[size_t(c)] + std::pow(std::max(linear, 0.0) / p.multiplier[size_t(c)], 1.0 / p.gamma[size_t(c)]);
  }
  /// The correction of Table 1b: back to linear.
  static double correct(const params& p, index_t c, double raw) noexcept {
    return p.multiplier[size_t(c)] * std::pow(std::max(raw - p.offset[size_t(c)], 0.0), p.gamma[size_t(c)]);
  }
  static void apply(const params& p, const glass_frame&, image<float>& img) {
    for (index_t c = 0; c < img.channels(); ++c)
      for (index_t t = 0; t < img.texels(); ++t)
        img.planes()(t, c) = float(encode(p, std::min<index_t>(c, 2), img.planes()(t, c)));
  }
};

/// \brief Sensor noise in linear units: shot noise of variance v / full_well and read noise of σ_read,
/// Gaussian, counter-based per (scan, pixel, channel) so a scan is reproducible.
struct sensor_noise {
  static constexpr scanner_stage stage = scanner_stage::sensor;
  static const char* name() noexcept { return "sensor_noise"; }
  struct params {
    double full_well = 20000;  ///< photo-electrons at a linear value of 1
    double read_sigma = 4e-4;  ///< read noise, linear units
  };
  static void apply(const params& p, const glass_frame& g, image<float>& img) {
    for (index_t c = 0; c < img.channels(); ++c)
      for (index_t t = 0; t < img.texels(); ++t) {
        const double v = img.planes()(t, c);
        const double sigma = std::sqrt(std::max(v, 0.0) / p.full_well + p.read_sigma * p.read_sigma);
        img.planes()(t, c) = float(v + sigma * normal01(g.scan_seed, std::uint64_t(t * img.channels() + c)));
      }
  }
};

/// \brief Clipping to [0, 1] and rounding to the request's depth (2^depth − 1 codes; 16 bits by default).
struct quantisation {
  static constexpr scanner_stage stage = scanner_stage::output;
  static const char* name() noexcept { return "quantisation"; }
  struct params {};
  static void apply(const params&, const glass_frame&, image<float>& img, int depth) {
    const double levels = std::ldexp(1.0, std::clamp(depth, 1, 16)) - 1;
    for (index_t c = 0; c < img.channels(); ++c)
      for (index_t t = 0; t < img.texels(); ++t) {
        const double v = std::clamp(double(img.planes()(t, c)), 0.0, 1.0);
        img.planes()(t, c) = float(std::round(v * levels) / levels);
      }
  }
};

/// \brief Illumination falloff across the glass: the lamp is brightest in the middle of the sensor line
/// (quadratic loss `edge_loss` at the ends of the glass) and drifts linearly along the scan direction.
struct illumination_falloff {
  static constexpr scanner_stage stage = scanner_stage::optics;
  static const char* name() noexcept { return "illumination_falloff"; }
  struct params {
    double edge_loss = 0.12;   ///< relative loss at the ends of the sensor line
    double scan_drift = 0.03;  ///< relative loss from the first to the last line of the glass
  };
  static double gain(const params& p, const glass_frame& g, double x_mm, double y_mm) noexcept {
    const double u = (x_mm - 0.5 * g.glass_width_mm) / (0.5 * g.glass_width_mm);
    return (1 - p.edge_loss * u * u) * (1 - p.scan_drift * y_mm / g.glass_height_mm);
  }
  static void apply(const params& p, const glass_frame& g, image<float>& img) {
    for (index_t y = 0; y < img.height(); ++y)
      for (index_t x = 0; x < img.width(); ++x) {
        const double k = gain(p, g, g.x0_mm + (double(x) + 0.5) * g.pitch_mm, g.y0_mm + (double(y) + 0.5) * g.pitch_mm);
        for (index_t c = 0; c < img.channels(); ++c) img(x, y, c) = float(k * double(img(x, y, c)));
      }
  }
};

/// \brief An out-of-focus spot (the sample lifts off the glass there): inside a disc of the glass the image
/// is blurred with σ = `sigma_mm`, fading out over `feather_mm` at its rim.
struct defocus {
  static constexpr scanner_stage stage = scanner_stage::optics;
  static const char* name() noexcept { return "defocus"; }
  struct params {
    double centre_x_mm = 5.5, centre_y_mm = 3, radius_mm = 1.5, feather_mm = 0.7;
    double sigma_mm = 0.12;
  };
  static void apply(const params& p, const glass_frame& g, image<float>& img) {
    detail::planar_map blurred = img.planes();
    detail::separable_filter(blurred, img.width(), img.height(), detail::gaussian_taps(p.sigma_mm / g.pitch_mm));
    for (index_t y = 0; y < img.height(); ++y)
      for (index_t x = 0; x < img.width(); ++x) {
        const double r = std::hypot(g.x0_mm + (double(x) + 0.5) * g.pitch_mm - p.centre_x_mm,
                                    g.y0_mm + (double(y) + 0.5) * g.pitch_mm - p.centre_y_mm);
        const double w = std::clamp((p.radius_mm + p.feather_mm - r) / std::max(1e-9, p.feather_mm), 0.0, 1.0);
        for (index_t c = 0; c < img.channels(); ++c)
          img(x, y, c) = float((1 - w) * double(img(x, y, c)) + w * double(blurred(x + img.width() * y, c)));
      }
  }
};

/// \brief Misplacement: each placement of the sample is off by a small rotation and translation (Gaussian,
/// σ = `rotation_sigma_deg`, `shift_sigma_mm`), the same every time that orientation is placed with that seed.
struct misplacement {
  static constexpr scanner_stage stage = scanner_stage::placement;
  static const char* name() noexcept { return "misplacement"; }
  struct params {
    double rotation_sigma_deg = 0.4, shift_sigma_mm = 0.15;
  };
  static sample_placement place(const params& p, std::uint64_t seed, double orientation_deg) noexcept {
    const std::uint64_t s = hash_combine(seed, std::uint64_t(std::llround(orientation_deg)) + 0x5ca9);
    return {p.rotation_sigma_deg * normal01(s, 0), p.shift_sigma_mm * normal01(s, 1),
            p.shift_sigma_mm * normal01(s, 2)};
  }
};

BTFX_END_NAMESPACE
