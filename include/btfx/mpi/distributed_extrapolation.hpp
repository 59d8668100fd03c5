#pragma once
/// \file
/// \brief `mpi::extrapolate_to_file`: `extrapolate_to_file` on the ranks of an MPI job. The output's tiles are
/// split into one consecutive range per rank (`tile_grid::range(rank + 1, ranks)`), every rank matches its
/// range and writes it into the one output file (`collective_btf_writer`); the file appears when all ranks
/// have written their share. It is byte for byte the file of one process (docs/scale-out.md).

#include <btfx/mpi/collective_btf_writer.hpp>
#include <btfx/mpi/communicator.hpp>
#include <btfx/mpi/row_share.hpp>
#include <btfx/pipeline/extrapolate_to_file.hpp>

#include <chrono>
#include <exception>
#include <optional>
#include <string>
#include <vector>

BTFX_BEGIN_NAMESPACE
namespace mpi {

namespace detail {
/// The rules of a distributed job on top of `extrapolate_to_file`'s; each message names the CLI option.
template <class = void>
void check_distributed_job(const btf_file& sample, const pipeline_params& p, const extrapolation_output& out) {
  if (out.tiles)
    btfx::fail(errc::invalid_argument, "--tiles: btfx-mpi splits the tiles by rank and writes one file; leave it out");
  if (p.method != extrapolation_method::pixel)
    btfx::fail(errc::invalid_argument, "--method ", to_string(p.method),
               " extrapolates the whole output at once and is not distributed; run it with btfx");
  if (out.format.value_or(sample.kind()) != sample.kind())
    btfx::fail(errc::invalid_argument, "--format: btfx-mpi writes the sample's format (", to_string(sample.kind()),
               "); convert the file with btfx convert");
}
}  // namespace detail

/// \brief The extrapolation of `extrapolate_to_file` by every rank of `comm` (collective: every rank calls it
/// with the same sample, prepared scans and settings). Each rank matches its tile range with
/// `p.extrapolation.search.threads` threads and writes it into `out.path` through MPI-IO; rank 0 writes the frame
/// and, when `out.report` is set, the report (distances reduced over all ranks, the distance map gathered).
/// The global statistics (f_c of Eq. 2, μ and σ of Eq. 4) are those of the whole scans: measured by every rank on
/// whole scans, or, when `prepared.images` is a row share (`image_set::first_row`, `whole_rows`; `plan_row_share`),
/// by all ranks together, band by band in band order; the PCA basis comes from the sample. So the file does not
/// depend on the number of ranks: it equals the one-process output byte for byte.
/// \return the report (on every rank; stage times are this rank's)
/// \throws btfx::error on every rank when any rank fails, naming that rank and its cause; nothing then
/// appears under `out.path`
template <class = void>
extrapolation_report extrapolate_to_file(const communicator& comm, const btf_file& sample, prepared_scans prepared,
                                         const pipeline_params& p, const extrapolation_output& out) {
  comm.step("extrapolate " + out.path, [&] {
    detail::check_distributed_job(sample, p, out);
    btfx::detail::check_extrapolation_job(sample, prepared, p, out);
  });
  const auto start = std::chrono::steady_clock::now();
  // A row share (`prepared.images.whole_rows`): the statistics of the whole output, measured by all ranks.
  std::optional<global_statistics<btfx::detail::pipeline_features>> measured;
  if (prepared.images.whole_rows > 0) {
    comm.step("statistics of " + out.path, [&] {
      validate_image_set(prepared.images, "scan");
      sample_topviews(sample, prepared);
    });
    measured = measure_global_statistics<btfx::detail::pipeline_features>(comm, sample_topviews(sample, prepared),
                                                                          prepared.images, p.extrapolation.features,
                                                                          p.extrapolation.search.threads);
  }
  extrapolation_report r = btfx::detail::begin_report(sample, prepared, p, out);
  r.ranks = comm.size();
  collective_btf_writer file(comm, sample.layout(r.width, r.height, out.scalar_size, out.path), out.path);
  std::vector<float> distances;  // this rank's, tile by tile
  double texels_here = 0;
  tile_grid grid;
  std::exception_ptr failure;
  try {
    const tile_part mine{comm.rank() + 1, comm.size()};
    with_search_policy(p.search, p.search_params, [&](auto search) {
      grid = btfx::detail::extrapolate_tile_range(
          sample, prepared, p, out, std::move(search), mine,
          [&](const tile& t, const match_result& m) {
            for (index_t b = 0; b < sample.blocks(); ++b)
              file.write_tile_rows(b, t.x, t.y, t.width, t.height, sample.eigen_textures(b), m.index);
            texels_here += double(t.texels());
            if (!out.report.empty()) distances.insert(distances.end(), m.distance.begin(), m.distance.end());
          },
          r, measured ? &*measured : nullptr);
    });
  } catch (...) {
    failure = std::current_exception();
  }
  const auto t0 = std::chrono::steady_clock::now();
  file.commit(failure);
  r.write_seconds += btfx::detail::seconds_since(t0);

  // The job's distances: the sum of each rank's (mean × texels), the largest, and the map in tile order.
  const double texels = double(r.width) * double(r.height);
  r.distance_mean = comm.sum(r.distance_mean * texels_here) / texels;
  r.distance_max = comm.max(r.distance_max);
  r.tile_count = index_t(comm.sum(double(r.tile_count)));
  r.total_seconds = out.read_seconds + prepared.seconds + btfx::detail::seconds_since(start);
  if (out.report.empty()) return r;
  const std::vector<float> all = comm.gather(distances, 0);
  std::exception_ptr report_failure;
  if (comm.rank() == 0) {
    try {
      r.distance_map = image<float>(r.width, r.height, 1);
      std::size_t at = 0;
      for (index_t i = 0; i < grid.size(); ++i) {
        const tile t = grid[i];
        for (index_t j = 0; j < t.texels(); ++j) r.distance_map.planes()(t.texel_of(j, r.width), 0) = all[at++];
      }
      write_extrapolation_report(r, out.report);
    } catch (...) {
      report_failure = std::current_exception();
    }
  }
  comm.agree(report_failure, "report " + out.report);
  return r;
}

}  // namespace mpi
BTFX_END_NAMESPACE
