// btfx calibrate: the colour correction of Sec. 3.2.1 / Table 1b from a ColorChecker scan; and the simulated
// chart as the scan device `sim:colour_checker` (so `btfx scan --device sim:colour_checker` makes a test chart).
#include "calibration_file.hpp"
#include "cli.hpp"

#include <btfx/device/simulated_colour_checker.hpp>

#include <cstdio>

namespace cli {
namespace {

int calibrate(const std::vector<std::string>& argv) {
  const args a(argv, {"scan", "out", "window"});
  const std::string scan_path = a.required("scan"), out = a.required("out");
  btfx::colour_calibration_params p;
  p.find.window = a.real("window", p.find.window);
  btfx::require_not_an_input(out, {scan_path});
  const btfx::image<float> scan = btfx::read_image(scan_path);
  const btfx::colour_calibration cal = btfx::calibrate_colour(scan, p);
  write_text(out, calibration_json(cal, scan_path));
  const auto& k = cal.correction;
  std::printf("ColorChecker at (%.1f, %.1f) px, %.1f x %.1f px, %.2f deg%s\n", cal.patches.centre_x,
              cal.patches.centre_y, cal.patches.width, cal.patches.height, cal.patches.rotation_deg,
              cal.patches.upside_down ? ", upside down" : "");
  for (size_t c = 0; c < 3; ++c)
    std::printf("%c: o = %.4f, m = %.4f, gamma = %.4f (rms %.2g raw)\n", "RGB"[c], k.offset[c], k.multiplier[c],
                k.gamma[c], cal.rms_raw[c]);
  std::printf("wrote %s\n", out.c_str());
  return 0;
}

// A 20-pixel-per-patch chart at 300 dpi (scaled with the dpi), placed slightly turned and off centre, through the
// default scanner response, sensor noise and 16-bit quantisation.
opened_device open_chart(const std::string& name) {
  if (name != "sim:colour_checker")
    btfx::fail(btfx::errc::invalid_argument, "device '", name, "': the simulated chart is sim:colour_checker");
  opened_device d;
  d.name = name;
  d.acquire = [](const btfx::scan_request& r) {
    btfx::sim::colour_checker_params p;
    const double s = r.dpi / 300.0;
    p.patch_px = std::max<index_t>(4, index_t(std::lround(20 * s)));
    p.gap_px = std::max<index_t>(1, index_t(std::lround(4 * s)));
    p.margin_px = std::max<index_t>(4, index_t(std::lround(24 * s)));
    p.rotation_deg = 1.2;
    p.shift_x_px = 3.5 * s;
    p.shift_y_px = -2.25 * s;
    p.depth = r.depth;
    return btfx::sim::colour_checker_scan(p);
  };
  d.turn_sample = [](double) {};
  d.options_json = [] { return std::string("{\"chart\": \"ColorChecker Classic (simulated)\"}"); };
  return d;
}

const device_registrar chart_registrar{{"sim:colour_checker", &open_chart}};
const command_registrar calibrate_registrar{
    {"calibrate", "--scan CHART.png --out calib.json [--window F]", &calibrate}};

}  // namespace
}  // namespace cli
