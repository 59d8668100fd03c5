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

#include <algorithm>
#include <cerrno>
#include <cfloat>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <fstream>
#include <string>
#include <utility>
#include <vector>

BTFX_BEGIN_NAMESPACE
namespace detail {

/// What a PFM header says: the raster's size, channels, byte order, |scale| and where the raster starts.
struct pfm_header {
  index_t width = 0, height = 0, channels = 0;
  bool little = true;
  double factor = 1;
  std::size_t offset = 0;
};
/// \brief Parses the header at the start of `bytes` (the whole file, or its first bytes) of a file of `file_size`
/// bytes; `path` names it in errors.
inline pfm_header parse_pfm_header(const std::vector<unsigned char>& bytes, std::size_t file_size,
                                   const std::string& path) {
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
  check_raster_size(path, "PFM", width, height, channels, 4, header.offset(), file_size);
  // |scale| is a scale factor by the format's definition; nearly every writer puts 1.
  return {index_t(width), index_t(height), channels, scale < 0, std::abs(scale), header.offset()};
}
/// Decodes stored rows into image rows `y_top` … `y_top + n − 1` of `img` (row 0 of `img` is image row `y0`):
/// `p` points at the stored row of image row `y_top + n − 1` (rows are stored bottom to top).
inline void decode_pfm_rows(const pfm_header& h, const unsigned char* p, index_t y_top, index_t n, index_t y0,
                            image<float>& img, const std::string& path) {
  for (index_t y = y_top + n - 1; y >= y_top; --y)
    for (index_t x = 0; x < h.width; ++x)
      for (index_t c = 0; c < h.channels; ++c, p += 4) {
        const std::uint32_t bits = h.little ? load_le32(p) : load_be32(p);
        float v;
        std::memcpy(&v, &bits, sizeof v);
        if (h.factor != 1.0 && std::isfinite(v)) {
          const double scaled = double(v) * h.factor;
          if (std::abs(scaled) > double(FLT_MAX))
            fail(errc::format, "'", path, "': PFM pixel (", x, ", ", y, ") channel ", c, " times the scale ", h.factor,
                 " overflows a float");
          v = static_cast<float>(scaled);
        }
        img(x, y - y0, c) = v;  // non-finite values are kept as stored: PFM can hold them
      }
}

/// \brief Decodes a PFM held in `bytes`; `path` names it in errors.
inline image<float> decode_pfm(const std::vector<unsigned char>& bytes, const std::string& path) {
  const pfm_header h = parse_pfm_header(bytes, bytes.size(), path);
  image<float> img(h.width, h.height, h.channels);
  decode_pfm_rows(h, bytes.data() + h.offset, 0, h.height, 0, img, path);
  return img;
}

}  // namespace detail

/// \brief Reads a PFM file ("PF": 3 channels, "Pf": 1 channel) of either byte order into an image whose row 0 is
/// the top row; values are multiplied by |scale| when it is not 1, and non-finite values are kept.
/// \throws btfx::error `errc::io` if the file cannot be read, `errc::format` if it is not a valid PFM file.
inline image<float> read_pfm(const std::string& path) {
  return detail::decode_pfm(detail::read_file_bytes(path), path);
}

namespace detail {
/// The header of the PFM file at `path` (its first bytes read) and the file's stream.
inline pfm_header read_pfm_header(std::ifstream& f, const std::string& path) {
  const file_head head = read_file_head(f, path, 512);
  return parse_pfm_header(head.bytes, head.size, path);
}
}  // namespace detail

/// The width and height of the PFM file at `path`, from its header.
inline std::pair<index_t, index_t> pfm_size(const std::string& path) {
  std::ifstream f;
  const detail::pfm_header h = detail::read_pfm_header(f, path);
  return {h.width, h.height};
}

/// \brief Image rows [y0, y1) (row 0 the top one) of the PFM file at `path`, reading only those rows: one
/// process's share of a scan too large for every process to hold (btfx/mpi). As `read_pfm` for the values.
/// \throws btfx::error as `read_pfm`, and `errc::invalid_argument` unless 0 ≤ y0 < y1 ≤ height.
inline image<float> read_pfm_rows(const std::string& path, index_t y0, index_t y1) {
  std::ifstream f;
  const detail::pfm_header h = detail::read_pfm_header(f, path);
  if (y0 < 0 || y1 <= y0 || y1 > h.height)
    detail::fail(errc::invalid_argument, "'", path, "': rows [", y0, ", ", y1, ") of a PFM of ", h.height, " rows");
  const std::size_t row = std::size_t(h.width) * std::size_t(h.channels) * 4;
  std::vector<unsigned char> bytes(row * std::size_t(y1 - y0));
  detail::read_file_range(f, path, h.offset + row * std::size_t(h.height - y1), bytes.data(), bytes.size(),
                          "rows " + std::to_string(y0) + " to " + std::to_string(y1));  // stored as y1 − 1 … y0
  image<float> img(h.width, y1 - y0, h.channels);
  detail::decode_pfm_rows(h, bytes.data(), y0, y1 - y0, y0, img, path);
  return img;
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
