#pragma once
/// \file
/// \brief Effect `masking`: height-field visibility of the view — an occluded texel shows its occluder.

#include <btfx/core/parallel.hpp>
#include <btfx/sim/detail/height_march.hpp>
#include <btfx/sim/shading.hpp>

#include <cmath>
#include <cstdint>
#include <vector>

BTFX_BEGIN_NAMESPACE
namespace sim {

/// \brief Masking: where the line of sight from a texel towards the viewer is blocked, the camera sees the
/// blocking surface instead (the occluder nearest the viewer), which gives the parallax of relief at
/// oblique views. Computed once per view direction for a whole map.
struct masking {
  static constexpr effect_kind kind = effect_kind::view_visibility;
  static const char* name() noexcept { return "masking"; }
  static index_t reach(const effect_params& p) noexcept { return p.march_reach; }

  /// Sets `seen[p]` (padded texel p) to the padded texel seen through p from direction `wo`.
  static void seen(const surface_map& m, const Eigen::Vector3d& wo, const effect_params& p,
                   std::vector<std::int32_t>& seen, unsigned threads) {
    const detail::height_ray ray(wo);
    const index_t pw = m.padded_width(), ph = m.padded_height();
    parallel_for(ph, threads, [&](index_t b, index_t e) {
      for (index_t y = b; y < e; ++y)
        for (index_t x = 0; x < pw; ++x) {
          index_t sx = x, sy = y;
          detail::march(m, x, y, ray, p.march_reach, [&](index_t, double ex, double px, double py) {
            if (ex > 0) {  // the last blocker along the ray is the first surface the viewer's ray meets
              sx = std::clamp<index_t>(index_t(std::lround(px)), 0, pw - 1);
              sy = std::clamp<index_t>(index_t(std::lround(py)), 0, ph - 1);
            }
          });
          seen[size_t(x + pw * y)] = std::int32_t(sx + pw * sy);
        }
    });
  }
};

}  // namespace sim
BTFX_END_NAMESPACE
