// sane_scanner against the real SANE stack: discovery, the library reference count, opening, typed options.
#include "sane_support.hpp"

#include <algorithm>

using btfx::sane_value;
using btfx_test::open_test_scanner;
using btfx_test::require_sane_stack;

namespace {
bool listed(const std::vector<btfx::sane_device_info>& ds, const std::string& name) {
  return std::any_of(ds.begin(), ds.end(), [&](const auto& d) { return d.name == name; });
}
}  // namespace

TEST_CASE("discovery lists the local and the network test devices", "[device][sane]") {
  require_sane_stack();
  const auto all = btfx::sane_devices();
  CHECK(listed(all, "test:0"));
  CHECK(listed(all, "test:1"));
  CHECK(listed(all, "net:127.0.0.1:test:0"));
  const auto local = btfx::sane_devices(true);
  CHECK(listed(local, "test:0"));
  CHECK_FALSE(listed(local, "net:127.0.0.1:test:0"));
  CHECK(btfx::detail::sane_library::references() == 0);
}

TEST_CASE("sane_init / sane_exit are reference-counted across scanners", "[device][sane]") {
  require_sane_stack();
  REQUIRE(btfx::detail::sane_library::references() == 0);
  for (int round = 0; round < 2; ++round) {  // the library comes back after a full sane_exit
    btfx::sane_scanner a("test:0");
    CHECK(btfx::detail::sane_library::references() == 1);
    {
      btfx::sane_scanner b("test:1");
      CHECK(btfx::detail::sane_library::references() == 2);
      btfx::sane_scanner moved = std::move(b);
      CHECK(btfx::detail::sane_library::references() == 2);
    }
    CHECK(btfx::detail::sane_library::references() == 1);
    CHECK(a.name() == "test:0");
  }
  CHECK(btfx::detail::sane_library::references() == 0);
}

TEST_CASE("a missing or busy device is a device error that says what to try", "[device][sane]") {
  require_sane_stack();
  for (const std::string name : {"test:7", "net:127.0.0.1:test:7"}) {
    try {
      btfx::sane_scanner s(name);
      FAIL("opened " << name);
    } catch (const btfx::error& e) {
      CHECK(e.code() == btfx::errc::device);
      CHECK_THAT(e.what(), Catch::Contains("'" + name + "'") && Catch::Contains("scanimage -L"));
    }
  }
  for (const auto& name : btfx_test::sane_transports()) {
    btfx::sane_scanner first(name);
    try {
      btfx::sane_scanner second(name);
      FAIL("opened " << name << " twice");
    } catch (const btfx::error& e) {
      CHECK(e.code() == btfx::errc::device);
      CHECK_THAT(e.what(), Catch::Contains("SANE_STATUS_DEVICE_BUSY") && Catch::Contains("busy"));
    }
  }
  CHECK(btfx::detail::sane_library::references() == 0);
}

TEST_CASE("options are read and written on their descriptor type", "[device][sane][options]") {
  for (const auto& name : btfx_test::sane_transports()) {
    INFO(name);
    btfx::sane_scanner s = open_test_scanner(name);
    // INT, FIXED, BOOL, STRING
    CHECK(std::get<int>(s.get("int")) == 42);
    CHECK(std::get<int>(s.set("int", 7)) == 7);
    CHECK(std::get<int>(s.get("int")) == 7);
    CHECK(std::get<int>(s.set("int", 9.0)) == 9);  // a number to an INT option
    CHECK(std::get<double>(s.set("fixed", 1.5)) == 1.5);
    CHECK(std::get<double>(s.set("fixed", 3)) == 3.0);  // an int to a FIXED option
    CHECK(std::get<bool>(s.set("bool-soft-select-soft-detect", true)));
    CHECK(std::get<bool>(s.get("bool-soft-select-soft-detect")));
    CHECK(std::get<std::string>(s.set("string", "short")) == "short");
    CHECK(std::get<std::string>(s.get("string")) == "short");
    CHECK(std::get<std::string>(s.set("string-constraint-string-list", "Second entry")) == "Second entry");
    // The resolution is FIXED on this backend, INT on many others: a double works for both.
    CHECK(std::get<double>(s.set("resolution", 75.0)) == 75.0);
    // INEXACT: the device changes the value and the client reads it back.
    const sane_value took = s.set("int-inexact", 5);
    CHECK(took == s.get("int-inexact"));
    CHECK(std::get<int>(took) != 5);
    // Wrong type, unknown value, unknown option, read-only and inactive options.
    CHECK_THROWS_WITH(s.set("int", "seven"), Catch::Contains("takes an integer"));
    CHECK_THROWS_WITH(s.set("mode", true), Catch::Contains("takes a string"));
    CHECK_THROWS_WITH(s.set("mode", "Sepia"), Catch::Contains("Gray|Color"));
    CHECK_THROWS_WITH(s.set("no-such-option", 1), Catch::Contains("has no option 'no-such-option'"));
    CHECK_THROWS_WITH(s.set("bool-soft-detect", true), Catch::Contains("cannot be set"));
    CHECK_THROWS_WITH(s.set("string", std::string(4096, 'x')), Catch::Contains("holds at most"));
    // RELOAD_OPTIONS: three-pass is inactive in Gray and becomes active in Color; through net this only works
    // because the descriptors are re-read.
    s.set("mode", "Gray");
    CHECK_THROWS_WITH(s.set("three-pass", true), Catch::Contains("inactive"));
    s.set("mode", "Color");
    CHECK(std::get<bool>(s.set("three-pass", true)));
    CHECK(std::get<std::string>(s.set("three-pass-order", "BRG")) == "BRG");
    s.set("three-pass", false);
    // The device still scans after all those errors.
    CHECK(s.scan(btfx_test::small_request(), "Gray").width == 39);
  }
}
