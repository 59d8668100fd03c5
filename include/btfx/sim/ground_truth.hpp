#pragma once
/// \file
/// \brief `simulate_ground_truth`: the ground-truth setting of Sec. 4.1 for a simulated material — the
/// reference BTF of the whole sample, the BTF of a cut-out (extracted before compression, compressed on its
/// own) and the four constraint images of the whole sample.

#include <btfx/btf/randomized_svd.hpp>
#include <btfx/btf/topview.hpp>
#include <btfx/core/image_set.hpp>
#include <btfx/sim/dome_simulator.hpp>
#include <btfx/sim/footprint.hpp>

BTFX_BEGIN_NAMESPACE
namespace sim {

struct ground_truth_params {
  index_t size = 128;                  ///< the large sample is size × size texels
  index_t sample_size = 48;            ///< the measured cut-out is sample_size² texels
  index_t sample_x = 0, sample_y = 0;  ///< top-left texel of the cut-out in the large sample
  angular_sampling sampling = angular_sampling::coarse();
  compression_params compression;  ///< k and the randomized SVD's knobs
  unsigned threads = 0;
  double topview_theta_deg = 22.0;
  /// 1: a texel is the surface at its centre. s > 1: a texel integrates the sensor footprint of `resample` by s
  /// over an s-times finer rendering (sim/footprint.hpp), like a camera pixel; use the same footprint as the
  /// scans it is compared with (e.g. 4 against 1200 dpi scans resampled to 300). Holds the whole material's
  /// measurement matrix in memory: 8 · 3 · #lights · #views bytes per texel.
  index_t supersampling = 1;
};

template <class Real = float>
struct ground_truth {
  tsvd_btf<Real> reference;  ///< whole material, compressed
  tsvd_btf<Real> sample;     ///< cut-out, compressed on its own
  image_set scans;           ///< topview images of the whole material, uncompressed
  topview_selection topview;
};

/// Selects the effects a scene declares (`Scene::effects`) in `simulate_ground_truth`.
struct scene_shading {};

/// \brief Measures a scene on a virtual dome and "scans" it at the sample's topview directions.
/// \tparam ShadingChoice `scene_shading` (the scene's own effect list) or a `shading<...>`.
/// Both maps carry the halo the effects need, so the cut-out is shaded exactly as inside the whole.
template <class ShadingChoice = scene_shading, class Real = float, class Scene>
ground_truth<Real> simulate_ground_truth(const Scene& scene, const ground_truth_params& p) {
  using Shading =
      std::conditional_t<std::is_same_v<ShadingChoice, scene_shading>, scene_effects_t<Scene>, ShadingChoice>;
  const effect_params ep = scene_effect_params(scene);
  const index_t halo = Shading::halo(ep);
  if (p.size < 1 || p.sample_size < 1 || p.sample_x < 0 || p.sample_y < 0 || p.sample_x + p.sample_size > p.size ||
      p.sample_y + p.sample_size > p.size)
    btfx::detail::fail(errc::invalid_argument, "simulate: the ", p.sample_size, "² cut-out at (", p.sample_x, ", ",
                       p.sample_y, ") must lie inside the ", p.size, "² material");
  if (p.supersampling < 1 || p.supersampling > 16)
    btfx::detail::fail(errc::invalid_argument, "simulate: supersampling ", p.supersampling, " must be in 1 … 16");
  ground_truth<Real> g;
  g.topview = find_topview(p.sampling, p.topview_theta_deg);
  btf_metadata meta;
  meta.measurement_setup = "btfx dome simulator";
  meta.light_source = Scene::name();
  const direction view = p.sampling.views[size_t(g.topview.view)];
  if (p.supersampling > 1) {
    const index_t s = p.supersampling, nl = p.sampling.light_count();
    const Eigen::MatrixXd whole =
        measure_with_footprint<Shading>(scene, 0, 0, p.size, p.size, s, p.sampling, p.threads, ep);
    g.reference = make_tsvd_btf<Real>(randomized_svd::compress(matrix_source(whole), p.compression), p.sampling, p.size,
                                      p.size, 3, meta);
    const Eigen::MatrixXd cut = measure_with_footprint<Shading>(scene, p.sample_x, p.sample_y, p.sample_size,
                                                                p.sample_size, s, p.sampling, p.threads, ep);
    g.sample = make_tsvd_btf<Real>(randomized_svd::compress(matrix_source(cut), p.compression), p.sampling,
                                   p.sample_size, p.sample_size, 3, meta);
    for (size_t o = 0; o < 4; ++o) {  // the topview rows of the uncompressed measurement
      g.scans[o] = image<float>(p.size, p.size, 3);
      for (index_t c = 0; c < 3; ++c)
        g.scans[o].plane(c) =
            whole.row(c + 3 * (g.topview.lights[o] + nl * g.topview.view)).transpose().template cast<float>();
    }
    return g;
  }
  const surface_map whole = surface_map::of(scene, 0, 0, p.size, p.size, p.threads, halo);
  const dome_simulator<Shading> dome(whole, p.sampling, p.threads, ep);
  g.reference = make_tsvd_btf<Real>(randomized_svd::compress(dome, p.compression), p.sampling, p.size, p.size, 3, meta);
  const surface_map cut = surface_map::of(scene, p.sample_x, p.sample_y, p.sample_size, p.sample_size, p.threads, halo);
  const dome_simulator<Shading> cut_dome(cut, p.sampling, p.threads, ep);
  g.sample = make_tsvd_btf<Real>(randomized_svd::compress(cut_dome, p.compression), p.sampling, p.sample_size,
                                 p.sample_size, 3, meta);
  for (size_t o = 0; o < 4; ++o) g.scans[o] = dome.render(p.sampling.lights[size_t(g.topview.lights[o])], view);
  return g;
}

}  // namespace sim
BTFX_END_NAMESPACE
