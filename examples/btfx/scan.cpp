// btfx scan / scan-set: acquire one scan, or the four orientations the extrapolation needs, from a scan device.
#include "cli.hpp"

#include <btfx/device/four_orientation_scan.hpp>

#include <cstdio>
#include <iostream>

namespace cli {
namespace {

const std::vector<std::string> scan_options{"device", "orientation", "dpi", "depth", "area", "out"};

// `--area X,Y,W,H` in mm from the glass origin; default the whole glass.
btfx::scan_request request_from(const args& a) {
  btfx::scan_request r;
  r.dpi = double(a.integer("dpi", 1200, 1, 100000));
  r.depth = int(a.integer("depth", 16, 1, 16));
  if (a.has("area")) {
    std::vector<double> v;
    std::string s = a.get("area", ""), part;
    for (size_t i = 0; i <= s.size(); ++i) {
      if (i == s.size() || s[i] == ',') {
        v.push_back(args::parse_real(part, "--area"));
        part.clear();
      } else {
        part += s[i];
      }
    }
    if (v.size() != 4 || v[2] <= 0 || v[3] <= 0)
      btfx::fail(btfx::errc::invalid_argument, "--area must be X,Y,W,H in mm with W, H > 0, got '", s, "'");
    r.x_mm = v[0];
    r.y_mm = v[1];
    r.width_mm = v[2];
    r.height_mm = v[3];
  }
  return r;
}

// The type-erased CLI device as a ScanDevice for four_orientation_scan.
struct cli_scan_device {
  opened_device& d;
  btfx::image<float> acquire(const btfx::scan_request& r) { return d.acquire(r); }
  std::string name() const { return d.name; }
  std::string options_json() const { return d.options_json ? d.options_json() : std::string("{}"); }
};

void place_sample(opened_device& d, double deg) {
  if (d.turn_sample) {
    d.turn_sample(deg);
    return;
  }
  std::printf("turn the sample to %.0f deg on the glass of %s, then press Enter\n", deg, d.name.c_str());
  std::fflush(stdout);
  std::string line;
  if (!std::getline(std::cin, line))
    btfx::fail(btfx::errc::device, "stdin closed while waiting for the sample to be turned to ", deg, " deg");
}

int scan(const std::vector<std::string>& argv) {
  const args a(argv, scan_options);
  const std::string out = a.required("out");
  const long long o = a.integer("orientation", 0, 0, 270);
  if (o % 90 != 0) btfx::fail(btfx::errc::invalid_argument, "--orientation must be 0, 90, 180 or 270, got ", o);
  const btfx::scan_request r = request_from(a);
  opened_device d = open_device(a.required("device"));
  if (d.turn_sample) d.turn_sample(double(o));
  const btfx::image<float> img = d.acquire(r);
  btfx::write_image(img, out);
  std::printf("scanned %s at %lld deg, %.0f dpi: %lldx%lld, wrote %s\n", d.name.c_str(), o, r.dpi,
              (long long)img.width(), (long long)img.height(), out.c_str());
  return 0;
}

int scan_set(const std::vector<std::string>& argv) {
  const args a(argv, {"device", "dpi", "depth", "area", "out"});
  const std::string dir = a.required("out");
  const btfx::scan_request r = request_from(a);
  opened_device d = open_device(a.required("device"));
  cli_scan_device dev{d};
  const auto set = btfx::four_orientation_scan(dev, r, [&](double deg) { place_sample(d, deg); });
  make_folder(dir);
  std::string json = "{\n  \"device\": " + btfx::json_writer::quoted(d.name) +
                     ",\n  \"request\": {\"dpi\": " + std::to_string(r.dpi) +
                     ", \"depth\": " + std::to_string(r.depth) + ", \"area_mm\": [" + std::to_string(r.x_mm) + ", " +
                     std::to_string(r.y_mm) + ", " + std::to_string(r.width_mm) + ", " + std::to_string(r.height_mm) +
                     "]},\n  \"scans\": [";
  for (size_t o = 0; o < 4; ++o) {
    char name[32];
    std::snprintf(name, sizeof name, "scan_%03d.png", int(btfx::scan_orientations_deg[o]));
    btfx::write_image(set.images[o], dir + "/" + name);
    json += std::string(o ? "," : "") +
            "\n    {\"orientation_deg\": " + std::to_string(int(btfx::scan_orientations_deg[o])) +
            ", \"file\": " + btfx::json_writer::quoted(name) + ", \"options\": " + set.record.options[o] + "}";
  }
  json += "\n  ]\n}\n";
  write_text(dir + "/scan_set.json", json);
  std::printf(
      "scanned %s four times at %.0f dpi: %lldx%lld, wrote %s/{scan_000,scan_090,scan_180,scan_270}.png and "
      "scan_set.json\n",
      d.name.c_str(), r.dpi, (long long)set.images[0].width(), (long long)set.images[0].height(), dir.c_str());
  return 0;
}

const command_registrar scan_registrar{
    {"scan", "--device NAME [--orientation 0|90|180|270] [--dpi N] [--depth 8|16] [--area X,Y,W,H] --out FILE.png",
     &scan}};
const command_registrar scan_set_registrar{
    {"scan-set", "--device NAME [--dpi N] [--depth 8|16] [--area X,Y,W,H] --out DIR", &scan_set}};

}  // namespace
}  // namespace cli
