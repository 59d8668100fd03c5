// calib.json: the colour correction `btfx calibrate` writes and `btfx extrapolate --calibration` reads.
#pragma once

#include <btfx/core/json_writer.hpp>
#include <btfx/features/colour_calibration.hpp>
#include <btfx/io/json_reader.hpp>

#include <string>
#include <vector>

namespace cli {

/// The correction as JSON: {"model": ..., "offset": [o_R, o_G, o_B], "multiplier": [...], "gamma": [...]} plus
/// what the fit measured when `cal` is given.
inline std::string calibration_json(const btfx::colour_calibration& cal, const std::string& scan_path) {
  auto v = [](const std::array<double, 3>& a) { return std::vector<double>(a.begin(), a.end()); };
  const auto& k = cal.correction;
  btfx::json_writer j;
  j.begin_object()
      .value("model", "linear = multiplier * max(raw - offset, 0)^gamma (Table 1b)")
      .value("scan", scan_path)
      .values("offset", v(k.offset))
      .values("multiplier", v(k.multiplier))
      .values("gamma", v(k.gamma))
      .values("rms_residual_raw", v(cal.rms_raw))
      .values("max_grey_error_linear", v(cal.max_linear_error));
  j.begin_object("chart")
      .value("centre_x_px", cal.patches.centre_x)
      .value("centre_y_px", cal.patches.centre_y)
      .value("width_px", cal.patches.width)
      .value("height_px", cal.patches.height)
      .value("rotation_deg", cal.patches.rotation_deg)
      .value("upside_down", cal.patches.upside_down)
      .value("samples_per_patch", (long long)cal.patches.samples_per_patch)
      .end();
  j.begin_array("greys");  // black … white, as Table 1a
  for (btfx::index_t s = 0; s < 6; ++s) {
    j.begin_object()
        .value("reflectance", btfx::colour_checker_grey_reflectance[size_t(s)])
        .values("raw", v(cal.patches.grey(s)))
        .values("used", std::vector<bool>{cal.used[0][size_t(s)], cal.used[1][size_t(s)], cal.used[2][size_t(s)]})
        .end();
  }
  j.end().end();
  return j.str();
}

/// Reads offset, multiplier and gamma from a calib.json; a missing or malformed field is an error naming it.
inline btfx::colour_correction read_calibration(const std::string& path) {
  const btfx::json_value doc = btfx::read_json_file(path);
  btfx::colour_correction k;
  auto three = [&](const char* key, std::array<double, 3>& out) {
    const btfx::json_value& a = doc.at(key);
    if (a.size() != 3)
      btfx::fail(btfx::errc::format, path, ": \"", key, "\" must hold 3 numbers (R, G, B), it holds ", a.size());
    for (size_t c = 0; c < 3; ++c) out[c] = a[c].as_number();
  };
  three("offset", k.offset);
  three("multiplier", k.multiplier);
  three("gamma", k.gamma);
  k.check();
  return k;
}

}  // namespace cli
