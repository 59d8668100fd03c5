// The test main: Catch2 v2 with floating-point traps on, so a silent NaN, a division by zero or an
// overflow inside btfx fails the test that caused it (issue: hard cases stay numerically stable).
#define CATCH_CONFIG_RUNNER
#include <catch2/catch.hpp>

#include "test_support.hpp"

int main(int argc, char* argv[]) {
  btfx_test::enable_fp_traps();
  return Catch::Session().run(argc, argv);
}
