#pragma once
/// \file
/// \brief Registration of the four scans (Sec. 3.2.1, done by hand in the paper): undo the nominal 0/90/180/270°
/// turn (`to_sample_frame`), estimate each scan's residual rotation and translation against the first to
/// sub-pixel accuracy, crop to the area all four cover and resample to the BTF's texel pitch.
///
/// The light comes from another side in every scan, so raw intensities do not match: the scans are compared
/// through their hue, lightly blurred: shading and illumination falloff scale all channels of a pixel alike and
/// white specular highlights add to all alike, so the albedo's colour pattern stays where the material is.
/// Measured on ideal scans of leather: 0.05 px; the gradient magnitude of log-luminance moved by 1–2 px with
/// the light, log-chromaticity (not invariant to highlights) by 0.5–2.6 px (docs/calibration.md). The estimate is coarse to
/// fine: an exhaustive normalised cross-correlation over rotations and integer shifts on the coarsest level of
/// a 2× pyramid, then Gauss–Newton (Lucas–Kanade, forward additive) on rotation, translation, gain and bias at
/// every level, accumulated in double (docs/calibration.md#registration).

#include <btfx/core/finite.hpp>
#include <btfx/device/simulated_scanner.hpp>
#include <btfx/features/image_set.hpp>
#include <btfx/features/resample.hpp>

#include <Eigen/Dense>

#include <array>
#include <cmath>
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
};

/// Knobs of `register_scans`.
struct registration_params {
  double max_shift = 0.15;          ///< largest translation searched, as a fraction of the image side
  double max_rotation_deg = 2.0;    ///< largest residual rotation searched
  index_t coarse_size = 64;         ///< the coarsest pyramid level is about this many pixels on its short side
  int iterations = 30;              ///< Gauss–Newton steps per level at most
  double feature_sigma = 2;         ///< blur of the features, pixels of the full-resolution scan
  double min_correlation = 0.25;    ///< below this NCC of the aligned feature images the scans do not match
  double min_overlap = 0.25;        ///< the common area must cover at least this fraction of the first scan
  resample_params resampling;
};

/// What `register_scans` found and made.
struct registration_result {
  image_set images;                           ///< registered, cropped, at the texel pitch
  std::array<rigid_transform, 4> transforms;  ///< scan o's residual misplacement against scan 0, scan pixels
  std::array<double, 4> correlation{1, 0, 0, 0};  ///< NCC of the aligned feature images
  index_t crop_x = 0, crop_y = 0;             ///< first texel of the crop in scan 0's texel grid
  double factor = 1;                          ///< scan pixels per texel
};

namespace detail {
using feature_map = image<float>;  ///< registration features, one channel per cue

/// \brief Hue as a unit vector in the opponent plane, (2R − G − B, √3 (G − B)) / its length, blurred with σ
/// pixels and standardised per channel: shading and falloff scale a pixel's channels alike and a white
/// highlight adds to all alike, so neither moves it (on linear, i.e. calibrated, scans).
inline feature_map registration_feature(const image<float>& img, double sigma) {
  const index_t w = img.width(), h = img.height(), nc = img.channels();
  if (nc < 3) fail(errc::invalid_input, "registration: the scans have ", nc, " channels; it matches on colour (RGB) scans");
  feature_map f(w, h, 2);
  double opp_sum = 0;
  for (index_t t = 0; t < img.texels(); ++t) {
    const double r = img.planes()(t, 0), g = img.planes()(t, 1), b = img.planes()(t, 2);
    opp_sum += std::hypot(2 * r - g - b, 1.7320508075688772 * (g - b));
  }
  const double eps = std::max(1e-12, 1e-6 * opp_sum / double(std::max<index_t>(1, img.texels())));
  for (index_t t = 0; t < img.texels(); ++t) {
    const double r = img.planes()(t, 0), g = img.planes()(t, 1), b = img.planes()(t, 2);
    const double a = 2 * r - g - b, bb = 1.7320508075688772 * (g - b), n = std::hypot(a, bb) + eps;
    f.planes()(t, 0) = float(a / n);
    f.planes()(t, 1) = float(bb / n);
  }
  sim::detail::separable_filter(f.planes(), w, h, sim::detail::gaussian_taps(sigma));
  for (index_t c = 0; c < 2; ++c) {
    const double mu = f.plane(c).template cast<double>().mean();
    const double sd = std::sqrt((f.plane(c).template cast<double>().array() - mu).square().mean());
    f.plane(c) = ((f.plane(c).template cast<double>().array() - mu) / (sd > 1e-12 ? sd : 1.0)).template cast<float>().matrix();
  }
  return f;
}

/// 2× reduction by 2 × 2 box means (a trailing odd row or column is dropped).
inline image<float> halve(const image<float>& img) {
  image<float> out(std::max<index_t>(1, img.width() / 2), std::max<index_t>(1, img.height() / 2), img.channels());
  for (index_t y = 0; y < out.height(); ++y)
    for (index_t x = 0; x < out.width(); ++x)
      for (index_t c = 0; c < img.channels(); ++c) {
        const index_t x1 = std::min(2 * x + 1, img.width() - 1), y1 = std::min(2 * y + 1, img.height() - 1);
        out(x, y, c) = 0.25f * (img(2 * x, 2 * y, c) + img(x1, 2 * y, c) + img(2 * x, y1, c) + img(x1, y1, c));
      }
  return out;
}

inline Eigen::Vector2d centre_of(const image<float>& img) { return {0.5 * double(img.width() - 1), 0.5 * double(img.height() - 1)}; }

/// NCC of f0(q) and f1(T q) over the pixels of f0 inside `margin` whose image lies inside f1.
inline double aligned_correlation(const feature_map& f0, const feature_map& f1, const rigid_transform& t, index_t margin) {
  const Eigen::Vector2d c = centre_of(f0);
  double n = 0, sa = 0, sb = 0, saa = 0, sbb = 0, sab = 0;
  for (index_t y = margin; y < f0.height() - margin; ++y)
    for (index_t x = margin; x < f0.width() - margin; ++x) {
      const Eigen::Vector2d q = t.apply({double(x), double(y)}, c);
      if (q.x() < 0 || q.y() < 0 || q.x() > double(f1.width() - 1) || q.y() > double(f1.height() - 1)) continue;
      for (index_t ch = 0; ch < f0.channels(); ++ch) {
        const double a = f0(x, y, ch), b = bilinear(f1, q.x(), q.y(), ch);
        n += 1, sa += a, sb += b, saa += a * a, sbb += b * b, sab += a * b;
      }
    }
  if (n < 16) return 0;
  const double va = saa - sa * sa / n, vb = sbb - sb * sb / n;
  return va > 0 && vb > 0 ? (sab - sa * sb / n) / std::sqrt(va * vb) : 0;
}

/// Exhaustive search over rotations and integer shifts (shift applied before the rotation, so one rotated
/// copy serves every shift); returns the best transform and its NCC.
inline rigid_transform coarse_search(const feature_map& f0, const feature_map& f1, const registration_params& p, double& best_ncc) {
  const index_t w = f0.width(), h = f0.height();
  const index_t s = std::max<index_t>(1, index_t(std::ceil(p.max_shift * double(std::min(w, h)))));
  const double step = std::max(0.05, 45.0 / double(std::max(w, h)));  // about half a pixel at the image corner
  const index_t nr = index_t(std::ceil(p.max_rotation_deg / step));
  const index_t margin = s + 1;
  if (w - 2 * margin < 8 || h - 2 * margin < 8) fail(errc::invalid_input, "registration: the scans are too small (", w, "x", h, ") to register");
  const Eigen::Vector2d c = centre_of(f0);
  best_ncc = -2;
  rigid_transform best;
  feature_map rotated(w, h, f1.channels());
  for (index_t k = -nr; k <= nr; ++k) {
    const double deg = double(k) * step;
    const rigid_transform r{deg, 0, 0};
    for (index_t y = 0; y < h; ++y)
      for (index_t x = 0; x < w; ++x) {
        const Eigen::Vector2d q = r.apply({double(x), double(y)}, c);
        for (index_t ch = 0; ch < f1.channels(); ++ch) rotated(x, y, ch) = float(bilinear(f1, q.x(), q.y(), ch));
      }
    for (index_t sy = -s; sy <= s; ++sy)
      for (index_t sx = -s; sx <= s; ++sx) {
        double n = 0, sa = 0, sb = 0, saa = 0, sbb = 0, sab = 0;
        for (index_t y = margin; y < h - margin; ++y)
          for (index_t x = margin; x < w - margin; ++x) {
            for (index_t ch = 0; ch < f0.channels(); ++ch) {
              const double a = f0(x, y, ch), b = rotated(x + sx, y + sy, ch);
              n += 1, sa += a, sb += b, saa += a * a, sbb += b * b, sab += a * b;
            }
          }
        const double va = saa - sa * sa / n, vb = sbb - sb * sb / n;
        const double ncc = va > 0 && vb > 0 ? (sab - sa * sb / n) / std::sqrt(va * vb) : -1;
        if (ncc > best_ncc) {
          best_ncc = ncc;
          const double a = deg * 3.14159265358979323846 / 180;
          best = {deg, std::cos(a) * double(sx) - std::sin(a) * double(sy), std::sin(a) * double(sx) + std::cos(a) * double(sy)};
        }
      }
  }
  return best;
}

/// Gauss–Newton on (θ, t, gain, bias) minimising Σ (g f1(T q) + b − f0(q))² over f0's interior.
inline rigid_transform refine(const feature_map& f0, const feature_map& f1, rigid_transform t, const registration_params& p) {
  const index_t w = f0.width(), h = f0.height();
  const index_t nc = f1.channels();
  feature_map gx(w, h, nc), gy(w, h, nc);
  for (index_t ch = 0; ch < nc; ++ch)
    for (index_t y = 0; y < h; ++y)
      for (index_t x = 0; x < w; ++x) {
        gx(x, y, ch) = 0.5f * (f1(std::min(x + 1, w - 1), y, ch) - f1(std::max<index_t>(x - 1, 0), y, ch));
        gy(x, y, ch) = 0.5f * (f1(x, std::min(y + 1, h - 1), ch) - f1(x, std::max<index_t>(y - 1, 0), ch));
      }
  const Eigen::Vector2d c = centre_of(f0);
  const index_t margin = std::max<index_t>(2, std::min(w, h) / 32);
  double gain = 1, bias = 0;
  for (int it = 0; it < p.iterations; ++it) {
    Eigen::Matrix<double, 5, 5> jtj = Eigen::Matrix<double, 5, 5>::Zero();
    Eigen::Matrix<double, 5, 1> jtr = Eigen::Matrix<double, 5, 1>::Zero();
    const double a = t.rotation_deg * 3.14159265358979323846 / 180, cs = std::cos(a), sn = std::sin(a);
    for (index_t y = margin; y < h - margin; ++y)
      for (index_t x = margin; x < w - margin; ++x) {
        const Eigen::Vector2d q = t.apply({double(x), double(y)}, c);
        if (q.x() < 1 || q.y() < 1 || q.x() > double(w - 2) || q.y() > double(h - 2)) continue;
        const double u0 = double(x) - c.x(), v0 = double(y) - c.y();
        for (index_t ch = 0; ch < nc; ++ch) {
          const double v = bilinear(f1, q.x(), q.y(), ch);
          const double ix = gain * bilinear(gx, q.x(), q.y(), ch), iy = gain * bilinear(gy, q.x(), q.y(), ch);
          Eigen::Matrix<double, 5, 1> j;
          j << ix * (-sn * u0 - cs * v0) + iy * (cs * u0 - sn * v0), ix, iy, v, 1.0;
          const double r = gain * v + bias - double(f0(x, y, ch));
          jtj.selfadjointView<Eigen::Lower>().rankUpdate(j);
          jtr += j * r;
        }
      }
    jtj = jtj.selfadjointView<Eigen::Lower>();
    const Eigen::Matrix<double, 5, 1> step = jtj.ldlt().solve(-jtr);
    if (!detail::all_finite(step)) break;
    t.rotation_deg += step(0) * 180 / 3.14159265358979323846;
    t.dx += step(1), t.dy += step(2), gain += step(3), bias += step(4);
    if (std::abs(step(1)) < 1e-4 && std::abs(step(2)) < 1e-4 && std::abs(step(0)) * double(std::max(w, h)) < 1e-4) break;
  }
  return t;
}
}  // namespace detail

/// \brief Estimates the rigid transform that maps `reference` pixels onto the same surface points of `moving`
/// (both in the sample frame, lit from anywhere); `correlation` receives the NCC of the aligned features.
inline rigid_transform estimate_rigid_transform(const image<float>& reference, const image<float>& moving,
                                                const registration_params& p, double& correlation) {
  if (reference.width() != moving.width() || reference.height() != moving.height())
    detail::fail(errc::invalid_input, "registration: scans of ", reference.width(), "x", reference.height(), " and ", moving.width(),
                 "x", moving.height(), " pixels; the four scans must have one size (the same scan area)");
  std::vector<image<float>> l0{reference}, l1{moving};
  while (std::min(l0.back().width(), l0.back().height()) >= 2 * p.coarse_size) {
    l0.push_back(detail::halve(l0.back()));
    l1.push_back(detail::halve(l1.back()));
  }
  rigid_transform t;
  for (size_t lvl = l0.size(); lvl-- > 0;) {
    const double sigma = std::max(1.0, p.feature_sigma / double(index_t(1) << lvl));
    const auto f0 = detail::registration_feature(l0[lvl], sigma), f1 = detail::registration_feature(l1[lvl], sigma);
    if (lvl + 1 == l0.size()) {
      double ncc;
      t = detail::coarse_search(f0, f1, p, ncc);
    } else {
      t.dx *= 2, t.dy *= 2;
    }
    t = detail::refine(f0, f1, t, p);
    if (lvl == 0) correlation = detail::aligned_correlation(f0, f1, t, std::max<index_t>(2, f0.width() / 32));
  }
  return t;
}

/// \brief Registers four scans of one sample taken at 0/90/180/270° (`glass_frame` true: as the scanner
/// delivered them; false: already turned into the sample frame), crops them to their common area and
/// resamples from `scan_dpi` to `texel_dpi`.
/// \throws btfx::error when the images differ in size, do not match (NCC below `min_correlation`: they show
/// different areas or do not overlap) or their common area is below `min_overlap`.
inline registration_result register_scans(const image_set& scans, double scan_dpi, double texel_dpi, const registration_params& p = {},
                                          bool glass_frame = true) {
  if (!std::isfinite(scan_dpi) || !std::isfinite(texel_dpi) || !(scan_dpi > 0) || !(texel_dpi > 0) || scan_dpi < texel_dpi)
    detail::fail(errc::invalid_argument, "registration: scan ", scan_dpi, " dpi and texel pitch ", texel_dpi,
                 " dpi must be finite and positive, the scan at least as fine as the texels");
  if (!(p.max_shift > 0 && p.max_shift < 0.5) || !(p.max_rotation_deg >= 0 && p.max_rotation_deg <= 20) || p.coarse_size < 16 ||
      p.iterations < 1)
    detail::fail(errc::invalid_argument, "registration: max shift ", p.max_shift, " (0 … 0.5), max rotation ", p.max_rotation_deg,
                 "° (0 … 20), coarse size ", p.coarse_size, " (≥ 16), ", p.iterations, " iterations (≥ 1)");
  image_set s;
  for (size_t o = 0; o < 4; ++o) {
    require_finite(scans[o], "scan " + std::to_string(o * 90) + "°");
    s[o] = glass_frame ? to_sample_frame(scans[o], double(o) * 90.0) : scans[o];
  }
  validate_image_set(s, "scan");
  registration_result r;
  for (size_t o = 1; o < 4; ++o) {
    r.transforms[o] = estimate_rigid_transform(s[0], s[o], p, r.correlation[o]);
    if (!(r.correlation[o] >= p.min_correlation))
      detail::fail(errc::invalid_input, "registration: scan ", o * 90, "° does not match scan 0° (feature correlation ",
                   r.correlation[o], " < ", p.min_correlation, "): the scans do not show the same area or do not overlap");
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
    detail::fail(errc::invalid_input, "registration: the four scans overlap in ", std::max<index_t>(nx, 0), "x", std::max<index_t>(ny, 0),
                 " texels only, below ", p.min_overlap * 100, " % of the first scan: the scans do not overlap enough");
  for (size_t o = 0; o < 4; ++o) {
    const image<float> blurred = low_pass(s[o], f, p.resampling);
    image<float> out(nx, ny, s[o].channels());
    for (index_t y = 0; y < ny; ++y)
      for (index_t x = 0; x < nx; ++x) {
        const Eigen::Vector2d q = r.transforms[o].apply({(double(x + r.crop_x) + 0.5) * f - 0.5, (double(y + r.crop_y) + 0.5) * f - 0.5}, c);
        for (index_t ch = 0; ch < out.channels(); ++ch) out(x, y, ch) = float(detail::bicubic(blurred, q.x(), q.y(), ch));
      }
    r.images[o] = std::move(out);
  }
  return r;
}

BTFX_END_NAMESPACE
