// "sim:NAME" scan devices: the simulated flatbed scanner with every scanner effect, on a built-in material.
#include "cli.hpp"

#include <btfx/device/simulated_scanner.hpp>
#include <btfx/sim/catalogue.hpp>

#include <memory>

namespace cli {
namespace {

/// `sim:NAME` or `sim:NAME:ideal` (no scanner effects: linear, noiseless, exact placement).
opened_device open_sim(const std::string& device) {
  std::string scene = device.substr(4);
  bool ideal = false;
  if (const auto colon = scene.find(':'); colon != std::string::npos) {
    if (scene.substr(colon + 1) != "ideal")
      btfx::fail(btfx::errc::invalid_argument, "device '", device, "': the only variant is sim:NAME:ideal");
    ideal = true;
    scene = scene.substr(0, colon);
  }
  return btfx::sim::visit_scene(scene, 1, [&](const auto& s) {
    using scene_type = std::decay_t<decltype(s)>;
    auto wrap = [&](auto scanner) {
      opened_device d;
      d.name = device;
      d.acquire = [scanner](const btfx::scan_request& r) { return scanner->acquire(r); };
      d.turn_sample = [scanner](double orientation_deg) { scanner->place(orientation_deg); };
      d.options_json = [scanner, ideal] {
        const auto& p = scanner->params();
        btfx::json_writer j;
        j.begin_object()
            .value("material", scene_type::name())
            .value(
                "effects",
                std::string(
                    ideal ? "none (ideal)"
                          : "misplacement, illumination_falloff, defocus, sensor_noise, colour_response, quantisation"))
            .value("rendering_effects", btfx::sim::scene_effects_t<scene_type>::names())
            .value("size_texels", (long long)p.size)
            .value("texel_dpi", p.texel_dpi)
            .value("lamp_theta_deg", p.lamp_theta_deg)
            .value("lamp_phi_glass_deg", btfx::scanner_lamp_phi_deg)
            .value("orientation_deg", scanner->orientation())
            .value("seed", (long long)p.seed)
            .end();
        return j.str();
      };
      return d;
    };
    if (ideal) return wrap(std::make_shared<btfx::simulated_scanner<scene_type>>(s));
    return wrap(std::make_shared<btfx::realistic_scanner<scene_type>>(s));
  });
}

const device_registrar sim_registrar{{"sim:", &open_sim}};

}  // namespace
}  // namespace cli
