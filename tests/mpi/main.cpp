// The test main of the MPI tests: MPI first, then Catch2 (v2) with floating-point traps on, the session of
// tests/catch_session.cpp. Every rank runs every test; ctest starts the program with mpirun -np 1 … 4
// (tests/CMakeLists.txt).
#include "../test_support.hpp"

#include <btfx/mpi/communicator.hpp>

int main(int argc, char* argv[]) {
  btfx::mpi::environment env(argc, argv);
  const int failed = btfx_test::run_catch_session(argc, argv);
  // One rank's failed assertion fails the job, whatever the others saw.
  return int(btfx::mpi::communicator().sum(double(failed)) > 0);
}
