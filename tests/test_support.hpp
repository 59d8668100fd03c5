#pragma once
// Helpers shared by the tests: floating-point traps and a scoped guard for building NaN/Inf inputs.
#include <cfenv>
#include <string>

namespace btfx_test {

constexpr int trapped = FE_INVALID | FE_DIVBYZERO | FE_OVERFLOW;

inline void enable_fp_traps() {
#if defined(__GLIBC__)
  feenableexcept(trapped);
#endif
}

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

}  // namespace btfx_test
