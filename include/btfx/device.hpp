#pragma once
/// \file
/// \brief Module header `btfx/device`: the ScanDevice concept and the four-orientation acquisition.
///
/// The SANE scanner needs libsane and is not included here: `#include <btfx/device/sane_scanner.hpp>` and link
/// `btfx::sane` (docs/sane.md).
#include <btfx/device/four_orientation_scan.hpp>
#include <btfx/device/scan_device.hpp>
#include <btfx/device/scanner_effects.hpp>
#include <btfx/device/simulated_colour_checker.hpp>
#include <btfx/device/simulated_scanner.hpp>
