#pragma once
/// \file
/// \brief Effect `subsurface_blur`: light entering a translucent material leaves it nearby — a Gaussian blur
/// of the diffuse term.

#include <btfx/core/detail/separable_filter.hpp>
#include <btfx/sim/shading.hpp>
#include <btfx/sim/surface_map.hpp>

#include <cmath>

BTFX_BEGIN_NAMESPACE
namespace sim {

/// \brief Subsurface scattering approximated by a normalised Gaussian blur (σ = `blur_sigma` texels) of the
/// diffuse light; the specular term, reflected at the surface, is left sharp. Energy-neutral: the blur keeps
/// the area sum. Applied once per light.
struct subsurface_blur {
  static constexpr effect_kind kind = effect_kind::diffuse_transport;
  static const char* name() noexcept { return "subsurface_blur"; }
  static index_t reach(const effect_params& p) noexcept { return index_t(std::ceil(3 * std::max(0.0, p.blur_sigma))); }

  struct map_state {};
  static map_state prepare(const surface_map&, const effect_params&, unsigned) { return {}; }
  static void transport(const surface_map& m, const map_state&, const effect_params& p,
                        btfx::detail::planar_map& diffuse) {
    btfx::detail::separable_filter(diffuse, m.padded_width(), m.padded_height(),
                                   btfx::detail::gaussian_taps(p.blur_sigma));
  }
};

}  // namespace sim
BTFX_END_NAMESPACE
