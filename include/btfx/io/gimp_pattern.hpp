#pragma once
/// \file
/// \brief GIMP pattern files (`.pat`, "GPAT"): the texture photographs Debian's gimp-data ships, read as
/// images (docs/formats.md#gimp-patterns), so real materials can serve as a simulated scene's albedo and relief.

#include <btfx/core/image.hpp>
#include <btfx/io/detail/byte_order.hpp>
#include <btfx/io/detail/file_bytes.hpp>
#include <btfx/io/detail/quantise.hpp>
#include <btfx/io/detail/raster_checks.hpp>

#include <string>
#include <vector>

BTFX_BEGIN_NAMESPACE
namespace detail {

/// True when `bytes` start like a GIMP pattern: a big-endian header whose bytes 20–23 are "GPAT".
inline bool is_gimp_pattern(const std::vector<unsigned char>& bytes) noexcept {
  return bytes.size() >= 24 && bytes[20] == 'G' && bytes[21] == 'P' && bytes[22] == 'A' && bytes[23] == 'T';
}

/// \brief Decodes a GIMP pattern held in `bytes`; `path` names it in errors. The header is five big-endian
/// 32-bit words (header size, version 1, width, height, bytes per pixel 1–4), "GPAT" and a name; the raster
/// (8-bit, row 0 on top) follows the header. Samples v become v / 255 (the photograph's display codes).
inline image<float> decode_gimp_pattern(const std::vector<unsigned char>& bytes, const std::string& path) {
  if (!is_gimp_pattern(bytes)) fail(errc::format, "'", path, "': not a GIMP pattern (no \"GPAT\" at byte 20)");
  const std::uint32_t header_size = load_be32(bytes.data()), version = load_be32(bytes.data() + 4);
  const std::uint32_t width = load_be32(bytes.data() + 8), height = load_be32(bytes.data() + 12);
  const std::uint32_t channels = load_be32(bytes.data() + 16);
  if (version != 1) fail(errc::format, "'", path, "': GIMP pattern version ", version, " is not supported (only 1)");
  if (channels < 1 || channels > 4)
    fail(errc::format, "'", path, "': GIMP pattern with ", channels, " bytes per pixel (1 to 4 are defined)");
  if (header_size < 24 || header_size > bytes.size())
    fail(errc::format, "'", path, "': GIMP pattern header size ", header_size, " is outside the file's ", bytes.size(),
         " bytes (corrupt file?)");
  check_raster_size(path, "GIMP pattern", width, height, int(channels), 1, header_size, bytes.size());
  const unsigned char* raster = bytes.data() + header_size;
  return dequantise(
      index_t(width), index_t(height), index_t(channels), 255u, [raster](std::size_t i) { return unsigned(raster[i]); },
      path);
}

}  // namespace detail

/// \brief Reads a GIMP pattern (`.pat`): 1–4 channels (grey, grey + alpha, RGB, RGBA), sample v as v / 255.
/// \throws btfx::error `errc::io` if the file cannot be read, `errc::format` if it is not a valid pattern.
inline image<float> read_gimp_pattern(const std::string& path) {
  return detail::decode_gimp_pattern(detail::read_file_bytes(path), path);
}

BTFX_END_NAMESPACE
