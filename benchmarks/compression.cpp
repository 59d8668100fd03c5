// Compression of a simulated BTF: randomized SVD (streamed from the dome simulator) against exact BDCSVD.
#include <btfx/btfx.hpp>

#include <catch2/catch.hpp>

#include <cstdio>

TEST_CASE("compression of a 64x64 coarse-sampled leather BTF (1875 x 4096)", "[compression]") {
  const btfx::sim::leather scene;
  const auto smp = btfx::angular_sampling::coarse();
  const auto map = btfx::sim::surface_map::of(scene, 0, 0, 64, 64);
  const btfx::sim::dome_simulator<> dome(map, smp);
  Eigen::MatrixXd s(dome.rows(), dome.cols());
  dome.read_columns(0, dome.cols(), s);
  const auto src = btfx::make_matrix_source(s);
  btfx::compression_params p;
  p.components = 16;
  BENCHMARK("exact BDCSVD, k = 16") { return btfx::exact_svd::compress(src, p); };
  for (int q : {0, 1, 2}) {
    p.power_iterations = q;
    BENCHMARK("randomized q = " + std::to_string(q) + ", k = 16, p = 10") { return btfx::randomized_svd::compress(src, p); };
  }
  BENCHMARK("simulate the measurement (dome simulator, all columns)") {
    dome.read_columns(0, dome.cols(), s);
    return s(0, 0);
  };
}
