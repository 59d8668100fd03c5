#pragma once
/// \file
/// \brief `read_binned_image`: an image file read row by row and binned b × b on the way (the mean of each block,
/// summed in double), so a scan far larger than memory — a full A4 glass at 1200 dpi is 10 205 × 14 031 pixels,
/// 1.7 GB as float RGB — never exists whole. Each raw row passes through a callback first: a per-pixel step that
/// must see the raw values (the colour correction, which is not linear; counting saturated pixels) runs there.

#include <btfx/io/image_file.hpp>

#include <algorithm>
#include <string>
#include <vector>

BTFX_BEGIN_NAMESPACE

/// \brief The image at `path` binned by `factor`: output pixel (x, y) is the mean of input pixels [x b, (x + 1) b) ×
/// [y b, (y + 1) b); the last w mod b columns and h mod b rows are dropped, as a scanner's binning does.
/// `on_row(y, values, width, channels)` sees each raw row that is binned, interleaved (x · channels + c), before
/// it is summed, and may change it in place. PNG (not interlaced), PGM/PPM and PFM are read row by row; other
/// files are decoded whole first.
/// \throws btfx::error as `read_image`; `errc::invalid_argument` unless 1 ≤ factor ≤ the shorter side.
template <class OnRow>
image<float> read_binned_image(const std::string& path, index_t factor, OnRow&& on_row) {
  const image_shape shape = read_image_shape(path);
  const index_t w = shape.width, h = shape.height, nc = shape.channels;
  if (factor < 1 || factor > std::min(w, h))
    detail::fail(errc::invalid_argument, "'", path, "': binning by ", factor, " needs 1 … ", std::min(w, h),
                 " (the shorter side of the ", w, "x", h, " image)");
  const index_t ow = w / factor, oh = h / factor;
  image<float> out(ow, oh, nc);
  std::vector<float> row(static_cast<size_t>(w * nc));
  std::vector<double> sum(static_cast<size_t>(ow * nc));
  const double scale = 1.0 / double(factor * factor);
  auto add = [&](index_t y) {  // `row` holds raw row y
    on_row(y, row.data(), w, nc);
    for (index_t x = 0; x < ow * factor; ++x)
      for (index_t c = 0; c < nc; ++c) sum[size_t((x / factor) * nc + c)] += double(row[size_t(x * nc + c)]);
    if ((y + 1) % factor) return;
    for (index_t x = 0; x < ow; ++x)
      for (index_t c = 0; c < nc; ++c) out(x, y / factor, c) = float(sum[size_t(x * nc + c)] * scale);
    std::fill(sum.begin(), sum.end(), 0.0);
  };
  auto add_rows = [&](const image<float>& img, index_t y0) {  // rows of `img` are raw rows y0, y0 + 1, …
    for (index_t y = 0; y < img.height() && y0 + y < oh * factor; ++y) {
      for (index_t x = 0; x < w; ++x)
        for (index_t c = 0; c < nc; ++c) row[size_t(x * nc + c)] = img(x, y, c);
      add(y0 + y);
    }
  };
  const detail::image_format format = detail::image_format_of(path);
  if (format == detail::image_format::png) {
    detail::png_row_reader reader(path);
    if (!reader.interlaced()) {
      for (index_t y = 0; y < oh * factor; ++y) {
        reader.next(row.data());
        add(y);
      }
      return out;
    }
  }
  if (format == detail::image_format::png || format == detail::image_format::other) {
    add_rows(read_image(path), 0);
    return out;
  }
  const index_t band = factor * std::max<index_t>(1, 64 / factor);  // whole blocks, about 64 rows
  for (index_t y0 = 0; y0 < oh * factor; y0 += band)
    add_rows(read_image_rows(path, y0, std::min(oh * factor, y0 + band)), y0);
  return out;
}

/// `read_binned_image` without a step on the raw rows.
inline image<float> read_binned_image(const std::string& path, index_t factor) {
  return read_binned_image(path, factor, [](index_t, float*, index_t, index_t) {});
}

BTFX_END_NAMESPACE
