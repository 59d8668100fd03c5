#pragma once
/// \file
/// \brief JPEG reading with stb_image (baseline and progressive, 8-bit): samples map linearly v ↔ v / 255,
/// as every integer format in btfx does (so an sRGB JPEG reads as display-encoded values).
///
/// Part of btfx::image_io: needs stb (Debian's compiled libstb).

#if !defined(BTFX_HAS_IMAGE_IO)
#error "btfx/io/jpeg.hpp needs stb: link the CMake target btfx::image_io (it defines BTFX_HAS_IMAGE_IO)"
#endif

#include <btfx/core/image.hpp>
#include <btfx/io/detail/file_bytes.hpp>
#include <btfx/io/detail/quantise.hpp>

#include <stb/stb_image.h>  // declarations only: the implementation is Debian's libstb

#include <climits>
#include <memory>
#include <string>
#include <vector>

BTFX_BEGIN_NAMESPACE
namespace detail {

/// \brief Decodes a JPEG held in `bytes`; `path` names it in errors. Gray stays 1 channel, colour is RGB.
inline image<float> decode_jpeg(const std::vector<unsigned char>& bytes, const std::string& path) {
  if (bytes.size() < 3 || bytes[0] != 0xff || bytes[1] != 0xd8 || bytes[2] != 0xff)
    fail(errc::format, "'", path, "': not a JPEG file (no SOI marker)");
  if (bytes.size() > std::size_t(INT_MAX))
    fail(errc::format, "'", path, "': JPEG of ", bytes.size(), " bytes is larger than stb can read (2 GiB)");
  int w = 0, h = 0, channels = 0;
  if (!stbi_info_from_memory(bytes.data(), int(bytes.size()), &w, &h, &channels))
    fail(errc::format, "'", path, "': cannot read the JPEG header (corrupt file?)");
  if (std::uint64_t(w) * std::uint64_t(h) > (std::uint64_t(1) << 28))
    fail(errc::format, "'", path, "': JPEG header claims a ", w, "x", h,
         " image, more than the 2^28 pixels btfx reads");
  const int want = channels >= 3 ? 3 : 1;
  const std::unique_ptr<stbi_uc, void (*)(void*)> pixels(
      stbi_load_from_memory(bytes.data(), int(bytes.size()), &w, &h, &channels, want), stbi_image_free);
  if (!pixels) {
    const char* reason = stbi_failure_reason();
    fail(errc::format, "'", path, "': cannot decode JPEG: ", reason ? reason : "unknown stb error",
         " (truncated or corrupt file?)");
  }
  const stbi_uc* p = pixels.get();
  return dequantise(
      w, h, want, 255, [p](std::size_t i) { return unsigned(p[i]); }, path);
}

}  // namespace detail

/// \brief Reads a JPEG file: 8-bit samples v become v / 255 (no transfer curve applied; use `srgb_decode`).
/// \throws btfx::error `errc::io` if the file cannot be read, `errc::format` if it is not a decodable JPEG.
inline image<float> read_jpeg(const std::string& path) {
  return detail::decode_jpeg(detail::read_file_bytes(path), path);
}

BTFX_END_NAMESPACE
