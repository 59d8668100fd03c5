#pragma once
/// \file
/// \brief `feature_params` (weights of Eq. 5, radius R) and the FeatureExtractor concept.

#include <btfx/core/image_set.hpp>

#include <Eigen/Core>

#include <type_traits>

BTFX_BEGIN_NAMESPACE

/// Runtime knobs of the constraint vectors. Defaults are the paper's best setting (Sec. 4.1).
struct feature_params {
  double w_s = 0.0;    ///< weight of the surface descriptor n (Eq. 5)
  double w_c = 1.0;    ///< weight of the colour images I (Eq. 5)
  index_t radius = 0;  ///< R: the extended vector spans (2R + 1)² texels, borders clamped to the edge
};

/// Constraint vectors, one row per texel (x + width·y).
using constraint_matrix = Eigen::Matrix<float, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;

/// \brief Requirements of a FeatureExtractor `F` (docs/concepts.md#featureextractor):
/// - `static const char* F::name()`;
/// - `static double F::weight(const feature_params&)` — 0 leaves the feature out of the search;
/// - `static index_t F::dimensions(const image_set&)`;
/// - `static void F::compute(const image_set&, Eigen::Ref<constraint_matrix> out)` — unweighted values,
///   #texels × dimensions, finite for every finite input.
template <class F, class = void>
struct is_feature_extractor : std::false_type {};
template <class F>
struct is_feature_extractor<F, std::void_t<decltype(static_cast<const char*>(F::name())),
                                           decltype(double(F::weight(std::declval<const feature_params&>()))),
                                           decltype(index_t(F::dimensions(std::declval<const image_set&>()))),
                                           decltype(F::compute(std::declval<const image_set&>(),
                                                               std::declval<Eigen::Ref<constraint_matrix>>()))>>
    : std::true_type {};
template <class F>
inline constexpr bool is_feature_extractor_v = is_feature_extractor<F>::value;
#ifdef __cpp_concepts
template <class F>
concept feature_extractor = is_feature_extractor_v<F>;
#endif

BTFX_END_NAMESPACE
