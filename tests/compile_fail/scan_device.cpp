// Must not compile: the device lacks name(); the static_assert names the missing member.
#include <btfx/device/four_orientation_scan.hpp>

struct anonymous_scanner {
  btfx::image<float> acquire(const btfx::scan_request&) { return btfx::image<float>(1, 1, 3); }
};

int main() {
  anonymous_scanner s;
  (void)btfx::four_orientation_scan(s, {}, [](double) {});
}
