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

/// What the header of a binary PGM/PPM says: the raster starts at `offset`.
struct pnm_header {
  index_t width = 0, height = 0, channels = 0;
  unsigned maxval = 0;
  int sample_bytes = 1;  ///< 2: 16-bit big-endian samples
  std::size_t offset = 0;
  std::size_t row_bytes() const noexcept {
    return std::size_t(width) * std::size_t(channels) * std::size_t(sample_bytes);
  }
};

/// \brief Parses the header of a binary PGM/PPM from its first bytes `bytes`, checked against the file's
/// `file_size`; `path` names it in errors.
inline pnm_header parse_pnm_header(const std::vector<unsigned char>& bytes, std::size_t file_size,
                                   const std::string& path) {
  if (bytes.size() < 2 || bytes[0] != 'P' || (bytes[1] != '5' && bytes[1] != '6')) {
    if (bytes.size() >= 2 && bytes[0] == 'P' && bytes[1] >= '1' && bytes[1] <= '7')
      fail(errc::format, "'", path, "': PNM type P", char(bytes[1]),
           " is not supported; only binary PGM (P5) and PPM (P6) are (convert with netpbm's pnmtopnm/pamtopnm)");
    fail(errc::format, "'", path, "': not a binary PGM/PPM file (it does not start with P5 or P6)");
  }
  pnm_header h;
  h.channels = bytes[1] == '5' ? 1 : 3;
  ascii_header header(bytes, path, "PNM", 2, true);
  const std::uint64_t width = header.unsigned_field("width");
  const std::uint64_t height = header.unsigned_field("height");
  const std::uint64_t maxval = header.unsigned_field("maxval");
  if (maxval == 0 || maxval > 65535)
    fail(errc::format, "'", path, "': PNM maxval ", maxval, " is not supported; it must be 1 to 65535");
  header.end("maxval");
  h.sample_bytes = maxval <= 255 ? 1 : 2;
  check_raster_size(path, "PNM", width, height, int(h.channels), h.sample_bytes, header.offset(), file_size);
  h.width = index_t(width), h.height = index_t(height), h.maxval = unsigned(maxval), h.offset = header.offset();
  return h;
}

/// The `rows` rows of samples at `raster` (file row `first_row` first) as an image.
inline image<float> decode_pnm_rows(const pnm_header& h, const unsigned char* raster, index_t first_row, index_t rows,
                                    const std::string& path) {
  if (h.sample_bytes == 1)
    return dequantise(
        h.width, rows, h.channels, h.maxval, [raster](std::size_t i) { return unsigned(raster[i]); }, path, first_row);
  return dequantise(
      h.width, rows, h.channels, h.maxval, [raster](std::size_t i) { return unsigned(load_be16(raster + 2 * i)); },
      path, first_row);
}

/// \brief Decodes a binary PGM (1 channel) or PPM (3 channels) held in `bytes`; `path` names it in errors.
inline image<float> decode_pnm(const std::vector<unsigned char>& bytes, const std::string& path) {
  const pnm_header h = parse_pnm_header(bytes, bytes.size(), path);
  return decode_pnm_rows(h, bytes.data() + h.offset, 0, h.height, path);
}

/// A header longer than this is not read by `read_pnm_rows` (comments run to at most this many bytes).
inline constexpr std::size_t pnm_max_header_bytes = 1 << 16;

}  // namespace detail

/// \brief Reads a binary PGM (P5, 1 channel) or PPM (P6, 3 channels); sample v becomes v / maxval.
/// \throws btfx::error `errc::io` if the file cannot be read, `errc::format` if it is not a valid P5/P6 file.
inline image<float> read_pnm(const std::string& path) {
  return detail::decode_pnm(detail::read_file_bytes(path), path);
}

/// \brief Image rows [y0, y1) (row 0 the top one) of the binary PGM/PPM at `path`, reading only those rows (a
/// scan larger than memory, one process's share of it: btfx/mpi). As `read_pnm` for the values.
/// \throws btfx::error as `read_pnm`, and `errc::invalid_argument` unless 0 ≤ y0 < y1 ≤ height.
inline image<float> read_pnm_rows(const std::string& path, index_t y0, index_t y1) {
  std::ifstream f;
  const detail::file_head head = detail::read_file_head(f, path, detail::pnm_max_header_bytes);
  const detail::pnm_header h = detail::parse_pnm_header(head.bytes, head.size, path);
  if (y0 < 0 || y1 <= y0 || y1 > h.height)
    detail::fail(errc::invalid_argument, "'", path, "': rows [", y0, ", ", y1, ") of a PNM of ", h.height, " rows");
  std::vector<unsigned char> bytes(h.row_bytes() * std::size_t(y1 - y0));
  detail::read_file_range(f, path, h.offset + h.row_bytes() * std::size_t(y0), bytes.data(), bytes.size(),
                          "rows " + std::to_string(y0) + " to " + std::to_string(y1));
  return detail::decode_pnm_rows(h, bytes.data(), y0, y1 - y0, path);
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
