// Pixel-wise extrapolation (Eq. 6), R = 0, on a simulated 128x128 sample extrapolated to 512x512 (k = 16).
#include <btfx/btfx.hpp>

#include <catch2/catch.hpp>

TEST_CASE("extrapolation 128^2 -> 512^2, R = 0, w_s = 0, w_c = 1", "[extrapolation]") {
  btfx::sim::ground_truth_params p;
  p.size = 512;
  p.sample_size = 128;
  p.sample_x = p.sample_y = 192;
  p.compression.components = 16;
  p.compression.power_iterations = 1;
  const auto g = btfx::sim::simulate_ground_truth(btfx::sim::leather{}, p);
  BENCHMARK("pixel_extrapolator<features<surface_descriptor, colour>, kd_search>") {
    btfx::pixel_extrapolator<> ex;
    return ex.run(g.sample, g.scans).matches.index[0];
  };
  btfx::extrapolation_params ep;
  ep.features.w_s = 1;
  ep.features.w_c = 10;
  ep.features.radius = 1;
  BENCHMARK("R = 1, w_s = 1, w_c = 10 (126 dimensions), kd_search") {
    btfx::pixel_extrapolator<> ex;
    return ex.run(g.sample, g.scans, ep).matches.index[0];
  };
}
