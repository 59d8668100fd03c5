#pragma once
/// \file
/// \brief Linear float ↔ 8/16-bit integer samples, shared by the PNG and PNM codecs.
///
/// Integer files hold linear codes: v ↔ v / maxval (scans are linear 16-bit data, so no gamma is applied).

#include <btfx/core/colour.hpp>
#include <btfx/core/image.hpp>
#include <btfx/io/detail/byte_order.hpp>

#include <algorithm>
#include <string>
#include <vector>

BTFX_BEGIN_NAMESPACE
namespace detail {

/// Colour channels are stored as they are (linear data such as scans).
struct linear_encoding {
  double operator()(double v) const noexcept { return v; }
};
/// Colour channels are scaled by an exposure and sRGB-encoded (renderings meant for display).
struct srgb_encoding {
  double exposure = 1.0;
  double operator()(double v) const noexcept { return srgb_encode(v * exposure); }
};

/// Throws `errc::invalid_argument` unless `bit_depth` is 8 or 16.
inline void require_bit_depth(int bit_depth, const std::string& path) {
  if (bit_depth != 8 && bit_depth != 16)
    fail(errc::invalid_argument, "cannot write '", path, "': bit depth ", bit_depth, " is not supported; use 8 or 16");
}

/// \brief The samples of `img` interleaved in file order (row 0 first), one byte each at depth 8 or two
/// big-endian bytes at depth 16 (how both PNG and PNM store them).
///
/// Colour channels go through `encode`; alpha (the last of 2 or 4 channels) is coverage, so it stays linear.
/// Values are clamped to [0, 1] and rounded to nearest. A non-finite pixel throws `errc::invalid_input`.
template <class Encoding>
std::vector<unsigned char> quantise(const image<float>& img, int bit_depth, Encoding encode, const std::string& path) {
  require_bit_depth(bit_depth, path);
  require_finite(img, "cannot write '" + path + "'");  // before any comparison: FE_INVALID may trap
  const index_t channels = img.channels(), texels = img.texels();
  const index_t alpha = channels == 2 || channels == 4 ? channels - 1 : -1;
  const double maxval = bit_depth == 8 ? 255.0 : 65535.0;
  const std::size_t sample_bytes = bit_depth == 8 ? 1 : 2;
  std::vector<unsigned char> out(static_cast<std::size_t>(texels * channels) * sample_bytes);
  unsigned char* p = out.data();
  for (index_t t = 0; t < texels; ++t)
    for (index_t c = 0; c < channels; ++c, p += sample_bytes) {
      const double v = double(img.planes()(t, c));
      const double code = std::clamp(c == alpha ? v : encode(v), 0.0, 1.0) * maxval + 0.5;
      if (sample_bytes == 1) *p = static_cast<unsigned char>(code);
      else store_be16(p, static_cast<unsigned>(code));
    }
  return out;
}

/// \brief The `width`×`height` image of `channels` interleaved samples, sample i = (x + width·y)·channels + c
/// read by `sample_at(i)`, each mapped v ↦ v / maxval.
///
/// A sample above `maxval` is a corrupt file: throws `errc::format` naming `path` and the pixel (row 0 of the
/// image is the file's row `first_row`).
template <class SampleAt>
image<float> dequantise(index_t width, index_t height, index_t channels, unsigned maxval, SampleAt sample_at,
                        const std::string& path, index_t first_row = 0) {
  // One division per code, not per sample; v / maxval rather than v · (1 / maxval) keeps codes exact.
  std::vector<float> value(std::size_t(maxval) + 1);
  for (unsigned v = 0; v <= maxval; ++v) value[v] = static_cast<float>(double(v) / double(maxval));
  image<float> img(width, height, channels);
  std::size_t i = 0;
  for (index_t t = 0; t < img.texels(); ++t)
    for (index_t c = 0; c < channels; ++c, ++i) {
      const unsigned v = sample_at(i);
      if (v > maxval)
        fail(errc::format, "'", path, "': sample ", v, " of pixel (", t % width, ", ", first_row + t / width,
             ") channel ", c, " exceeds the file's maxval ", maxval, " (corrupt file?)");
      img.planes()(t, c) = value[v];
    }
  return img;
}

}  // namespace detail
BTFX_END_NAMESPACE
