#pragma once
/// \file
/// \brief `read_image` / `write_image`: one entry point for PNG, binary PGM/PPM and PFM files (and GIMP patterns, read
/// only); `read_image_shape` and `read_image_rows` for images too large to hold whole.

#include <btfx/io/detail/file_bytes.hpp>
#include <btfx/io/gimp_pattern.hpp>
#include <btfx/io/pfm.hpp>
#include <btfx/io/png.hpp>
#include <btfx/io/pnm.hpp>

#include <cctype>
#include <string>

BTFX_BEGIN_NAMESPACE

/// \brief How `write_image` encodes integer formats.
struct image_write_options {
  int bit_depth = 16;  ///< 8 or 16 for PNG and PGM/PPM (linear codes); PFM always stores 32-bit floats
};

namespace detail {
/// The extension of `path` from its last '.', lower-cased ("" if the file name has none).
inline std::string lower_extension(const std::string& path) {
  const std::size_t dot = path.find_last_of('.'), slash = path.find_last_of('/');
  if (dot == std::string::npos || (slash != std::string::npos && dot < slash)) return "";
  std::string ext = path.substr(dot);
  for (char& ch : ext) ch = static_cast<char>(std::tolower(static_cast<unsigned char>(ch)));
  return ext;
}
/// The formats `read_image` recognises by their first bytes.
enum class image_format { png, pfm, pnm, other };
inline image_format sniff_image_format(const std::vector<unsigned char>& b) {
  if (b.size() >= 4 && b[0] == 0x89 && b[1] == 'P' && b[2] == 'N' && b[3] == 'G') return image_format::png;
  if (b.size() >= 2 && b[0] == 'P' && (b[1] == 'F' || b[1] == 'f')) return image_format::pfm;
  if (b.size() >= 2 && b[0] == 'P' && b[1] >= '1' && b[1] <= '7') return image_format::pnm;
  return image_format::other;
}
inline image_format image_format_of(const std::string& path) {
  std::ifstream f;
  return sniff_image_format(read_file_head(f, path, 8).bytes);
}
}  // namespace detail

/// \brief Decodes a PNG, binary PGM/PPM (P5/P6), PFM or GIMP pattern (.pat) file held in memory, recognised by its
/// content. Integer samples v become v / maxval (linear); row 0 is the top row. `name` names the bytes in errors.
/// \throws btfx::error `errc::format` if the content is not one of these formats or is truncated or corrupt.
inline image<float> decode_image(const std::vector<unsigned char>& bytes, const std::string& name) {
  switch (detail::sniff_image_format(bytes)) {
    case detail::image_format::png: return detail::decode_png(bytes, name);
    case detail::image_format::pfm: return detail::decode_pfm(bytes, name);
    case detail::image_format::pnm: return detail::decode_pnm(bytes, name);
    default: break;
  }
  if (detail::is_gimp_pattern(bytes)) return detail::decode_gimp_pattern(bytes, name);
  detail::fail(errc::format, "'", name, "': not a PNG, binary PGM/PPM (P5/P6), PFM or GIMP pattern file",
               bytes.empty() ? " (the file is empty)" : "", "; read_image recognises files by their content");
}

/// \brief Reads a PNG, binary PGM/PPM (P5/P6), PFM or GIMP pattern (.pat) file, recognised by its content (not its
/// extension). Integer samples v become v / maxval (linear); row 0 is the top row. \throws btfx::error `errc::io` if
/// the file cannot be read, `errc::format` if the content is not one of these formats or is truncated or corrupt.
inline image<float> read_image(const std::string& path) { return decode_image(detail::read_file_bytes(path), path); }

/// Width, height and channel count of an image file.
struct image_shape {
  index_t width = 0, height = 0, channels = 0;
};

/// \brief The shape of the image file at `path` from its header alone (a GIMP pattern is decoded whole), for
/// the formats `read_image` reads; the channels are those `read_image` gives.
/// \throws btfx::error as `read_image`.
inline image_shape read_image_shape(const std::string& path) {
  switch (detail::image_format_of(path)) {
    case detail::image_format::png: {
      const detail::png_row_reader r(path);
      return {r.width(), r.height(), r.channels()};
    }
    case detail::image_format::pfm: {
      std::ifstream f;
      const detail::pfm_header h = detail::read_pfm_header(f, path);
      return {h.width, h.height, h.channels};
    }
    case detail::image_format::pnm: {
      std::ifstream f;
      const detail::file_head head = detail::read_file_head(f, path, detail::pnm_max_header_bytes);
      const detail::pnm_header h = detail::parse_pnm_header(head.bytes, head.size, path);
      return {h.width, h.height, h.channels};
    }
    default: {
      const image<float> img = read_image(path);
      return {img.width(), img.height(), img.channels()};
    }
  }
}

/// \brief Image rows [y0, y1) (row 0 the top one) of the image file at `path`: for PNG, PGM/PPM and PFM only
/// those rows are held (and, for PNG, only the rows above y1 decoded); a GIMP pattern is decoded whole. The values
/// are those of `read_image`'s rows.
/// \throws btfx::error as `read_image`, and `errc::invalid_argument` unless 0 ≤ y0 < y1 ≤ height.
inline image<float> read_image_rows(const std::string& path, index_t y0, index_t y1) {
  switch (detail::image_format_of(path)) {
    case detail::image_format::png: return read_png_rows(path, y0, y1);
    case detail::image_format::pfm: return read_pfm_rows(path, y0, y1);
    case detail::image_format::pnm: return read_pnm_rows(path, y0, y1);
    default: break;
  }
  const image<float> whole = read_image(path);
  if (y0 < 0 || y1 <= y0 || y1 > whole.height())
    detail::fail(errc::invalid_argument, "'", path, "': rows [", y0, ", ", y1, ") of an image of ", whole.height(),
                 " rows");
  image<float> img(whole.width(), y1 - y0, whole.channels());
  for (index_t y = y0; y < y1; ++y)
    for (index_t x = 0; x < whole.width(); ++x)
      for (index_t c = 0; c < whole.channels(); ++c) img(x, y - y0, c) = whole(x, y, c);
  return img;
}

/// \brief Writes `img` in the format its extension names (case-insensitive): `.png` (1–4 channels), `.pgm`
/// (1 channel), `.ppm` (3 channels), `.pnm` (1 or 3), `.pfm` (1 or 3, 32-bit float).
/// \throws btfx::error `errc::invalid_argument` for an unknown extension or a channel count the format cannot hold,
/// plus whatever `write_png`, `write_pnm` and `write_pfm` throw. The target appears only when the whole file was
/// written.
inline void write_image(const image<float>& img, const std::string& path, const image_write_options& options = {}) {
  const std::string ext = detail::lower_extension(path);
  if (ext == ".png") return write_png(img, path, options.bit_depth);
  if (ext == ".pfm") return write_pfm(img, path);
  if ((ext == ".pgm" && img.channels() != 1) || (ext == ".ppm" && img.channels() != 3))
    detail::fail(errc::invalid_argument, "cannot write '", path, "': a ", ext, " file holds ", ext == ".pgm" ? 1 : 3,
                 " channel(s), the image has ", img.channels(), "; use .pnm to choose PGM or PPM by channel count");
  if (ext == ".pgm" || ext == ".ppm" || ext == ".pnm") return write_pnm(img, path, options.bit_depth);
  detail::fail(errc::invalid_argument, "cannot write '", path,
               "': ", ext.empty() ? std::string("the name has no extension") : "unknown image extension '" + ext + "'",
               "; write_image writes .png, .pgm, .ppm, .pnm and .pfm");
}

BTFX_END_NAMESPACE
