// Catch2 (v2)'s implementation, compiled once for the test programs (the MPI tests too): the first and only
// include of catch.hpp with CATCH_CONFIG_RUNNER. Floating-point traps are on, so a silent NaN, a division by zero
// or an overflow inside btfx fails the test that caused it (issue: hard cases stay numerically stable).
#define CATCH_CONFIG_RUNNER
#include <catch2/catch.hpp>

#include "test_support.hpp"

int btfx_test::run_catch_session(int argc, char* argv[]) {
  enable_fp_traps();
  return Catch::Session().run(argc, argv);
}
