// Distributed compression (btfx/mpi): `mpi::randomized_svd` of the compression benchmark's 16 384 × 8 192 matrix
// (k = 100, q = 2, default oversampling) with its texel columns split across the ranks of the job that runs this
// program, one thread per rank. Run it with 1 and 2 ranks side by side (docs/scale-out.md#measured):
//   mpirun -np N build/benchmarks/btfx_mpi_benchmarks --benchmark-samples 3
// BTFX_BENCH_SCALE=s divides both dimensions by s. Only rank 0 reports.
#define CATCH_CONFIG_RUNNER
#include <catch2/catch.hpp>

#include "known_matrix.hpp"

#include <btfx/btf/column_source.hpp>
#include <btfx/mpi/distributed_svd.hpp>

#include <Eigen/Core>

#include <cstdio>
#include <cstdlib>
#include <string>

namespace {
using btfx::index_t;
const btfx::mpi::communicator world;

index_t bench_scale() {
  const char* v = std::getenv("BTFX_BENCH_SCALE");
  return v ? std::max<index_t>(1, std::atoll(v)) : 1;
}
}  // namespace

TEST_CASE("distributed randomized SVD, 16384/s x 8192/s, k = 100, q = 2", "[mpi][compression]") {
  Eigen::setNbThreads(1);
  const index_t s = bench_scale();
  const bench::known_matrix m(16384 / s, 8192 / s, std::min<index_t>(1024, 8192 / s), 2);
  const auto src = btfx::make_matrix_source(m.s);
  btfx::compression_params cp;
  cp.components = 100, cp.power_iterations = 2;
  const btfx::svd_factors f = btfx::mpi::randomized_svd(world, src, cp);
  const btfx::svd_factors one = btfx::randomized_svd::compress(src, cp);
  CHECK((f.sigma - one.sigma).norm() <= 1e-9 * one.sigma(0));
  if (world.rank() == 0)
    std::printf("%d rank(s): sigma_0 %.12f, sigma_99 %.12f, optimal e %.3f %%\n", world.size(), f.sigma(0), f.sigma(99),
                m.optimal_percent(100));
  const std::string name = "mpi::randomized_svd q = 2 on " + std::to_string(world.size()) + " rank(s)";
  BENCHMARK(name.c_str()) { return btfx::mpi::randomized_svd(world, src, cp); };
}

int main(int argc, char* argv[]) {
  btfx::mpi::environment env(argc, argv);
  if (world.rank() != 0) std::freopen("/dev/null", "w", stdout);
  const int failed = Catch::Session().run(argc, argv);
  return int(world.sum(double(failed)) > 0);
}
