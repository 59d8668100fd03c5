#pragma once
/// \file
/// \brief `surface_point`: what a material scene says about one point of the surface, and the Scene concept.

#include <btfx/core/config.hpp>

#include <Eigen/Core>

#include <string>
#include <type_traits>
#include <utility>

BTFX_BEGIN_NAMESPACE
namespace sim {

/// Height field, albedo and BRDF parameters at one point (texel units).
struct surface_point {
  double height = 0;                     ///< in texels, z up
  Eigen::Array3d albedo{0.5, 0.5, 0.5};  ///< diffuse albedo, linear RGB
  double specular = 0.04;                ///< Fresnel reflectance at normal incidence
  double roughness = 0.5;                ///< GGX α
};

/// \brief `albedo` with its colour scaled by `chroma` about its luminance (Rec. 709 weights): 1 keeps it, 0 is
/// grey. The luminance stays, so shading and contrast do not change with the scene's hue.
inline Eigen::Array3d desaturate(const Eigen::Array3d& albedo, double chroma) noexcept {
  const double y = 0.2126 * albedo[0] + 0.7152 * albedo[1] + 0.0722 * albedo[2];
  return (y + chroma * (albedo - y)).max(0.0).min(1.0);
}

/// \brief Requirements of a Scene `S` (docs/concepts.md#scene):
/// - `surface_point S::at(double x, double y) const` — the surface at texel position (x, y), x to the
///   right, y down the image rows, defined for any position so that any window is the same material;
/// - `static std::string S::name()`.
template <class S, class = void>
struct is_scene : std::false_type {};
template <class S>
struct is_scene<
    S, std::void_t<decltype(surface_point(std::declval<const S&>().at(0.0, 0.0))), decltype(std::string(S::name()))>>
    : std::true_type {};
template <class S>
inline constexpr bool is_scene_v = is_scene<S>::value;
#ifdef __cpp_concepts
template <class S>
concept scene = is_scene_v<S>;
#endif

}  // namespace sim
BTFX_END_NAMESPACE
