#pragma once
/// \file
/// \brief Row shares of the scans: each rank of a distributed extrapolation holds only the image rows its tiles
/// read (plus the halo) and those of its bands of the global statistics, and the ranks measure the statistics
/// together (`mpi::band_split`): every band's sums reach every rank and are merged in band order, so f_c of
/// Eq. 2 and μ, σ of Eq. 4 are the bits one process computes (docs/scale-out.md).

#include <btfx/extrap/global_statistics.hpp>
#include <btfx/extrap/tile.hpp>
#include <btfx/mpi/communicator.hpp>
#include <btfx/mpi/distributed_svd.hpp>

#include <algorithm>
#include <utility>
#include <vector>

BTFX_BEGIN_NAMESPACE
namespace mpi {

/// Rows of the output per band of the global statistics on a row share (`measure_global_statistics`'s default).
inline constexpr index_t statistics_band_rows = 64;

/// \brief Bands policy of `measure_global_statistics` (extrap/global_statistics.hpp): this rank measures bands
/// `share_of(bands, rank, size)` and every rank gets all bands' sums in band order.
class band_split {
 public:
  explicit band_split(communicator c) : comm_(c) {}
  std::pair<index_t, index_t> range(index_t bands) const {
    const column_share s = share_of(bands, comm_.rank(), comm_.size());
    return {s.first, s.first + s.count};
  }
  std::vector<unsigned char> exchange(std::vector<unsigned char> mine) const { return comm_.all_gather(mine); }

 private:
  communicator comm_;
};

/// Image rows [first_row, first_row + rows) of every scan that one rank reads.
struct row_share {
  index_t first_row = 0, rows = 0;
};

/// \brief The rows rank `rank` of `ranks` needs of a `width` × `height` output in tiles of `tile_width` ×
/// `tile_height`: those of its tile range (`tile_grid::range(rank + 1, ranks)`) grown by `halo` rows (R plus the
/// features' footprint), and those of its bands of the statistics (`band_split`, bands of
/// `statistics_band_rows` and of `alignment_band_rows`).
inline row_share plan_row_share(index_t width, index_t height, index_t tile_width, index_t tile_height, index_t halo,
                                int rank, int ranks) {
  index_t y0 = height, y1 = 0;
  const tile_grid grid(width, height, tile_width, tile_height);
  const auto [t0, t1] = grid.range(rank + 1, ranks);
  if (t0 < t1) {
    y0 = std::max<index_t>(0, grid[t0].y - halo);
    y1 = std::min<index_t>(height, grid[t1 - 1].y + grid[t1 - 1].height + halo);
  }
  for (const index_t band : {statistics_band_rows, alignment_band_rows}) {
    const index_t bands = (height + band - 1) / band;
    const column_share s = share_of(bands, rank, ranks);
    if (s.count == 0) continue;
    y0 = std::min(y0, s.first * band);
    y1 = std::max(y1, std::min(height, (s.first + s.count) * band));
  }
  if (y1 <= y0) return {0, 1};  // nothing to do here: one row keeps the images valid
  return {y0, y1 - y0};
}

/// \brief `measure_global_statistics` of a row share (`scans.first_row`, `scans.whole_rows`) with the bands split
/// across the ranks of `comm`: the same statistics, bit for bit, as one process measuring the whole scans.
/// Collective.
template <class Features>
global_statistics<Features> measure_global_statistics(const communicator& comm, const image_set& sample_topviews,
                                                      const image_set& scans, const feature_params& p,
                                                      unsigned threads = 0) {
  return btfx::measure_global_statistics<Features>(sample_topviews, scans, p, threads, statistics_band_rows,
                                                   band_split(comm));
}

}  // namespace mpi
BTFX_END_NAMESPACE
