#pragma once
/// \file
/// \brief Feature `surface_descriptor`: photometric-normal difference images of CIELAB L* (Eq. 3),
/// standardised (Eq. 4).

#include <btfx/core/colour.hpp>
#include <btfx/features/feature_params.hpp>

#include <cmath>

BTFX_BEGIN_NAMESPACE

/// \brief n = [n₁, n₂]: ñ₁ = L̃_{0°} − L̃_{180°}, ñ₂ = L̃_{270°} − L̃_{90°} (Eq. 3), each standardised to
/// zero mean and unit deviation (Eq. 4), weighted by w_s.
///
/// Numerics: mean and deviation accumulate in double over centred values. A difference image whose
/// deviation is below 1e-6 of its RMS (or zero) carries no structure; it becomes 0 instead of being
/// divided by a vanishing σ. Single-channel images use the value as luminance.
struct surface_descriptor {
  static const char* name() noexcept { return "surface_descriptor"; }
  static double weight(const feature_params& p) noexcept { return p.w_s; }
  static index_t dimensions(const image_set&) noexcept { return 2; }

  static Eigen::VectorXd lightness(const image<float>& im) {
    Eigen::VectorXd l(im.texels());
    for (index_t t = 0; t < im.texels(); ++t) {
      const auto px = im.planes().row(t);
      l(t) = im.channels() >= 3 ? cielab_lightness(px(0), px(1), px(2)) : cielab_lightness(px(0), px(0), px(0));
    }
    return l;
  }
  /// Eq. 4 on one difference image, in place.
  static void standardise(Eigen::VectorXd& n) {
    const double mu = n.mean();
    n.array() -= mu;
    const double sigma = std::sqrt(n.squaredNorm() / double(n.size()));
    const double rms = std::sqrt(mu * mu + sigma * sigma);
    if (sigma > 1e-6 * rms && sigma > 1e-300)
      n /= sigma;
    else
      n.setZero();
  }
  static void compute(const image_set& s, Eigen::Ref<constraint_matrix> out) {
    const Eigen::VectorXd l0 = lightness(s[0]), l90 = lightness(s[1]), l180 = lightness(s[2]), l270 = lightness(s[3]);
    Eigen::VectorXd n1 = l0 - l180, n2 = l270 - l90;
    standardise(n1);
    standardise(n2);
    out.col(0) = n1.cast<float>();
    out.col(1) = n2.cast<float>();
  }
};

BTFX_END_NAMESPACE
