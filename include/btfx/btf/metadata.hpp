#pragma once
/// \file
/// \brief `btf_metadata`: the descriptive header fields of a Bonn `.btf` file (FORMATS.md).

#include <btfx/core/config.hpp>

#include <array>
#include <string>
#include <vector>

BTFX_BEGIN_NAMESPACE

/// Header fields that describe a measurement but do not change how values are computed.
struct btf_metadata {
  std::string measurement_setup, image_sensor, light_source;  ///< char[80] each in the file
  float ppmm = 0.f;                                           ///< texels per millimetre (0 = unknown)
  std::array<float, 3> rgb_scale{1.f, 1.f, 1.f};
  bool cosine_included = true;  ///< cos θ_l already multiplied in
  std::string xml;
  std::vector<std::string> channel_names{"R", "G", "B"};
  std::vector<std::array<float, 9>> rotations;  ///< per-view 3×3 rotations (signatures ending in R)
  bool dynamic_range_log = false;               ///< FMF12 flag: stored values are log(x + 1e-5)
  index_t height_map_width = 0, height_map_height = 0;
  std::vector<float> height_map;  ///< FMF12 header block, f16 in the file
};

BTFX_END_NAMESPACE
