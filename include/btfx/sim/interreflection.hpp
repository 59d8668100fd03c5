#pragma once
/// \file
/// \brief Effect `interreflection`: one diffuse bounce from the neighbours, weighted by how much of the
/// hemisphere they fill (ambient occlusion).

#include <btfx/core/detail/separable_filter.hpp>
#include <btfx/core/parallel.hpp>
#include <btfx/sim/detail/height_march.hpp>
#include <btfx/sim/shading.hpp>

#include <algorithm>
#include <cmath>
#include <vector>

BTFX_BEGIN_NAMESPACE
namespace sim {

/// \brief One-bounce interreflection. The fraction 1 − s of a texel's cosine-weighted hemisphere that sees
/// the surface rather than the sky (s from a horizon search in `sky_directions` azimuths: a sector with
/// horizon elevation β sees the sky with weight cos²β) receives the mean reflected diffuse light of the
/// neighbours within `bounce_radius`; the texel reflects it with its albedo:
/// L_bounce = ρ · (1 − s) · mean_neighbours(L_diffuse) · bounce_strength.
/// The sky visibility is computed once per map, the bounce once per light.
struct interreflection {
  static constexpr effect_kind kind = effect_kind::diffuse_transport;
  static const char* name() noexcept { return "interreflection"; }
  static index_t reach(const effect_params& p) noexcept { return p.bounce_radius + p.sky_reach; }

  /// Sky visibility s per padded texel, in [0, 1].
  struct map_state {
    std::vector<float> sky;
  };
  static map_state prepare(const surface_map& m, const effect_params& p, unsigned threads) {
    map_state st;
    st.sky.assign(size_t(m.padded_texels()), 1.0f);
    const index_t k = std::max<index_t>(1, p.sky_directions), pw = m.padded_width();
    std::vector<detail::height_ray> rays;
    for (index_t a = 0; a < k; ++a) {
      const double phi = 2 * pi * double(a) / double(k);
      rays.emplace_back(Eigen::Vector3d(std::cos(phi), std::sin(phi), 1e-9));  // horizontal: march the whole reach
    }
    parallel_for(m.padded_height(), threads, [&](index_t b, index_t e) {
      for (index_t y = b; y < e; ++y)
        for (index_t x = 0; x < pw; ++x) {
          double sum = 0;
          for (const auto& r : rays) {
            const double tan_beta = detail::horizon_tangent(m, x, y, r, p.sky_reach);
            sum += 1.0 / (1.0 + tan_beta * tan_beta);  // cos²β
          }
          st.sky[size_t(x + pw * y)] = float(sum / double(k));
        }
    });
    return st;
  }

  /// Adds the bounce to `diffuse` (padded texels × 3, the reflected diffuse light of each texel).
  static void transport(const surface_map& m, const map_state& st, const effect_params& p,
                        btfx::detail::planar_map& diffuse) {
    btfx::detail::planar_map gathered = diffuse;
    btfx::detail::separable_filter(gathered, m.padded_width(), m.padded_height(),
                                   btfx::detail::box_taps(p.bounce_radius));
    for (index_t t = 0; t < m.padded_texels(); ++t) {
      const double occluded = (1.0 - double(st.sky[size_t(t)])) * p.bounce_strength;
      const Eigen::Array3d& rho = m.padded_points[size_t(t)].albedo;
      for (index_t c = 0; c < 3; ++c) diffuse(t, c) += float(rho(c) * occluded * double(gathered(t, c)));
    }
  }
};

}  // namespace sim
BTFX_END_NAMESPACE
