// The test main of btfx_tests and btfx_sane_tests: the Catch2 session of tests/catch_session.cpp.
#include "test_support.hpp"

int main(int argc, char* argv[]) { return btfx_test::run_catch_session(argc, argv); }
