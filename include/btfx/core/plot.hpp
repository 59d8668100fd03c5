#pragma once
/// \file
/// \brief `plot`: a chart people can read — axis titles with units, tick labels, a legend naming each series —
/// laid out once (the legend below the axes, in columns) and written two ways: `plot_svg` (text stays text, scales in
/// docs) and `plot_image` (a raster with a built-in 5 × 7 pixel font, for the PNG beside it).
///
/// Series are points (optionally numbered, e.g. table rows), lines joining points in order (a Pareto front) or
/// steps (a histogram's outline over bins). Axes are linear or log₁₀; ticks fall on 1, 2 or 5 × 10ⁿ (linear) or on
/// powers of ten (log), and the tick labels show values, not exponents.

#include <btfx/core/colour.hpp>
#include <btfx/core/error.hpp>
#include <btfx/core/image.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <limits>
#include <string>
#include <vector>

BTFX_BEGIN_NAMESPACE

/// \brief One axis: its title (with the unit, e.g. "time (s, log scale)"), scale and range (NaN = from the data).
struct plot_axis {
  std::string title;
  bool log10 = false;
  double lo = std::numeric_limits<double>::quiet_NaN(), hi = std::numeric_limits<double>::quiet_NaN();
};

/// \brief One named series, drawn in `colour` (linear RGB in [0, 1]).
struct plot_series {
  enum class style { points, line, steps };
  std::string name;  ///< in the legend
  style kind = style::points;
  std::vector<double> x, y;              ///< steps: x holds the bin edges (one more than y)
  std::vector<std::string> labels;       ///< points: text beside each point (optional)
  std::array<float, 3> colour{0, 0, 0};  ///< linear RGB (the SVG gets its sRGB codes)
  bool filled = true;                    ///< points: filled squares, else outlines
};

/// \brief A chart: title, axes, series, size in pixels.
struct plot {
  std::string title;
  plot_axis x, y;
  std::vector<plot_series> series;
  int width = 900, height = 560;
};

namespace detail {
/// Drawing primitives in pixel coordinates (y down), shared by the SVG and raster writers.
struct plot_item {
  enum class what { line, box, text } kind = what::line;
  double x0 = 0, y0 = 0, x1 = 0, y1 = 0;  ///< line ends; box centre (x0, y0) and half size x1; text anchor
  std::array<float, 3> colour{0, 0, 0};
  double width = 1;  ///< line width; text size (px per font pixel × 7 is the cap height)
  bool filled = true;
  int anchor = 0;         ///< text: −1 start, 0 middle, 1 end
  bool vertical = false;  ///< text turned 90° counter-clockwise
  std::string text;
};

inline double nice_step(double span, int target) {
  const double raw = span / std::max(1, target), p = std::pow(10.0, std::floor(std::log10(raw)));
  for (const double m : {1.0, 2.0, 5.0, 10.0})
    if (m * p >= raw) return m * p;
  return 10 * p;
}
inline std::string tick_text(double v) {
  char b[32];
  std::snprintf(b, sizeof b, "%g", std::abs(v) < 1e-12 ? 0.0 : v);
  return b;
}

/// Range and ticks of an axis over the data values `vals`.
struct axis_layout {
  double lo = 0, hi = 1;
  std::vector<double> ticks;
};
inline axis_layout layout_axis(const plot_axis& a, const std::vector<double>& vals) {
  double lo = std::numeric_limits<double>::infinity(), hi = -lo;
  for (const double v : vals)
    if (std::isfinite(v) && (!a.log10 || v > 0)) lo = std::min(lo, v), hi = std::max(hi, v);
  if (!(lo <= hi)) lo = a.log10 ? 1 : 0, hi = a.log10 ? 10 : 1;
  if (std::isfinite(a.lo)) lo = a.lo;
  if (std::isfinite(a.hi)) hi = a.hi;
  axis_layout r;
  if (a.log10) {
    r.lo = std::floor(std::log10(lo)), r.hi = std::ceil(std::log10(hi) - 1e-9);
    if (r.hi <= r.lo) r.hi = r.lo + 1;
    for (double e = r.lo; e <= r.hi + 1e-9; ++e) r.ticks.push_back(std::pow(10.0, e));
    return r;
  }
  if (hi - lo < 1e-300) hi = lo + 1;
  const double step = nice_step(hi - lo, 6);
  r.lo = std::floor(lo / step + 1e-9) * step, r.hi = std::ceil(hi / step - 1e-9) * step;
  for (double t = r.lo; t <= r.hi + step * 1e-6; t += step) r.ticks.push_back(t);
  return r;
}

inline std::vector<plot_item> layout_plot(const plot& p) {
  if (p.width < 200 || p.height < 150 || p.width > 8192 || p.height > 8192)
    fail(errc::invalid_argument, "plot: size ", p.width, "x", p.height, " must be 200 … 8192 × 150 … 8192");
  std::vector<double> xs, ys;
  for (const auto& s : p.series) {
    if (s.kind == plot_series::style::steps ? s.x.size() != s.y.size() + 1 : s.x.size() != s.y.size())
      fail(errc::invalid_argument, "plot: series '", s.name, "' has ", s.x.size(), " x and ", s.y.size(), " y values");
    xs.insert(xs.end(), s.x.begin(), s.x.end());
    ys.insert(ys.end(), s.y.begin(), s.y.end());
    if (s.kind == plot_series::style::steps) ys.push_back(0);
  }
  const axis_layout ax = layout_axis(p.x, xs), ay = layout_axis(p.y, ys);
  std::vector<const plot_series*> named;
  size_t longest = 0;
  for (const auto& s : p.series)
    if (!s.name.empty()) named.push_back(&s), longest = std::max(longest, s.name.size());
  const double left = 90, right = 30, top = p.title.empty() ? 24 : 48;
  const double column_w = 12.0 * double(longest) + 48;
  const size_t columns = std::max<size_t>(1, size_t((p.width - left - right) / column_w));
  const double bottom = 70 + (named.empty() ? 0 : 16 + 24.0 * double((named.size() + columns - 1) / columns));
  const double w = p.width - left - right, h = p.height - top - bottom;
  if (h < 60)
    fail(errc::invalid_argument, "plot: ", p.height, " px leave no room for the axes above a legend of ", named.size(),
         " entries");
  auto fx = [&](double v) {
    const double t =
        p.x.log10 ? (std::log10(std::max(v, 1e-300)) - ax.lo) / (ax.hi - ax.lo) : (v - ax.lo) / (ax.hi - ax.lo);
    return left + std::clamp(t, -0.02, 1.02) * w;
  };
  auto fy = [&](double v) {
    const double t =
        p.y.log10 ? (std::log10(std::max(v, 1e-300)) - ay.lo) / (ay.hi - ay.lo) : (v - ay.lo) / (ay.hi - ay.lo);
    return top + h - std::clamp(t, -0.02, 1.02) * h;
  };
  std::vector<plot_item> out;
  auto line = [&](double x0, double y0, double x1, double y1, std::array<float, 3> c, double width) {
    plot_item i;
    i.x0 = x0, i.y0 = y0, i.x1 = x1, i.y1 = y1, i.colour = c, i.width = width;
    out.push_back(i);
  };
  auto text = [&](double x, double y, const std::string& t, double size, int anchor, bool vertical,
                  std::array<float, 3> c) {
    plot_item i;
    i.kind = plot_item::what::text, i.x0 = x, i.y0 = y, i.text = t, i.width = size, i.anchor = anchor,
    i.vertical = vertical, i.colour = c;
    out.push_back(i);
  };
  const std::array<float, 3> black{0, 0, 0}, grid{0.88f, 0.88f, 0.88f};
  for (const double t : ax.ticks) {
    line(fx(t), top, fx(t), top + h, grid, 1);
    line(fx(t), top + h, fx(t), top + h + 5, black, 1);
    text(fx(t), top + h + 20, tick_text(t), 2, 0, false, black);
  }
  for (const double t : ay.ticks) {
    line(left, fy(t), left + w, fy(t), grid, 1);
    line(left - 5, fy(t), left, fy(t), black, 1);
    text(left - 9, fy(t) + 7, tick_text(t), 2, 1, false, black);
  }
  line(left, top + h, left + w, top + h, black, 1.5);
  line(left, top, left, top + h, black, 1.5);
  text(left + w / 2, top + h + 52, p.x.title, 2, 0, false, black);
  text(22, top + h / 2, p.y.title, 2, 0, true, black);
  if (!p.title.empty()) text(left + w / 2, 30, p.title, 2, 0, false, black);
  for (const auto& s : p.series) {
    if (s.kind == plot_series::style::line)
      for (size_t i = 1; i < s.x.size(); ++i) line(fx(s.x[i - 1]), fy(s.y[i - 1]), fx(s.x[i]), fy(s.y[i]), s.colour, 2);
    if (s.kind == plot_series::style::steps)
      for (size_t i = 0; i < s.y.size(); ++i) {
        line(fx(s.x[i]), fy(s.y[i]), fx(s.x[i + 1]), fy(s.y[i]), s.colour, 2);
        if (i + 1 < s.y.size()) line(fx(s.x[i + 1]), fy(s.y[i]), fx(s.x[i + 1]), fy(s.y[i + 1]), s.colour, 2);
      }
    if (s.kind == plot_series::style::points)
      for (size_t i = 0; i < s.x.size(); ++i) {
        plot_item b;
        b.kind = plot_item::what::box, b.x0 = fx(s.x[i]), b.y0 = fy(s.y[i]), b.x1 = 4, b.colour = s.colour,
        b.filled = s.filled;
        out.push_back(b);
        if (i < s.labels.size()) text(b.x0 + 8, b.y0 - 6, s.labels[i], 1, -1, false, s.colour);
      }
  }
  // The legend, below the x-axis title: a sample of each series and its name, in as many columns as fit.
  for (size_t i = 0; i < named.size(); ++i) {
    const auto& s = *named[i];
    const double lx = left + double(i % columns) * column_w, ly = top + h + 84 + 24.0 * double(i / columns);
    if (s.kind == plot_series::style::points) {
      plot_item b;
      b.kind = plot_item::what::box, b.x0 = lx + 10, b.y0 = ly - 4, b.x1 = 4, b.colour = s.colour, b.filled = s.filled;
      out.push_back(b);
    } else {
      line(lx, ly - 4, lx + 20, ly - 4, s.colour, 2);
    }
    text(lx + 28, ly + 3, s.name, 2, -1, false, black);
  }
  return out;
}

/// The 5 × 7 glyph of printable ASCII `c` (five columns, bit 0 = top row); others are blank.
inline std::array<unsigned char, 5> glyph5x7(char c) noexcept {
  static const unsigned char font[95][5] = {
      {0x00, 0x00, 0x00, 0x00, 0x00}, {0x00, 0x00, 0x5F, 0x00, 0x00}, {0x00, 0x07, 0x00, 0x07, 0x00},
      {0x14, 0x7F, 0x14, 0x7F, 0x14}, {0x24, 0x2A, 0x7F, 0x2A, 0x12}, {0x23, 0x13, 0x08, 0x64, 0x62},
      {0x36, 0x49, 0x55, 0x22, 0x50}, {0x00, 0x05, 0x03, 0x00, 0x00}, {0x00, 0x1C, 0x22, 0x41, 0x00},
      {0x00, 0x41, 0x22, 0x1C, 0x00}, {0x08, 0x2A, 0x1C, 0x2A, 0x08}, {0x08, 0x08, 0x3E, 0x08, 0x08},
      {0x00, 0x50, 0x30, 0x00, 0x00}, {0x08, 0x08, 0x08, 0x08, 0x08}, {0x00, 0x60, 0x60, 0x00, 0x00},
      {0x20, 0x10, 0x08, 0x04, 0x02}, {0x3E, 0x51, 0x49, 0x45, 0x3E}, {0x00, 0x42, 0x7F, 0x40, 0x00},
      {0x42, 0x61, 0x51, 0x49, 0x46}, {0x21, 0x41, 0x45, 0x4B, 0x31}, {0x18, 0x14, 0x12, 0x7F, 0x10},
      {0x27, 0x45, 0x45, 0x45, 0x39}, {0x3C, 0x4A, 0x49, 0x49, 0x30}, {0x01, 0x71, 0x09, 0x05, 0x03},
      {0x36, 0x49, 0x49, 0x49, 0x36}, {0x06, 0x49, 0x49, 0x29, 0x1E}, {0x00, 0x36, 0x36, 0x00, 0x00},
      {0x00, 0x56, 0x36, 0x00, 0x00}, {0x08, 0x14, 0x22, 0x41, 0x00}, {0x14, 0x14, 0x14, 0x14, 0x14},
      {0x00, 0x41, 0x22, 0x14, 0x08}, {0x02, 0x01, 0x51, 0x09, 0x06}, {0x32, 0x49, 0x79, 0x41, 0x3E},
      {0x7E, 0x11, 0x11, 0x11, 0x7E}, {0x7F, 0x49, 0x49, 0x49, 0x36}, {0x3E, 0x41, 0x41, 0x41, 0x22},
      {0x7F, 0x41, 0x41, 0x22, 0x1C}, {0x7F, 0x49, 0x49, 0x49, 0x41}, {0x7F, 0x09, 0x09, 0x01, 0x01},
      {0x3E, 0x41, 0x41, 0x51, 0x32}, {0x7F, 0x08, 0x08, 0x08, 0x7F}, {0x00, 0x41, 0x7F, 0x41, 0x00},
      {0x20, 0x40, 0x41, 0x3F, 0x01}, {0x7F, 0x08, 0x14, 0x22, 0x41}, {0x7F, 0x40, 0x40, 0x40, 0x40},
      {0x7F, 0x02, 0x04, 0x02, 0x7F}, {0x7F, 0x04, 0x08, 0x10, 0x7F}, {0x3E, 0x41, 0x41, 0x41, 0x3E},
      {0x7F, 0x09, 0x09, 0x09, 0x06}, {0x3E, 0x41, 0x51, 0x21, 0x5E}, {0x7F, 0x09, 0x19, 0x29, 0x46},
      {0x46, 0x49, 0x49, 0x49, 0x31}, {0x01, 0x01, 0x7F, 0x01, 0x01}, {0x3F, 0x40, 0x40, 0x40, 0x3F},
      {0x1F, 0x20, 0x40, 0x20, 0x1F}, {0x7F, 0x20, 0x18, 0x20, 0x7F}, {0x63, 0x14, 0x08, 0x14, 0x63},
      {0x03, 0x04, 0x78, 0x04, 0x03}, {0x61, 0x51, 0x49, 0x45, 0x43}, {0x00, 0x7F, 0x41, 0x41, 0x00},
      {0x02, 0x04, 0x08, 0x10, 0x20}, {0x00, 0x41, 0x41, 0x7F, 0x00}, {0x04, 0x02, 0x01, 0x02, 0x04},
      {0x40, 0x40, 0x40, 0x40, 0x40}, {0x00, 0x01, 0x02, 0x04, 0x00}, {0x20, 0x54, 0x54, 0x54, 0x78},
      {0x7F, 0x48, 0x44, 0x44, 0x38}, {0x38, 0x44, 0x44, 0x44, 0x20}, {0x38, 0x44, 0x44, 0x48, 0x7F},
      {0x38, 0x54, 0x54, 0x54, 0x18}, {0x08, 0x7E, 0x09, 0x01, 0x02}, {0x0C, 0x52, 0x52, 0x52, 0x3E},
      {0x7F, 0x08, 0x04, 0x04, 0x78}, {0x00, 0x44, 0x7D, 0x40, 0x00}, {0x20, 0x40, 0x44, 0x3D, 0x00},
      {0x7F, 0x10, 0x28, 0x44, 0x00}, {0x00, 0x41, 0x7F, 0x40, 0x00}, {0x7C, 0x04, 0x18, 0x04, 0x78},
      {0x7C, 0x08, 0x04, 0x04, 0x78}, {0x38, 0x44, 0x44, 0x44, 0x38}, {0x7C, 0x14, 0x14, 0x14, 0x08},
      {0x08, 0x14, 0x14, 0x18, 0x7C}, {0x7C, 0x08, 0x04, 0x04, 0x08}, {0x48, 0x54, 0x54, 0x54, 0x20},
      {0x04, 0x3F, 0x44, 0x40, 0x20}, {0x3C, 0x40, 0x40, 0x20, 0x7C}, {0x1C, 0x20, 0x40, 0x20, 0x1C},
      {0x3C, 0x40, 0x30, 0x40, 0x3C}, {0x44, 0x28, 0x10, 0x28, 0x44}, {0x0C, 0x50, 0x50, 0x50, 0x3C},
      {0x44, 0x64, 0x54, 0x4C, 0x44}, {0x00, 0x08, 0x36, 0x41, 0x00}, {0x00, 0x00, 0x7F, 0x00, 0x00},
      {0x00, 0x41, 0x36, 0x08, 0x00}, {0x02, 0x01, 0x02, 0x04, 0x02}};
  if (c < 32 || c > 126) return {0, 0, 0, 0, 0};
  const unsigned char* g = font[c - 32];
  return {g[0], g[1], g[2], g[3], g[4]};
}
/// The raster font has ASCII only: common non-ASCII characters of titles become their ASCII spelling.
inline std::string ascii_text(const std::string& s) {
  static const std::pair<const char*, const char*> map[] = {{"₁₀", "10"}, {"×", "x"},     {"·", "."},  {"–", "-"},
                                                            {"—", "-"},   {"−", "-"},     {"²", "^2"}, {"°", " deg"},
                                                            {"‖", "|"},   {"θ", "theta"}, {"φ", "phi"}};
  std::string r;
  for (size_t i = 0; i < s.size();) {
    bool done = false;
    for (const auto& [from, to] : map) {
      const size_t n = std::char_traits<char>::length(from);
      if (s.compare(i, n, from) == 0) {
        r += to, i += n, done = true;
        break;
      }
    }
    if (done) continue;
    if (static_cast<unsigned char>(s[i]) < 0x80) r += s[i++];
    else {  // skip an unknown UTF-8 sequence, show '?'
      ++i;
      while (i < s.size() && (static_cast<unsigned char>(s[i]) & 0xC0) == 0x80) ++i;
      r += '?';
    }
  }
  return r;
}
/// sRGB hex of a linear colour, as `write_png_srgb8` encodes the raster: both files show the same colours.
inline std::string svg_colour(const std::array<float, 3>& c) {
  char b[16];
  std::snprintf(b, sizeof b, "#%02x%02x%02x", int(std::lround(255 * srgb_encode(c[0]))),
                int(std::lround(255 * srgb_encode(c[1]))), int(std::lround(255 * srgb_encode(c[2]))));
  return b;
}
inline std::string xml_escape(const std::string& s) {
  std::string r;
  for (const char c : s)
    r += c == '<' ? "&lt;" : c == '>' ? "&gt;" : c == '&' ? "&amp;" : c == '"' ? "&quot;" : std::string(1, c);
  return r;
}
}  // namespace detail

/// \brief The chart as an SVG document (sans-serif text, 7 px cap height per font pixel of the raster).
inline std::string plot_svg(const plot& p) {
  const auto items = detail::layout_plot(p);
  std::string s;
  char b[512];
  std::snprintf(
      b, sizeof b,
      "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"%d\" height=\"%d\" viewBox=\"0 0 %d %d\" "
      "font-family=\"DejaVu Sans, Arial, sans-serif\">\n<rect width=\"100%%\" height=\"100%%\" fill=\"white\"/>\n",
      p.width, p.height, p.width, p.height);
  s += b;
  for (const auto& i : items) {
    const std::string c = detail::svg_colour(i.colour);
    if (i.kind == detail::plot_item::what::line) {
      std::snprintf(b, sizeof b,
                    "<line x1=\"%.1f\" y1=\"%.1f\" x2=\"%.1f\" y2=\"%.1f\" stroke=\"%s\" stroke-width=\"%.1f\"/>\n",
                    i.x0, i.y0, i.x1, i.y1, c.c_str(), i.width);
    } else if (i.kind == detail::plot_item::what::box) {
      std::snprintf(b, sizeof b,
                    "<rect x=\"%.1f\" y=\"%.1f\" width=\"%.1f\" height=\"%.1f\" fill=\"%s\" stroke=\"%s\" "
                    "stroke-width=\"1.5\"/>\n",
                    i.x0 - i.x1, i.y0 - i.x1, 2 * i.x1, 2 * i.x1, i.filled ? c.c_str() : "white", c.c_str());
    } else {
      const char* anchor = i.anchor < 0 ? "start" : i.anchor > 0 ? "end" : "middle";
      const double size = 7 * i.width / 0.72;  // cap height ≈ 0.72 em
      if (i.vertical)
        std::snprintf(b, sizeof b,
                      "<text x=\"%.1f\" y=\"%.1f\" font-size=\"%.1f\" text-anchor=\"%s\" fill=\"%s\" "
                      "transform=\"rotate(-90 %.1f %.1f)\">",
                      i.x0, i.y0, size, anchor, c.c_str(), i.x0, i.y0);
      else
        std::snprintf(b, sizeof b, "<text x=\"%.1f\" y=\"%.1f\" font-size=\"%.1f\" text-anchor=\"%s\" fill=\"%s\">",
                      i.x0, i.y0, size, anchor, c.c_str());
      s += b;
      s += detail::xml_escape(i.text) + "</text>\n";
      continue;
    }
    s += b;
  }
  return s + "</svg>\n";
}

/// \brief The chart as a linear RGB image in [0, 1] (white background), for `write_png_srgb8`.
inline image<float> plot_image(const plot& p) {
  const auto items = detail::layout_plot(p);
  image<float> img(p.width, p.height, 3, 1.f);
  auto dot = [&](double x, double y, const std::array<float, 3>& c) {
    const index_t xi = index_t(std::floor(x)), yi = index_t(std::floor(y));
    if (xi < 0 || yi < 0 || xi >= img.width() || yi >= img.height()) return;
    for (index_t k = 0; k < 3; ++k) img(xi, yi, k) = c[size_t(k)];
  };
  for (const auto& i : items) {
    if (i.kind == detail::plot_item::what::line) {
      const int n = int(std::max(std::abs(i.x1 - i.x0), std::abs(i.y1 - i.y0))) + 1,
                t = std::max(1, int(std::lround(i.width)));
      for (int s = 0; s <= n; ++s) {
        const double x = i.x0 + (i.x1 - i.x0) * s / n, y = i.y0 + (i.y1 - i.y0) * s / n;
        for (int a = 0; a < t; ++a)
          for (int b = 0; b < t; ++b) dot(x + a - (t - 1) / 2.0, y + b - (t - 1) / 2.0, i.colour);
      }
    } else if (i.kind == detail::plot_item::what::box) {
      const int r = int(i.x1);
      for (int dy = -r; dy <= r; ++dy)
        for (int dx = -r; dx <= r; ++dx)
          if (i.filled || std::abs(dx) == r || std::abs(dy) == r) dot(i.x0 + dx, i.y0 + dy, i.colour);
    } else {
      const std::string t = detail::ascii_text(i.text);
      const int s = std::max(1, int(i.width)), advance = 6 * s;
      const double len = double(t.size()) * advance - s;
      // Along the text: start offset from the anchor; the baseline is y0 (x0 for vertical text, which runs upwards).
      const double start = i.anchor < 0 ? 0 : i.anchor > 0 ? -len : -len / 2;
      for (size_t ch = 0; ch < t.size(); ++ch) {
        const auto g = detail::glyph5x7(t[ch]);
        for (int col = 0; col < 5; ++col)
          for (int row = 0; row < 7; ++row)
            if (g[size_t(col)] >> row & 1)
              for (int a = 0; a < s; ++a)
                for (int b = 0; b < s; ++b) {
                  const double along = start + double(ch) * advance + col * s + a, up = (7 - row) * s - b;
                  if (i.vertical) dot(i.x0 - up + 7 * s / 2.0, i.y0 - along, i.colour);
                  else dot(i.x0 + along, i.y0 - up, i.colour);
                }
      }
    }
  }
  return img;
}

BTFX_END_NAMESPACE
