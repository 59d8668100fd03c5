// The test main of the MPI tests: MPI first, then Catch2 (v2) with floating-point traps on, as tests/test_main.cpp.
// Every rank runs every test; ctest starts the program with mpirun -np 1 … 4 (tests/CMakeLists.txt).
#define CATCH_CONFIG_RUNNER
#include <catch2/catch.hpp>

#include "../test_support.hpp"

#include <btfx/mpi/communicator.hpp>

int main(int argc, char* argv[]) {
  btfx::mpi::environment env(argc, argv);
  btfx_test::enable_fp_traps();
  const int failed = Catch::Session().run(argc, argv);
  // One rank's failed assertion fails the job, whatever the others saw.
  return int(btfx::mpi::communicator().sum(double(failed)) > 0);
}
