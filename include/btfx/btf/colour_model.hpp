#pragma once
/// \file
/// \brief The colour models of DFMF files (FORMATS.md): how the three stored channels map to linear RGB.
///
/// Decoding of models 0 (RGB) and 11 (Ylog, U/Y, V/Y) follows the reference reader `btf.hh` exactly, except
/// that btfx does not clamp the YUV → RGB result to [0, 1] (a linear BTF value may exceed 1; `btf.hh` clamps).
/// No reference reader implements the others; btfx reads them as documented at `decode_colour` (docs/formats.md).
/// Only 0 and 11 are written.

#include <btfx/core/error.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>

BTFX_BEGIN_NAMESPACE

/// \brief The DFMF colour model field (i32 in the file).
enum class colour_model : std::int32_t {
  rgb = 0,              ///< linear R, G, B
  yuv = 1,              ///< Y, U, V (the YUV → RGB matrix of the sheet)
  lab = 2,              ///< CIE L*a*b*, D65 white Y = 1 (btfx's reading)
  pca = 3,              ///< decorrelated: RGB = M · c + mean (btfx's reading)
  ycocg = 4,            ///< Y, Co, Cg
  ylog_uv = 9,          ///< log(Y + ε), U, V
  ylog_ulog_vlog = 10,  ///< log(Y + ε), log(U + ε), log(V + ε) (btfx's reading)
  ylog_u_over_y = 11,   ///< log(Y + ε), U/Y, V/Y as `btf.hh` decodes it (UBO2014 files)
  log_rgb = 12          ///< log(R + ε), log(G + ε), log(B + ε)
};

/// ε of the logarithmic models (`btf.hh`'s `drr_eps`), also the FMF12 dynamic-range offset.
inline constexpr double log_epsilon = 1e-5;

/// \brief Whether `v` is a colour model of the sheet.
inline bool is_colour_model(std::int32_t v) noexcept { return (v >= 0 && v <= 4) || (v >= 9 && v <= 12); }

/// \brief The name btfx uses for `m` ("rgb", "ylog_u_over_y", …).
inline const char* to_string(colour_model m) noexcept {
  switch (m) {
    case colour_model::rgb: return "rgb";
    case colour_model::yuv: return "yuv";
    case colour_model::lab: return "lab";
    case colour_model::pca: return "pca";
    case colour_model::ycocg: return "ycocg";
    case colour_model::ylog_uv: return "ylog_uv";
    case colour_model::ylog_ulog_vlog: return "ylog_ulog_vlog";
    case colour_model::ylog_u_over_y: return "ylog_u_over_y";
    case colour_model::log_rgb: return "log_rgb";
  }
  return "unknown";
}

/// \brief Whether btfx can write `m` (0 RGB and 11, the models `btf.hh` reads).
inline bool is_writable(colour_model m) noexcept { return m == colour_model::rgb || m == colour_model::ylog_u_over_y; }

/// \brief A colour model with the mean and 3×3 matrix the file stores next to it (only `pca` uses them).
struct colour_transform {
  colour_model model = colour_model::rgb;
  std::array<float, 3> mean{0.f, 0.f, 0.f};
  std::array<float, 9> matrix{1.f, 0.f, 0.f, 0.f, 1.f, 0.f, 0.f, 0.f, 1.f};  ///< row-major
};

namespace detail {

using rgb3 = std::array<double, 3>;

/// YUV → RGB of the sheet and `btf.hh`.
inline constexpr double yuv_to_rgb_m[9] = {1, 0, 1.13983, 1, -0.39465, -0.5806, 1, 2.03211, 0};

inline rgb3 mul3(const double* m, const rgb3& c) noexcept {
  return {m[0] * c[0] + m[1] * c[1] + m[2] * c[2], m[3] * c[0] + m[4] * c[1] + m[5] * c[2],
          m[6] * c[0] + m[7] * c[1] + m[8] * c[2]};
}
/// RGB → YUV: the exact inverse of `yuv_to_rgb_m` (so model 11 round-trips to rounding), computed once.
inline const std::array<double, 9>& rgb_to_yuv_m() noexcept {
  static const std::array<double, 9> inv = [] {
    const double* a = yuv_to_rgb_m;
    const double det =
        a[0] * (a[4] * a[8] - a[5] * a[7]) - a[1] * (a[3] * a[8] - a[5] * a[6]) + a[2] * (a[3] * a[7] - a[4] * a[6]);
    return std::array<double, 9>{
        (a[4] * a[8] - a[5] * a[7]) / det, (a[2] * a[7] - a[1] * a[8]) / det, (a[1] * a[5] - a[2] * a[4]) / det,
        (a[5] * a[6] - a[3] * a[8]) / det, (a[0] * a[8] - a[2] * a[6]) / det, (a[2] * a[3] - a[0] * a[5]) / det,
        (a[3] * a[7] - a[4] * a[6]) / det, (a[1] * a[6] - a[0] * a[7]) / det, (a[0] * a[4] - a[1] * a[3]) / det};
  }();
  return inv;
}
/// exp(v) − ε with the argument capped so that any finite stored value decodes to a finite one.
inline double exp_minus_eps(double v) noexcept { return std::exp(std::min(v, 80.0)) - log_epsilon; }

/// CIE L*a*b* (D65, Y_n = 1) → linear sRGB.
inline rgb3 lab_to_rgb(const rgb3& lab) noexcept {
  constexpr double delta = 6.0 / 29.0;
  auto finv = [&](double t) { return t > delta ? t * t * t : 3 * delta * delta * (t - 4.0 / 29.0); };
  const double fy = (lab[0] + 16.0) / 116.0, fx = fy + lab[1] / 500.0, fz = fy - lab[2] / 200.0;
  const rgb3 xyz{0.95047 * finv(fx), finv(fy), 1.08883 * finv(fz)};
  static constexpr double xyz_to_rgb[9] = {3.2404542, -1.5371385, -0.4985314, -0.9692660, 1.8760108,
                                           0.0415560, 0.0556434,  -0.2040259, 1.0572252};
  return mul3(xyz_to_rgb, xyz);
}

}  // namespace detail

/// \brief Linear RGB of three stored channel values `c` under `t`. Finite for finite input (exponent arguments
/// are capped at 80). Readings:
/// - rgb: c; yuv: YUV→RGB · c; ycocg: (Y + Co − Cg, Y + Cg, Y − Co − Cg); lab: CIELAB (D65) → linear sRGB;
/// - pca: M · c + mean (M row-major as stored);
/// - ylog_uv: Y = e^{c0} − ε, U = c1, V = c2; ylog_ulog_vlog: Y, U, V = e^{c} − ε each;
/// - ylog_u_over_y (`btf.hh`): Y = e^{c0} − ε, U = c1·Y + ε, V = c2·Y + ε; log_rgb: e^{c} − ε;
/// the YUV models then apply YUV → RGB, unclamped.
inline std::array<double, 3> decode_colour(const colour_transform& t, const std::array<double, 3>& c) noexcept {
  using detail::exp_minus_eps;
  using detail::yuv_to_rgb_m;
  switch (t.model) {
    case colour_model::rgb: return c;
    case colour_model::yuv: return detail::mul3(yuv_to_rgb_m, c);
    case colour_model::lab: return detail::lab_to_rgb(c);
    case colour_model::pca: {
      const double m[9] = {t.matrix[0], t.matrix[1], t.matrix[2], t.matrix[3], t.matrix[4],
                           t.matrix[5], t.matrix[6], t.matrix[7], t.matrix[8]};
      const auto r = detail::mul3(m, c);
      return {r[0] + t.mean[0], r[1] + t.mean[1], r[2] + t.mean[2]};
    }
    case colour_model::ycocg: return {c[0] + c[1] - c[2], c[0] + c[2], c[0] - c[1] - c[2]};
    case colour_model::ylog_uv: return detail::mul3(yuv_to_rgb_m, {exp_minus_eps(c[0]), c[1], c[2]});
    case colour_model::ylog_ulog_vlog:
      return detail::mul3(yuv_to_rgb_m, {exp_minus_eps(c[0]), exp_minus_eps(c[1]), exp_minus_eps(c[2])});
    case colour_model::ylog_u_over_y: {
      const double y = exp_minus_eps(c[0]);
      return detail::mul3(yuv_to_rgb_m, {y, c[1] * y + log_epsilon, c[2] * y + log_epsilon});
    }
    case colour_model::log_rgb: return {exp_minus_eps(c[0]), exp_minus_eps(c[1]), exp_minus_eps(c[2])};
  }
  return c;
}

/// \brief The stored channel values of linear RGB under a writable model (the inverse of `decode_colour`).
///
/// Model 11: Y is taken as max(Y, 0) (a log needs Y + ε > 0; SVD ringing can make Y slightly negative), and
/// where Y < 1e-9 the ratios are stored as 0, so U and V decode as ε instead of dividing by almost zero.
/// \throws btfx::error errc::invalid_argument for a model btfx does not write.
inline std::array<double, 3> encode_colour(const colour_transform& t, const std::array<double, 3>& rgb) {
  switch (t.model) {
    case colour_model::rgb: return rgb;
    case colour_model::ylog_u_over_y: {
      const auto yuv = detail::mul3(detail::rgb_to_yuv_m().data(), rgb);
      const double y = std::max(yuv[0], 0.0);
      if (y < 1e-9) return {std::log(y + log_epsilon), 0.0, 0.0};
      return {std::log(y + log_epsilon), (yuv[1] - log_epsilon) / y, (yuv[2] - log_epsilon) / y};
    }
    default:
      detail::fail(errc::invalid_argument, "colour model ", int(t.model), " (", to_string(t.model),
                   ") is read but not written by btfx; write rgb (0) or ylog_u_over_y (11)");
  }
}

BTFX_END_NAMESPACE
