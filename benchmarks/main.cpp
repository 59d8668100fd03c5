// Benchmark main (Catch2 v2). Run: build/benchmarks/btfx_benchmarks [tag] --benchmark-samples N
#define CATCH_CONFIG_RUNNER
#include <catch2/catch.hpp>

int main(int argc, char* argv[]) { return Catch::Session().run(argc, argv); }
