#pragma once
/// \file
/// \brief PFM (portable float map): "PF" 3 channels or "Pf" 1 channel of 32-bit floats; the sign of the scale
/// line gives the byte order (negative: little-endian) and rows are stored bottom to top.

#include <btfx/core/atomic_file.hpp>
#include <btfx/core/image.hpp>
#include <btfx/io/detail/ascii_header.hpp>
#include <btfx/io/detail/byte_order.hpp>
#include <btfx/io/detail/file_bytes.hpp>
#include <btfx/io/detail/raster_checks.hpp>

#include <cfloat>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <string>
#include <vector>

BTFX_BEGIN_NAMESPACE
namespace detail {

/// \brief Decodes a PFM held in `bytes`; `path` names it in errors.
inline image<float> decode_pfm(const std::vector<unsigned char>& bytes, const std::string& path) {
  if (bytes.size() < 2 || bytes[0] != 'P' || (bytes[1] != 'F' && bytes[1] != 'f'))
    fail(errc::format, "'", path, "': not a PFM file (it does not start with PF or Pf)");
  const int channels = bytes[1] == 'F' ? 3 : 1;
  ascii_header header(bytes, path, "PFM", 2, false);
  const std::uint64_t width = header.unsigned_field("width");
  const std::uint64_t height = header.unsigned_field("height");
  const double scale = header.real_field("scale");
  if (!std::isfinite(scale) || scale == 0.0)
    fail(errc::format, "'", path, "': PFM scale ", scale,
         " is invalid; it must be a finite non-zero number (negative: little-endian, positive: big-endian)");
  header.end("scale");
  check_raster_size(path, "PFM", width, height, channels, 4, header.offset(), bytes.size());

  const bool little = scale < 0;
  // |scale| is a scale factor by the format's definition; nearly every writer puts 1.
  const double factor = std::abs(scale);
  const auto w = index_t(width), h = index_t(height);
  image<float> img(w, h, channels);
  const unsigned char* p = bytes.data() + header.offset();
  for (index_t y = h - 1; y >= 0; --y)  // the first stored row is the bottom one
    for (index_t x = 0; x < w; ++x)
      for (index_t c = 0; c < channels; ++c, p += 4) {
        const std::uint32_t bits = little ? load_le32(p) : load_be32(p);
        float v;
        std::memcpy(&v, &bits, sizeof v);
        if (factor != 1.0 && std::isfinite(v)) {
          const double scaled = double(v) * factor;
          if (std::abs(scaled) > double(FLT_MAX))
            fail(errc::format, "'", path, "': PFM pixel (", x, ", ", y, ") channel ", c, " times the scale ", factor,
                 " overflows a float");
          v = static_cast<float>(scaled);
        }
        img(x, y, c) = v;  // non-finite values are kept as stored: PFM can hold them
      }
  return img;
}

}  // namespace detail

/// \brief Reads a PFM file ("PF": 3 channels, "Pf": 1 channel) of either byte order into an image whose row 0 is
/// the top row; values are multiplied by |scale| when it is not 1, and non-finite values are kept.
/// \throws btfx::error `errc::io` if the file cannot be read, `errc::format` if it is not a valid PFM file.
inline image<float> read_pfm(const std::string& path) {
  return detail::decode_pfm(detail::read_file_bytes(path), path);
}

/// \brief Writes `img` (1 or 3 channels) as a little-endian PFM (scale −1.0), rows bottom to top.
///
/// Values are stored bit for bit, non-finite ones included (PFM represents them exactly).
/// \throws btfx::error `errc::invalid_argument` for another channel count, `errc::io` if writing fails.
/// The target appears only when the whole file was written.
inline void write_pfm(const image<float>& img, const std::string& path) {
  detail::require_writable(img, path, "PFM", {1, 3});
  const index_t w = img.width(), h = img.height(), channels = img.channels();
  const std::string header =
      std::string(channels == 3 ? "PF\n" : "Pf\n") + std::to_string(w) + " " + std::to_string(h) + "\n-1.0\n";
  atomic_file file(path);
  file.write(header.data(), header.size());
  std::vector<unsigned char> row(static_cast<std::size_t>(w * channels) * 4);
  for (index_t y = h - 1; y >= 0; --y) {
    unsigned char* p = row.data();
    for (index_t x = 0; x < w; ++x)
      for (index_t c = 0; c < channels; ++c, p += 4) {
        const float v = img(x, y, c);
        std::uint32_t bits;
        std::memcpy(&bits, &v, sizeof bits);
        detail::store_le32(p, bits);
      }
    file.write(row.data(), row.size());
  }
  file.commit();
}

BTFX_END_NAMESPACE
