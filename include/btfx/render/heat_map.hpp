#pragma once
/// \file
/// \brief `heat_map`: a single-channel image of non-negative values coloured with viridis, with a labelled colour bar.
///
/// The colours are those of matplotlib's viridis (perceptually uniform, readable in grey and by most colour-blind
/// viewers), sampled at nine points and interpolated in sRGB. The bar's labels (0, the middle and the top of the
/// scale) are drawn with a built-in 3 × 5 pixel font, so the PNG explains itself without a page around it.

#include <btfx/core/colour.hpp>
#include <btfx/core/error.hpp>
#include <btfx/core/image.hpp>

#include <Eigen/Core>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

BTFX_BEGIN_NAMESPACE

/// \brief Scale, enlargement and labels of a heat map.
struct heat_map_params {
  double max_value = 0;    ///< top of the scale; 0 = the 99th percentile rounded up to 1, 2 or 5 × 10ⁿ
  double label_scale = 1;  ///< labels show value × label_scale (100 for percent)
  std::string unit;        ///< appended to the labels, e.g. "%" (only digits, '.', '%' can be drawn)
  index_t scale = 0;       ///< integer enlargement of the map; 0 = so that the shorter side is at least 256
};

namespace detail {
/// sRGB viridis at t = 0, 1/8, …, 1.
inline Eigen::Array3d viridis_srgb(double t) noexcept {
  static const double lut[9][3] = {{68, 1, 84},    {71, 44, 122}, {59, 81, 139},  {44, 113, 142}, {33, 144, 141},
                                   {39, 173, 129}, {92, 200, 99}, {170, 220, 50}, {253, 231, 37}};
  t = std::clamp(std::isfinite(t) ? t : 0.0, 0.0, 1.0) * 8;
  const int i = std::min(7, int(t));
  const double f = t - i;
  Eigen::Array3d c;
  for (int k = 0; k < 3; ++k) c(k) = ((1 - f) * lut[i][k] + f * lut[i + 1][k]) / 255;
  return c;
}
/// Rows of a 3 × 5 glyph for '0'–'9', '.', '%' (bit 2 = left column); ' ' and others are blank.
inline std::array<unsigned char, 5> glyph(char ch) noexcept {
  static const unsigned char digits[10][5] = {{7, 5, 5, 5, 7}, {2, 6, 2, 2, 7}, {7, 1, 7, 4, 7}, {7, 1, 7, 1, 7},
                                              {5, 5, 7, 1, 1}, {7, 4, 7, 1, 7}, {7, 4, 7, 5, 7}, {7, 1, 1, 1, 1},
                                              {7, 5, 7, 5, 7}, {7, 5, 7, 1, 7}};
  if (ch >= '0' && ch <= '9') {
    const auto* d = digits[ch - '0'];
    return {d[0], d[1], d[2], d[3], d[4]};
  }
  if (ch == '.') return {0, 0, 0, 0, 2};
  if (ch == '%') return {5, 1, 2, 4, 5};
  return {0, 0, 0, 0, 0};
}
/// Draws `text` into linear RGB `img` with its top-left corner at (x, y), each font pixel `s` × `s`.
inline void draw_text(image<float>& img, index_t x, index_t y, const std::string& text, index_t s, float value) {
  for (const char ch : text) {
    const auto g = glyph(ch);
    for (index_t r = 0; r < 5; ++r)
      for (index_t c = 0; c < 3; ++c)
        if (g[size_t(r)] & (4 >> c))
          for (index_t dy = 0; dy < s; ++dy)
            for (index_t dx = 0; dx < s; ++dx) {
              const index_t px = x + c * s + dx, py = y + r * s + dy;
              if (px >= 0 && py >= 0 && px < img.width() && py < img.height())
                for (index_t k = 0; k < img.channels(); ++k) img(px, py, k) = value;
            }
    x += 4 * s;
  }
}
/// 1, 2 or 5 × 10ⁿ at or above v > 0.
inline double nice_ceiling(double v) noexcept {
  const double e = std::pow(10.0, std::floor(std::log10(v)));
  for (const double m : {1.0, 2.0, 5.0, 10.0})
    if (m * e >= v * (1 - 1e-12)) return m * e;
  return 10 * e;
}
inline std::string label(double v, double step) {
  const int decimals = std::clamp(int(-std::floor(std::log10(step) + 1e-9)), 0, 4);
  char buf[48];
  std::snprintf(buf, sizeof buf, "%.*f", decimals, v);
  return buf;
}
}  // namespace detail

/// \brief The scale top `heat_map` uses for `values` under `p` (p.max_value, or the rounded 99th percentile).
inline double heat_map_scale(const image<float>& values, const heat_map_params& p = {}) {
  if (p.max_value > 0 && std::isfinite(p.max_value)) return p.max_value;
  std::vector<float> v;
  for (index_t t = 0; t < values.texels(); ++t)
    if (std::isfinite(values.planes()(t, 0))) v.push_back(std::max(0.f, values.planes()(t, 0)));
  if (v.empty()) return 1;
  const size_t at = std::min(v.size() - 1, size_t(0.99 * double(v.size())));
  std::nth_element(v.begin(), v.begin() + std::ptrdiff_t(at), v.end());
  return v[at] > 0 ? detail::nice_ceiling(double(v[at])) : 1.0;
}

/// \brief Linear RGB picture of `values` (channel 0) in viridis, 0 … scale, with a colour bar and labels on a white
/// margin to the right. Non-finite values are drawn mid-grey. Write it with `write_png_srgb8(img, path)`.
inline image<float> heat_map(const image<float>& values, const heat_map_params& p = {}) {
  if (values.empty()) detail::fail(errc::invalid_argument, "heat_map: the image is empty");
  if (!std::isfinite(p.label_scale)) detail::fail(errc::invalid_argument, "heat_map: the label scale is not finite");
  const double top = heat_map_scale(values, p);
  const index_t s = p.scale > 0 ? p.scale
                                : std::max<index_t>(1, (256 + std::min(values.width(), values.height()) - 1) /
                                                           std::min(values.width(), values.height()));
  const index_t mw = values.width() * s, mh = std::max<index_t>(values.height() * s, 64), font = mh >= 200 ? 2 : 1;
  const std::string labels[3] = {detail::label(0, top * p.label_scale / 2) + p.unit,
                                 detail::label(top * p.label_scale / 2, top * p.label_scale / 2) + p.unit,
                                 detail::label(top * p.label_scale, top * p.label_scale / 2) + p.unit};
  index_t text_w = 0;
  for (const auto& l : labels) text_w = std::max(text_w, index_t(l.size()) * 4 * font);
  const index_t bar_x = mw + 8 * font, bar_w = 8 * font, text_x = bar_x + bar_w + 4 * font, pad = 4 * font;
  image<float> out(text_x + text_w + pad, mh + 2 * pad, 3, 1.f);
  auto put = [&](index_t x, index_t y, const Eigen::Array3d& srgb) {
    for (index_t k = 0; k < 3; ++k) out(x, y + pad, k) = float(srgb_decode(srgb(k)));
  };
  for (index_t y = 0; y < values.height() * s; ++y)
    for (index_t x = 0; x < mw; ++x) {
      const float v = values(x / s, y / s, 0);
      put(x, y, std::isfinite(v) ? detail::viridis_srgb(double(v) / top) : Eigen::Array3d(0.5, 0.5, 0.5));
    }
  for (index_t y = 0; y < mh; ++y)
    for (index_t x = bar_x; x < bar_x + bar_w; ++x) put(x, y, detail::viridis_srgb(1 - double(y) / double(mh - 1)));
  const index_t glyph_h = 5 * font;
  const index_t ys[3] = {pad + mh - glyph_h, pad + (mh - glyph_h) / 2, pad};
  for (int i = 0; i < 3; ++i) {
    detail::draw_text(out, text_x, ys[i], labels[i], font, 0.f);
    for (index_t x = bar_x - 2 * font; x < bar_x; ++x)  // tick
      for (index_t k = 0; k < 3; ++k) out(x, ys[i] + glyph_h / 2, k) = 0.f;
  }
  return out;
}

BTFX_END_NAMESPACE
