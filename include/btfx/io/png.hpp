#pragma once
/// \file
/// \brief PNG: read 1/2/4/8/16-bit files with stb_image, write linear 8/16-bit files and sRGB 8-bit renderings
/// with libpng. Gray, gray+alpha, RGB and RGBA map to 1, 2, 3 and 4 channels; samples map linearly v ↔ v / maxval.
///
/// Part of btfx::image_io: needs stb (Debian's compiled libstb) and libpng.

#if !defined(BTFX_HAS_IMAGE_IO)
#error "btfx/io/png.hpp needs stb and libpng: link the CMake target btfx::image_io (it defines BTFX_HAS_IMAGE_IO)"
#endif

#include <btfx/core/atomic_file.hpp>
#include <btfx/core/image.hpp>
#include <btfx/io/detail/byte_order.hpp>
#include <btfx/io/detail/file_bytes.hpp>
#include <btfx/io/detail/quantise.hpp>
#include <btfx/io/detail/raster_checks.hpp>

#include <png.h>
#include <stb/stb_image.h>  // declarations only: the implementation is Debian's libstb

#include <climits>
#include <cerrno>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <memory>
#include <ostream>
#include <string>
#include <vector>

BTFX_BEGIN_NAMESPACE
namespace detail {

/// Texels a PNG may claim (2^28: 1 GiB per float channel); stb adds its own limits.
inline constexpr std::uint64_t png_max_texels = std::uint64_t(1) << 28;
/// Deflate cannot compress better than 1032:1, so a PNG's pixels take at most that many times its IDAT data.
inline constexpr std::uint64_t deflate_max_ratio = 1032;

/// \brief Walks the chunks of the PNG in `bytes` up to IEND and returns the total size of its IDAT data;
/// throws `errc::format` naming the chunk where the file is truncated or corrupt.
///
/// stb stops reading at IEND without looking at what follows, so without this walk a cut-off file can decode.
inline std::uint64_t png_idat_bytes(const std::vector<unsigned char>& bytes, const std::string& path) {
  std::uint64_t idat = 0;
  std::size_t at = 8;
  for (bool first = true;; first = false) {
    if (bytes.size() - at < 12)
      fail(errc::format, "'", path, "': truncated PNG: the file ends (", bytes.size(),
           " bytes) within the chunk header at byte ", at, first ? ", before the IHDR" : ", before the IEND chunk");
    const std::uint64_t length = load_be32(&bytes[at]);
    const std::string type(reinterpret_cast<const char*>(&bytes[at + 4]), 4);
    if (length > 0x7fffffffu)
      fail(errc::format, "'", path, "': corrupt PNG: the chunk at byte ", at, " claims ", length, " bytes");
    if (first && (type != "IHDR" || length != 13))
      fail(errc::format, "'", path, "': corrupt PNG: the first chunk is not a 13-byte IHDR");
    if (length + 12 > bytes.size() - at)
      fail(errc::format, "'", path, "': truncated PNG: the ", type, " chunk at byte ", at, " needs ", length + 12,
           " bytes, only ", bytes.size() - at, " are left");
    if (type == "IDAT") idat += length;
    if (type == "IEND") return idat;
    at += std::size_t(length) + 12;
  }
}

/// \brief Decodes a PNG held in `bytes`; `path` names it in errors.
///
/// The IHDR is checked against the file before stb sees it: stb allocates the claimed raster up front.
inline image<float> decode_png(const std::vector<unsigned char>& bytes, const std::string& path) {
  static const unsigned char signature[8] = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n'};
  if (bytes.size() < 8 || std::memcmp(bytes.data(), signature, 8) != 0)
    fail(errc::format, "'", path, "': not a PNG file (no PNG signature)");
  const std::uint64_t idat = png_idat_bytes(bytes, path);
  const std::uint64_t width = load_be32(&bytes[16]), height = load_be32(&bytes[20]);
  require_dimensions(path, "PNG", width, height);
  if (width * height > png_max_texels)
    fail(errc::format, "'", path, "': PNG header claims a ", width, "x", height, " image, more than the 2^28 pixels ",
         "btfx reads (corrupt file?)");
  const unsigned depth = bytes[24], colour_type = bytes[25];
  // A lower bound on the samples per pixel; stb rejects invalid colour types itself.
  const unsigned samples = colour_type == 2 ? 3 : colour_type == 4 ? 2 : colour_type == 6 ? 4 : 1;
  if (width * height * samples * depth / 8 > deflate_max_ratio * idat)
    fail(errc::format, "'", path, "': PNG header claims a ", width, "x", height, " image, which cannot fit in ", idat,
         " bytes of image data (deflate compresses at most 1032:1): the file is truncated or corrupt");
  if (bytes.size() > std::size_t(INT_MAX))
    fail(errc::format, "'", path, "': PNG of ", bytes.size(), " bytes is larger than stb can read (2 GiB)");

  int w = 0, h = 0, channels = 0;
  // Always 16-bit: stb widens 8-bit v to 257·v, and 257·v / 65535 = v / 255, so one path serves every depth.
  const std::unique_ptr<stbi_us, void (*)(void*)> pixels(
      stbi_load_16_from_memory(bytes.data(), int(bytes.size()), &w, &h, &channels, 0), stbi_image_free);
  if (!pixels) {
    const char* reason = stbi_failure_reason();
    fail(errc::format, "'", path, "': cannot decode PNG: ", reason ? reason : "unknown stb error",
         " (truncated or corrupt file?)");
  }
  const stbi_us* p = pixels.get();
  return dequantise(
      w, h, channels, 65535, [p](std::size_t i) { return unsigned(p[i]); }, path);
}

/// What the libpng callbacks share. Trivially destructible: libpng longjmps across the frames that hold it.
struct png_sink {
  atomic_file* out;
  char message[256];
};

inline void png_sink_error(png_structp png, png_const_charp message) {
  auto* sink = static_cast<png_sink*>(png_get_error_ptr(png));
  std::snprintf(sink->message, sizeof sink->message, "%s", message);
  png_longjmp(png, 1);
}
inline void png_sink_warning(png_structp, png_const_charp) {}
inline void png_sink_write(png_structp png, png_bytep data, std::size_t n) {
  auto* sink = static_cast<png_sink*>(png_get_io_ptr(png));
  bool written = true;
  try {  // never unwind through libpng's C frames, and longjmp only outside the handler
    sink->out->write(data, n);
  } catch (const error&) {
    written = false;
  }
  if (!written) png_error(png, "writing failed (disk full?)");
}
inline void png_sink_flush(png_structp) {}

/// \brief Encodes `rows` (big-endian samples at depth 16) into `sink`; false with `sink.message` set on failure.
///
/// libpng reports errors by longjmp, so this frame and those below hold no object with a destructor.
inline bool png_encode(png_sink& sink, png_uint_32 width, png_uint_32 height, int depth, int colour_type, bool srgb,
                       png_bytepp rows) {
  png_structp png = png_create_write_struct(PNG_LIBPNG_VER_STRING, &sink, png_sink_error, png_sink_warning);
  if (!png) {
    std::snprintf(sink.message, sizeof sink.message, "%s", "cannot create the libpng writer (out of memory?)");
    return false;
  }
  png_infop info = png_create_info_struct(png);
  if (!info) {
    std::snprintf(sink.message, sizeof sink.message, "%s", "cannot create the libpng info (out of memory?)");
    png_destroy_write_struct(&png, nullptr);
    return false;
  }
  if (setjmp(png_jmpbuf(png))) {  // a libpng error: png_sink_error has filled sink.message
    png_destroy_write_struct(&png, &info);
    return false;
  }
  png_set_write_fn(png, &sink, png_sink_write, png_sink_flush);
  png_set_user_limits(png, PNG_UINT_31_MAX, PNG_UINT_31_MAX);  // libpng's default cap is 10^6 pixels across
  png_set_IHDR(png, info, width, height, depth, colour_type, PNG_INTERLACE_NONE, PNG_COMPRESSION_TYPE_DEFAULT,
               PNG_FILTER_TYPE_DEFAULT);
  // Say what the codes mean, for viewers that honour it: sRGB for renderings, gamma 1 for linear data.
  if (srgb) png_set_sRGB_gAMA_and_cHRM(png, info, PNG_sRGB_INTENT_PERCEPTUAL);
  else png_set_gAMA_fixed(png, info, PNG_GAMMA_LINEAR);
  png_write_info(png, info);
  png_write_image(png, rows);
  png_write_end(png, info);
  png_destroy_write_struct(&png, &info);
  return true;
}

/// Quantises `img` through `encode` and writes it with libpng; `srgb` selects the colour-space chunk.
template <class Encoding>
void write_png_encoded(const image<float>& img, const std::string& path, int bit_depth, Encoding encode, bool srgb) {
  require_writable(img, path, "PNG", {1, 2, 3, 4});
  if (std::uint64_t(img.width()) > PNG_UINT_31_MAX || std::uint64_t(img.height()) > PNG_UINT_31_MAX)
    fail(errc::invalid_argument, "cannot write '", path, "': ", img.width(), "x", img.height(),
         " is too large for PNG");
  std::vector<unsigned char> samples = quantise(img, bit_depth, encode, path);
  const std::size_t stride = samples.size() / std::size_t(img.height());
  std::vector<png_bytep> rows(static_cast<std::size_t>(img.height()));
  for (std::size_t y = 0; y < rows.size(); ++y) rows[y] = samples.data() + y * stride;
  static const int colour_types[] = {PNG_COLOR_TYPE_GRAY, PNG_COLOR_TYPE_GRAY_ALPHA, PNG_COLOR_TYPE_RGB,
                                     PNG_COLOR_TYPE_RGB_ALPHA};
  atomic_file file(path);
  png_sink sink{&file, {}};
  if (!png_encode(sink, png_uint_32(img.width()), png_uint_32(img.height()), bit_depth,
                  colour_types[img.channels() - 1], srgb, rows.data()))
    fail(errc::io, "cannot write '", path, "': libpng: ", sink.message);
  file.commit();
}

}  // namespace detail

/// \brief Reads a PNG of any bit depth and colour type; sample v becomes v / (2^depth − 1), no gamma applied.
///
/// Gray, gray+alpha, RGB and RGBA give 1, 2, 3 and 4 channels; palette images give 3 (4 with transparency).
/// \throws btfx::error `errc::io` if the file cannot be read, `errc::format` if it is not a valid PNG
/// (the message carries stb's reason).
inline image<float> read_png(const std::string& path) {
  return detail::decode_png(detail::read_file_bytes(path), path);
}

namespace detail {
/// The message of a libpng reader's error. Trivially destructible: libpng longjmps across the frames that hold it.
struct png_read_message {
  char text[256];
};
inline void png_read_error(png_structp png, png_const_charp message) {
  auto* m = static_cast<png_read_message*>(png_get_error_ptr(png));
  std::snprintf(m->text, sizeof m->text, "%s", message);
  png_longjmp(png, 1);
}

/// \brief A PNG file decoded by libpng one row at a time, top to bottom: the rows `read_png` gives (palette and
/// low bit depths expanded, transparency as alpha, 8-bit v read as 257 v / 65535 like stb), without the image in
/// memory. Interlaced files cannot be read this way (`interlaced()`): their rows arrive in seven passes.
///
/// Every call into libpng sits in a member with its own `setjmp` and no object with a destructor in its frame.
class png_row_reader {
 public:
  explicit png_row_reader(const std::string& path) : path_(path) {
    file_ = std::fopen(path.c_str(), "rb");
    if (!file_) fail(errc::io, "cannot open '", path, "': ", std::strerror(errno));
    try {  // a constructor that throws runs no destructor
      open();
    } catch (...) {
      close();
      throw;
    }
  }
  ~png_row_reader() { close(); }
  png_row_reader(const png_row_reader&) = delete;
  png_row_reader& operator=(const png_row_reader&) = delete;

  index_t width() const noexcept { return index_t(width_); }
  index_t height() const noexcept { return index_t(height_); }
  index_t channels() const noexcept { return channels_; }
  bool interlaced() const noexcept { return interlaced_; }
  /// The row the next `next` decodes.
  index_t row() const noexcept { return row_; }

  /// \brief Decodes the next row into `out` (width · channels interleaved values).
  /// \throws btfx::error `errc::format` naming the row when the file is truncated or corrupt there.
  void next(float* out) {
    if (interlaced_ || row_ >= index_t(height_))
      fail(errc::invalid_argument, "'", path_, "': no row ", row_, " to read row by row (", height_, " rows",
           interlaced_ ? ", interlaced" : "", ")");
    if (!read_row())
      fail(errc::format, "'", path_, "': truncated or corrupt PNG at row ", row_, ": libpng: ", message_.text);
    const std::size_t n = std::size_t(width_) * std::size_t(channels_);
    if (depth_ == 16)
      for (std::size_t i = 0; i < n; ++i) out[i] = value_[load_be16(&buffer_[2 * i])];
    else
      for (std::size_t i = 0; i < n; ++i) out[i] = value_[257u * buffer_[i]];
    ++row_;
  }

 private:
  void open() {
    unsigned char signature[8] = {};
    if (std::fread(signature, 1, 8, file_) != 8 || png_sig_cmp(signature, 0, 8) != 0)
      fail(errc::format, "'", path_, "': not a PNG file (no PNG signature)");
    png_ = png_create_read_struct(PNG_LIBPNG_VER_STRING, &message_, png_read_error, png_sink_warning);
    info_ = png_ ? png_create_info_struct(png_) : nullptr;
    if (!info_) fail(errc::io, "cannot read '", path_, "': cannot create the libpng reader (out of memory?)");
    if (!start())
      fail(errc::format, "'", path_, "': cannot read the PNG header: libpng: ", message_.text,
           " (truncated or corrupt file?)");
    require_dimensions(path_, "PNG", width_, height_);
    if (std::uint64_t(width_) * std::uint64_t(height_) > png_max_texels)
      fail(errc::format, "'", path_, "': PNG header claims a ", width_, "x", height_,
           " image, more than the 2^28 pixels btfx reads (corrupt file?)");
    for (unsigned v = 0; v <= 65535; ++v) value_[v] = static_cast<float>(double(v) / 65535.0);
  }
  bool start() {
    if (setjmp(png_jmpbuf(png_))) return false;
    png_init_io(png_, file_);
    png_set_sig_bytes(png_, 8);
    png_set_user_limits(png_, PNG_UINT_31_MAX, PNG_UINT_31_MAX);  // libpng's default cap is 10^6 pixels across
    png_read_info(png_, info_);
    width_ = png_get_image_width(png_, info_);
    height_ = png_get_image_height(png_, info_);
    interlaced_ = png_get_interlace_type(png_, info_) != PNG_INTERLACE_NONE;
    png_set_expand(png_);  // palette → RGB, gray below 8 bits → 8, tRNS → alpha
    png_read_update_info(png_, info_);
    channels_ = index_t(png_get_channels(png_, info_));
    depth_ = png_get_bit_depth(png_, info_);
    buffer_.resize(png_get_rowbytes(png_, info_));
    return true;
  }
  bool read_row() {
    if (setjmp(png_jmpbuf(png_))) return false;
    png_read_row(png_, buffer_.data(), nullptr);
    return true;
  }
  void close() noexcept {
    if (png_) png_destroy_read_struct(&png_, info_ ? &info_ : nullptr, nullptr);
    if (file_) std::fclose(file_);
    png_ = nullptr, info_ = nullptr, file_ = nullptr;
  }

  std::string path_;
  std::FILE* file_ = nullptr;
  png_structp png_ = nullptr;
  png_infop info_ = nullptr;
  png_read_message message_{};
  png_uint_32 width_ = 0, height_ = 0;
  index_t channels_ = 0;
  int depth_ = 8;
  bool interlaced_ = false;
  index_t row_ = 0;
  std::vector<unsigned char> buffer_;
  std::vector<float> value_ = std::vector<float>(65536);
};
}  // namespace detail

/// \brief Image rows [y0, y1) (row 0 the top one) of the PNG at `path`, decoding it row by row with libpng and
/// keeping only those (a scan larger than memory, one process's share of it: btfx/mpi); the values of
/// `read_png`'s rows. An interlaced PNG is decoded whole first. Reading stops at row y1, so damage after it goes
/// unnoticed.
/// \throws btfx::error as `read_png`, and `errc::invalid_argument` unless 0 ≤ y0 < y1 ≤ height.
inline image<float> read_png_rows(const std::string& path, index_t y0, index_t y1) {
  detail::png_row_reader reader(path);
  if (y0 < 0 || y1 <= y0 || y1 > reader.height())
    detail::fail(errc::invalid_argument, "'", path, "': rows [", y0, ", ", y1, ") of a PNG of ", reader.height(),
                 " rows");
  const index_t w = reader.width(), nc = reader.channels();
  image<float> img(w, y1 - y0, nc);
  if (reader.interlaced()) {
    const image<float> whole = read_png(path);
    for (index_t y = y0; y < y1; ++y)
      for (index_t x = 0; x < w; ++x)
        for (index_t c = 0; c < nc; ++c) img(x, y - y0, c) = whole(x, y, c);
    return img;
  }
  std::vector<float> row(std::size_t(w * nc));
  for (index_t y = 0; y < y1; ++y) {
    reader.next(row.data());
    if (y < y0) continue;
    for (index_t x = 0; x < w; ++x)
      for (index_t c = 0; c < nc; ++c) img(x, y - y0, c) = row[std::size_t(x * nc + c)];
  }
  return img;
}

/// \brief Writes `img` (1–4 channels: gray, gray+alpha, RGB, RGBA) as a linear PNG of `bit_depth` 8 or 16;
/// values are clamped to [0, 1] and rounded to nearest, and the file is tagged gamma 1.
/// \throws btfx::error `errc::invalid_argument` for another channel count or depth, `errc::invalid_input` for a
/// non-finite pixel, `errc::io` if writing fails. The target appears only when the whole file was written.
inline void write_png(const image<float>& img, const std::string& path, int bit_depth = 16) {
  detail::write_png_encoded(img, path, bit_depth, detail::linear_encoding{}, false);
}

/// \brief Writes a rendering for display: colour channels times `exposure`, clamped and sRGB-encoded into an 8-bit
/// PNG tagged sRGB. Alpha (the last of 2 or 4 channels) is coverage: it is neither exposed nor encoded.
/// \param exposure linear scale applied before encoding; finite, positive and at most 1e30.
/// \throws btfx::error as `write_png`, and `errc::invalid_argument` for a bad exposure.
inline void write_png_srgb8(const image<float>& img, const std::string& path, double exposure = 1.0) {
  // The upper bound keeps float-max × exposure far from double overflow (FE_OVERFLOW may trap).
  if (!std::isfinite(exposure) || exposure <= 0.0 || exposure > 1e30)
    detail::fail(errc::invalid_argument, "cannot write '", path, "': exposure ", exposure,
                 " must be finite, positive and at most 1e30");
  detail::write_png_encoded(img, path, 8, detail::srgb_encoding{exposure}, true);
}

BTFX_END_NAMESPACE
