#pragma once
// Shared by the SANE tests: they run under with_sane_stack.sh, which provides SANE_CONFIG_DIR with the `test`
// backend (test:0, test:1) and the `net` backend pointing at a private saned (net:127.0.0.1:test:0).
#include <btfx/device/sane_scanner.hpp>

#include <catch2/catch.hpp>

#include <cstdlib>
#include <string>
#include <vector>

namespace btfx_test {

inline void require_sane_stack() {
  if (!std::getenv("BTFX_SANE_STACK"))
    FAIL("run the SANE tests through ctest (tests/device/sane/with_sane_stack.sh provides the SANE stack)");
}

/// The same virtual scanner, directly and through saned.
inline const std::vector<std::string>& sane_transports() {
  static const std::vector<std::string> names{"test:0", "net:127.0.0.1:test:0"};
  return names;
}

/// A small request: 20 × 10 mm at 50 dpi → 39 × 19 pixels.
inline btfx::scan_request small_request(int depth = 8) {
  btfx::scan_request r;
  r.dpi = 50;
  r.depth = depth;
  r.width_mm = 20;
  r.height_mm = 10;
  return r;
}

/// Opens `name` with the test options on and a known picture.
inline btfx::sane_scanner open_test_scanner(const std::string& name, btfx::sane_scanner_params p = {}) {
  require_sane_stack();
  btfx::sane_scanner s(name, std::move(p));
  s.set("enable-test-options", true);
  s.set("test-picture", "Color pattern");
  return s;
}

}  // namespace btfx_test
