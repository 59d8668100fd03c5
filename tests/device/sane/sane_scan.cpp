// Scans through the real SANE stack, locally and through saned: the two must agree byte for byte.
#include "sane_support.hpp"

#include <cstdint>

using btfx::sane_scan;
using btfx::sane_value;
using btfx_test::open_test_scanner;
using btfx_test::small_request;

namespace {

struct setting {
  std::string option;
  sane_value value;
};

sane_scan scan_on(const std::string& device, const std::vector<setting>& settings, const btfx::scan_request& r,
                  const std::string& mode, btfx::sane_scanner_params p = {}) {
  btfx::sane_scanner s = open_test_scanner(device, std::move(p));
  s.set("mode", mode);  // first: the mode and depth switch other options on and off
  s.set("depth", r.depth);
  for (const auto& x : settings) s.set(x.option, x.value);
  return s.scan(r, mode);
}

/// Scans on both transports and checks they agree exactly; returns the local scan.
sane_scan scan_both(const std::vector<setting>& settings, const btfx::scan_request& r, const std::string& mode,
                    btfx::sane_scanner_params p = {}) {
  const sane_scan local = scan_on("test:0", settings, r, mode, p);
  const sane_scan net = scan_on("net:127.0.0.1:test:0", settings, r, mode, p);
  CHECK(net.width == local.width);
  CHECK(net.height == local.height);
  CHECK(net.channels == local.channels);
  CHECK(net.depth == local.depth);
  CHECK(net.samples == local.samples);  // byte for byte
  return local;
}

bool all_equal(const sane_scan& s, std::uint16_t v) {
  for (auto x : s.samples)
    if (x != v) return false;
  return !s.samples.empty();
}

}  // namespace

TEST_CASE("gray and colour at 1, 8 and 16 bits, locally and through saned", "[device][sane][scan]") {
  const std::vector<setting> white{{"test-picture", std::string("Solid white")}};
  const std::vector<setting> black{{"test-picture", std::string("Solid black")}};
  for (const std::string mode : {"Gray", "Color"})
    for (int depth : {1, 8, 16}) {
      INFO(mode << " " << depth << " bit");
      const sane_scan w = scan_both(white, small_request(depth), mode);
      CHECK(w.width == 39);  // 20 mm at 50 dpi
      CHECK(w.height == 19);
      CHECK(w.channels == (mode == "Gray" ? 1 : 3));
      CHECK(w.depth == depth);
      // SANE's 1-bit gray sends 1 for black; every other format full scale for white.
      const bool lineart = depth == 1 && mode == "Gray";
      CHECK(all_equal(w, std::uint16_t(lineart ? 0u : (1u << depth) - 1u)));
      const btfx::image<float> img = btfx::to_image(w);
      CHECK(img.planes().minCoeff() == 1.0f);
      const sane_scan b = scan_both(black, small_request(depth), mode);
      CHECK(all_equal(b, lineart ? 1 : 0));
      CHECK(btfx::to_image(b).planes().maxCoeff() == 0.0f);
      scan_both({}, small_request(depth), mode);  // the colour pattern agrees as well
    }
}

TEST_CASE("acquire is a 16-bit colour scan with samples code / 65535", "[device][sane][scan]") {
  btfx::sane_scanner s = open_test_scanner("test:0");
  static_assert(btfx::is_scan_device_v<btfx::sane_scanner>);
  const btfx::image<float> img = s.acquire(small_request(16));
  const sane_scan raw = s.scan(small_request(16), "Color");
  REQUIRE((img.width() == 39 && img.height() == 19 && img.channels() == 3));
  for (btfx::index_t y = 0; y < 19; ++y)
    for (btfx::index_t x = 0; x < 39; ++x)
      for (int c = 0; c < 3; ++c) CHECK(img(x, y, c) == float(double(raw.at(x, y, c)) / 65535.0));
  CHECK_THAT(s.options_json(), Catch::Contains("\"mode\": \"Color\"") && Catch::Contains("\"depth\": 16") &&
                                   Catch::Contains("\"resolution\": 50"));
}

TEST_CASE("three-pass scans equal single-pass ones; through saned a lost pass is an error", "[device][sane][scan]") {
  for (int depth : {8, 16}) {
    const sane_scan single = scan_on("test:0", {}, small_request(depth), "Color");
    for (const std::string order : {"RGB", "GBR", "BRG"}) {
      INFO(depth << " bit, order " << order);
      const std::vector<setting> three{{"three-pass", true}, {"three-pass-order", order}};
      const sane_scan passes = scan_on("test:0", three, small_request(depth), "Color");
      CHECK(passes.samples == single.samples);
      // sane-backends 1.2 through saned delivers only the last two passes: never an image.
      CHECK_THROWS_WITH(scan_on("net:127.0.0.1:test:0", three, small_request(depth), "Color"),
                        Catch::Contains("three-pass scan ended without"));
    }
  }
}

TEST_CASE("a hand scanner (lines = -1) is read until EOF", "[device][sane][scan]") {
  btfx::scan_request whole = small_request(8);
  whole.width_mm = whole.height_mm = 0;  // a hand scanner fixes its own width
  whole.dpi = 25;
  const sane_scan s = scan_both({{"hand-scanner", true}}, whole, "Color");
  CHECK(s.width == 108);  // 11 cm at 25 dpi
  CHECK(s.height > 0);
  btfx::sane_scanner dev = open_test_scanner("test:0");
  dev.set("hand-scanner", true);
  dev.scan(whole, "Gray");
  CHECK_THAT(dev.options_json(), Catch::Contains("\"lines_announced\": -1"));
}

TEST_CASE("line padding (ppl-loss) is skipped using bytes_per_line", "[device][sane][scan]") {
  for (int depth : {8, 16}) {
    const sane_scan padded = scan_both({{"ppl-loss", 5}}, small_request(depth), "Color");
    CHECK(padded.width == 39 - 5);
    CHECK(padded.height == 19);
    btfx::sane_scanner dev = open_test_scanner("test:0");
    dev.set("ppl-loss", 5);
    dev.scan(small_request(depth), "Color");
    // bytes_per_line still holds the lost pixels: the stride is not width × samples.
    CHECK_THAT(dev.options_json(), Catch::Contains("\"bytes_per_line\": " + std::to_string(39 * 3 * depth / 8)));
  }
}

TEST_CASE("read limits, delays and byte order give the same samples", "[device][sane][scan]") {
  const sane_scan plain = scan_on("test:0", {}, small_request(16), "Color");
  // 37-byte reads split samples and lines; the delay makes saned send GOOD with 0 bytes.
  const std::vector<setting> limited{
      {"read-limit", true}, {"read-limit-size", 37}, {"read-delay", true}, {"read-delay-duration", 1000}};
  CHECK(scan_both(limited, small_request(16), "Color").samples == plain.samples);
  const sane_scan swapped = scan_both({{"invert-endianess", true}}, small_request(16), "Color");
  REQUIRE(swapped.samples.size() == plain.samples.size());
  for (size_t i = 0; i < plain.samples.size(); ++i)
    CHECK(swapped.samples[i] == std::uint16_t((plain.samples[i] >> 8) | (plain.samples[i] << 8)));
}

TEST_CASE("fuzzy parameters before sane_start do not change the image", "[device][sane][scan]") {
  const sane_scan plain = scan_on("test:0", {}, small_request(8), "Color");
  const std::vector<setting> fuzzy{{"fuzzy-parameters", true}};
  CHECK(scan_on("test:0", fuzzy, small_request(8), "Color").samples == plain.samples);
  // Through saned the test backend reports 0 lines after the start when the area is not whole millimetres: an
  // error, never an image.
  try {
    const sane_scan net = scan_on("net:127.0.0.1:test:0", fuzzy, small_request(8), "Color");
    CHECK(net.samples == plain.samples);
  } catch (const btfx::error& e) {
    CHECK_THAT(e.what(), Catch::Contains("a frame of 0 lines"));
  }
}

TEST_CASE("a size in mm is not truncated a pixel short by fixed point", "[device][sane][scan]") {
  btfx::scan_request letter_width = small_request(8);
  letter_width.dpi = 100;
  letter_width.width_mm = 215.9;  // 8.5 inch = 850 pixels at 100 dpi
  letter_width.height_mm = 2;
  CHECK(scan_both({}, letter_width, "Gray").width == 850);
  // What a plain SANE_FIX-rounded br-x gives: one pixel short.
  btfx::sane_scanner s = open_test_scanner("test:0");
  s.set("mode", "Gray");
  s.set("resolution", 100.0);
  s.set("tl-x", 0.0);
  s.set("br-x", 215.9);
  CHECK(s.scan().width == 849);
}

/// The scan equals `expected`, or fails with a device error from the test backend's non-blocking bug.
void same_or_nonblocking_error(btfx::sane_scanner& s, const btfx::scan_request& r, const sane_scan& expected) {
  try {
    const sane_scan x = s.scan(r, "Color");
    CHECK(x.samples == expected.samples);
  } catch (const btfx::error& e) {
    CHECK(e.code() == btfx::errc::device);
    CHECK_THAT(e.what(), Catch::Contains("sane_read returned -1 bytes") || Catch::Contains("the frame ended") ||
                             Catch::Contains("status -1, which SANE does not define"));
  }
}

TEST_CASE("non-blocking reads give the blocking image or a device error, never a wrong image", "[device][sane][scan]") {
  const sane_scan plain = scan_on("test:0", {}, small_request(16), "Color");
  btfx::sane_scanner_params nb;
  nb.non_blocking = true;
  // The test backend's non-blocking mode returns GOOD with length -1 when no data is ready (SANE.md pitfall 10)
  // or ends the frame early; through saned that arrives as status -1 or as zero-length reads.
  for (const auto& name : btfx_test::sane_transports())
    for (const bool select : {false, true}) {
      INFO(name << (select ? " with select fd and delay" : ""));
      btfx::sane_scanner s = open_test_scanner(name, nb);
      s.set("mode", "Color");
      s.set("depth", 16);
      s.set("non-blocking", true);
      s.set("select-fd", select);
      s.set("read-delay", select);
      same_or_nonblocking_error(s, small_request(16), plain);
    }
  // A blocking client with the backend's option on: through saned this mostly gives the image, but
  // sane-backends 1.2.1 sometimes answers status -1 (seen under ASan timing); never a wrong image.
  btfx::sane_scanner blocking = open_test_scanner("net:127.0.0.1:test:0", {});
  blocking.set("mode", "Color");
  blocking.set("depth", 16);
  blocking.set("non-blocking", true);
  same_or_nonblocking_error(blocking, small_request(16), plain);
}
