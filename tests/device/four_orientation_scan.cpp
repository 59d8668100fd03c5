#include <btfx/device.hpp>

#include <catch2/catch.hpp>

#include <vector>

namespace {

// A device whose image encodes the orientation it was turned to, so the order of the set can be checked.
struct turntable_device {
  double orientation = -1;
  int scans = 0;
  btfx::index_t width = 5;
  void turn_sample(double deg) { orientation = deg; }
  btfx::image<float> acquire(const btfx::scan_request& r) {
    ++scans;
    btfx::image<float> img(width, 3, 3, float(orientation / 360.0));
    img(0, 0, 0) = float(r.dpi / 1000.0);
    return img;
  }
  std::string name() const { return "turntable"; }
  std::string options_json() const { return "{\"orientation\": " + std::to_string(int(orientation)) + "}"; }
};

struct plain_device {
  btfx::image<float> acquire(const btfx::scan_request&) { return btfx::image<float>(2, 2, 3, 0.5f); }
  std::string name() const { return "plain"; }
};

}  // namespace

TEST_CASE("four_orientation_scan turns, scans and records 0, 90, 180, 270", "[device][four_orientation_scan]") {
  static_assert(btfx::is_scan_device_v<turntable_device> && btfx::has_turn_sample<turntable_device>::value);
  static_assert(!btfx::has_turn_sample<plain_device>::value && !btfx::has_options_json<plain_device>::value);
  turntable_device d;
  btfx::scan_request r;
  r.dpi = 300;
  const auto set = btfx::four_orientation_scan(d, r);
  CHECK(d.scans == 4);
  for (int o = 0; o < 4; ++o) {
    CHECK(set.images[size_t(o)](2, 2, 1) == Approx(o * 90 / 360.0));
    CHECK(set.images[size_t(o)](0, 0, 0) == Approx(0.3));
    CHECK(set.record.options[size_t(o)] == "{\"orientation\": " + std::to_string(o * 90) + "}");
  }
  CHECK(set.record.device == "turntable");
  CHECK(set.record.request.dpi == 300);
}

TEST_CASE("four_orientation_scan with a callback; mismatched scans are an error", "[device][four_orientation_scan]") {
  plain_device p;
  std::vector<double> asked;
  const auto set = btfx::four_orientation_scan(p, {}, [&](double deg) { asked.push_back(deg); });
  CHECK(asked == std::vector<double>{0, 90, 180, 270});
  CHECK(set.record.options[0].empty());
  turntable_device d;
  CHECK_THROWS_WITH(btfx::four_orientation_scan(d, {},
                                                [&](double deg) {
                                                  d.turn_sample(deg);
                                                  d.width = deg > 100 ? 6 : 5;  // the user moved the scan area
                                                }),
                    Catch::Contains("turntable") && Catch::Contains("one grid"));
}
