// Extrapolators on a simulated 128x128 sample extrapolated to 512x512 (k = 16): pixel-wise (Eq. 6) at R = 0
// and R = 1, and the texture optimisation (Sec. 4.1: scales 4, 2, 1, R = 8). Figures: docs/performance.md.
#include <btfx/extrap.hpp>
#include <btfx/sim/ground_truth.hpp>
#include <btfx/sim/leather.hpp>

#include <catch2/catch.hpp>

TEST_CASE("extrapolation 128^2 -> 512^2, R = 0, w_s = 0, w_c = 1", "[extrapolation]") {
  btfx::sim::ground_truth_params p;
  p.size = 512;
  p.sample_size = 128;
  p.sample_x = p.sample_y = 192;
  p.compression.components = 16;
  p.compression.power_iterations = 1;
  const auto g = btfx::sim::simulate_ground_truth(btfx::sim::leather{}, p);
  BENCHMARK("pixel_extrapolator<features<surface_descriptor, colour>, default_search>") {
    btfx::pixel_extrapolator<> ex;
    return ex.run(g.sample, g.scans).matches.index[0];
  };
  btfx::extrapolation_params ep;
  ep.features.w_s = 1;
  ep.features.w_c = 10;
  ep.features.radius = 1;
  BENCHMARK("R = 1, w_s = 1, w_c = 10 (126 dimensions), default_search (certified PCA)") {
    btfx::pixel_extrapolator<> ex;
    return ex.run(g.sample, g.scans, ep).matches.index[0];
  };
  BENCHMARK("texture_optimisation_extrapolator (4, 2, 1; R = 8; 3 iterations)") {
    btfx::texture_optimisation_extrapolator<> to;
    return to.run(g.sample, g.scans).btf.eigen_textures()(0, 0);
  };
}
