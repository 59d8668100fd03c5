#pragma once
/// \file
/// \brief Module header `btfx/device`: the ScanDevice concept.
#include <btfx/device/scan_device.hpp>
