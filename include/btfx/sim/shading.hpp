#pragma once
/// \file
/// \brief Rendering-side effects as policy classes and their composition `shading<Effects...>`.
///
/// A value is π · f_r · (n·ω_i)₊ with the local (height-field) normal n, so a flat white Lambertian
/// surface measures cos θ_i: the BTF already contains the cosine (FMF cosine flag set).
///
/// An effect is a small empty type with a `kind`:
/// - `effect_kind::local_term` — a reflectance term of one point, `static Eigen::Array3d radiance(const
///   shading_context&)`, marked `diffuse` (acted on by transport effects) or not (specular);
/// - `effect_kind::light_visibility` — multiplies a per-light visibility map (self-shadowing);
/// - `effect_kind::view_visibility` — says which texel is seen through each texel for a view (masking);
/// - `effect_kind::diffuse_transport` — moves diffuse light between texels (interreflection, subsurface
///   blur), applied in the order listed.
/// Only local terms are evaluated per point; the others act on a whole `surface_map` and are computed once
/// per map, light or view (see `dome_simulator`). An effect not listed in `shading<...>` is not compiled into
/// the configuration: `has_effect_v` says which are, and nothing of an unlisted effect is instantiated.

#include <btfx/core/direction.hpp>
#include <btfx/sim/surface_point.hpp>

#include <Eigen/Core>

#include <algorithm>
#include <cmath>
#include <string>
#include <type_traits>
#include <utility>

BTFX_BEGIN_NAMESPACE
namespace sim {

/// What role an effect plays in the composition (see the file comment).
enum class effect_kind { local_term, light_visibility, view_visibility, diffuse_transport };

/// \brief Runtime knobs of the neighbourhood effects, in texels (a scene may supply its own with
/// `effect_params effect_settings() const`).
struct effect_params {
  double shadow_softness = 0.35;  ///< height excess (texels) over which a shadow or masking edge fades
  index_t march_reach = 24;       ///< texels marched towards the light (shadowing) or the viewer (masking)
  index_t sky_directions = 8;     ///< azimuths of the horizon search for the sky visibility
  index_t sky_reach = 12;         ///< texels searched for the horizon
  index_t bounce_radius = 4;      ///< neighbours within this box radius light a texel (interreflection)
  double bounce_strength = 1.0;   ///< scales the one-bounce light (1 = the approximation as derived)
  double blur_sigma = 1.0;        ///< σ of the subsurface blur of the diffuse term, texels
};

/// What an effect sees at one texel for one light/view pair.
struct shading_context {
  const surface_point& point;
  const Eigen::Vector3d &n, &wi, &wo;  ///< local normal, light and view directions (unit, local frame)
  double n_dot_l, n_dot_v;             ///< both > 0 when an effect is evaluated
};

/// Lambertian diffuse reflection.
struct lambert {
  static constexpr effect_kind kind = effect_kind::local_term;
  static constexpr bool diffuse = true;
  static const char* name() noexcept { return "lambert"; }
  static index_t reach(const effect_params&) noexcept { return 0; }
  static Eigen::Array3d radiance(const shading_context& c) noexcept { return c.point.albedo * c.n_dot_l; }
};

/// Microfacet specular: GGX distribution, Smith height-correlated masking, Schlick Fresnel.
struct ggx_specular {
  static constexpr effect_kind kind = effect_kind::local_term;
  static constexpr bool diffuse = false;
  static const char* name() noexcept { return "ggx_specular"; }
  static index_t reach(const effect_params&) noexcept { return 0; }
  static Eigen::Array3d radiance(const shading_context& c) noexcept {
    // In scalars, as detail::dot3: per texel, light and view, Eigen's 3-vector expressions are calls in the -O1
    // sanitizer build, where they were most of a dome simulation's time.
    const double* wi = c.wi.data();
    const double* wo = c.wo.data();
    const double* n = c.n.data();
    double hx = wi[0] + wo[0], hy = wi[1] + wo[1], hz = wi[2] + wo[2];
    // As Eigen's normalized(): h = 0 (opposite directions, never both above the facet) stays 0.
    if (const double hh = hx * hx + hy * hy + hz * hz; hh > 0) {
      const double len = std::sqrt(hh);
      hx /= len, hy /= len, hz /= len;
    }
    const double a2 = std::max(1e-6, c.point.roughness * c.point.roughness);
    const double nh = std::max(0.0, n[0] * hx + n[1] * hy + n[2] * hz);
    const double vh = std::max(0.0, wo[0] * hx + wo[1] * hy + wo[2] * hz);
    const double den = nh * nh * (a2 - 1) + 1;
    const double d = a2 / (pi * den * den);
    const double gl = c.n_dot_v * std::sqrt(c.n_dot_l * c.n_dot_l * (1 - a2) + a2);
    const double gv = c.n_dot_l * std::sqrt(c.n_dot_v * c.n_dot_v * (1 - a2) + a2);
    const double vis = 0.5 / (gl + gv);   // G / (4 n·l n·v)
    const double m = 1 - vh, m2 = m * m;  // Schlick's (1 − v·h)⁵ by products: std::pow was a quarter of a scan
    const double f = c.point.specular + (1 - c.point.specular) * (m2 * m2 * m);
    return Eigen::Array3d::Constant(pi * d * vis * f * c.n_dot_l);
  }
};

namespace detail {
/// a · b written out: per texel, light and view, where Eigen's expression is a call in the -O1 sanitizer build.
inline double dot3(const Eigen::Vector3d& a, const Eigen::Vector3d& b) noexcept {
  const double *x = a.data(), *y = b.data();
  return x[0] * y[0] + x[1] * y[1] + x[2] * y[2];
}
template <class E, effect_kind K>
inline constexpr bool is_kind_v = E::kind == K;
template <class E, bool Diffuse>
constexpr bool is_term_v() {
  if constexpr (E::kind == effect_kind::local_term) return E::diffuse == Diffuse;
  else return false;
}
/// Sum of the local terms of `Effects` whose `diffuse` flag is `Diffuse`, or of all of them.
template <int Which, class... Effects>  // 0 = specular, 1 = diffuse, 2 = all
Eigen::Array3d local_sum(const shading_context& c) noexcept {
  Eigen::Array3d sum = Eigen::Array3d::Zero();
  auto add = [&](auto tag) {
    using E = typename decltype(tag)::type;
    if constexpr (E::kind == effect_kind::local_term)
      if constexpr (Which == 2 || E::diffuse == (Which == 1)) sum += E::radiance(c);
  };
  (add(std::common_type<Effects>{}), ...);
  return sum;
}
}  // namespace detail

/// \brief The configuration made of the listed effects (a type list); its local terms are summed per point,
/// facets turned away from the light or the view are black.
template <class... Effects>
struct shading {
  static_assert(sizeof...(Effects) > 0, "btfx: shading<> needs at least one effect, e.g. shading<lambert>");
  static_assert(
      ((Effects::kind == effect_kind::local_term) || ...),
      "btfx: shading<...> needs a local reflectance term (lambert or ggx_specular) for the effects to act on");
  static_assert((int(Effects::kind == effect_kind::view_visibility) + ... + 0) <= 1,
                "btfx: shading<...> lists more than one view-visibility (masking) effect");

  /// True when `E` is one of the listed effects.
  template <class E>
  static constexpr bool has = (std::is_same_v<E, Effects> || ...);
  /// Number of listed effects of kind `K`.
  template <effect_kind K>
  static constexpr int count = (int(Effects::kind == K) + ... + 0);
  /// True when every effect is local, so a texel's value needs nothing but the texel.
  static constexpr bool local_only = count<effect_kind::local_term> == int(sizeof...(Effects));

  /// The sum of the local terms at one point (the whole value when `local_only`).
  static Eigen::Array3d eval(const surface_point& p, const Eigen::Vector3d& n, const Eigen::Vector3d& wi,
                             const Eigen::Vector3d& wo) noexcept {
    return eval_part<2>(p, n, wi, wo);
  }
  /// The local terms at one point: 0 = the specular ones, 1 = the diffuse ones, 2 = all.
  template <int Which>
  static Eigen::Array3d eval_part(const surface_point& p, const Eigen::Vector3d& n, const Eigen::Vector3d& wi,
                                  const Eigen::Vector3d& wo) noexcept {
    const double nl = detail::dot3(n, wi), nv = detail::dot3(n, wo);
    if (!(nl > 0) || !(nv > 0) || !(wi.z() > 0)) return Eigen::Array3d::Zero();
    const shading_context c{p, n, wi, wo, nl, nv};
    return detail::local_sum<Which, Effects...>(c);
  }
  /// Texels of neighbourhood the effects read beyond a window (sum of the reaches, so chained effects are exact).
  static index_t halo(const effect_params& ep) noexcept {
    if constexpr (local_only) return 0;
    else return (Effects::reach(ep) + ... + 0) + 1;
  }
  /// "lambert+ggx_specular+…", for messages and reports.
  static std::string names() {
    std::string s;
    ((s += (s.empty() ? "" : "+") + std::string(Effects::name())), ...);
    return s;
  }
};

/// \brief `has_effect_v<Shading, E>`: whether the configuration lists effect `E` (false for anything that is
/// not a `shading<...>`).
template <class Shading, class E>
struct has_effect : std::false_type {};
template <class E, class... Effects>
struct has_effect<shading<Effects...>, E> : std::bool_constant<(std::is_same_v<E, Effects> || ...)> {};
template <class Shading, class E>
inline constexpr bool has_effect_v = has_effect<Shading, E>::value;

using default_shading = shading<lambert, ggx_specular>;

/// The effects a scene calls for: `Scene::effects` when it declares them, else `default_shading`.
template <class Scene, class = void>
struct scene_effects {
  using type = default_shading;
};
template <class Scene>
struct scene_effects<Scene, std::void_t<typename Scene::effects>> {
  using type = typename Scene::effects;
};
template <class Scene>
using scene_effects_t = typename scene_effects<Scene>::type;

namespace detail {
template <class S, class = void>
struct has_effect_settings : std::false_type {};
template <class S>
struct has_effect_settings<S, std::void_t<decltype(effect_params(std::declval<const S&>().effect_settings()))>>
    : std::true_type {};
}  // namespace detail

/// The effect knobs a scene asks for: `scene.effect_settings()` when it has one, else the defaults.
template <class Scene>
effect_params scene_effect_params(const Scene& s) {
  if constexpr (detail::has_effect_settings<Scene>::value) return s.effect_settings();
  else return effect_params{};
}

}  // namespace sim
BTFX_END_NAMESPACE
