#pragma once
/// \file
/// \brief Feature `colour`: I^X(x, y), the four images' channels enrolled (Eq. 5, second part).

#include <btfx/features/feature_params.hpp>

BTFX_BEGIN_NAMESPACE

/// The colour constraint: [I_{0°}(x, y, :), …, I_{270°}(x, y, :)], weighted by w_c.
struct colour {
  static const char* name() noexcept { return "colour"; }
  static double weight(const feature_params& p) noexcept { return p.w_c; }
  static index_t dimensions(const image_set& s) noexcept { return 4 * s[0].channels(); }
  static void compute(const image_set& s, Eigen::Ref<constraint_matrix> out) {
    const index_t nc = s[0].channels();
    for (index_t o = 0; o < 4; ++o)
      for (index_t c = 0; c < nc; ++c) out.col(o * nc + c) = s[size_t(o)].plane(c);
  }
};

BTFX_END_NAMESPACE
