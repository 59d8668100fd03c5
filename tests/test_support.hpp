#pragma once
// Helpers shared by the tests: floating-point traps and a scoped guard for building NaN/Inf inputs.
#include <cfenv>
#include <filesystem>
#include <string>
#include <vector>

namespace btfx_test {

constexpr int trapped = FE_INVALID | FE_DIVBYZERO | FE_OVERFLOW;

inline void enable_fp_traps() {
#if defined(__GLIBC__)
  feenableexcept(trapped);
#endif
}

/// Runs the Catch2 session with floating-point traps on (tests/catch_session.cpp, compiled once for every test
/// program); each program's main calls it.
int run_catch_session(int argc, char* argv[]);

/// Turns the traps off while a test constructs NaN/Inf inputs on purpose; restores them on scope exit.
class fp_traps_off {
 public:
  fp_traps_off() {
#if defined(__GLIBC__)
    saved_ = fedisableexcept(trapped);
#endif
  }
  ~fp_traps_off() {
#if defined(__GLIBC__)
    feclearexcept(FE_ALL_EXCEPT);
    feenableexcept(saved_);
#endif
  }
  fp_traps_off(const fp_traps_off&) = delete;
  fp_traps_off& operator=(const fp_traps_off&) = delete;

 private:
  int saved_ = 0;
};

/// A path in the test data folder (the working directory of the test run).
inline std::string data_path(const std::string& name) { return std::string(BTFX_TEST_DATA_DIR) + "/" + name; }

/// Files in the test data folder whose name starts with `prefix` and that look like atomic_file temporaries.
inline std::vector<std::string> temporaries(const std::string& prefix) {
  std::vector<std::string> found;
  for (const auto& entry : std::filesystem::directory_iterator(data_path("")))
    if (const std::string name = entry.path().filename().string();
        name.rfind(prefix, 0) == 0 && name.find(".tmp-") != std::string::npos)
      found.push_back(name);
  return found;
}

}  // namespace btfx_test
