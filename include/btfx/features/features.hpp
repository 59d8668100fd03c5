#pragma once
/// \file
/// \brief `features<Extractors...>`: compile-time composition of feature extractors into the constraint
/// vectors C_0 (Eq. 5) and their extension over a (2R + 1)² neighbourhood, C_R (Sec. 3.2.4).

#include <btfx/features/feature_params.hpp>

#include <algorithm>
#include <vector>

BTFX_BEGIN_NAMESPACE

/// \brief Constraint vectors from the listed extractors, in the listed order; an extractor whose weight is
/// 0 is left out, so its dimensions do not enter the search. Only listed extractors are compiled in.
template <class... Extractors>
struct features {
  static_assert(sizeof...(Extractors) > 0, "btfx: features<> needs at least one feature extractor");
  static_assert((is_feature_extractor_v<Extractors> && ...),
                "btfx: a type in features<...> is not a FeatureExtractor: it needs static name(), "
                "weight(const feature_params&), dimensions(const image_set&) and compute(const image_set&, "
                "Eigen::Ref<constraint_matrix>) (docs/concepts.md#featureextractor)");

  /// Dimensions of C_0 for this image set and weights.
  static index_t base_dimensions(const image_set& s, const feature_params& p) {
    return ((Extractors::weight(p) != 0.0 ? Extractors::dimensions(s) : index_t(0)) + ...);
  }
  /// Dimensions of C_R.
  static index_t dimensions(const image_set& s, const feature_params& p) {
    const index_t side = 2 * p.radius + 1;
    return side * side * base_dimensions(s, p);
  }

  /// C_0 (Eq. 5): #texels × base_dimensions.
  static constraint_matrix base(const image_set& s, const feature_params& p) {
    validate_image_set(s, "constraint images");
    check(p);
    constraint_matrix c0(s[0].texels(), base_dimensions(s, p));
    index_t col = 0;
    (append<Extractors>(s, p, c0, col), ...);
    return c0;
  }

  /// C_R: the C_0 of the (2R + 1)² neighbours, rows of the window outer, columns inner; texels beyond the
  /// border repeat the edge texel.
  static constraint_matrix compute(const image_set& s, const feature_params& p) {
    constraint_matrix c0 = base(s, p);
    if (p.radius == 0) return c0;
    const index_t w = s[0].width(), h = s[0].height(), d = c0.cols(), r = p.radius;
    constraint_matrix cr(c0.rows(), dimensions(s, p));
    for (index_t y = 0; y < h; ++y)
      for (index_t x = 0; x < w; ++x) {
        index_t col = 0;
        for (index_t dy = -r; dy <= r; ++dy)
          for (index_t dx = -r; dx <= r; ++dx, col += d) {
            const index_t xx = std::clamp<index_t>(x + dx, 0, w - 1), yy = std::clamp<index_t>(y + dy, 0, h - 1);
            cr.row(x + w * y).segment(col, d) = c0.row(xx + w * yy);
          }
      }
    return cr;
  }

  static void check(const feature_params& p) {
    if (p.radius < 0) detail::fail(errc::invalid_argument, "radius R = ", p.radius, " must be ≥ 0");
    if (!std::isfinite(p.w_s) || !std::isfinite(p.w_c) || p.w_s < 0 || p.w_c < 0)
      detail::fail(errc::invalid_argument, "weights w_s = ", p.w_s, ", w_c = ", p.w_c, " must be finite and ≥ 0");
    // The weighted features are floats: a weight beyond float's range would turn every feature into Inf or
    // 0. Only the weights' ratio matters for Eq. 6, so the range costs nothing.
    for (const double w : {p.w_s, p.w_c})
      if (w != 0 && !(w >= min_weight && w <= max_weight))
        detail::fail(errc::invalid_argument, "weights w_s = ", p.w_s, ", w_c = ", p.w_c, " must be 0 or within [",
                     min_weight, ", ", max_weight, "] (only their ratio matters; scale both)");
    if (((Extractors::weight(p) == 0.0) && ...))
      detail::fail(errc::invalid_argument, "every feature weight is 0: nothing to match on (set w_c or w_s > 0)");
  }

  static constexpr double min_weight = 1e-20, max_weight = 1e20;  ///< the weights' range (or exactly 0)

 private:
  template <class E>
  static void append(const image_set& s, const feature_params& p, constraint_matrix& c0, index_t& col) {
    const double w = E::weight(p);
    if (w == 0.0) return;
    const index_t d = E::dimensions(s);
    constraint_matrix part(c0.rows(), d);
    E::compute(s, part);
    c0.middleCols(col, d) = part * float(w);
    col += d;
  }
};

BTFX_END_NAMESPACE
