#pragma once
/// \file
/// \brief `read_image` / `write_image`: one entry point for PNG, binary PGM/PPM and PFM files (and GIMP patterns, read
/// only).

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
}  // namespace detail

/// \brief Decodes a PNG, binary PGM/PPM (P5/P6), PFM or GIMP pattern (.pat) file held in memory, recognised by its
/// content. Integer samples v become v / maxval (linear); row 0 is the top row. `name` names the bytes in errors.
/// \throws btfx::error `errc::format` if the content is not one of these formats or is truncated or corrupt.
inline image<float> decode_image(const std::vector<unsigned char>& bytes, const std::string& name) {
  if (bytes.size() >= 4 && bytes[0] == 0x89 && bytes[1] == 'P' && bytes[2] == 'N' && bytes[3] == 'G')
    return detail::decode_png(bytes, name);
  if (bytes.size() >= 2 && bytes[0] == 'P' && (bytes[1] == 'F' || bytes[1] == 'f'))
    return detail::decode_pfm(bytes, name);
  if (bytes.size() >= 2 && bytes[0] == 'P' && bytes[1] >= '1' && bytes[1] <= '7')
    return detail::decode_pnm(bytes, name);
  if (detail::is_gimp_pattern(bytes)) return detail::decode_gimp_pattern(bytes, name);
  detail::fail(errc::format, "'", name, "': not a PNG, binary PGM/PPM (P5/P6), PFM or GIMP pattern file",
               bytes.empty() ? " (the file is empty)" : "", "; read_image recognises files by their content");
}

/// \brief Reads a PNG, binary PGM/PPM (P5/P6), PFM or GIMP pattern (.pat) file, recognised by its content (not its
/// extension). Integer samples v become v / maxval (linear); row 0 is the top row. \throws btfx::error `errc::io` if
/// the file cannot be read, `errc::format` if the content is not one of these formats or is truncated or corrupt.
inline image<float> read_image(const std::string& path) { return decode_image(detail::read_file_bytes(path), path); }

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
