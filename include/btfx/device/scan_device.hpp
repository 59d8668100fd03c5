#pragma once
/// \file
/// \brief The ScanDevice concept: something that acquires an image of what lies on its glass.
///
/// Turning the sample between the four scans is not the device's job: the four-orientation acquisition
/// is a workflow over any ScanDevice (docs/concepts.md#scandevice).

#include <btfx/core/image.hpp>

#include <string>
#include <type_traits>
#include <utility>

BTFX_BEGIN_NAMESPACE

/// What to scan: resolution, bit depth and the area of the glass, in millimetres from its origin.
struct scan_request {
  double dpi = 1200;                                       ///< the paper scanned at 1200 dpi
  int depth = 16;                                          ///< bits per channel; the paper used 16
  double x_mm = 0, y_mm = 0, width_mm = 0, height_mm = 0;  ///< 0 × 0 = the whole glass
};

namespace detail {
template <class D, class = void>
struct has_scan_acquire : std::false_type {};
template <class D>
struct has_scan_acquire<
    D, std::void_t<decltype(image<float>(std::declval<D&>().acquire(std::declval<const scan_request&>())))>>
    : std::true_type {};
template <class D, class = void>
struct has_scan_name : std::false_type {};
template <class D>
struct has_scan_name<D, std::void_t<decltype(std::string(std::declval<const D&>().name()))>> : std::true_type {};
}  // namespace detail

/// \brief Requirements of a ScanDevice `D`:
/// - `image<float> D::acquire(const scan_request&)` — a raw RGB scan, samples in [0, 1] (16-bit codes / 65535),
///   image row 0 the first line the sensor read;
/// - `std::string D::name() const` — for messages.
template <class D, class = void>
struct is_scan_device : std::false_type {};
template <class D>
struct is_scan_device<
    D, std::void_t<decltype(image<float>(std::declval<D&>().acquire(std::declval<const scan_request&>()))),
                   decltype(std::string(std::declval<const D&>().name()))>> : std::true_type {};
template <class D>
inline constexpr bool is_scan_device_v = is_scan_device<D>::value;
#ifdef __cpp_concepts
template <class D>
concept scan_device = is_scan_device_v<D>;
#endif

/// The messages of `BTFX_REQUIRE_SCAN_DEVICE`, one per missing member (docs/concepts.md#scandevice).
#define BTFX_SCAN_DEVICE_NEEDS_ACQUIRE                                                       \
  "btfx: not a ScanDevice: it needs the member `image<float> acquire(const scan_request&)` " \
  "(docs/concepts.md#scandevice)"
#define BTFX_SCAN_DEVICE_NEEDS_NAME \
  "btfx: not a ScanDevice: it needs the member `std::string name() const` (docs/concepts.md#scandevice)"

/// \brief `BTFX_REQUIRE_SCAN_DEVICE(D);` in a host template: one `static_assert` per ScanDevice member, whose
/// message names the member `D` lacks.
#define BTFX_REQUIRE_SCAN_DEVICE(D)                                                          \
  static_assert(::btfx::detail::has_scan_acquire<D>::value, BTFX_SCAN_DEVICE_NEEDS_ACQUIRE); \
  static_assert(::btfx::detail::has_scan_name<D>::value, BTFX_SCAN_DEVICE_NEEDS_NAME)

BTFX_END_NAMESPACE
