#pragma once
/// \file
/// \brief Registration of the four scans (Sec. 3.2.1, done by hand in the paper): undo the nominal 0/90/180/270°
/// turn (`to_sample_frame`; on a glass that is not square, cut to the part all four turns share), estimate each
/// scan's residual rotation and translation against the first to sub-pixel accuracy, crop to the area all four
/// cover and resample to the BTF's texel pitch.
///
/// The light comes from another side in every scan, so raw intensities do not match: the scans are compared
/// through their hue, lightly blurred: shading and illumination falloff scale all channels of a pixel alike and
/// white specular highlights add to all alike, so the albedo's colour pattern stays where the material is.
/// Measured on ideal scans of leather: 0.05 px; the gradient magnitude of log-luminance moved by 1–2 px with
/// the light, log-chromaticity (not invariant to highlights) by 0.5–2.6 px (docs/calibration.md). The estimate is
/// coarse to fine: an exhaustive normalised cross-correlation over rotations and integer shifts on the coarsest level
/// of a 2× pyramid, then Gauss–Newton (Lucas–Kanade, forward additive) on rotation, translation, gain and bias at every
/// level, accumulated in double; then a second, weighted pass from that estimate: the hue of a pixel with little chroma
/// is mostly noise, so each pixel of the pair counts by the smaller of its two chromas (the same weight in both scans,
/// so the weighting cannot move the estimate with the light) and the features are blurred as a normalised convolution
/// with that weight (docs/calibration.md#registration). A material without hue (grey leather, greige cloth) is
/// registered by the same-light pass: each scan against the prediction of itself under its own light by photometric
/// stereo on the other three, which is exact for Lambertian shading at the true placement, so the light cannot bias it
/// (docs/calibration.md#same-light).

#include <btfx/core/finite.hpp>
#include <btfx/core/image_set.hpp>
#include <btfx/core/parallel.hpp>
#include <btfx/core/resample.hpp>
#include <btfx/core/scan_frame.hpp>
#include <btfx/features/colour_checker_chart.hpp>

#include <Eigen/Dense>

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <string>
#include <vector>

BTFX_BEGIN_NAMESPACE

/// \brief A rigid map of reference pixel q (x right, y down) to q' = R(θ)(q − c) + c + t, with c the image
/// centre and R(θ) turning +x towards +y.
struct rigid_transform {
  double rotation_deg = 0;
  double dx = 0, dy = 0;  ///< t, pixels
  Eigen::Vector2d apply(const Eigen::Vector2d& q, const Eigen::Vector2d& centre) const {
    const double a = rotation_deg * 3.14159265358979323846 / 180, cs = std::cos(a), sn = std::sin(a);
    const Eigen::Vector2d u = q - centre;
    return centre + Eigen::Vector2d(cs * u.x() - sn * u.y() + dx, sn * u.x() + cs * u.y() + dy);
  }
  /// The map back: q = Rᵀ(q' − c) + c − Rᵀ t.
  rigid_transform inverse() const {
    const double a = rotation_deg * 3.14159265358979323846 / 180, cs = std::cos(a), sn = std::sin(a);
    return {-rotation_deg, -(cs * dx + sn * dy), -(-sn * dx + cs * dy)};
  }
};

/// Knobs of `register_scans`.
struct registration_params {
  double max_shift = 0.15;        ///< largest translation searched, as a fraction of the image side
  double max_rotation_deg = 2.0;  ///< largest residual rotation searched
  index_t coarse_size = 64;       ///< the coarsest pyramid level is about this many pixels on its short side
  int iterations = 30;            ///< Gauss–Newton steps per level at most
  double feature_sigma = 2;       ///< blur of the features, pixels of the full-resolution scan
  double min_correlation = 0.25;  ///< below this NCC of the aligned feature images the scans do not match
  double min_overlap = 0.25;      ///< the common area must cover at least this fraction of the first scan
  /// Second pass: a pixel counts by m² / (m² + (k · median m)²), m the smaller of its chromas in the two scans,
  /// k this knee; 0 = no second pass (every pixel's hue alike).
  double chroma_knee = 0.3;
  /// Peaks of the exhaustive search within this NCC of the best count as equally good; the one with the smallest
  /// shift wins (a periodic weave matches one period off about as well: docs/calibration.md#periodic).
  double peak_tolerance = 0.02;
  /// When the same-light pass runs (docs/calibration.md#same-light): every scan registered against the prediction
  /// of itself under its own light from the other three. `without_hue` (the default): when some scan has no hue to
  /// match on; `always`: after hue too, which registers woven cloth better (hue moves with the light on a weave:
  /// 2.1× → 1.5× the ground-truth setting) but deep relief with cast shadows worse (a rock photograph: 1.09× →
  /// 1.24×, docs/calibration.md#materials); `never`: hue only, a material without hue is refused.
  enum class same_light_use { never, without_hue, always };
  same_light_use same_light = same_light_use::without_hue;
  int same_light_levels = 2;  ///< the same-light pass runs on this many of the finest pyramid levels
  /// The same-light pass blurs, where some scan is out of focus, the other scans to the same blur
  /// (docs/calibration.md#same-light, "Defocus equalisation"); false: only the sharpness weight.
  bool equalise_defocus = true;
  /// Blur of the same-light pass's linear colour, pixels of each level: the pass compares values, not hue, so it
  /// keeps the detail (grey leather with the defocus spot, seeds 1–6: 0.6 px registers within 0.10 texel, 2 px
  /// within 0.20, docs/calibration.md#materials).
  double same_light_sigma = 0.6;
  /// The transforms are estimated on the scans halved until they have at most this many pixels (the finer levels
  /// cost most of the time and memory): a full A4 glass binned to 600 dpi, cut to the 216 mm square all four
  /// orientations share, is 26 Mpx and is registered at 6.5 Mpx (docs/performance.md#a4).
  index_t max_pixels = index_t(1) << 23;
  unsigned threads = 0;  ///< for the Gauss–Newton sums; 0 = all hardware threads (results do not depend on it)
  resample_params resampling;
};

/// The CLI's name of a `same_light_use`: "never", "auto" (`without_hue`) or "always".
inline const char* to_string(registration_params::same_light_use u) noexcept {
  using use = registration_params::same_light_use;
  return u == use::always ? "always" : u == use::never ? "never" : "auto";
}
/// "never", "auto" or "always" as a `same_light_use`; `what` names the setting in the message (e.g. "--same-light").
inline registration_params::same_light_use parse_same_light_use(const std::string& name, const std::string& what) {
  using use = registration_params::same_light_use;
  for (use u : {use::never, use::without_hue, use::always})
    if (name == to_string(u)) return u;
  detail::fail(errc::invalid_argument, what, " must be auto, always or never, got '", name, "'");
}

/// What `register_scans` found and made.
struct registration_result {
  image_set images;                                    ///< registered, cropped, at the texel pitch
  std::array<rigid_transform, 4> transforms;           ///< scan o's residual misplacement against scan 0, scan pixels
  std::array<double, 4> correlation{1, 0, 0, 0};       ///< NCC of the aligned feature images (of the last pass)
  std::array<bool, 4> hue{true, false, false, false};  ///< the hue pass found scan o (else it started from luminance)
  bool same_light = false;                             ///< the same-light pass refined all four (`same_light_use`)
  double defocus_sigma_px = 0;  ///< the defocus spot's blur the same-light pass equalised, scan pixels; 0 = none
  /// Scans whose sample-frame shapes differ (a 90° scan of a portrait glass is landscape) are cut about their
  /// centres to the size all four share, `cut_width` × `cut_height` pixels from (`cut_x[o]`, `cut_y[o]`) of scan o
  /// in the sample frame; `transforms` and the crop below are in the cut scans' pixels. 0 × 0 (a result made by
  /// hand): no cut.
  std::array<index_t, 4> cut_x{}, cut_y{};
  index_t cut_width = 0, cut_height = 0;
  int halvings = 0;                ///< the transforms were estimated on the scans halved this often (`max_pixels`)
  index_t crop_x = 0, crop_y = 0;  ///< first texel of the crop in the cut scan 0's texel grid
  index_t width = 0, height = 0;   ///< the registered grid, texels
  double factor = 1;               ///< scan pixels per texel
  resample_params resampling;      ///< the low-pass applied before sampling
};

namespace detail {
using feature_map = image<float>;  ///< registration features, one channel per cue

/// \brief Hue as a unit vector in the opponent plane, (2R − G − B, √3 (G − B)) / its length, blurred with σ
/// pixels and standardised per channel: shading and falloff scale a pixel's channels alike and a white
/// highlight adds to all alike, so neither moves it (on linear, i.e. calibrated, scans). With a `weight` map the
/// blur is a normalised convolution, G * (w · hue) / G * w, and a third channel holds G * w (the residual weight
/// of `refine`).
template <class = void>
feature_map registration_feature(const image<float>& img, double sigma, const image<float>* weight = nullptr) {
  const index_t w = img.width(), h = img.height(), nc = img.channels();
  if (nc < 3)
    fail(errc::invalid_input, "registration: the scans have ", nc, " channels; it matches on colour (RGB) scans");
  feature_map f(w, h, weight ? 3 : 2);
  double opp_sum = 0;
  for (index_t t = 0; t < img.texels(); ++t) {
    const double r = img.planes()(t, 0), g = img.planes()(t, 1), b = img.planes()(t, 2);
    opp_sum += std::hypot(2 * r - g - b, 1.7320508075688772 * (g - b));
  }
  const double eps = std::max(1e-12, 1e-6 * opp_sum / double(std::max<index_t>(1, img.texels())));
  for (index_t t = 0; t < img.texels(); ++t) {
    const double r = img.planes()(t, 0), g = img.planes()(t, 1), b = img.planes()(t, 2);
    const double a = 2 * r - g - b, bb = 1.7320508075688772 * (g - b), n = std::hypot(a, bb) + eps;
    const double wt = weight ? double(weight->planes()(t, 0)) : 1.0;
    f.planes()(t, 0) = float(wt * a / n);
    f.planes()(t, 1) = float(wt * bb / n);
    if (weight) f.planes()(t, 2) = float(wt);
  }
  detail::separable_filter(f.planes(), w, h, detail::gaussian_taps(sigma));
  if (weight) {
    // Where no weight reaches, the feature is 0 (the mean after standardisation) rather than 0 / 0.
    const double floor_w = std::max(1e-30, 1e-3 * f.plane(2).template cast<double>().mean());
    for (index_t t = 0; t < img.texels(); ++t) {
      const double d = std::max(double(f.planes()(t, 2)), floor_w);
      f.planes()(t, 0) = float(f.planes()(t, 0) / d), f.planes()(t, 1) = float(f.planes()(t, 1) / d);
    }
  }
  for (index_t c = 0; c < 2; ++c) {
    const double mu = f.plane(c).template cast<double>().mean();
    const double sd = std::sqrt((f.plane(c).template cast<double>().array() - mu).square().mean());
    f.plane(c) =
        ((f.plane(c).template cast<double>().array() - mu) / (sd > 1e-12 ? sd : 1.0)).template cast<float>().matrix();
  }
  return f;
}

/// Chroma |(2R − G − B, √3 (G − B))| of every pixel.
template <class = void>
image<float> chroma(const image<float>& img) {
  image<float> c(img.width(), img.height(), 1);
  for (index_t t = 0; t < img.texels(); ++t) {
    const double r = img.planes()(t, 0), g = img.planes()(t, 1), b = img.planes()(t, 2);
    c.planes()(t, 0) = float(std::hypot(2 * r - g - b, 1.7320508075688772 * (g - b)));
  }
  return c;
}

/// 2× reduction by 2 × 2 box means (a trailing odd row or column is dropped).
template <class = void>
image<float> halve(const image<float>& img) {
  image<float> out(std::max<index_t>(1, img.width() / 2), std::max<index_t>(1, img.height() / 2), img.channels());
  for (index_t y = 0; y < out.height(); ++y)
    for (index_t x = 0; x < out.width(); ++x)
      for (index_t c = 0; c < img.channels(); ++c) {
        const index_t x1 = std::min(2 * x + 1, img.width() - 1), y1 = std::min(2 * y + 1, img.height() - 1);
        out(x, y, c) = 0.25f * (img(2 * x, 2 * y, c) + img(x1, 2 * y, c) + img(2 * x, y1, c) + img(x1, y1, c));
      }
  return out;
}

inline Eigen::Vector2d centre_of(const image<float>& img) {
  return {0.5 * double(img.width() - 1), 0.5 * double(img.height() - 1)};
}

/// \brief The second pass's weights of a pair aligned by `t`, in the reference's pixels and in the moving
/// scan's: the same surface point weighs the same in both (see `registration_params::chroma_knee`).
template <class = void>
std::array<image<float>, 2> pair_weights(const image<float>& reference, const image<float>& moving,
                                         const rigid_transform& t, double knee) {
  const index_t w = reference.width(), h = reference.height();
  const image<float> c0 = chroma(reference), c1 = chroma(moving);
  const Eigen::Vector2d c = centre_of(reference);
  auto warp = [&](const image<float>& from, const rigid_transform& map) {  // out(q) = from(map q), 0 outside
    image<float> out(w, h, 1, 0.f);
    for (index_t y = 0; y < h; ++y)
      for (index_t x = 0; x < w; ++x) {
        const Eigen::Vector2d q = map.apply({double(x), double(y)}, c);
        if (q.x() >= 0 && q.y() >= 0 && q.x() <= double(w - 1) && q.y() <= double(h - 1))
          out(x, y, 0) = float(bilinear(from, q.x(), q.y(), 0));
      }
    return out;
  };
  image<float> m = warp(c1, t);
  for (index_t i = 0; i < m.texels(); ++i) m.planes()(i, 0) = std::min(m.planes()(i, 0), c0.planes()(i, 0));
  std::vector<float> sorted(m.planes().data(), m.planes().data() + m.texels());
  std::nth_element(sorted.begin(), sorted.begin() + std::ptrdiff_t(sorted.size() / 2), sorted.end());
  const double k2 = std::pow(knee * double(sorted[sorted.size() / 2]), 2);
  for (index_t i = 0; i < m.texels(); ++i) {
    const double m2 = double(m.planes()(i, 0)) * double(m.planes()(i, 0));
    m.planes()(i, 0) = m2 > 0 ? float(m2 / (m2 + k2)) : 0.f;
  }
  return {m, warp(m, t.inverse())};
}

/// NCC of f0(q) and f1(T q) over the pixels of f0 inside `margin` whose image lies inside f1.
template <class = void>
double aligned_correlation(const feature_map& f0, const feature_map& f1, const rigid_transform& t, index_t margin,
                           index_t nc = 2) {
  const bool weighted = f0.channels() > nc;
  const Eigen::Vector2d c = centre_of(f0);
  double n = 0, sa = 0, sb = 0, saa = 0, sbb = 0, sab = 0;
  for (index_t y = margin; y < f0.height() - margin; ++y)
    for (index_t x = margin; x < f0.width() - margin; ++x) {
      const Eigen::Vector2d q = t.apply({double(x), double(y)}, c);
      if (q.x() < 0 || q.y() < 0 || q.x() > double(f1.width() - 1) || q.y() > double(f1.height() - 1)) continue;
      if (weighted && !(f0(x, y, nc) > 0)) continue;
      for (index_t ch = 0; ch < nc; ++ch) {  // the cue's channels, not the weight
        const double a = f0(x, y, ch), b = bilinear(f1, q.x(), q.y(), ch);
        n += 1, sa += a, sb += b, saa += a * a, sbb += b * b, sab += a * b;
      }
    }
  if (n < 16) return 0;
  const double va = saa - sa * sa / n, vb = sbb - sb * sb / n;
  return va > 0 && vb > 0 ? (sab - sa * sb / n) / std::sqrt(va * vb) : 0;
}

/// \brief Exhaustive search over rotations and integer shifts (shift applied before the rotation, so one rotated
/// copy serves every shift); returns the transform of the smallest shift among the peaks (local maxima over the
/// shifts, each at its best rotation) within `peak_tolerance` of the best NCC, and that peak's NCC.
template <class = void>
rigid_transform coarse_search(const feature_map& f0, const feature_map& f1, const registration_params& p,
                              double& best_ncc) {
  const index_t w = f0.width(), h = f0.height();
  const index_t s = std::max<index_t>(1, index_t(std::ceil(p.max_shift * double(std::min(w, h)))));
  const double step = std::max(0.05, 45.0 / double(std::max(w, h)));  // about half a pixel at the image corner
  const index_t nr = index_t(std::ceil(p.max_rotation_deg / step));
  const index_t margin = s + 1;
  if (w - 2 * margin < 8 || h - 2 * margin < 8)
    fail(errc::invalid_input, "registration: the scans are too small (", w, "x", h, ") to register");
  const Eigen::Vector2d c = centre_of(f0);
  const index_t side = 2 * s + 1, nch = f0.channels(), iw = w - 2 * margin, ih = h - 2 * margin;
  if (f1.channels() < nch)
    fail(errc::invalid_argument, "registration: ", f1.channels(), " feature channels against ", nch);
  // NCC is unchanged by a constant offset: both maps are centred by their means, which keeps the sums below
  // well conditioned. f0's interior is fixed, so its sums are taken once.
  auto mean = [&](const feature_map& f) {
    double sum = 0;
    for (index_t ch = 0; ch < nch; ++ch) sum += f.plane(ch).cast<double>().sum();
    return sum / double(nch * f.texels());
  };
  const double mean0 = mean(f0), mean1 = mean(f1), n = double(nch * iw * ih);
  Eigen::MatrixXd a(iw, ih * nch);  // column y + ih·ch: interior row y of channel ch
  for (index_t ch = 0; ch < nch; ++ch)
    for (index_t y = 0; y < ih; ++y)
      for (index_t x = 0; x < iw; ++x) a(x, y + ih * ch) = double(f0(x + margin, y + margin, ch)) - mean0;
  const double sa = a.sum(), saa = a.squaredNorm(), va = saa - sa * sa / n;
  // Per rotation (in parallel; each writes its own slice), the NCC of every shift: the shifted window's sums
  // of b and b² from summed-area tables, Σ a·b as dot products of rows. Merged in rotation order below, so the
  // thread count does not change the result.
  const index_t nrot = 2 * nr + 1;
  std::vector<double> ncc_of(size_t(nrot * side * side));
  parallel_for(nrot, p.threads, [&](index_t k0, index_t k1) {
    Eigen::MatrixXd b(w, h * nch);                           // column y + h·ch: row y of channel ch, centred
    Eigen::MatrixXd sat1(w + 1, h + 1), sat2(w + 1, h + 1);  // Σ over channels and [0, x) × [0, y) of b, b²
    for (index_t k = k0; k < k1; ++k) {
      const rigid_transform r{double(k - nr) * step, 0, 0};
      for (index_t y = 0; y < h; ++y)
        for (index_t x = 0; x < w; ++x) {
          const Eigen::Vector2d q = r.apply({double(x), double(y)}, c);
          // rounded to float as the features are, so the search sees what a stored rotated map would hold
          for (index_t ch = 0; ch < nch; ++ch) b(x, y + h * ch) = double(float(bilinear(f1, q.x(), q.y(), ch))) - mean1;
        }
      sat1.setZero(), sat2.setZero();
      for (index_t y = 0; y < h; ++y)
        for (index_t x = 0; x < w; ++x) {
          double v = 0, v2 = 0;
          for (index_t ch = 0; ch < nch; ++ch) v += b(x, y + h * ch), v2 += b(x, y + h * ch) * b(x, y + h * ch);
          sat1(x + 1, y + 1) = v + sat1(x, y + 1) + sat1(x + 1, y) - sat1(x, y);
          sat2(x + 1, y + 1) = v2 + sat2(x, y + 1) + sat2(x + 1, y) - sat2(x, y);
        }
      auto window = [&](const Eigen::MatrixXd& t, index_t x0, index_t y0) {
        return t(x0 + iw, y0 + ih) - t(x0, y0 + ih) - t(x0 + iw, y0) + t(x0, y0);
      };
      for (index_t sy = -s; sy <= s; ++sy)
        for (index_t sx = -s; sx <= s; ++sx) {
          const index_t x0 = margin + sx, y0 = margin + sy;
          double sab = 0;
          for (index_t ch = 0; ch < nch; ++ch)
            for (index_t y = 0; y < ih; ++y) sab += a.col(y + ih * ch).dot(b.col(y0 + y + h * ch).segment(x0, iw));
          const double sb = window(sat1, x0, y0), sbb = window(sat2, x0, y0), vb = sbb - sb * sb / n;
          // a flat window: the table's differences leave rounding, not variance
          const bool flat = !(va > 1e-12 * saa) || !(vb > 1e-12 * sbb);
          ncc_of[size_t(k * side * side + (sx + s) + side * (sy + s))] =
              flat ? -1 : (sab - sa * sb / n) / std::sqrt(va * vb);
        }
    }
  });
  std::vector<double> peak(size_t(side * side), -2);  // per shift: the best NCC over the rotations …
  std::vector<rigid_transform> at(peak.size());       // … and its transform
  for (index_t k = 0; k < nrot; ++k) {
    const double deg = double(k - nr) * step, rad = deg * 3.14159265358979323846 / 180;
    for (index_t sy = -s; sy <= s; ++sy)
      for (index_t sx = -s; sx <= s; ++sx) {
        const size_t i = size_t((sx + s) + side * (sy + s));
        const double ncc = ncc_of[size_t(k * side * side) + i];
        if (ncc > peak[i]) {
          peak[i] = ncc;
          at[i] = {deg, std::cos(rad) * double(sx) - std::sin(rad) * double(sy),
                   std::sin(rad) * double(sx) + std::cos(rad) * double(sy)};
        }
      }
  }
  const double top = *std::max_element(peak.begin(), peak.end());
  best_ncc = -2;
  rigid_transform best;
  double best_shift = 0;
  for (index_t y = 0; y < side; ++y)
    for (index_t x = 0; x < side; ++x) {
      const size_t i = size_t(x + side * y);
      if (peak[i] < top - p.peak_tolerance) continue;
      bool local_max = true;
      for (index_t dy = -1; dy <= 1 && local_max; ++dy)
        for (index_t dx = -1; dx <= 1; ++dx)
          if (x + dx >= 0 && y + dy >= 0 && x + dx < side && y + dy < side &&
              peak[size_t(x + dx + side * (y + dy))] > peak[i])
            local_max = false;
      const double shift = std::hypot(at[i].dx, at[i].dy);
      if (local_max && (best_ncc < -1 || shift < best_shift || (shift == best_shift && peak[i] > best_ncc)))
        best_ncc = peak[i], best = at[i], best_shift = shift;
    }
  return best;
}

/// Gauss–Newton on (θ, t, gain, bias) minimising Σ ω(q) (g f1(T q) + b − f0(q))² over f0's interior, ω f0's
/// weight channel if it has one, else 1.
template <class = void>
rigid_transform refine(const feature_map& f0, const feature_map& f1, rigid_transform t, const registration_params& p,
                       index_t nc = 2) {
  const index_t w = f0.width(), h = f0.height();
  if (nc < 1 || nc > 3) fail(errc::invalid_argument, "registration: ", nc, " feature channels (1 … 3)");
  const bool weighted = f0.channels() > nc;
  const index_t stride = 3 * nc;
  // f1 and its central differences interleaved per pixel (v…, ∂x…, ∂y…): one bilinear lookup serves all.
  std::vector<float> s(size_t(stride * w * h));
  for (index_t y = 0; y < h; ++y)
    for (index_t x = 0; x < w; ++x) {
      float* px = &s[size_t(stride * (x + w * y))];
      for (index_t ch = 0; ch < nc; ++ch) {
        px[ch] = f1(x, y, ch);
        px[nc + ch] = 0.5f * (f1(std::min(x + 1, w - 1), y, ch) - f1(std::max<index_t>(x - 1, 0), y, ch));
        px[2 * nc + ch] = 0.5f * (f1(x, std::min(y + 1, h - 1), ch) - f1(x, std::max<index_t>(y - 1, 0), ch));
      }
    }
  const Eigen::Vector2d c = centre_of(f0);
  const index_t margin = std::max<index_t>(2, std::min(w, h) / 32);
  double gain = 1, bias = 0;
  for (int it = 0; it < p.iterations; ++it) {
    // Per row: the upper triangle of Jᵀ W J (15) and Jᵀ W r (5); rows in parallel, summed in row order so the
    // result does not depend on the thread count.
    std::vector<std::array<double, 20>> rows(static_cast<size_t>(h));
    const double a = t.rotation_deg * 3.14159265358979323846 / 180, cs = std::cos(a), sn = std::sin(a);
    parallel_for(h - 2 * margin, p.threads, [&](index_t r0, index_t r1) {
      for (index_t y = margin + r0; y < margin + r1; ++y) {
        std::array<double, 20>& acc = rows[size_t(y)];
        acc.fill(0);
        for (index_t x = margin; x < w - margin; ++x) {
          const double u0 = double(x) - c.x(), v0 = double(y) - c.y();
          const double qx = c.x() + cs * u0 - sn * v0 + t.dx, qy = c.y() + sn * u0 + cs * v0 + t.dy;
          if (qx < 1 || qy < 1 || qx > double(w - 2) || qy > double(h - 2)) continue;
          const index_t x0 = index_t(qx), y0 = index_t(qy);
          const double fx = qx - double(x0), fy = qy - double(y0);
          const double w00 = (1 - fx) * (1 - fy), w10 = fx * (1 - fy), w01 = (1 - fx) * fy, w11 = fx * fy;
          const float* p00 = &s[size_t(stride * (x0 + w * y0))];
          const float *p10 = p00 + stride, *p01 = p00 + stride * w, *p11 = p01 + stride;
          double val[9];
          for (index_t k = 0; k < stride; ++k)
            val[k] = w00 * double(p00[k]) + w10 * double(p10[k]) + w01 * double(p01[k]) + w11 * double(p11[k]);
          const double omega = weighted ? double(f0(x, y, nc)) : 1.0;
          if (!(omega > 0)) continue;
          const double du = -sn * u0 - cs * v0, dv = cs * u0 - sn * v0;  // ∂q/∂θ
          for (index_t ch = 0; ch < nc; ++ch) {
            const double v = val[ch], ix = gain * val[nc + ch], iy = gain * val[2 * nc + ch];
            const double j[5] = {ix * du + iy * dv, ix, iy, v, 1.0};
            const double r = gain * v + bias - double(f0(x, y, ch));
            for (int i = 0, k = 0; i < 5; ++i) {
              const double wj = omega * j[i];
              acc[size_t(15 + i)] += wj * r;
              for (int l = i; l < 5; ++l) acc[size_t(k++)] += wj * j[l];
            }
          }
        }
      }
    });
    std::array<double, 20> sum{};
    for (index_t y = margin; y < h - margin; ++y)
      for (size_t k = 0; k < 20; ++k) sum[k] += rows[size_t(y)][k];
    Eigen::Matrix<double, 5, 5> jtj;
    Eigen::Matrix<double, 5, 1> jtr;
    for (int i = 0, k = 0; i < 5; ++i) {
      jtr(i) = sum[size_t(15 + i)];
      for (int l = i; l < 5; ++l, ++k) jtj(i, l) = jtj(l, i) = sum[size_t(k)];
    }
    const Eigen::Matrix<double, 5, 1> step = jtj.ldlt().solve(-jtr);
    if (!detail::all_finite(step)) break;
    t.rotation_deg += step(0) * 180 / 3.14159265358979323846;
    t.dx += step(1), t.dy += step(2), gain += step(3), bias += step(4);
    // Converged when no corner moves by 0.001 px (the estimate is good to ~0.1 px).
    if (std::abs(step(1)) < 1e-3 && std::abs(step(2)) < 1e-3 && std::abs(step(0)) * double(std::max(w, h)) < 1e-3)
      break;
  }
  return t;
}
/// \brief Blurred log-luminance, standardised: the start for a material without hue (`register_scans`). It moves
/// with the light by up to ~2.4 px at 1200 dpi (docs/calibration.md#registration), well inside the basin of the
/// same-light pass that follows.
template <class = void>
feature_map luminance_feature(const image<float>& img, double sigma, const image<float>* = nullptr) {
  const index_t w = img.width(), h = img.height();
  feature_map f(w, h, 1);
  double mean = 0;
  for (index_t t = 0; t < img.texels(); ++t) mean += double(img.planes().row(t).template cast<double>().sum());
  const double eps = std::max(1e-12, 1e-3 * mean / double(std::max<index_t>(1, img.texels())));
  for (index_t t = 0; t < img.texels(); ++t)
    f.planes()(t, 0) = float(std::log(std::max(0.0, double(img.planes().row(t).template cast<double>().sum())) + eps));
  detail::separable_filter(f.planes(), w, h, detail::gaussian_taps(sigma));
  const double mu = f.plane(0).template cast<double>().mean();
  const double sd = std::sqrt((f.plane(0).template cast<double>().array() - mu).square().mean());
  f.plane(0) =
      ((f.plane(0).template cast<double>().array() - mu) / (sd > 1e-12 ? sd : 1.0)).template cast<float>().matrix();
  return f;
}

/// \brief Coarse to fine over the pyramids `l0`, `l1` (finest first) on the cue `feature(image, σ, weight)` of
/// `nc` channels: from `start`, given at the finest level, or from an exhaustive search on the coarsest when
/// there is none; `w0`, `w1` (pyramids alike) weight the features.
template <class Feature>
rigid_transform coarse_to_fine(const std::vector<image<float>>& l0, const std::vector<image<float>>& l1,
                               const std::vector<image<float>>* w0, const std::vector<image<float>>* w1,
                               const rigid_transform* start, const registration_params& p, double& correlation,
                               const Feature& feature, index_t nc) {
  rigid_transform t;
  const double coarsest = double(index_t(1) << (l0.size() - 1));
  if (start) t = *start, t.dx /= coarsest, t.dy /= coarsest;
  for (size_t lvl = l0.size(); lvl-- > 0;) {
    const double sigma = std::max(1.0, p.feature_sigma / double(index_t(1) << lvl));
    const auto f0 = feature(l0[lvl], sigma, w0 ? &(*w0)[lvl] : nullptr);
    const auto f1 = feature(l1[lvl], sigma, w1 ? &(*w1)[lvl] : nullptr);
    if (lvl + 1 != l0.size()) {
      t.dx *= 2, t.dy *= 2;
    } else if (!start) {
      double ncc;
      t = coarse_search(f0, f1, p, ncc);
    }
    t = refine(f0, f1, t, p, nc);
    if (lvl == 0) correlation = aligned_correlation(f0, f1, t, std::max<index_t>(2, f0.width() / 32), nc);
  }
  return t;
}

/// 2× pyramid of `finest` down to about `registration_params::coarse_size` pixels (finest first).
template <class = void>
std::vector<image<float>> pyramid(const image<float>& finest, index_t coarse_size) {
  std::vector<image<float>> l{finest};
  while (std::min(l.back().width(), l.back().height()) >= 2 * coarse_size) l.push_back(halve(l.back()));
  return l;
}

/// \brief Gauss–Newton on the three transforms at once (t[0] the identity), per-scan gains g_k (g_0 = 1) and a
/// bias b, minimising Σ_q Σ_ch (Σ_k v_k g_k f_k(T_k q) + b)², v = (1, −1, 1, −1): the residual of every scan
/// against its same-light prediction at once (`same_light_pass`). Scan by scan would crawl: on relief of one
/// albedo a shift of the 90° and 270° scans across their light trades against a shift of the 180° scan along
/// the other axis to first order (all three only move h_XY), so the sum is flat along joint moves.
template <class = void>
void refine_jointly(const std::array<feature_map, 4>& f, const image<float>& sharp, std::array<rigid_transform, 4>& t,
                    const registration_params& p) {
  constexpr int np = 13;  // (θ, t_x, t_y, g) for k = 1, 2, 3, then b
  constexpr int nt = np * (np + 1) / 2;
  const index_t w = f[0].width(), h = f[0].height(), nc = f[0].channels(), stride = 3 * nc;
  std::array<std::vector<float>, 4> s;  // value and central differences interleaved per pixel, as in `refine`
  for (size_t k = 0; k < 4; ++k) {
    s[k].resize(size_t(stride * w * h));
    for (index_t y = 0; y < h; ++y)
      for (index_t x = 0; x < w; ++x) {
        float* px = &s[k][size_t(stride * (x + w * y))];
        for (index_t ch = 0; ch < nc; ++ch) {
          px[ch] = f[k](x, y, ch);
          px[nc + ch] = 0.5f * (f[k](std::min(x + 1, w - 1), y, ch) - f[k](std::max<index_t>(x - 1, 0), y, ch));
          px[2 * nc + ch] = 0.5f * (f[k](x, std::min(y + 1, h - 1), ch) - f[k](x, std::max<index_t>(y - 1, 0), ch));
        }
      }
  }
  const Eigen::Vector2d c = centre_of(f[0]);
  const index_t margin = std::max<index_t>(2, std::min(w, h) / 32);
  const double v[4] = {1, -1, 1, -1};
  struct state {
    std::array<rigid_transform, 4> t;
    std::array<double, 4> gain{1, 1, 1, 1};
    double bias = 0;
  };
  // The normal equations at `x` and its mean robust cost: Cauchy's k² log(1 + r²/k²) (plain r² for k² = 0), each
  // residual weighted by 1 / (1 + r²/k²) (iteratively reweighted least squares), so where the model does not hold
  // (a defocus spot blurs one scan, a cast shadow) does not pull the fit. A pixel some scan does not cover costs as
  // much as a residual of 2k: a fit cannot pay for itself by turning the bad part out of view.
  const index_t counted = (w - 2 * margin) * (h - 2 * margin) * nc;
  auto normal_equations = [&](const state& x, Eigen::Matrix<double, np, np>& jtj, Eigen::Matrix<double, np, 1>& jtr,
                              double k2) {
    std::vector<std::array<double, nt + np + 2>> rows(static_cast<size_t>(h));
    std::array<double, 4> cs{1, 1, 1, 1}, sn{0, 0, 0, 0};
    for (size_t k = 1; k < 4; ++k) {
      const double a = x.t[k].rotation_deg * 3.14159265358979323846 / 180;
      cs[k] = std::cos(a), sn[k] = std::sin(a);
    }
    parallel_for(h - 2 * margin, p.threads, [&](index_t r0, index_t r1) {
      for (index_t y = margin + r0; y < margin + r1; ++y) {
        auto& acc = rows[size_t(y)];
        acc.fill(0);
        for (index_t px = margin; px < w - margin; ++px) {
          const double u0 = double(px) - c.x(), v0 = double(y) - c.y();
          double val[4][9];
          double dth[4][2];
          bool inside = true;
          for (size_t k = 0; k < 4 && inside; ++k) {
            const double qx = c.x() + cs[k] * u0 - sn[k] * v0 + x.t[k].dx,
                         qy = c.y() + sn[k] * u0 + cs[k] * v0 + x.t[k].dy;
            if (qx < 1 || qy < 1 || qx > double(w - 2) || qy > double(h - 2)) {
              inside = false;
              break;
            }
            const index_t x0 = index_t(qx), y0 = index_t(qy);
            const double fx = qx - double(x0), fy = qy - double(y0);
            const double w00 = (1 - fx) * (1 - fy), w10 = fx * (1 - fy), w01 = (1 - fx) * fy, w11 = fx * fy;
            const float* p00 = &s[k][size_t(stride * (x0 + w * y0))];
            const float *p10 = p00 + stride, *p01 = p00 + stride * w, *p11 = p01 + stride;
            for (index_t i = 0; i < stride; ++i)
              val[k][i] = w00 * double(p00[i]) + w10 * double(p10[i]) + w01 * double(p01[i]) + w11 * double(p11[i]);
            dth[k][0] = -sn[k] * u0 - cs[k] * v0, dth[k][1] = cs[k] * u0 - sn[k] * v0;  // ∂q/∂θ
          }
          if (!inside) continue;
          acc[nt + np + 1] += double(nc);
          for (index_t ch = 0; ch < nc; ++ch) {
            double j[np];
            double r = x.bias;
            for (size_t k = 0; k < 4; ++k) r += v[k] * x.gain[k] * val[k][ch];
            for (size_t k = 1; k < 4; ++k) {
              const double a = v[k] * x.gain[k], ix = a * val[k][nc + ch], iy = a * val[k][2 * nc + ch];
              double* jk = j + 4 * (k - 1);
              jk[0] = ix * dth[k][0] + iy * dth[k][1], jk[1] = ix, jk[2] = iy, jk[3] = v[k] * val[k][ch];
            }
            j[12] = 1;
            const double wr = double(sharp(px, y, 0)) * (k2 > 0 ? 1 / (1 + r * r / k2) : 1.0);
            for (int i = 0, m = 0; i < np; ++i) {
              acc[size_t(nt + i)] += wr * j[i] * r;
              for (int l = i; l < np; ++l) acc[size_t(m++)] += wr * j[i] * j[l];
            }
            acc[nt + np] += k2 > 0 ? k2 * std::log1p(r * r / k2) : r * r;
          }
        }
      }
    });
    std::array<double, nt + np + 2> sum{};
    for (index_t y = margin; y < h - margin; ++y)
      for (size_t i = 0; i < sum.size(); ++i) sum[i] += rows[size_t(y)][i];
    for (int i = 0, m = 0; i < np; ++i) {
      jtr(i) = sum[size_t(nt + i)];
      for (int l = i; l < np; ++l, ++m) jtj(i, l) = jtj(l, i) = sum[size_t(m)];
    }
    // Too few covered pixels counts as no fit at all.
    const double covered = sum[nt + np + 1];
    if (!(covered > 0.05 * double(counted))) return std::numeric_limits<double>::infinity();
    return (sum[nt + np] + (double(counted) - covered) * k2 * std::log1p(4.0)) / double(counted);
  };
  // Levenberg–Marquardt: the valley above is long and flat, where a plain Gauss–Newton step overshoots.
  state x;
  x.t = t;
  Eigen::Matrix<double, np, np> jtj;
  Eigen::Matrix<double, np, 1> jtr;
  const double k2 = normal_equations(x, jtj, jtr, 0);  // the Cauchy scale: the start's RMS residual
  if (!std::isfinite(k2) || !(k2 > 0)) return;
  double cost = normal_equations(x, jtj, jtr, k2), lambda = 1e-3;
  for (int it = 0; it < 4 * p.iterations; ++it) {
    Eigen::Matrix<double, np, np> a = jtj;
    a.diagonal().array() += lambda * jtj.diagonal().array() + 1e-12 * jtj.trace();
    const Eigen::Matrix<double, np, 1> step = a.ldlt().solve(-jtr);
    if (!detail::all_finite(step)) break;
    state y = x;
    double moved = 0;
    for (size_t k = 1; k < 4; ++k) {
      const double* d = step.data() + 4 * (k - 1);
      y.t[k].rotation_deg += d[0] * 180 / 3.14159265358979323846;
      y.t[k].dx += d[1], y.t[k].dy += d[2], y.gain[k] += d[3];
      moved = std::max({moved, std::abs(d[1]), std::abs(d[2]), std::abs(d[0]) * double(std::max(w, h))});
    }
    y.bias += step(12);
    Eigen::Matrix<double, np, np> jtj_y;
    Eigen::Matrix<double, np, 1> jtr_y;
    const double cost_y = normal_equations(y, jtj_y, jtr_y, k2);
    if (cost_y <= cost) {
      x = y, cost = cost_y, jtj = jtj_y, jtr = jtr_y, lambda = std::max(1e-7, lambda / 3);
      if (moved < 1e-3) break;  // no corner moves by 0.001 px
    } else {
      lambda *= 10;
      if (lambda > 1e6) break;
    }
  }
  t = x.t;
}

/// Per scan of `levels` at level `lvl`, in its own frame: e_k, the high-pass energy of its luminance (minus its blur
/// with σ = 1, squared, blurred with σ = 3). A defocus spot takes it away where it blurs the scan.
template <class = void>
std::array<image<float>, 4> high_pass_energy(const std::array<std::vector<image<float>>, 4>& levels, size_t lvl) {
  const index_t w = levels[0][lvl].width(), h = levels[0][lvl].height();
  std::array<image<float>, 4> e;
  for (size_t k = 0; k < 4; ++k) {
    const image<float>& img = levels[k][lvl];
    image<float> lum(w, h, 1), blurred;
    for (index_t i = 0; i < img.texels(); ++i) lum.planes()(i, 0) = img.planes().row(i).sum();
    blurred = lum;
    detail::separable_filter(blurred.planes(), w, h, detail::gaussian_taps(1.0));
    for (index_t i = 0; i < img.texels(); ++i) {
      const float d = lum.planes()(i, 0) - blurred.planes()(i, 0);
      lum.planes()(i, 0) = d * d;
    }
    detail::separable_filter(lum.planes(), w, h, detail::gaussian_taps(3.0));
    e[k] = std::move(lum);
  }
  return e;
}

/// The energies `e` (`high_pass_energy`) of the four scans at the surface point of scan-0 pixel `q`, through `t`;
/// false where some scan does not cover it.
template <class = void>
bool energies_at(const std::array<image<float>, 4>& e, const std::array<rigid_transform, 4>& t,
                 const Eigen::Vector2d& q, const Eigen::Vector2d& c, std::array<double, 4>& v) {
  const index_t w = e[0].width(), h = e[0].height();
  for (size_t k = 0; k < 4; ++k) {
    const Eigen::Vector2d p = t[k].apply(q, c);
    if (p.x() < 0 || p.y() < 0 || p.x() > double(w - 1) || p.y() > double(h - 1)) return false;
    v[k] = bilinear(e[k], p.x(), p.y(), 0);
  }
  return true;
}

/// \brief Per pixel of scan 0, how sharp all four scans are there through `t` (that level's transforms), from their
/// energies `e` against the median of the four: ω = Π_k min(1, e_k / (½ median))². A defocus spot blurs a different
/// part of the sample in each turned scan, and a prediction from a blurred scan is not the sharp scan's under its
/// light. The weight multiplies a residual that vanishes at the true placement whatever the weight, so it cannot
/// move the estimate with the light.
template <class = void>
image<float> sharpness_weight(const std::array<image<float>, 4>& e, const std::array<rigid_transform, 4>& t) {
  const index_t w = e[0].width(), h = e[0].height();
  const Eigen::Vector2d c = centre_of(e[0]);
  image<float> omega(w, h, 1, 0.f);
  for (index_t y = 0; y < h; ++y)
    for (index_t x = 0; x < w; ++x) {
      std::array<double, 4> v{};
      if (!energies_at(e, t, {double(x), double(y)}, c, v)) continue;
      std::array<double, 4> sorted = v;
      std::sort(sorted.begin(), sorted.end());
      const double half_median = 0.25 * (sorted[1] + sorted[2]);
      double wt = 1;
      for (size_t k = 0; k < 4; ++k) wt *= half_median > 0 ? std::pow(std::min(1.0, v[k] / half_median), 2) : 1.0;
      omega(x, y, 0) = float(wt);
    }
  return omega;
}

/// \brief Defocus equalisation (docs/calibration.md#same-light). Where scan j is out of focus it shows
/// (1 − b_j) S_j + b_j G_σ * S_j (S_j the sharp image, b_j its blur there): the same-light relation Σ_k v_k I_k = 0
/// is linear, so it holds again once every other scan is blurred alike there: f_k ← (1 − n_k) f_k + n_k G_σ * f_k,
/// n_k = max_j b_j − b_k. The blur b_j = 1 − √r_j from r_j, scan j's energy over the second largest of the four at
/// that surface point (the blurred share keeps almost none of it); r above 0.64 counts as sharp (the lights alone
/// change the detail that much). σ is the candidate with the smallest mean |residual| on the pixels some scan
/// blurs by half or more, `sigma` < 0 to choose it, ≥ 0 to take it (pixels of the finest level); 0 leaves the
/// features as they are (no spot). Returns the σ used. The weights come from the start's transforms `t`: the
/// spot's rim is smooth, so a misplacement of a few pixels moves them little.
template <class = void>
double equalise_defocus(const std::array<image<float>, 4>& e, const std::array<rigid_transform, 4>& t, size_t lvl,
                        std::array<feature_map, 4>& f, double sigma) {
  const index_t w = f[0].width(), h = f[0].height(), nc = f[0].channels();
  const Eigen::Vector2d c = centre_of(f[0]);
  auto blur_at = [&](const Eigen::Vector2d& q, std::array<double, 4>& b) {
    if (!energies_at(e, t, q, c, b)) return false;
    std::array<double, 4> sorted = b;
    std::sort(sorted.begin(), sorted.end());
    for (double& x : b)
      x = sorted[2] > 0 ? std::clamp((0.8 - std::sqrt(std::min(1.0, x / sorted[2]))) / 0.8, 0.0, 1.0) : 0;
    return true;
  };
  std::array<image<float>, 4> need;  // n_k in scan k's own frame
  bool any = false;
  for (size_t k = 0; k < 4; ++k) {
    need[k] = image<float>(w, h, 1, 0.f);
    const rigid_transform back = t[k].inverse();
    for (index_t y = 0; y < h; ++y)
      for (index_t x = 0; x < w; ++x) {
        std::array<double, 4> b{};
        if (!blur_at(back.apply({double(x), double(y)}, c), b)) continue;
        need[k](x, y, 0) = float(std::max(0.0, *std::max_element(b.begin(), b.end()) - b[k]));
        any = any || need[k](x, y, 0) > 0;
      }
  }
  if (!any || sigma == 0) return sigma;
  auto equalised = [&](double s) {
    std::array<feature_map, 4> g = f;
    for (size_t k = 0; k < 4; ++k) {
      planar_map blurred = f[k].planes();
      separable_filter(blurred, w, h, gaussian_taps(s));
      for (index_t i = 0; i < w * h; ++i)
        g[k].planes().row(i) += need[k].planes()(i, 0) * (blurred.row(i) - f[k].planes().row(i));
    }
    return g;
  };
  const double to_level = 1.0 / double(index_t(1) << lvl);
  if (sigma > 0) {
    f = equalised(std::max(0.3, sigma * to_level));
    return sigma;
  }
  std::vector<Eigen::Vector2d> spot;  // the pixels of scan 0 where some scan is blurred by half or more
  for (index_t y = 0; y < h; ++y)
    for (index_t x = 0; x < w; ++x) {
      std::array<double, 4> b{};
      if (blur_at({double(x), double(y)}, b) && *std::max_element(b.begin(), b.end()) >= 0.5)
        spot.emplace_back(double(x), double(y));
    }
  double best = std::numeric_limits<double>::infinity(), chosen = 0;
  std::array<feature_map, 4> kept = f;
  for (double s : {0.0, 1.5, 2.0, 3.0, 4.0, 5.0, 6.0, 7.0, 8.0, 10.0, 12.0, 16.0}) {
    std::array<feature_map, 4> g = s > 0 ? equalised(std::max(0.3, s * to_level)) : f;
    double sum = 0;
    for (const Eigen::Vector2d& q : spot)
      for (index_t ch = 0; ch < nc; ++ch) {
        double r = 0;
        for (size_t k = 0; k < 4; ++k) {
          const Eigen::Vector2d pk = t[k].apply(q, c);
          r += (k % 2 ? -1.0 : 1.0) * bilinear(g[k], pk.x(), pk.y(), ch);
        }
        sum += std::abs(r);
      }
    if (sum < best) best = sum, chosen = s, kept = std::move(g);
  }
  f = std::move(kept);
  return chosen;
}

/// \brief The same-light pass (docs/calibration.md#same-light). Under the four lamps of one elevation at azimuths
/// 0, 90, 180, 270° a Lambertian pixel's four values I_o = ρ l_o · n satisfy I_0 − I_90 + I_180 − I_270 = 0
/// (l_0 + l_180 = l_90 + l_270), so photometric stereo on the other three predicts scan o under its own light
/// exactly: P_o = I_{o+90} + I_{o−90} − I_{o+180}, whatever the albedo and the relief. The scans are registered
/// against their predictions all at once (`refine_jointly`, on the linear colour blurred by σ) on the finest
/// `same_light_levels` pyramid levels (coarsest first). Transforms are scan pixels of scan 0 → scan o (t[0] the
/// identity); `correlation[o]` receives the NCC of scan o and its prediction on the finest level. Returns the
/// defocus spot's σ it equalised (`equalise_defocus`), pixels of the finest level; 0 = none.
template <class = void>
double same_light_pass(const image_set& s, std::array<rigid_transform, 4>& t, const registration_params& p,
                       std::array<double, 4>& correlation) {
  std::array<std::vector<image<float>>, 4> levels;
  for (size_t o = 0; o < 4; ++o) levels[o] = pyramid(s[o], p.coarse_size);
  double mean = 0;  // one scale for every scan keeps their relative brightness (the prediction's weights are ±1)
  for (index_t i = 0; i < s[0].texels(); ++i) mean += double(s[0].planes().row(i).template cast<double>().sum());
  mean /= 3 * double(std::max<index_t>(1, s[0].texels()));
  const double scale = mean > 1e-12 ? 1 / mean : 1.0;
  const size_t top = std::min(levels[0].size(), size_t(std::max(1, p.same_light_levels)));
  auto features_at = [&](size_t lvl) {
    std::array<feature_map, 4> f;
    for (size_t o = 0; o < 4; ++o) {
      f[o] = levels[o][lvl];
      f[o].planes() *= float(scale);
      detail::separable_filter(f[o].planes(), f[o].width(), f[o].height(), detail::gaussian_taps(p.same_light_sigma));
    }
    return f;
  };
  auto transforms_at = [&](size_t lvl) {
    std::array<rigid_transform, 4> tl = t;
    for (auto& x : tl) x.dx /= double(index_t(1) << lvl), x.dy /= double(index_t(1) << lvl);
    return tl;
  };
  // The defocus spot's blur, chosen once on the level below the pass where there is one (a quarter of the work of
  // its coarsest level, and the spot is many pixels wide there too); 0 = no spot.
  double spot_sigma = 0;
  if (p.equalise_defocus) {
    const size_t lvl = std::min(top, levels[0].size() - 1);
    std::array<feature_map, 4> f = features_at(lvl);
    spot_sigma = std::max(0.0, equalise_defocus(high_pass_energy(levels, lvl), transforms_at(lvl), lvl, f, -1));
  }
  for (size_t lvl = top; lvl-- > 0;) {
    const double to_level = 1.0 / double(index_t(1) << lvl);
    std::array<feature_map, 4> f = features_at(lvl);
    const index_t w = f[0].width(), h = f[0].height(), nc = f[0].channels();
    if (nc > 3)
      fail(errc::invalid_input, "registration: the scans have ", nc, " channels; the same-light pass takes up to 3");
    const Eigen::Vector2d c = centre_of(f[0]);
    std::array<rigid_transform, 4> tl = transforms_at(lvl);
    feature_map prediction(w, h, nc + 1);
    // Builds P_o and its coverage (the weight channel: 1 where every scan of the prediction covers the pixel).
    auto predict = [&](size_t o) {
      prediction.planes().setZero();
      for (index_t y = 0; y < h; ++y)
        for (index_t x = 0; x < w; ++x) {
          bool inside = true;
          for (size_t k = 0; k < 4 && inside; ++k) {
            if (k == o) continue;
            const Eigen::Vector2d q = tl[k].apply({double(x), double(y)}, c);
            if (q.x() < 0 || q.y() < 0 || q.x() > double(w - 1) || q.y() > double(h - 1)) {
              inside = false;
              break;
            }
            const double sign = (k + 2) % 4 == o ? -1.0 : 1.0;  // the opposite light enters with −1
            for (index_t ch = 0; ch < nc; ++ch) prediction(x, y, ch) += float(sign * bilinear(f[k], q.x(), q.y(), ch));
          }
          if (!inside)
            for (index_t ch = 0; ch < nc; ++ch) prediction(x, y, ch) = 0;
          prediction(x, y, nc) = inside ? 1.f : 0.f;
        }
    };
    const std::array<image<float>, 4> e = high_pass_energy(levels, lvl);
    if (spot_sigma > 0) equalise_defocus(e, tl, lvl, f, spot_sigma);
    refine_jointly(f, sharpness_weight(e, tl), tl, p);
    for (size_t o = 1; o < 4; ++o) t[o] = {tl[o].rotation_deg, tl[o].dx / to_level, tl[o].dy / to_level};
    if (lvl == 0)
      for (size_t o = 1; o < 4; ++o) {
        predict(o);
        correlation[o] = aligned_correlation(prediction, f[o], tl[o], std::max<index_t>(2, w / 32), nc);
      }
  }
  return spot_sigma;
}
}  // namespace detail

/// \brief `scan`, scan o of a set `register_scans` registered into `r`, turned into the sample frame and at the
/// scans' resolution (any channels, e.g. its L* computed before downsampling), low-passed and resampled onto the
/// registered grid exactly as the colour was.
template <class = void>
image<float> resample_registered(const image<float>& scan, size_t o, const registration_result& r);

namespace detail {
/// Scan o of `r` resampled onto the registered grid: the cut is `cut_w` × `cut_h` pixels of `scan` from (x0, y0).
template <class = void>
image<float> resample_from(const image<float>& scan, size_t o, const registration_result& r, index_t x0, index_t y0,
                           index_t cut_w, index_t cut_h) {
  const double f = r.factor;
  const Eigen::Vector2d c(0.5 * double(cut_w - 1), 0.5 * double(cut_h - 1));
  const Eigen::Vector2d at{double(x0), double(y0)};
  const image<float> blurred = low_pass(scan, f, r.resampling);
  image<float> out(r.width, r.height, scan.channels());
  for (index_t y = 0; y < r.height; ++y)
    for (index_t x = 0; x < r.width; ++x) {
      const Eigen::Vector2d q =
          at +
          r.transforms[o].apply({(double(x + r.crop_x) + 0.5) * f - 0.5, (double(y + r.crop_y) + 0.5) * f - 0.5}, c);
      for (index_t ch = 0; ch < out.channels(); ++ch) out(x, y, ch) = float(bicubic(blurred, q.x(), q.y(), ch));
    }
  return out;
}
}  // namespace detail

template <class>
image<float> resample_registered(const image<float>& scan, size_t o, const registration_result& r) {
  if (o > 3) detail::fail(errc::invalid_argument, "resample_registered: scan ", o, " of 4");
  const bool cut = r.cut_width > 0 || r.cut_height > 0;  // 0 × 0: no cut, the whole scans (a result made by hand)
  if (cut && (r.cut_width < 1 || r.cut_height < 1 || scan.width() < r.cut_x[o] + r.cut_width ||
              scan.height() < r.cut_y[o] + r.cut_height))
    detail::fail(errc::invalid_argument, "resample_registered: a ", scan.width(), "x", scan.height(), " scan ", o * 90,
                 "°, but the registration cut ", r.cut_width, "x", r.cut_height, " pixels from (", r.cut_x[o], ", ",
                 r.cut_y[o], ") of it");
  return cut ? detail::resample_from(scan, o, r, r.cut_x[o], r.cut_y[o], r.cut_width, r.cut_height)
             : detail::resample_from(scan, o, r, 0, 0, scan.width(), scan.height());
}

/// \brief Estimates the rigid transform that maps `reference` pixels onto the same surface points of `moving`
/// (both in the sample frame, lit from anywhere); `correlation` receives the NCC of the aligned features (of
/// the weighted pass when there is one, `registration_params::chroma_knee`).
template <class = void>
rigid_transform estimate_rigid_transform(const image<float>& reference, const image<float>& moving,
                                         const registration_params& p, double& correlation) {
  if (reference.width() != moving.width() || reference.height() != moving.height())
    detail::fail(errc::invalid_input, "registration: scans of ", reference.width(), "x", reference.height(), " and ",
                 moving.width(), "x", moving.height(),
                 " pixels; the four scans must have one size (the same scan area)");
  const std::vector<image<float>> l0 = detail::pyramid(reference, p.coarse_size),
                                  l1 = detail::pyramid(moving, p.coarse_size);
  auto hue = [](const image<float>& img, double sigma, const image<float>* w) {
    return detail::registration_feature(img, sigma, w);
  };
  rigid_transform t = detail::coarse_to_fine(l0, l1, nullptr, nullptr, nullptr, p, correlation, hue, 2);
  if (p.chroma_knee > 0 && correlation >= p.min_correlation) {
    const auto w = detail::pair_weights(reference, moving, t, p.chroma_knee);
    const std::vector<image<float>> w0 = detail::pyramid(w[0], p.coarse_size),
                                    w1 = detail::pyramid(w[1], p.coarse_size);
    t = detail::coarse_to_fine(l0, l1, &w0, &w1, &t, p, correlation, hue, 2);
  }
  return t;
}

namespace detail {
/// Before refusing scan o as not matching `first` (scan 0 in the sample frame, as registered): does it match when
/// turned as one of the other orientations (`turned(o, other)`: scan o so turned and brought to `first`'s frame,
/// empty where it cannot be)? Then the set is out of order, and the user is told which.
template <class Turned>
void check_turns(const image<float>& first, size_t o, const registration_params& p, const Turned& turned) {
  for (size_t other = 1; other < 4; ++other) {
    if (other == o) continue;
    const image<float> candidate = turned(o, other);
    if (candidate.empty()) continue;
    double correlation = 0;
    estimate_rigid_transform(first, candidate, p, correlation);
    if (correlation >= p.min_correlation)
      fail(errc::invalid_input, "registration: scan ", o * 90, "° matches scan 0° when turned as the ", other * 90,
           "° scan (hue correlation ", correlation,
           "): the scans are not in the order 0°, 90°, 180°, 270°; pass them in that order");
  }
}

/// Before refusing: is scan `k` (as given, or turned by a quarter) a ColorChecker chart's scan passed as one of the
/// material's? Its patches then rank as the chart's colours (`colour_checker_likeness`), and the user is told.
template <class = void>
void check_not_a_chart(const image<float>& scan, size_t k) {
  if (scan.channels() < 3) return;
  const double likeness = std::max(colour_checker_likeness(scan), colour_checker_likeness(to_sample_frame(scan, 0.0)));
  if (likeness >= 0.9)
    fail(errc::invalid_input, "registration: scan ", k * 90,
         "° is a scan of a ColorChecker chart (its 24 patches rank ", "as the chart's colours, correlation ", likeness,
         "), not of the material: calibrate with it (btfx ", "calibrate) and give four scans of the material");
}

/// The `w` × `h` pixels of `img` from (x0, y0).
inline image<float> cut_image(const image<float>& img, index_t x0, index_t y0, index_t w, index_t h) {
  image<float> out(w, h, img.channels());
  for (index_t c = 0; c < img.channels(); ++c)
    for (index_t y = 0; y < h; ++y)
      for (index_t x = 0; x < w; ++x) out(x, y, c) = img(x0 + x, y0 + y, c);
  return out;
}

/// \brief `t`, estimated between images halved (`halve`) from `w` × `h` pixels, in the pixels of the unhalved
/// ones: q' = R(q − c) + c + t there with q = 2 q_h + ½ gives t = 2 t_h + (R − I) d, d = c − (2 c_h + ½)
/// (0 for even sizes).
inline rigid_transform unhalved(const rigid_transform& t, index_t w, index_t h) {
  const double a = t.rotation_deg * 3.14159265358979323846 / 180, cs = std::cos(a), sn = std::sin(a);
  const double dx = 0.5 * double(w - 1) - (double(std::max<index_t>(1, w / 2)) - 0.5),
               dy = 0.5 * double(h - 1) - (double(std::max<index_t>(1, h / 2)) - 0.5);
  return {t.rotation_deg, 2 * t.dx + (cs - 1) * dx - sn * dy, 2 * t.dy + sn * dx + (cs - 1) * dy};
}
}  // namespace detail

/// \brief Registers four scans of one sample taken at 0/90/180/270° (`glass_frame` true: as the scanner
/// delivered them; false: already turned into the sample frame), crops them to their common area and
/// resamples from `scan_dpi` to `texel_dpi`. Scans of a glass that is not square are cut to the part of the
/// sample frame all four share (`registration_result::cut_x`); scans above `registration_params::max_pixels`
/// are registered halved.
/// \throws btfx::error when the scans cover different areas of the glass (sizes), do not match (NCC below
/// `min_correlation`: they show different areas or do not overlap; a scan that matches when turned as another
/// orientation is named, the set being out of order, and so is a scan of a colour chart) or their common area is
/// below `min_overlap`.
template <class = void>
registration_result register_scans(const image_set& scans, double scan_dpi, double texel_dpi,
                                   const registration_params& p = {}, bool glass_frame = true) {
  if (!std::isfinite(scan_dpi) || !std::isfinite(texel_dpi) || !(scan_dpi > 0) || !(texel_dpi > 0) ||
      scan_dpi < texel_dpi)
    detail::fail(errc::invalid_argument, "registration: scan ", scan_dpi, " dpi and texel pitch ", texel_dpi,
                 " dpi must be finite and positive, the scan at least as fine as the texels");
  if (!(p.max_shift > 0 && p.max_shift < 0.5) || !(p.max_rotation_deg >= 0 && p.max_rotation_deg <= 20) ||
      p.coarse_size < 16 || p.iterations < 1 || !(p.chroma_knee >= 0 && p.chroma_knee <= 100) ||
      !(p.peak_tolerance >= 0 && p.peak_tolerance <= 1) || p.same_light_levels < 1 ||
      !(p.same_light_sigma >= 0.3 && p.same_light_sigma <= 10))
    detail::fail(errc::invalid_argument, "registration: max shift ", p.max_shift, " (0 … 0.5), max rotation ",
                 p.max_rotation_deg, "° (0 … 20), coarse size ", p.coarse_size, " (≥ 16), ", p.iterations,
                 " iterations (≥ 1), chroma knee ", p.chroma_knee, " (0 … 100), peak tolerance ", p.peak_tolerance,
                 " (0 … 1), same-light pass on ", p.same_light_levels, " levels (≥ 1) with σ ", p.same_light_sigma,
                 " px (0.3 … 10)");
  registration_result r;
  // A glass that is not square shows, turned into the sample frame, areas of other shapes: cut each scan about its
  // centre to the size all four share (the rest no other orientation covers), in the same pass as the turn.
  std::array<std::pair<index_t, index_t>, 4> turned_size;
  for (size_t o = 0; o < 4; ++o) {
    const index_t w0 = scans[0].width(), h0 = scans[0].height(), w = scans[o].width(), h = scans[o].height();
    if (!((w == w0 && h == h0) || (!glass_frame && w == h0 && h == w0))) {
      for (size_t k : {size_t(0), o}) detail::check_not_a_chart(scans[k], k);  // a chart scanned on its own
      detail::fail(errc::invalid_input, "registration: scan ", o * 90, "° is ", w, "x", h, " pixels but scan 0° is ",
                   w0, "x", h0, ": the four scans must cover one area of the glass (one size",
                   glass_frame ? "" : ", or turned", ")");
    }
    require_finite(scans[o], "scan " + std::to_string(o * 90) + "°");
    turned_size[o] = glass_frame ? sample_frame_size(w, h, double(o) * 90.0) : std::pair{w, h};
  }
  r.cut_width = turned_size[0].first, r.cut_height = turned_size[0].second;
  for (size_t o = 1; o < 4; ++o)
    r.cut_width = std::min(r.cut_width, turned_size[o].first),
    r.cut_height = std::min(r.cut_height, turned_size[o].second);
  image_set s;
  for (size_t o = 0; o < 4; ++o) {
    r.cut_x[o] = (turned_size[o].first - r.cut_width) / 2, r.cut_y[o] = (turned_size[o].second - r.cut_height) / 2;
    const bool whole = turned_size[o] == std::pair{r.cut_width, r.cut_height};
    if (glass_frame)
      s[o] = to_sample_frame(scans[o], double(o) * 90.0, r.cut_x[o], r.cut_y[o], r.cut_width, r.cut_height);
    else s[o] = whole ? scans[o] : detail::cut_image(scans[o], r.cut_x[o], r.cut_y[o], r.cut_width, r.cut_height);
  }
  validate_image_set(s, "scan");
  // Estimated on the scans halved down to `max_pixels`, the features' blur halved alike.
  registration_params rq = p;
  image_set reduced;
  const image_set* est = &s;
  std::vector<std::pair<index_t, index_t>> sizes;  // before each halving
  while ((*est)[0].texels() > std::max<index_t>(1, p.max_pixels) &&
         std::min((*est)[0].width(), (*est)[0].height()) >= 4 * p.coarse_size) {
    sizes.emplace_back((*est)[0].width(), (*est)[0].height());
    image_set halved;
    for (size_t o = 0; o < 4; ++o) halved[o] = detail::halve((*est)[o]);
    reduced = std::move(halved), est = &reduced;
    rq.feature_sigma /= 2;
  }
  r.halvings = int(sizes.size());
  const image_set& e = *est;
  // Scan o of the glass turned as orientation `other`, cut and halved as `e`; empty if it is too small for that.
  auto turned = [&](size_t o, size_t other) {
    const double a = double(other) * 90.0;
    const auto [w, h] = sample_frame_size(scans[o].width(), scans[o].height(), a);
    if (w < r.cut_width || h < r.cut_height) return image<float>{};
    image<float> v =
        to_sample_frame(scans[o], a, (w - r.cut_width) / 2, (h - r.cut_height) / 2, r.cut_width, r.cut_height);
    for (size_t k = 0; k < sizes.size(); ++k) v = detail::halve(v);
    return v;
  };
  auto refuse = [&](size_t o, const char* cue) {
    for (size_t k = 0; k < 4; ++k) detail::check_not_a_chart(scans[k], k);
    for (size_t k = 1; k < 4 && glass_frame; ++k)  // a scan out of order also spoils the same-light pass of others
      if (!r.hue[k]) detail::check_turns(e[0], k, rq, turned);
    detail::fail(errc::invalid_input, "registration: scan ", o * 90, "° does not match scan 0° (", cue, " correlation ",
                 r.correlation[o], " < ", p.min_correlation,
                 "): the scans do not show the same area or do not overlap");
  };
  for (size_t o = 1; o < 4; ++o) {
    r.transforms[o] = estimate_rigid_transform(e[0], e[o], rq, r.correlation[o]);
    r.hue[o] = r.correlation[o] >= p.min_correlation;
    if (r.hue[o]) continue;
    if (p.same_light == registration_params::same_light_use::never) refuse(o, "hue");
    // No hue to match on: start from luminance, biased by the light but inside the same-light pass's basin.
    const auto l0 = detail::pyramid(e[0], p.coarse_size), l1 = detail::pyramid(e[o], p.coarse_size);
    r.transforms[o] = detail::coarse_to_fine(
        l0, l1, nullptr, nullptr, nullptr, rq, r.correlation[o],
        [](const image<float>& img, double sigma, const image<float>*) {
          return detail::luminance_feature(img, sigma);
        },
        1);
  }
  const bool same_light =
      p.same_light == registration_params::same_light_use::always ||
      (p.same_light == registration_params::same_light_use::without_hue && !(r.hue[1] && r.hue[2] && r.hue[3]));
  r.same_light = same_light;
  if (same_light) r.defocus_sigma_px = detail::same_light_pass(e, r.transforms, rq, r.correlation);
  for (size_t o = 1; o < 4; ++o)
    if (!(r.correlation[o] >= p.min_correlation)) refuse(o, same_light ? "same-light" : "hue");
  for (size_t k = sizes.size(); k-- > 0;) {
    for (size_t o = 1; o < 4; ++o) r.transforms[o] = detail::unhalved(r.transforms[o], sizes[k].first, sizes[k].second);
    r.defocus_sigma_px *= 2;
  }
  // The common area: shrink the first scan's frame until its corners land inside every scan.
  const index_t w = s[0].width(), h = s[0].height();
  const Eigen::Vector2d c = detail::centre_of(s[0]);
  auto inside = [&](double m) {
    for (size_t o = 1; o < 4; ++o)
      for (int k = 0; k < 4; ++k) {
        const Eigen::Vector2d q(k & 1 ? double(w) - 0.5 - m : m - 0.5, k & 2 ? double(h) - 0.5 - m : m - 0.5);
        const Eigen::Vector2d t = r.transforms[o].apply(q, c);
        if (t.x() < -0.5 || t.y() < -0.5 || t.x() > double(w) - 0.5 || t.y() > double(h) - 0.5) return false;
      }
    return true;
  };
  double m = 0;
  while (2 * m < double(std::min(w, h)) && !inside(m)) m += 0.25;
  r.factor = scan_dpi / texel_dpi;
  const double f = r.factor;
  r.crop_x = r.crop_y = index_t(std::ceil(m / f - 1e-9));
  const index_t nx = index_t(std::floor((double(w) - m) / f + 1e-9)) - r.crop_x;
  const index_t ny = index_t(std::floor((double(h) - m) / f + 1e-9)) - r.crop_y;
  if (nx < 1 || ny < 1 || double(nx * ny) * f * f < p.min_overlap * double(w * h))
    detail::fail(errc::invalid_input, "registration: the four scans overlap in ", std::max<index_t>(nx, 0), "x",
                 std::max<index_t>(ny, 0), " texels only, below ", p.min_overlap * 100,
                 " % of the first scan: the scans do not overlap enough");
  r.width = nx, r.height = ny, r.resampling = p.resampling;
  for (size_t o = 0; o < 4; ++o)  // `s` is cut already
    r.images[o] = detail::resample_from(s[o], o, r, 0, 0, r.cut_width, r.cut_height);
  return r;
}

BTFX_END_NAMESPACE
