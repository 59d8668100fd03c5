#pragma once
// Table 2's error–time plot: each method a numbered point in its own colour, named in the legend, the Pareto front
// joined; axes titled with units (mean time in s on a log axis, mean relative error e in %). Written through the
// render module's plot (core/plot.hpp) as SVG and as PNG beside it.
#include <btfx/core/atomic_file.hpp>
#include <btfx/io/png.hpp>
#include <btfx/core/plot.hpp>

#include <algorithm>
#include <array>
#include <string>
#include <vector>

namespace btfx_bench {

struct plot_point {
  double seconds = 0, error_percent = 0;
  int label = 0;     ///< the table row number drawn beside the point
  std::string name;  ///< the method, in the legend
};

/// Indices of the points no other point beats in both time and error (ties: the earlier one stays).
inline std::vector<size_t> pareto_front(const std::vector<plot_point>& pts) {
  std::vector<size_t> front;
  for (size_t i = 0; i < pts.size(); ++i) {
    bool dominated = false;
    for (size_t j = 0; j < pts.size() && !dominated; ++j)
      dominated = j != i && pts[j].seconds <= pts[i].seconds && pts[j].error_percent <= pts[i].error_percent &&
                  (pts[j].seconds < pts[i].seconds || pts[j].error_percent < pts[i].error_percent || j < i);
    if (!dominated) front.push_back(i);
  }
  std::sort(front.begin(), front.end(), [&](size_t a, size_t b) { return pts[a].seconds < pts[b].seconds; });
  return front;
}

/// The plot of `pts`; `path` ends in .png, the SVG goes beside it with the extension .svg.
inline void write_pareto_plot(const std::vector<plot_point>& pts, const std::string& path) {
  // Matplotlib's tab10, as linear RGB (the plot sRGB-encodes it again).
  static const std::array<std::array<float, 3>, 10> palette{{{0.012f, 0.19f, 0.46f},
                                                             {1.0f, 0.21f, 0.0f},
                                                             {0.023f, 0.36f, 0.023f},
                                                             {0.68f, 0.019f, 0.021f},
                                                             {0.3f, 0.13f, 0.5f},
                                                             {0.27f, 0.097f, 0.07f},
                                                             {0.78f, 0.19f, 0.54f},
                                                             {0.22f, 0.22f, 0.22f},
                                                             {0.5f, 0.5f, 0.013f},
                                                             {0.0075f, 0.53f, 0.62f}}};
  btfx::plot p;
  p.title = "Table 2: accuracy against time";
  p.x.title = "mean time per extrapolation (s, log scale)";
  p.x.log10 = true;
  p.y.title = "mean relative error e (%)";
  p.y.lo = 0;
  p.height = std::max(720, 420 + 24 * int(pts.size() + 1));  // the axes above a legend of a row per point
  btfx::plot_series front;
  front.name = "Pareto front";
  front.kind = btfx::plot_series::style::line;
  front.colour = {0.1f, 0.1f, 0.1f};
  for (const size_t i : pareto_front(pts)) front.x.push_back(pts[i].seconds), front.y.push_back(pts[i].error_percent);
  p.series.push_back(front);
  for (size_t i = 0; i < pts.size(); ++i) {
    btfx::plot_series s;
    s.name = std::to_string(pts[i].label) + ": " + pts[i].name;
    s.x = {pts[i].seconds}, s.y = {pts[i].error_percent}, s.labels = {std::to_string(pts[i].label)};
    s.colour = palette[i % palette.size()];
    p.series.push_back(s);
  }
  btfx::write_png_srgb8(btfx::plot_image(p), path);
  std::string svg = path;
  svg.replace(svg.size() - 4, 4, ".svg");
  const std::string text = btfx::plot_svg(p);
  btfx::atomic_file f(svg);
  f.write(text.data(), text.size());
  f.commit();
}

}  // namespace btfx_bench
