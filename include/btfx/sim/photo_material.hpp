#pragma once
/// \file
/// \brief Scene `photo_material`: a texture photograph as albedo and relief, so materials nobody designed
/// for btfx (e.g. the stone, cloth, paper and wood photographs of Debian's gimp-data) can be simulated.

#include <btfx/core/colour.hpp>
#include <btfx/core/detail/separable_filter.hpp>
#include <btfx/core/error.hpp>
#include <btfx/core/finite.hpp>
#include <btfx/core/image.hpp>
#include <btfx/sim/self_shadowing.hpp>
#include <btfx/sim/shading.hpp>
#include <btfx/sim/surface_point.hpp>

#include <algorithm>
#include <cmath>
#include <memory>
#include <vector>

BTFX_BEGIN_NAMESPACE
namespace sim {

/// How a photograph becomes a surface.
struct photo_params {
  /// Texels per photo pixel. A tileable pattern repeats every width·scale texels: keep that period above the
  /// cut-out's size, or the cut-out holds the whole material and extrapolation becomes easy.
  double texels_per_pixel = 2.0;
  /// Height range in texels. The height is the photo's lightness, smoothed: bright is high, the usual
  /// shape-from-shading guess for stone, bark, paper and weave photographs.
  double relief = 2.0;
  double relief_blur = 1.0;  ///< Gaussian σ of the height smoothing, photo pixels
  bool srgb = true;          ///< the photo holds display codes (sRGB): decode them to linear albedo
  double specular = 0.04;    ///< Fresnel reflectance at normal incidence
  double roughness = 0.4;    ///< GGX α
};

/// \brief A texture photograph (1 or 3 channels, values in [0, 1], tiled without seams when the pattern is
/// tileable) as a scene: albedo from its colour, height from its lightness, bilinear between its pixels.
class photo_material {
 public:
  using effects = shading<lambert, ggx_specular, self_shadowing>;
  static std::string name() { return "photo"; }

  /// \throws btfx::error `errc::invalid_argument` for an empty photo, one with other than 1, 3 or 4 channels
  /// (alpha is ignored), a non-finite pixel, or parameters outside their ranges.
  explicit photo_material(const image<float>& photo, const photo_params& p = {}) : p_(p) {
    if (photo.empty() || (photo.channels() != 1 && photo.channels() < 3) || photo.channels() > 4)
      btfx::fail(errc::invalid_argument, "photo_material: the photo must have 1, 3 or 4 channels and pixels (it is ",
                 photo.width(), "x", photo.height(), "x", photo.channels(), ")");
    if (!btfx::detail::all_finite(photo.planes()))
      btfx::fail(errc::invalid_input, "photo_material: the photo has a NaN or Inf pixel");
    if (!(p.texels_per_pixel > 0 && p.texels_per_pixel <= 1e4) || !(p.relief >= 0 && p.relief <= 1e3) ||
        !(p.relief_blur >= 0 && p.relief_blur <= 100) || !(p.roughness > 0 && p.roughness <= 1) ||
        !(p.specular >= 0 && p.specular <= 1))
      btfx::fail(errc::invalid_argument, "photo_material: texels_per_pixel must be in (0, 1e4], relief in [0, 1e3], ",
                 "relief_blur in [0, 100], roughness in (0, 1], specular in [0, 1]");
    auto d = std::make_shared<data>();
    d->width = photo.width(), d->height = photo.height();
    const index_t n = photo.texels();
    d->albedo.resize(n, 3);
    std::vector<double> lightness(static_cast<size_t>(n));
    for (index_t t = 0; t < n; ++t) {
      Eigen::Array3d display;
      for (index_t c = 0; c < 3; ++c)
        display[c] = std::clamp(double(photo.planes()(t, photo.channels() == 1 ? 0 : c)), 0.0, 1.0);
      Eigen::Array3d linear = display;
      if (p.srgb)
        for (index_t c = 0; c < 3; ++c) linear[c] = srgb_decode(display[c]);
      // A photo's darkest pixels are shadow, not black paint: keep albedo in the range real materials have.
      d->albedo.row(t) = linear.max(0.01).min(0.95).cast<float>().transpose();
      lightness[size_t(t)] = 0.2126 * display[0] + 0.7152 * display[1] + 0.0722 * display[2];
    }
    d->relief = lightness_height(lightness, d->width, d->height, p);
    data_ = std::move(d);
  }

  effect_params effect_settings() const noexcept {
    effect_params e;
    // A shadow cast by a step of the full relief at θ_i = 75° is ~3.7 relief long.
    e.march_reach = std::clamp<index_t>(index_t(std::ceil(4 * p_.relief)) + 2, 4, 64);
    return e;
  }

  surface_point at(double x, double y) const noexcept {
    const data& d = *data_;
    const double u = x / p_.texels_per_pixel - 0.5, v = y / p_.texels_per_pixel - 0.5;  // pixel centres
    const double fu = std::floor(u), fv = std::floor(v), a = u - fu, b = v - fv;
    const index_t x0 = wrap(index_t(fu), d.width), y0 = wrap(index_t(fv), d.height);
    const index_t x1 = wrap(x0 + 1, d.width), y1 = wrap(y0 + 1, d.height);
    const index_t t00 = x0 + d.width * y0, t10 = x1 + d.width * y0, t01 = x0 + d.width * y1, t11 = x1 + d.width * y1;
    const double w00 = (1 - a) * (1 - b), w10 = a * (1 - b), w01 = (1 - a) * b, w11 = a * b;
    surface_point s;
    s.height = w00 * d.relief[size_t(t00)] + w10 * d.relief[size_t(t10)] + w01 * d.relief[size_t(t01)] +
               w11 * d.relief[size_t(t11)];
    s.albedo = (w00 * d.albedo.row(t00).cast<double>() + w10 * d.albedo.row(t10).cast<double>() +
                w01 * d.albedo.row(t01).cast<double>() + w11 * d.albedo.row(t11).cast<double>())
                   .transpose()
                   .array();
    s.specular = p_.specular;
    s.roughness = p_.roughness;
    return s;
  }

 private:
  struct data {
    index_t width = 0, height = 0;
    Eigen::Matrix<float, Eigen::Dynamic, 3> albedo;  // linear RGB per photo pixel
    std::vector<double> relief;                      // height in texels, per photo pixel
  };
  static index_t wrap(index_t i, index_t n) noexcept { return ((i % n) + n) % n; }

  /// Lightness smoothed with wrap-around (the pattern tiles), mapped from its 2nd…98th percentile to [0, relief].
  static std::vector<double> lightness_height(const std::vector<double>& lightness, index_t w, index_t h,
                                              const photo_params& p) {
    const std::vector<double> taps = btfx::detail::gaussian_taps(p.relief_blur);
    const index_t r = std::min<index_t>(index_t(taps.size()) - 1, std::min(w, h));
    const index_t pw = w + 2 * r, ph = h + 2 * r;  // padded with the pattern's own wrap-around
    btfx::detail::planar_map m(pw * ph, 1);
    for (index_t y = 0; y < ph; ++y)
      for (index_t x = 0; x < pw; ++x) m(x + pw * y, 0) = float(lightness[size_t(wrap(x - r, w) + w * wrap(y - r, h))]);
    btfx::detail::separable_filter(m, pw, ph, taps);
    std::vector<double> out(lightness.size());
    for (index_t y = 0; y < h; ++y)
      for (index_t x = 0; x < w; ++x) out[size_t(x + w * y)] = m(x + r + pw * (y + r), 0);
    std::vector<double> sorted = out;
    std::sort(sorted.begin(), sorted.end());
    const double lo = sorted[size_t(0.02 * double(sorted.size() - 1))],
                 hi = sorted[size_t(0.98 * double(sorted.size() - 1))];
    const double range = hi - lo;
    for (double& v : out)
      v = range > 1e-6 ? p.relief * std::clamp((v - lo) / range, 0.0, 1.0) : 0.0;  // flat photo: flat
    return out;
  }

  std::shared_ptr<const data> data_;
  photo_params p_;
};
static_assert(is_scene_v<photo_material>);

}  // namespace sim
BTFX_END_NAMESPACE
