#pragma once
// A minimal scatter plot for the benchmarks: error against time (log axis), numbered points, the Pareto
// front joined and marked, written as a PNG through io/png.hpp. No fonts: points carry their table row
// number in a 3 × 5 pixel digit face, the axes carry tick marks at powers of ten (time) and every 10 % (error).
#include <btfx/core/image.hpp>
#include <btfx/io/png.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <string>
#include <vector>

namespace btfx_bench {

struct plot_point {
  double seconds = 0, error_percent = 0;
  int label = 0;  ///< the table row number drawn beside the point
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

class canvas {
 public:
  canvas(btfx::index_t w, btfx::index_t h) : img_(w, h, 3, 1.f) {}
  void dot(btfx::index_t x, btfx::index_t y, std::array<float, 3> c) {
    if (x < 0 || y < 0 || x >= img_.width() || y >= img_.height()) return;
    for (btfx::index_t k = 0; k < 3; ++k) img_(x, y, k) = c[size_t(k)];
  }
  void box(btfx::index_t x, btfx::index_t y, btfx::index_t r, std::array<float, 3> c, bool filled) {
    for (btfx::index_t dy = -r; dy <= r; ++dy)
      for (btfx::index_t dx = -r; dx <= r; ++dx)
        if (filled || std::abs(dx) == r || std::abs(dy) == r) dot(x + dx, y + dy, c);
  }
  void line(double x0, double y0, double x1, double y1, std::array<float, 3> c) {
    const int n = int(std::max(std::abs(x1 - x0), std::abs(y1 - y0))) + 1;
    for (int i = 0; i <= n; ++i) {
      const double t = double(i) / n;
      dot(btfx::index_t(std::lround(x0 + t * (x1 - x0))), btfx::index_t(std::lround(y0 + t * (y1 - y0))), c);
    }
  }
  /// A number in a 3 × 5 digit face scaled by `s`, top-left at (x, y).
  void number(btfx::index_t x, btfx::index_t y, int value, btfx::index_t s, std::array<float, 3> c) {
    static const char* glyphs[10] = {"111101101101111", "010110010010111", "111001111100111", "111001111001111",
                                     "101101111001001", "111100111001111", "111100111101111", "111001001001001",
                                     "111101111101111", "111101111001111"};
    const std::string digits = std::to_string(value);
    for (size_t d = 0; d < digits.size(); ++d)
      for (btfx::index_t gy = 0; gy < 5; ++gy)
        for (btfx::index_t gx = 0; gx < 3; ++gx)
          if (glyphs[digits[d] - '0'][gx + 3 * gy] == '1')
            for (btfx::index_t k = 0; k < s * s; ++k) dot(x + btfx::index_t(d) * 4 * s + gx * s + k % s, y + gy * s + k / s, c);
  }
  const btfx::image<float>& image() const noexcept { return img_; }

 private:
  btfx::image<float> img_;
};

/// Error (%) against time (s, log axis); Pareto-optimal points filled red and joined, the others grey outlines.
inline void write_pareto_plot(const std::vector<plot_point>& pts, const std::string& path) {
  const btfx::index_t w = 900, h = 600, left = 70, right = 30, top = 30, bottom = 60;
  canvas c(w, h);
  double t0 = 1e300, t1 = 0, e1 = 0;
  for (const auto& p : pts) t0 = std::min(t0, p.seconds), t1 = std::max(t1, p.seconds), e1 = std::max(e1, p.error_percent);
  const double lt0 = std::floor(std::log10(std::max(t0, 1e-3))), lt1 = std::ceil(std::log10(std::max(t1, 1e-3)) + 1e-9);
  const double emax = std::ceil(std::max(e1, 1.0) / 10) * 10;
  auto px = [&](double s) { return double(left) + (std::log10(std::max(s, 1e-3)) - lt0) / std::max(lt1 - lt0, 1.0) * double(w - left - right); };
  auto py = [&](double e) { return double(h - bottom) - e / emax * double(h - top - bottom); };
  const std::array<float, 3> black{0, 0, 0}, grey{0.55f, 0.55f, 0.55f}, red{0.85f, 0.1f, 0.1f}, light{0.9f, 0.9f, 0.9f};
  for (double e = 0; e <= emax + 1e-9; e += 10) {
    c.line(double(left), py(e), double(w - right), py(e), light);
    c.number(8, btfx::index_t(py(e)) - 5, int(e), 2, black);
  }
  for (double l = lt0; l <= lt1 + 1e-9; ++l) {
    c.line(px(std::pow(10, l)), double(top), px(std::pow(10, l)), double(h - bottom), light);
    // tick label: the exponent of ten (0 = 1 s), a minus sign drawn before negative ones (the face has digits only)
    const btfx::index_t lx = btfx::index_t(px(std::pow(10, l))) - 4, ly = h - bottom + 12;
    c.number(lx, ly, int(std::abs(l)), 2, black);
    if (l < 0)
      for (btfx::index_t t = 0; t < 2; ++t) c.line(double(lx - 9), double(ly + 4 + t), double(lx - 4), double(ly + 4 + t), black);
  }
  c.line(double(left), double(h - bottom), double(w - right), double(h - bottom), black);
  c.line(double(left), double(top), double(left), double(h - bottom), black);
  const auto front = pareto_front(pts);
  for (size_t k = 1; k < front.size(); ++k)
    c.line(px(pts[front[k - 1]].seconds), py(pts[front[k - 1]].error_percent), px(pts[front[k]].seconds),
           py(pts[front[k]].error_percent), red);
  for (size_t i = 0; i < pts.size(); ++i) {
    const bool best = std::find(front.begin(), front.end(), i) != front.end();
    const auto x = btfx::index_t(px(pts[i].seconds)), y = btfx::index_t(py(pts[i].error_percent));
    c.box(x, y, 4, best ? red : grey, best);
    c.number(x + 7, y - 14, pts[i].label, 2, best ? red : grey);
  }
  btfx::write_png(c.image(), path, 8);
}

}  // namespace btfx_bench
