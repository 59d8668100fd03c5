#pragma once
/// \file
/// \brief Size and shape checks shared by the image codecs: headers are validated against the real file
/// size before anything is allocated, and writers reject images their format cannot hold.

#include <btfx/core/image.hpp>

#include <cstdint>
#include <initializer_list>
#include <string>

BTFX_BEGIN_NAMESPACE
namespace detail {

/// Largest width or height a header may claim (PNG's own limit); keeps the size arithmetic below from overflowing.
inline constexpr std::uint64_t max_image_dimension = (std::uint64_t(1) << 31) - 1;

/// \brief Throws `errc::format` naming `path` unless 1 ≤ width, height ≤ `max_image_dimension`.
inline void require_dimensions(const std::string& path, const char* format, std::uint64_t width, std::uint64_t height) {
  if (width == 0 || height == 0)
    fail(errc::format, "'", path, "': ", format, " header claims a ", width, "x", height,
         " image; width and height must be at least 1 (corrupt file?)");
  if (width > max_image_dimension || height > max_image_dimension)
    fail(errc::format, "'", path, "': ", format, " header claims a ", width, "x", height, " image; more than ",
         max_image_dimension, " pixels across is not supported (corrupt file?)");
}

/// \brief Checks the dimensions and that width·height·channels samples of `sample_bytes` each fit in the
/// `file_size − offset` bytes after the header; throws `errc::format` (truncated or corrupt) otherwise.
/// \return the raster's size in bytes.
inline std::size_t check_raster_size(const std::string& path, const char* format, std::uint64_t width,
                                     std::uint64_t height, int channels, int sample_bytes, std::size_t offset,
                                     std::size_t file_size) {
  require_dimensions(path, format, width, height);
  const std::uint64_t row = width * std::uint64_t(channels) * std::uint64_t(sample_bytes);  // < 2^35
  const std::uint64_t available = file_size > offset ? file_size - offset : 0;
  // Divide rather than multiply: width·height·row can overflow 64 bits for a corrupt header.
  if (height > available / row)
    fail(errc::format, "'", path, "': ", format, " header claims a ", width, "x", height, " image of ", channels,
         " channel(s) x ", sample_bytes, " byte(s), but only ", available, " bytes follow the header (byte ", offset,
         "): the file is truncated or corrupt");
  return static_cast<std::size_t>(row * height);
}

/// \brief Throws `errc::invalid_argument` unless `img` is non-empty and has one of the channel counts `format` stores.
inline void require_writable(const image<float>& img, const std::string& path, const char* format,
                             std::initializer_list<index_t> channel_counts) {
  if (img.empty())
    fail(errc::invalid_argument, "cannot write '", path, "': the image is empty (", img.width(), "x", img.height(),
         ")");
  for (index_t c : channel_counts)
    if (c == img.channels()) return;
  std::string allowed;
  for (index_t c : channel_counts) allowed += (allowed.empty() ? "" : ", ") + std::to_string(c);
  fail(errc::invalid_argument, "cannot write '", path, "': ", format, " stores ", allowed,
       " channel(s), the image has ", img.channels());
}

}  // namespace detail
BTFX_END_NAMESPACE
