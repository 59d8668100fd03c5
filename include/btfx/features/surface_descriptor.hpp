#pragma once
/// \file
/// \brief Feature `surface_descriptor`: photometric-normal difference images of CIELAB L* (Eq. 3),
/// standardised (Eq. 4).

#include <btfx/core/colour.hpp>
#include <btfx/features/feature_params.hpp>

#include <cmath>
#include <vector>

BTFX_BEGIN_NAMESPACE

/// \brief CIELAB L* of every pixel (one channel); with `factors`, of the pixel with channel c scaled by
/// factors[c] (f_c of Eq. 1). Single-channel images use the value as luminance.
inline image<float> lightness_image(const image<float>& im, const std::vector<double>* factors = nullptr) {
  if (factors && index_t(factors->size()) != im.channels())
    detail::fail(errc::invalid_argument, "lightness: ", factors->size(), " factors for ", im.channels(), " channels");
  image<float> l(im.width(), im.height(), 1);
  const index_t last = im.channels() >= 3 ? 2 : 0;
  for (index_t t = 0; t < im.texels(); ++t) {
    double v[3];
    for (index_t c = 0; c < 3; ++c) {
      const index_t k = std::min(c, last);
      v[c] = double(im.planes()(t, k)) * (factors ? (*factors)[size_t(k)] : 1.0);
    }
    l.planes()(t, 0) = float(cielab_lightness(v[0], v[1], v[2]));
  }
  return l;
}

/// \brief n = [n₁, n₂]: ñ₁ = L̃_{0°} − L̃_{180°}, ñ₂ = L̃_{270°} − L̃_{90°} (Eq. 3), each standardised to
/// zero mean and unit deviation (Eq. 4), weighted by w_s. L̃ is the set's `lightness` when it has one (computed
/// before downsampling, `fine_lightness`), else the L* of its images.
///
/// Numerics: mean and deviation accumulate in double over centred values. A difference image whose
/// deviation is below 1e-6 of its RMS (or zero) carries no structure; it becomes 0 instead of being
/// divided by a vanishing σ.
struct surface_descriptor {
  static const char* name() noexcept { return "surface_descriptor"; }
  static double weight(const feature_params& p) noexcept { return p.w_s; }
  static index_t dimensions(const image_set&) noexcept { return 2; }

  /// L̃ of image `o` of the set, as a vector over its texels.
  static Eigen::VectorXd lightness(const image_set& s, size_t o) {
    if (s.has_lightness()) return s.lightness[o].plane(0).cast<double>();
    return lightness_image(s[o]).plane(0).cast<double>();
  }
  /// ñ₁, ñ₂ of Eq. 3.
  static void differences(const image_set& s, Eigen::VectorXd& n1, Eigen::VectorXd& n2) {
    n1 = lightness(s, 0) - lightness(s, 2);
    n2 = lightness(s, 3) - lightness(s, 1);
  }
  /// Eq. 4 on one difference image, in place.
  static void standardise(Eigen::VectorXd& n) {
    const double mu = n.mean();
    n.array() -= mu;
    const double sigma = std::sqrt(n.squaredNorm() / double(n.size()));
    const double rms = std::sqrt(mu * mu + sigma * sigma);
    if (sigma > 1e-6 * rms && sigma > 1e-300) n /= sigma;
    else n.setZero();
  }
  static void compute(const image_set& s, Eigen::Ref<constraint_matrix> out) {
    Eigen::VectorXd n1, n2;
    differences(s, n1, n2);
    standardise(n1);
    standardise(n2);
    out.col(0) = n1.cast<float>();
    out.col(1) = n2.cast<float>();
  }
};

BTFX_END_NAMESPACE
