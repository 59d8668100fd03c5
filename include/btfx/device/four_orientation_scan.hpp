#pragma once
/// \file
/// \brief `four_orientation_scan`: the four scans I_{0°}, I_{90°}, I_{180°}, I_{270°} of Sec. 3.2 from any ScanDevice.
///
/// The device does not turn the sample: a callback does (the caller prompts the user for a real scanner; a
/// simulated scanner turns its virtual sample). See docs/concepts.md#scandevice.

#include <btfx/btf/topview.hpp>
#include <btfx/core/image_set.hpp>
#include <btfx/device/scan_device.hpp>

#include <array>
#include <string>
#include <type_traits>
#include <utility>

BTFX_BEGIN_NAMESPACE

/// Optional ScanDevice member `std::string D::options_json() const`: the settings of its last scan, as JSON.
template <class D, class = void>
struct has_options_json : std::false_type {};
template <class D>
struct has_options_json<D, std::void_t<decltype(std::string(std::declval<const D&>().options_json()))>>
    : std::true_type {};

/// Optional ScanDevice member `void D::turn_sample(double orientation_deg)`: a device that can turn its sample.
template <class D, class = void>
struct has_turn_sample : std::false_type {};
template <class D>
struct has_turn_sample<D, std::void_t<decltype(std::declval<D&>().turn_sample(0.0))>> : std::true_type {};

/// What was asked and what the device reported for each scan.
struct four_orientation_record {
  std::string device;                    ///< `name()` of the device
  scan_request request;                  ///< the same for all four scans
  std::array<std::string, 4> options{};  ///< `options_json()` after each scan, or "" when the device has none
};

/// The four scans, in the order 0°, 90°, 180°, 270°, and how they were taken.
struct four_orientation_scans {
  image_set images;
  four_orientation_record record;
};

/// \brief Calls `turn_sample(φ)` then `device.acquire(request)` for φ = 0°, 90°, 180°, 270°.
/// \tparam Device a ScanDevice (docs/concepts.md#scandevice)
/// \param turn_sample `void(double orientation_deg)`: puts the sample at φ before the scan
/// Throws a `btfx::error` when the four images do not share one size and channel count.
template <class Device, class TurnSample>
four_orientation_scans four_orientation_scan(Device& device, const scan_request& request, TurnSample&& turn_sample) {
  BTFX_REQUIRE_SCAN_DEVICE(Device);
  four_orientation_scans out;
  out.record.device = device.name();
  out.record.request = request;
  for (size_t o = 0; o < 4; ++o) {
    turn_sample(scan_orientations_deg[o]);
    out.images[o] = device.acquire(request);
    if constexpr (has_options_json<Device>::value) out.record.options[o] = device.options_json();
  }
  validate_image_set(out.images, "four-orientation scan on '" + out.record.device + "':");
  return out;
}

/// \brief The same with the device's own `turn_sample` (e.g. a simulated scanner).
template <class Device>
four_orientation_scans four_orientation_scan(Device& device, const scan_request& request) {
  static_assert(has_turn_sample<Device>::value,
                "this ScanDevice cannot turn its sample: pass a turn_sample(double orientation_deg) callback");
  return four_orientation_scan(device, request, [&](double phi) { device.turn_sample(phi); });
}

BTFX_END_NAMESPACE
