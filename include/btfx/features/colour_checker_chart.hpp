#pragma once
/// \file
/// \brief The ColorChecker Classic chart (4 × 6 patches, six greys in the bottom row with the reflectances of
/// Table 1a) and `find_colour_checker`: locating its patches in a raw scan (Sec. 3.2.1).
///
/// Detection (docs/calibration.md#finding-the-patches): the chart's dark card against a lighter (or darker)
/// background. The background level is the median of the scan's outermost pixel ring; pixels further from it
/// than half the largest contrast belong to the card; each row of the card is filled between its first and
/// last card pixel (a rotated rectangle is convex, so the bright patches inside do not leave holes); the
/// filled region's centroid and second moments give the chart's centre, orientation and side lengths (a
/// uniform W × H rectangle has variances W²/12 and H²/12 along its axes). Patch values are the means over a
/// square of `window` × the cell size about each cell centre. The grey row is told from the top row by its
/// lower chroma, so a chart turned by 180° is read the right way round.

#include <btfx/core/colour.hpp>
#include <btfx/core/error.hpp>
#include <btfx/core/image.hpp>

#include <Eigen/Eigenvalues>

#include <algorithm>
#include <array>
#include <cmath>
#include <tuple>
#include <vector>

BTFX_BEGIN_NAMESPACE

/// Rows and columns of the ColorChecker Classic.
inline constexpr index_t colour_checker_rows = 4, colour_checker_cols = 6;

/// \brief Reflectances of the six grey patches, black … white (Table 1a, [Mye10]), as fractions.
inline constexpr std::array<double, 6> colour_checker_grey_reflectance{0.0310, 0.0911, 0.1954, 0.3720, 0.6090, 0.9476};

/// \brief Linear RGB reflectance of patch (row, col), row 0 on top; the bottom row is the greys of Table 1a
/// (white on the left, as on the chart), the others the published sRGB values of the chart, decoded.
inline std::array<double, 3> colour_checker_patch(index_t row, index_t col) {
  if (row < 0 || row >= colour_checker_rows || col < 0 || col >= colour_checker_cols)
    detail::fail(errc::invalid_argument, "colour_checker_patch: (", row, ", ", col,
                 ") is not a patch of the 4 × 6 chart");
  if (row == colour_checker_rows - 1) {
    const double r = colour_checker_grey_reflectance[size_t(5 - col)];
    return {r, r, r};
  }
  static constexpr unsigned char srgb[18][3] = {
      {115, 82, 68},  {194, 150, 130}, {98, 122, 157}, {87, 108, 67},  {133, 128, 177}, {103, 189, 170},
      {214, 126, 44}, {80, 91, 166},   {193, 90, 99},  {94, 60, 108},  {157, 188, 64},  {224, 163, 46},
      {56, 61, 150},  {70, 148, 73},   {175, 54, 60},  {231, 199, 31}, {187, 86, 149},  {8, 133, 161}};
  const auto& p = srgb[row * colour_checker_cols + col];
  return {srgb_decode(p[0] / 255.0), srgb_decode(p[1] / 255.0), srgb_decode(p[2] / 255.0)};
}

/// Knobs of `find_colour_checker`.
struct colour_checker_find_params {
  double window = 0.4;         ///< side of each patch's sampling square, as a fraction of the cell size
  double min_contrast = 0.02;  ///< smallest card/background contrast (raw units) that counts as a chart
};

/// Where the chart is and what its patches read.
struct colour_checker_patches {
  double centre_x = 0, centre_y = 0;  ///< chart centre, pixels (x right, y down)
  double width = 0, height = 0;       ///< chart card size, pixels
  double rotation_deg = 0;            ///< of the chart's long axis from +x, towards +y (image rows down)
  bool upside_down = false;           ///< the grey row was found on top (chart turned by 180°)
  /// Mean raw value of patch (row, col, channel), rows as printed (greys in row 3); indexed [row·6 + col][c].
  std::vector<std::array<double, 3>> mean;
  /// Fraction of the patch's pixels at the top or bottom code (clipped), per [row·6 + col][c].
  std::vector<std::array<double, 3>> clipped;
  index_t samples_per_patch = 0;
  /// The grey row's raw values, black … white (the order of Table 1a), per channel.
  std::array<double, 3> grey(index_t step) const {
    return mean[size_t((colour_checker_rows - 1) * colour_checker_cols + 5 - step)];
  }
  std::array<double, 3> grey_clipped(index_t step) const {
    return clipped[size_t((colour_checker_rows - 1) * colour_checker_cols + 5 - step)];
  }
};

/// \brief Finds the ColorChecker in a raw RGB scan and reads its patches (see the file comment).
/// Limits: the whole card lies inside the scan with a background margin, its rotation is below 45°, it
/// is landscape (6 patches across), and the background differs from the card's black frame by at least
/// `min_contrast`. Non-finite pixels are an error.
template <class = void>
colour_checker_patches find_colour_checker(const image<float>& scan, const colour_checker_find_params& p = {}) {
  if (scan.channels() < 3 || scan.width() < 24 || scan.height() < 16)
    detail::fail(errc::invalid_input, "ColorChecker scan: ", scan.width(), "x", scan.height(), "x", scan.channels(),
                 " is too small for a 4 × 6 chart (needs RGB, at least 24 × 16 pixels)");
  require_finite(scan, "ColorChecker scan");
  if (!(p.window > 0 && p.window <= 1) || !(p.min_contrast > 0))
    detail::fail(errc::invalid_argument, "find_colour_checker: window ", p.window, " must be in (0, 1], min_contrast ",
                 p.min_contrast, " > 0");
  const index_t w = scan.width(), h = scan.height();
  std::vector<double> lum(size_t(scan.texels()));
  for (index_t t = 0; t < scan.texels(); ++t)
    lum[size_t(t)] = (double(scan.planes()(t, 0)) + double(scan.planes()(t, 1)) + double(scan.planes()(t, 2))) / 3;
  auto quantile = [](std::vector<double> v, double q) {
    const size_t at = std::min(v.size() - 1, size_t(q * double(v.size())));
    std::nth_element(v.begin(), v.begin() + std::ptrdiff_t(at), v.end());
    return v[at];
  };
  std::vector<double> ring;
  for (index_t x = 0; x < w; ++x) ring.push_back(lum[size_t(x)]), ring.push_back(lum[size_t(x + w * (h - 1))]);
  for (index_t y = 1; y + 1 < h; ++y) ring.push_back(lum[size_t(w * y)]), ring.push_back(lum[size_t(w - 1 + w * y)]);
  const double bg = quantile(ring, 0.5);
  const double lo = quantile(lum, 0.01), hi = quantile(lum, 0.99);
  const double far = std::abs(lo - bg) > std::abs(hi - bg) ? lo : hi;
  if (!(std::abs(far - bg) >= p.min_contrast))
    detail::fail(errc::invalid_input, "ColorChecker scan: no chart found (the largest contrast to the background ", bg,
                 " is ", std::abs(far - bg), ", below ", p.min_contrast, "); scan the chart on a light background");
  const double threshold = 0.5 * std::abs(far - bg);

  // Row-wise convex fill of the card, then its moments (double).
  double n = 0, sx = 0, sy = 0, sxx = 0, syy = 0, sxy = 0;
  for (index_t y = 0; y < h; ++y) {
    index_t first = -1, last = -1;
    for (index_t x = 0; x < w; ++x)
      if (std::abs(lum[size_t(x + w * y)] - bg) > threshold) {
        if (first < 0) first = x;
        last = x;
      }
    for (index_t x = first; first >= 0 && x <= last; ++x) {
      const double fx = double(x), fy = double(y);
      n += 1, sx += fx, sy += fy, sxx += fx * fx, syy += fy * fy, sxy += fx * fy;
    }
  }
  if (n < 24) detail::fail(errc::invalid_input, "ColorChecker scan: the chart region has only ", n, " pixels");
  colour_checker_patches r;
  r.centre_x = sx / n, r.centre_y = sy / n;
  Eigen::Matrix2d cov;
  cov << sxx / n - r.centre_x * r.centre_x, sxy / n - r.centre_x * r.centre_y, sxy / n - r.centre_x * r.centre_y,
      syy / n - r.centre_y * r.centre_y;
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> eig(cov);
  Eigen::Vector2d axis = eig.eigenvectors().col(1);  // the long axis (larger variance)
  if (axis.x() < 0) axis = -axis;
  r.rotation_deg = std::atan2(axis.y(), axis.x()) * 180 / 3.14159265358979323846;
  r.width = std::sqrt(12 * std::max(eig.eigenvalues()(1), 0.0));
  r.height = std::sqrt(12 * std::max(eig.eigenvalues()(0), 0.0));
  if (!(std::abs(r.rotation_deg) < 45) || r.width < double(colour_checker_cols) * 2 ||
      r.height < double(colour_checker_rows) * 2)
    detail::fail(errc::invalid_input, "ColorChecker scan: the chart found is ", r.width, " x ", r.height, " pixels at ",
                 r.rotation_deg, "°; it must be landscape, turned by less than 45°, at least 2 pixels per patch");
  const Eigen::Vector2d across = axis, down(-axis.y(), axis.x());  // chart x (columns) and y (rows) in the image
  const double cell_w = r.width / double(colour_checker_cols), cell_h = r.height / double(colour_checker_rows);
  const index_t steps = std::max<index_t>(1, index_t(std::floor(p.window * std::min(cell_w, cell_h))));

  auto read = [&](bool flipped) {
    std::vector<std::array<double, 3>> mean(size_t(colour_checker_rows * colour_checker_cols)), clip(mean.size());
    for (index_t row = 0; row < colour_checker_rows; ++row)
      for (index_t col = 0; col < colour_checker_cols; ++col) {
        const index_t ir = flipped ? colour_checker_rows - 1 - row : row,
                      ic = flipped ? colour_checker_cols - 1 - col : col;
        const Eigen::Vector2d c = Eigen::Vector2d(r.centre_x, r.centre_y) +
                                  (double(ic) + 0.5 - 0.5 * double(colour_checker_cols)) * cell_w * across +
                                  (double(ir) + 0.5 - 0.5 * double(colour_checker_rows)) * cell_h * down;
        std::array<double, 3> sum{0, 0, 0}, clipped{0, 0, 0};
        double count = 0;
        for (index_t j = 0; j < steps; ++j)
          for (index_t i = 0; i < steps; ++i) {
            const double u = (double(i) + 0.5) / double(steps) - 0.5, v = (double(j) + 0.5) / double(steps) - 0.5;
            const Eigen::Vector2d q = c + p.window * (u * cell_w * across + v * cell_h * down);
            const index_t x = index_t(std::lround(q.x())), y = index_t(std::lround(q.y()));
            if (x < 0 || y < 0 || x >= w || y >= h) continue;
            for (index_t ch = 0; ch < 3; ++ch) {
              const double s = scan(x, y, ch);
              sum[size_t(ch)] += s;
              clipped[size_t(ch)] += (s >= 1.0 - 1e-6 || s <= 1e-6) ? 1.0 : 0.0;
            }
            count += 1;
          }
        if (count == 0)
          detail::fail(errc::invalid_input, "ColorChecker scan: patch (", row, ", ", col, ") lies outside the scan");
        for (size_t ch = 0; ch < 3; ++ch) mean[size_t(row * colour_checker_cols + col)][ch] = sum[ch] / count;
        for (size_t ch = 0; ch < 3; ++ch) clip[size_t(row * colour_checker_cols + col)][ch] = clipped[ch] / count;
        r.samples_per_patch = index_t(count);
      }
    return std::make_pair(mean, clip);
  };
  auto chroma = [](const std::vector<std::array<double, 3>>& m, index_t row) {
    double s = 0;
    for (index_t col = 0; col < colour_checker_cols; ++col) {
      const auto& v = m[size_t(row * colour_checker_cols + col)];
      s += *std::max_element(v.begin(), v.end()) - *std::min_element(v.begin(), v.end());
    }
    return s;
  };
  auto [mean, clip] = read(false);
  if (chroma(mean, 0) < chroma(mean, colour_checker_rows - 1)) {  // the greys are on top: turned by 180°
    std::tie(mean, clip) = read(true);
    r.upside_down = true;
  }
  r.mean = std::move(mean);
  r.clipped = std::move(clip);
  return r;
}

/// \brief How much `scan` looks like a ColorChecker: the rank correlation (Spearman) of the 72 raw patch values
/// `find_colour_checker` reads with the chart's reference colours (any monotonic scanner response keeps the
/// ranks), −1 where it finds no chart. A material read as a chart gives 24 "patches" of about one colour, whose
/// ranks are noise (a simulated chart scan: 0.996; the built-in materials and gimp-data's 51 RGB photographs:
/// at most 0.25).
template <class = void>
double colour_checker_likeness(const image<float>& scan) {
  colour_checker_patches found;
  try {
    found = find_colour_checker(scan);
  } catch (const error&) {
    return -1;
  }
  std::vector<double> read, reference;
  for (index_t i = 0; i < colour_checker_rows * colour_checker_cols; ++i) {
    const std::array<double, 3> ref = colour_checker_patch(i / colour_checker_cols, i % colour_checker_cols);
    for (size_t c = 0; c < 3; ++c) read.push_back(found.mean[size_t(i)][c]), reference.push_back(ref[c]);
  }
  auto ranks = [](const std::vector<double>& v) {  // ties share their mean rank
    std::vector<size_t> order(v.size());
    for (size_t i = 0; i < order.size(); ++i) order[i] = i;
    std::sort(order.begin(), order.end(), [&](size_t a, size_t b) { return v[a] < v[b]; });
    std::vector<double> r(v.size());
    for (size_t i = 0; i < order.size();) {
      size_t j = i;
      while (j + 1 < order.size() && v[order[j + 1]] == v[order[i]]) ++j;
      for (size_t k = i; k <= j; ++k) r[order[k]] = 0.5 * double(i + j);
      i = j + 1;
    }
    return r;
  };
  const std::vector<double> a = ranks(read), b = ranks(reference);
  const double mean = 0.5 * double(a.size() - 1);
  double ab = 0, aa = 0, bb = 0;
  for (size_t i = 0; i < a.size(); ++i)
    ab += (a[i] - mean) * (b[i] - mean), aa += (a[i] - mean) * (a[i] - mean), bb += (b[i] - mean) * (b[i] - mean);
  return aa > 0 && bb > 0 ? ab / std::sqrt(aa * bb) : 0.0;
}

BTFX_END_NAMESPACE
