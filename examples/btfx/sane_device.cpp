// The SANE device opener: any device name no other prefix claims ("test:0", "net:host:epson2:libusb:001:004").
// Compiled only when btfx::sane exists (examples/CMakeLists.txt).
#include "cli.hpp"

#include <btfx/device/sane_scanner.hpp>

#include <memory>

namespace cli {
namespace {

opened_device open_sane(const std::string& name) {
  auto scanner = std::make_shared<btfx::sane_scanner>(name);
  opened_device d;
  d.name = name;
  d.acquire = [scanner](const btfx::scan_request& r) { return scanner->acquire(r); };
  d.options_json = [scanner] { return scanner->options_json(); };
  return d;  // no turn_sample: the user turns the sample on the glass
}

const device_registrar sane_registrar{{"", &open_sane}};

}  // namespace
}  // namespace cli
