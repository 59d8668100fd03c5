// What the registration of four raw 1200 dpi scans costs (features/registration.hpp): leather with every
// scanner effect, calibrated, at 64 and 256 texels (256² and 1024² scan pixels), with and without the second,
// chroma-weighted pass (`registration_params::chroma_knee`; docs/calibration.md#registration has what it buys),
// what computing the surface descriptor's L̃ before downsampling adds (`fine_lightness`), and the same-light pass
// with and without its defocus equalisation.

#include <btfx/device/four_orientation_scan.hpp>
#include <btfx/device/simulated_colour_checker.hpp>
#include <btfx/device/simulated_scanner.hpp>
#include <btfx/features/colour_calibration.hpp>
#include <btfx/features/fine_lightness.hpp>
#include <btfx/features/registration.hpp>
#include <btfx/sim/leather.hpp>

#include <catch2/catch.hpp>

using btfx::index_t;

namespace {
btfx::image_set calibrated_scans(index_t texels) {
  btfx::simulated_scanner_params sp;
  sp.size = texels;
  sp.seed = 3;
  btfx::realistic_scanner<btfx::sim::leather> scanner(btfx::sim::leather{}, sp);
  btfx::scan_request req;
  req.dpi = 1200;
  btfx::image_set raw = btfx::four_orientation_scan(scanner, req, [&](double phi) { scanner.place(phi); }).images;
  const auto cal = btfx::calibrate_colour(btfx::sim::colour_checker_scan({}));
  for (auto& s : raw) cal.correction.apply(s);
  return raw;
}
}  // namespace

TEST_CASE("register_scans: four 1200 dpi scans to 300 dpi", "[registration]") {
  for (index_t texels : {index_t(64), index_t(256)}) {
    const btfx::image_set raw = calibrated_scans(texels);
    const std::string px = std::to_string(4 * texels) + "² px";
    btfx::registration_params one_pass;  // leather has hue: the default registers it on hue alone
    one_pass.chroma_knee = 0;
    BENCHMARK("hue, one pass, " + px) { return btfx::register_scans(raw, 1200, 300, one_pass).factor; };
    BENCHMARK("hue + chroma-weighted pass (default), " + px) { return btfx::register_scans(raw, 1200, 300).factor; };
    const btfx::registration_result reg = btfx::register_scans(raw, 1200, 300);
    const std::vector<double> f{1.0, 1.0, 1.0};
    BENCHMARK("L* before downsampling (fine_lightness), " + px) {
      return btfx::fine_lightness(raw, reg, f)[0].width();
    };
    // The same-light pass after hue (`always`; docs/calibration.md#same-light), with the defocus spot equalised
    // (default) and with the sharpness weight only.
    btfx::registration_params same_light;
    same_light.same_light = btfx::registration_params::same_light_use::always;
    BENCHMARK("hue + same-light, defocus equalised, " + px) {
      return btfx::register_scans(raw, 1200, 300, same_light).factor;
    };
    same_light.equalise_defocus = false;
    BENCHMARK("hue + same-light, sharpness weight only, " + px) {
      return btfx::register_scans(raw, 1200, 300, same_light).factor;
    };
  }
}
