#pragma once
/// \file
/// \brief Effect `self_shadowing`: height-field visibility of the light (a ray march towards the light).

#include <btfx/core/parallel.hpp>
#include <btfx/sim/detail/height_march.hpp>
#include <btfx/sim/shading.hpp>

#include <algorithm>
#include <vector>

BTFX_BEGIN_NAMESPACE
namespace sim {

/// \brief Self-shadowing: a texel is lit only where the ray towards the light clears the height field.
/// The edge fades over `effect_params::shadow_softness` texels of height, so visibility is in [0, 1] and only
/// ever darkens. Computed once per light direction for a whole map.
struct self_shadowing {
  static constexpr effect_kind kind = effect_kind::light_visibility;
  static const char* name() noexcept { return "self_shadowing"; }
  static index_t reach(const effect_params& p) noexcept { return p.march_reach; }

  /// Multiplies `v` (one entry per padded texel) by the visibility of light `wi`.
  static void visibility(const surface_map& m, const Eigen::Vector3d& wi, const effect_params& p, std::vector<float>& v,
                         unsigned threads) {
    const detail::height_ray ray(wi);
    if (ray.vertical) return;
    const double soft = std::max(1e-6, p.shadow_softness);
    const index_t pw = m.padded_width();
    parallel_for(m.padded_height(), threads, [&](index_t b, index_t e) {
      for (index_t y = b; y < e; ++y)
        for (index_t x = 0; x < pw; ++x) {
          double excess = 0;
          detail::march(m, x, y, ray, p.march_reach,
                        [&](index_t, double ex, double, double) { excess = std::max(excess, ex); });
          v[size_t(x + pw * y)] *= float(std::clamp(1.0 - excess / soft, 0.0, 1.0));
        }
    });
  }
};

}  // namespace sim
BTFX_END_NAMESPACE
