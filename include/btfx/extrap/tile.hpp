#pragma once
/// \file
/// \brief `tile` and `tile_grid`: the output of an extrapolation processed in rectangles, so working memory is
/// bounded by the tile, not the output, and a job splits by tile range across processes (`btfx extrapolate
/// --tiles I/N`, then `btfx merge`).

#include <btfx/core/error.hpp>
#include <btfx/core/parallel.hpp>

#include <algorithm>
#include <future>
#include <type_traits>
#include <utility>
#include <vector>

BTFX_BEGIN_NAMESPACE

/// \brief The output texels [x, x + width) × [y, y + height); texel (x', y') of the tile is row
/// (x' − x) + width · (y' − y) of anything computed for it (raster order, as the whole output).
struct tile {
  index_t x = 0, y = 0, width = 0, height = 0;
  index_t texels() const noexcept { return width * height; }
  bool empty() const noexcept { return width <= 0 || height <= 0; }
  /// Row `j` of the tile as a texel of the `output_width`-wide output (raster order).
  index_t texel_of(index_t j, index_t output_width) const noexcept {
    return x + j % width + output_width * (y + j / width);
  }
  /// The tile grown by `r` texels on every side and clipped to a `w` × `h` image: what a tile reads to compute
  /// C_R (Sec. 3.2.4) of its own texels, which reach R texels beyond it.
  tile halo(index_t r, index_t w, index_t h) const noexcept {
    const index_t x0 = std::max<index_t>(0, x - r), y0 = std::max<index_t>(0, y - r);
    const index_t x1 = std::min<index_t>(w, x + width + r), y1 = std::min<index_t>(h, y + height + r);
    return {x0, y0, x1 - x0, y1 - y0};
  }
  friend bool operator==(const tile& a, const tile& b) noexcept {
    return a.x == b.x && a.y == b.y && a.width == b.width && a.height == b.height;
  }
};

/// \brief A `width` × `height` output cut into tiles of at most `tile_width` × `tile_height`, numbered in
/// raster order; the last column and row of tiles are narrower when the sizes do not divide.
class tile_grid {
 public:
  tile_grid() = default;
  /// \throws btfx::error errc::invalid_argument for an empty output or a tile size below 1.
  tile_grid(index_t width, index_t height, index_t tile_width, index_t tile_height)
      : width_(width), height_(height), tw_(tile_width), th_(tile_height) {
    if (width < 1 || height < 1) detail::fail(errc::invalid_argument, "tile_grid: the output is ", width, "x", height);
    if (tile_width < 1 || tile_height < 1)
      detail::fail(errc::invalid_argument, "tile_grid: tile size ", tile_width, "x", tile_height,
                   " must be at least 1x1");
    columns_ = (width + tile_width - 1) / tile_width;
    rows_ = (height + tile_height - 1) / tile_height;
  }
  index_t width() const noexcept { return width_; }
  index_t height() const noexcept { return height_; }
  index_t tile_width() const noexcept { return tw_; }
  index_t tile_height() const noexcept { return th_; }
  /// Number of tiles.
  index_t size() const noexcept { return columns_ * rows_; }
  /// Tile i (raster order).
  tile operator[](index_t i) const noexcept {
    const index_t cx = i % columns_, cy = i / columns_;
    const index_t x = cx * tw_, y = cy * th_;
    return {x, y, std::min(tw_, width_ - x), std::min(th_, height_ - y)};
  }
  /// \brief Tiles [first, last) of range `part` (1 … `parts`): consecutive tiles, the ranges as equal as whole
  /// tiles allow. More parts than tiles leaves some ranges empty.
  /// \throws btfx::error errc::invalid_argument unless 1 ≤ part ≤ parts.
  std::pair<index_t, index_t> range(index_t part, index_t parts) const {
    if (parts < 1 || part < 1 || part > parts)
      detail::fail(errc::invalid_argument, "tile range ", part, "/", parts, ": need 1 ≤ I ≤ N");
    return {size() * (part - 1) / parts, size() * part / parts};
  }

 private:
  index_t width_ = 0, height_ = 0, tw_ = 1, th_ = 1, columns_ = 0, rows_ = 0;
};

/// \brief Tiles [first, last) of `grid`, `threads` at a time: `work(tile, inner_threads)` computes a tile's
/// result on a worker, `sink(tile, result)` takes the results on the calling thread in tile order (so a writer
/// needs no lock and output does not depend on the thread count).
///
/// Tiles run in batches of `threads`; the next batch is computed while `sink` consumes the current one, so
/// writing overlaps the search. At most two batches of results are held. When a batch has fewer tiles than
/// threads (small outputs, the last batch), each tile's `work` gets the spare threads as `inner_threads`.
/// The first exception of `work` or `sink` is rethrown after every started worker has finished.
/// \param threads 0 = all hardware threads
template <class Work, class Sink>
void run_tiles(const tile_grid& grid, index_t first, index_t last, unsigned threads, Work&& work, Sink&& sink) {
  using result = std::decay_t<decltype(work(tile{}, 1u))>;
  threads = resolve_threads(threads);
  const auto compute = [&](index_t b) {
    const index_t e = std::min<index_t>(last, b + index_t(threads));
    const unsigned inner = std::max(1u, threads / unsigned(e - b));
    std::vector<result> out(size_t(e - b));
    parallel_for(e - b, threads, [&](index_t i0, index_t i1) {
      for (index_t i = i0; i < i1; ++i) out[size_t(i)] = work(grid[b + i], inner);
    });
    return out;
  };
  if (first >= last) return;
  std::vector<result> current = compute(first);
  for (index_t b = first; b < last; b += index_t(threads)) {
    const index_t next = b + index_t(threads);
    std::future<std::vector<result>> ahead;  // its destructor waits, also when sink throws
    if (next < last) ahead = std::async(std::launch::async, compute, next);
    for (index_t i = b; i < std::min(last, next); ++i) sink(grid[i], std::move(current[size_t(i - b)]));
    if (next < last) current = ahead.get();
  }
}

BTFX_END_NAMESPACE
