// Every status sane_read can return is a device error naming the device and what to do; the device scans again.
#include "sane_support.hpp"

#include <memory>
#include <utility>

using btfx_test::open_test_scanner;
using btfx_test::small_request;

TEST_CASE("injected read errors map to device errors and leave the device usable", "[device][sane][errors]") {
  const std::vector<std::pair<std::string, std::string>> statuses{
      {"SANE_STATUS_UNSUPPORTED", "does not support"},
      {"SANE_STATUS_CANCELLED", "cancelled"},
      {"SANE_STATUS_DEVICE_BUSY", "busy"},
      {"SANE_STATUS_INVAL", "rejected"},
      {"SANE_STATUS_JAMMED", "clear the paper path"},
      {"SANE_STATUS_NO_DOCS", "no document in the feeder"},
      {"SANE_STATUS_COVER_OPEN", "close it"},
      {"SANE_STATUS_IO_ERROR", "saned runs"},
      {"SANE_STATUS_NO_MEM", "lower resolution"},
      {"SANE_STATUS_ACCESS_DENIED", "permissions"},
      {"SANE_STATUS_EOF", "the frame ended after 0 of"}};  // EOF at once: a short frame, not an empty image
  for (const auto& name : btfx_test::sane_transports()) {
    const bool net = name.rfind("net:", 0) == 0;
    auto local = std::make_unique<btfx::sane_scanner>(open_test_scanner(name));
    for (const auto& [status, advice] : statuses) {
      INFO(name << " " << status);
      // Through saned a handle whose read failed is finished (docs/sane.md): a new one for every status.
      if (net) {
        local.reset();
        local = std::make_unique<btfx::sane_scanner>(open_test_scanner(name));
      }
      btfx::sane_scanner& s = *local;
      s.set("read-return-value", status);
      try {
        s.scan(small_request(), "Color");
        FAIL("scanned despite " << status);
      } catch (const btfx::error& e) {
        CHECK(e.code() == btfx::errc::device);
        CHECK_THAT(e.what(), Catch::Contains("'" + name + "'") && Catch::Contains(advice));
        if (status != "SANE_STATUS_EOF") CHECK_THAT(e.what(), Catch::Contains(status));
      }
      if (net) {
        CHECK_THROWS_WITH(s.set("read-return-value", "Default"), Catch::Contains("open the device again"));
        local.reset();
        local = std::make_unique<btfx::sane_scanner>(open_test_scanner(name));
      } else {
        s.set("read-return-value", "Default");  // the same handle scans again
      }
      CHECK(local->scan(small_request(), "Color").height == 19);
    }
  }
}

TEST_CASE("cancel ends a scan with a device error; the next scan works", "[device][sane][errors]") {
  for (const auto& name : btfx_test::sane_transports()) {
    INFO(name);
    btfx::sane_scanner* self = nullptr;
    int calls = 0;
    btfx::sane_scanner_params p;
    p.progress = [&](long long read, long long expected) {
      CHECK(read <= expected);
      if (++calls == 1) self->cancel();
    };
    btfx::sane_scanner s = open_test_scanner(name, p);
    self = &s;
    s.set("read-limit", true);  // several chunks, so there is a read after the cancel
    s.set("read-limit-size", 64);
    CHECK_THROWS_WITH(s.scan(small_request(), "Color"), Catch::Contains("SANE_STATUS_CANCELLED"));
    calls = 10;  // no more cancelling
    if (name.rfind("net:", 0) == 0) {
      CHECK_THROWS_WITH(s.scan(small_request(), "Color"), Catch::Contains("open the device again"));
      continue;  // the next iteration's handle is new (the test below scans after a net cancel)
    }
    CHECK(s.scan(small_request(), "Color").width == 39);
  }
}

TEST_CASE("the document feeder runs empty: no documents, with advice", "[device][sane][errors]") {
  btfx::sane_scanner s = open_test_scanner("test:0");
  s.set("source", "Automatic Document Feeder");
  bool empty = false;
  for (int page = 0; page < 12 && !empty; ++page) {
    try {
      s.scan(small_request(), "Gray");
    } catch (const btfx::error& e) {
      CHECK(page == 10);  // the test backend's feeder holds 10 pages
      CHECK_THAT(e.what(), Catch::Contains("SANE_STATUS_NO_DOCS") && Catch::Contains("flatbed"));
      empty = true;
    }
  }
  CHECK(empty);
  s.set("source", "Flatbed");
  CHECK(s.scan(small_request(), "Gray").height == 19);
}

TEST_CASE("bad requests are invalid arguments, before anything is sent", "[device][sane][errors]") {
  btfx::sane_scanner s = open_test_scanner("test:0");
  btfx::scan_request r = small_request();
  r.dpi = 0;
  CHECK_THROWS_WITH(s.scan(r, "Color"), Catch::Contains("dpi"));
  r = small_request();
  r.height_mm = 0;
  CHECK_THROWS_WITH(s.scan(r, "Color"), Catch::Contains("empty"));
  r = small_request();
  r.depth = 12;
  CHECK_THROWS(s.scan(r, "Color"));  // the device offers 1|8|16
  CHECK(s.scan(small_request(), "Color").width == 39);
}
