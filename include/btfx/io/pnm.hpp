#pragma once
/// \file
/// \brief Binary PGM/PPM (P5/P6): 1 or 3 channels of 8-bit samples (maxval ≤ 255) or 16-bit big-endian
/// samples (maxval ≤ 65535), mapped linearly v ↔ v / maxval.

#include <btfx/core/atomic_file.hpp>
#include <btfx/core/image.hpp>
#include <btfx/io/detail/ascii_header.hpp>
#include <btfx/io/detail/byte_order.hpp>
#include <btfx/io/detail/file_bytes.hpp>
#include <btfx/io/detail/quantise.hpp>
#include <btfx/io/detail/raster_checks.hpp>

#include <string>
#include <vector>

BTFX_BEGIN_NAMESPACE
namespace detail {

/// \brief Decodes a binary PGM (1 channel) or PPM (3 channels) held in `bytes`; `path` names it in errors.
inline image<float> decode_pnm(const std::vector<unsigned char>& bytes, const std::string& path) {
  if (bytes.size() < 2 || bytes[0] != 'P' || (bytes[1] != '5' && bytes[1] != '6')) {
    if (bytes.size() >= 2 && bytes[0] == 'P' && bytes[1] >= '1' && bytes[1] <= '7')
      fail(errc::format, "'", path, "': PNM type P", char(bytes[1]),
           " is not supported; only binary PGM (P5) and PPM (P6) are (convert with netpbm's pnmtopnm/pamtopnm)");
    fail(errc::format, "'", path, "': not a binary PGM/PPM file (it does not start with P5 or P6)");
  }
  const int channels = bytes[1] == '5' ? 1 : 3;
  ascii_header header(bytes, path, "PNM", 2, true);
  const std::uint64_t width = header.unsigned_field("width");
  const std::uint64_t height = header.unsigned_field("height");
  const std::uint64_t maxval = header.unsigned_field("maxval");
  if (maxval == 0 || maxval > 65535)
    fail(errc::format, "'", path, "': PNM maxval ", maxval, " is not supported; it must be 1 to 65535");
  header.end("maxval");
  const int sample_bytes = maxval <= 255 ? 1 : 2;
  check_raster_size(path, "PNM", width, height, channels, sample_bytes, header.offset(), bytes.size());
  const unsigned char* raster = bytes.data() + header.offset();
  const auto w = index_t(width), h = index_t(height);
  if (sample_bytes == 1)
    return dequantise(
        w, h, channels, unsigned(maxval), [raster](std::size_t i) { return unsigned(raster[i]); }, path);
  return dequantise(
      w, h, channels, unsigned(maxval), [raster](std::size_t i) { return unsigned(load_be16(raster + 2 * i)); }, path);
}

}  // namespace detail

/// \brief Reads a binary PGM (P5, 1 channel) or PPM (P6, 3 channels); sample v becomes v / maxval.
/// \throws btfx::error `errc::io` if the file cannot be read, `errc::format` if it is not a valid P5/P6 file.
inline image<float> read_pnm(const std::string& path) {
  return detail::decode_pnm(detail::read_file_bytes(path), path);
}

/// \brief Writes `img` as binary PGM (1 channel) or PPM (3 channels) with maxval 255 (`bit_depth` 8) or
/// 65535 (`bit_depth` 16, big-endian samples); values are clamped to [0, 1] and rounded to nearest.
/// \throws btfx::error `errc::invalid_argument` for another channel count or depth, `errc::invalid_input` for a
/// non-finite pixel, `errc::io` if writing fails. The target appears only when the whole file was written.
inline void write_pnm(const image<float>& img, const std::string& path, int bit_depth = 16) {
  detail::require_writable(img, path, "PNM", {1, 3});
  const std::vector<unsigned char> samples = detail::quantise(img, bit_depth, detail::linear_encoding{}, path);
  const std::string header = (img.channels() == 1 ? "P5\n" : "P6\n") + std::to_string(img.width()) + " " +
                             std::to_string(img.height()) + "\n" + (bit_depth == 8 ? "255" : "65535") + "\n";
  atomic_file file(path);
  file.write(header.data(), header.size());
  file.write(samples.data(), samples.size());
  file.commit();
}

BTFX_END_NAMESPACE
