#pragma once
/// \file
/// \brief `extrapolate_to_file`: Sec. 3.3 (or Sec. 4.1's texture optimisation) from a sample and prepared scans
/// to the large sample's .btf, tile by tile with the global statistics of the whole output, each finished tile
/// streamed to the file (`progressive_btf_writer`) or to a part file of a split job (`btf_part_writer`), and
/// the report (`extrapolation_report`).

#include <btfx/core/atomic_file.hpp>
#include <btfx/extrap/pixel_extrapolator.hpp>
#include <btfx/extrap/texture_optimisation.hpp>
#include <btfx/io/btf_file.hpp>
#include <btfx/io/progressive_btf.hpp>
#include <btfx/pipeline/extrapolation_report.hpp>
#include <btfx/pipeline/pipeline_params.hpp>
#include <btfx/pipeline/scan_preparation.hpp>
#include <btfx/pipeline/search_choice.hpp>

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <functional>
#include <optional>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

BTFX_BEGIN_NAMESPACE

/// Tile range `part` of `parts` (1 ≤ part ≤ parts) of a job split over processes (`btfx extrapolate --tiles I/N`).
struct tile_part {
  index_t part = 1, parts = 1;
};

/// Where and how `extrapolate_to_file` writes.
struct extrapolation_output {
  std::string path;                ///< --out: the .btf, or the part file with `tiles`
  std::string report;              ///< --report: the JSON report (and its distance map beside); empty = none
  std::optional<btf_kind> format;  ///< --format; unset = the sample's (a conversion holds the output in memory)
  int scalar_size = 4;             ///< --precision: 2, 4 or 8 bytes
  std::optional<tile_part> tiles;  ///< --tiles I/N: only those tiles, into a part file (`merge_btf_parts` joins them)
  double read_seconds = 0;         ///< the caller's time reading the inputs, for the report
  /// After each tile written, on the calling thread: (tiles done, tiles of this run).
  std::function<void(index_t done, index_t total)> progress;
};

/// The files a job writes: the output, and the report and its distance map when asked for.
inline std::vector<std::string> output_files(const extrapolation_output& out) {
  std::vector<std::string> files{out.path};
  if (!out.report.empty()) files.push_back(out.report), files.push_back(match_distance_file(out.report));
  return files;
}

/// The files a job reads: the sample and `prepared.inputs` (scans, calibration).
template <class = void>
std::vector<std::string> job_inputs(const btf_file& sample, const prepared_scans& prepared) {
  std::vector<std::string> in;
  if (!sample.path().empty()) in.push_back(sample.path());
  in.insert(in.end(), prepared.inputs.begin(), prepared.inputs.end());
  return in;
}

/// \brief What decides the bytes of a split job's output, so `merge_btf_parts` refuses parts of different jobs:
/// every setting but the output, report, threads and progress; the input files by name and size (paths differ
/// between machines).
template <class = void>
std::string job_description(const btf_file& sample, const prepared_scans& prepared, const pipeline_params& p,
                            const extrapolation_output& out) {
  auto file = [](const std::string& path) {
    std::error_code ec;
    const auto size = std::filesystem::file_size(path, ec);
    return std::filesystem::path(path).filename().string() + ":" + (ec ? std::string("?") : std::to_string(size));
  };
  const scan_preparation_params& s = p.preparation;
  const extrapolation_params& e = p.extrapolation;
  std::ostringstream job;
  job.precision(17);
  job << "btfx extrapolate; parts " << (out.tiles ? out.tiles->parts : 1) << "; sample "
      << (sample.path().empty() ? std::string("(in memory)") : file(sample.path())) << "; scans";
  for (const std::string& f : prepared.inputs) job << " " << file(f);
  job << "; radius " << e.features.radius << "; ws " << e.features.w_s << "; wc " << e.features.w_c << "; method "
      << to_string(p.method) << "; search " << to_string(p.search) << "; eps " << e.search.eps << "; pca-components "
      << p.search_params.pca.components << "; pca-candidates " << p.search_params.pca.candidates << "; seed "
      << p.search_params.seed << "; format " << to_string(out.format.value_or(sample.kind())) << "; precision "
      << out.scalar_size << "; scan-dpi " << s.scan_dpi.value_or(0) << "; texel-dpi " << prepared.texel_dpi
      << "; tile-size " << e.tile_width << "x" << e.tile_height << "; topview " << e.topview_theta_deg;
  if (s.calibration) job << "; calibration";
  if (s.register_scans) job << "; register";
  if (s.max_shift_mm) job << "; max-shift " << *s.max_shift_mm;
  if (s.same_light) job << "; same-light " << to_string(*s.same_light);
  if (s.fine_descriptors) job << "; fine-descriptors";
  if (s.repair_defocus) job << "; repair-defocus";
  return job.str();
}

namespace detail {
using pipeline_features = features<surface_descriptor, colour>;

inline double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

/// The rules of `extrapolate_to_file`, checked before any work; each message names the CLI option.
template <class = void>
void check_extrapolation_job(const btf_file& sample, const prepared_scans& prepared, const pipeline_params& p,
                             const extrapolation_output& out) {
  if (out.path.empty()) fail(errc::invalid_argument, "extrapolate_to_file: no output path");
  if (out.tiles && out.format.value_or(sample.kind()) != sample.kind())
    fail(errc::invalid_argument, "--tiles writes the sample's format (", to_string(sample.kind()),
         "); convert the merged file with btfx convert");
  if (p.method != extrapolation_method::pixel) {
    if (sample.kind() != btf_kind::fmf)
      fail(errc::invalid_argument, "--method ", to_string(p.method),
           " needs an FMF (TSVD) sample: btfx convert --format fmf first");
    if (out.tiles)
      fail(errc::invalid_argument, "--tiles needs --method pixel (", to_string(p.method), " is not tiled)");
  }
  for (const std::string& file : output_files(out)) require_not_an_input(file, job_inputs(sample, prepared));
}

/// The report's fields that the job decides before any matching (inputs, settings, sizes, scan preparation).
template <class = void>
extrapolation_report begin_report(const btf_file& sample, const prepared_scans& prepared, const pipeline_params& p,
                                  const extrapolation_output& out) {
  extrapolation_report r;
  r.sample = sample.path();
  r.output = out.path;
  r.calibration = p.preparation.calibration_file;
  r.scans = prepared.inputs;
  if (!r.calibration.empty() && !r.scans.empty()) r.scans.pop_back();
  r.sample_format = sample.kind();
  r.output_format = out.format.value_or(sample.kind());
  r.params = p;
  r.params.preparation.calibration.reset();  // the file names it
  r.width = prepared.images[0].width(), r.height = prepared.images.output_rows();
  r.sample_width = sample.width(), r.sample_height = sample.height();
  r.split = bool(out.tiles);
  if (out.tiles) r.part = out.tiles->part, r.parts = out.tiles->parts;
  r.topview = prepared.topview;
  r.scan_dpi = prepared.scan_dpi;
  r.scan_binning = prepared.binned;
  r.texel_dpi = prepared.texel_dpi;
  r.registration = prepared.registration;
  r.defocus = prepared.defocus;
  r.read_seconds = out.read_seconds;
  r.prepare_seconds = prepared.seconds;
  return r;
}

/// \brief Sec. 3.3 for tile range `part` of the output's tile grid with the `Search` policy (the part of
/// `extrapolate_to_file` that a distributed job shares, btfx/mpi): prepares the extrapolator on the whole scans
/// (global statistics, so the range does not change a texel's result), then matches the range `threads` tiles
/// at a time and hands each finished tile to `write(tile, match)` on the calling thread, in tile order. The
/// report gets the stages, the statistics, the tile counts, the distances (mean and max of the range; the map
/// where `r.distance_map` is allocated) and the write time. With `measured`, the statistics of the whole output
/// are those (a row share of the scans, btfx/mpi), not measured here. \return the tile grid of the whole output
template <class Search, class Write>
tile_grid extrapolate_tile_range(const btf_file& sample, prepared_scans& prepared, const pipeline_params& p,
                                 const extrapolation_output& out, Search search, tile_part part, Write&& write,
                                 extrapolation_report& r,
                                 const global_statistics<pipeline_features>* measured = nullptr) {
  pixel_extrapolator<pipeline_features, Search> x(std::move(search));
  const image_set& scans = prepared.images;
  if (measured) x.prepare(sample_topviews(sample, prepared), *measured, p.extrapolation);
  else x.prepare(sample_topviews(sample, prepared), scans, p.extrapolation);
  r.stage_seconds.emplace_back("topview", prepared.topview_seconds);
  for (const auto& st : x.stage_seconds()) r.stage_seconds.push_back(st);
  r.alignment = x.statistics().alignment;
  r.dimensions = x.statistics().dimensions;

  const tile_grid grid = x.grid(p.extrapolation);
  const auto [first, last] = grid.range(part.part, part.parts);
  r.tile_count = last - first;
  r.grid_tiles = grid.size();
  // The mean and max distance, summed as the tiles arrive (in texel order): all of them would cost 8 bytes per texel.
  double sum = 0;
  std::size_t count = 0;
  index_t done = 0;
  // Tiles are matched `threads` at a time while this thread writes the finished ones, in tile order.
  const auto t0 = std::chrono::steady_clock::now();
  x.match_tiles(scans, first, last, p.extrapolation, [&](const tile& t, const match_result& m) {
    const auto t1 = std::chrono::steady_clock::now();
    write(t, m);
    for (index_t j = 0; j < t.texels() && !r.distance_map.empty(); ++j)
      r.distance_map.planes()(t.texel_of(j, r.width), 0) = float(m.distance[size_t(j)]);
    for (double v : m.distance) sum += v, r.distance_max = std::max(r.distance_max, v);
    count += m.distance.size();
    r.write_seconds += seconds_since(t1);
    if (out.progress) out.progress(++done, r.tile_count);
  });
  // Writing overlaps the search; "search" is the wall time of the tile loop not spent in writing.
  r.stage_seconds.emplace_back("search", seconds_since(t0) - r.write_seconds);
  r.distance_mean = sum / double(std::max<std::size_t>(1, count));
  return grid;
}

/// Sec. 3.3 tile by tile: each tile's eigen-texture rows to the file (or the part file) as it arrives.
template <class Search>
void extrapolate_tiles(const btf_file& sample, prepared_scans& prepared, const pipeline_params& p,
                       const extrapolation_output& out, Search search, extrapolation_report& r) {
  const bool same_format = r.output_format == sample.kind();
  std::optional<progressive_btf_writer> whole;
  std::optional<btf_part_writer> piece;
  if (same_format) {
    btf_file_layout layout = sample.layout(r.width, r.height, out.scalar_size, out.path);
    if (out.tiles)
      piece.emplace(std::move(layout), out.path, out.tiles->part, out.tiles->parts,
                    job_description(sample, prepared, p, out));
    else whole.emplace(std::move(layout), out.path);
  }
  std::vector<btf_file::matrix> in_memory;  // only for a format conversion
  if (!same_format)
    for (index_t b = 0; b < sample.blocks(); ++b)
      in_memory.emplace_back(r.width * r.height, sample.eigen_textures(b).cols());
  extrapolate_tile_range(
      sample, prepared, p, out, std::move(search), out.tiles.value_or(tile_part{}),
      [&](const tile& t, const match_result& m) {
        for (index_t b = 0; b < sample.blocks(); ++b) {
          if (whole) {  // gathered from the sample's rows straight into the file: no copy of the tile
            whole->write_tile_rows(b, t.x, t.y, t.width, t.height, sample.eigen_textures(b), m.index);
            continue;
          }
          const auto rows = copy_eigen_texture_rows<float>(sample.eigen_textures(b), m);
          if (piece) piece->write_tile(b, t.x, t.y, t.width, t.height, rows);
          if (!same_format)
            for (index_t j = 0; j < t.texels(); ++j) in_memory[size_t(b)].row(t.texel_of(j, r.width)) = rows.row(j);
        }
      },
      r);
  const auto t2 = std::chrono::steady_clock::now();
  if (whole) whole->commit();
  if (piece) piece->commit();
  if (!same_format) {
    btf_write_options o;
    o.format = r.output_format;
    o.scalar_size = out.scalar_size;
    sample.with_eigen_textures(std::move(in_memory), r.width, r.height).write(out.path, o);
  }
  r.write_seconds += seconds_since(t2);
}

/// A whole-output extrapolator (Sec. 4.1's texture optimisation, K-nearest regression): the eigen-texture rows
/// of the whole output at once, so untiled, from the TSVD sample itself.
template <class Extrapolator>
void extrapolate_whole(Extrapolator&& x, const btf_file& sample, prepared_scans& prepared, const pipeline_params& p,
                       const extrapolation_output& out, extrapolation_report& r) {
  auto e = x.run(sample.fmf(), std::move(prepared.images), p.extrapolation);
  r.topview = e.topview;
  const std::vector<double>& d = e.matches.distance;
  for (index_t t = 0; t < index_t(d.size()) && !r.distance_map.empty(); ++t)
    r.distance_map.planes()(t, 0) = float(d[size_t(t)]);
  double sum = 0;
  for (double v : d) sum += v, r.distance_max = std::max(r.distance_max, v);
  r.distance_mean = sum / double(std::max<std::size_t>(1, d.size()));
  r.alignment = std::move(e.alignment);
  r.dimensions = e.dimensions;
  r.stage_seconds = std::move(e.stage_seconds);
  r.tile_count = 1;
  const auto t0 = std::chrono::steady_clock::now();
  btf_write_options o;
  o.format = r.output_format;
  o.scalar_size = out.scalar_size;
  btf_file(std::move(e.btf)).write(out.path, o);
  r.write_seconds = seconds_since(t0);
}
}  // namespace detail

/// \brief The whole extrapolation after `prepare_scans`: checks the job (an output that is one of its inputs,
/// --tiles with a format conversion or texture optimisation, …), matches the scans against the sample's
/// topview images with the chosen search policy (`p.search`) and writes `out.path` — the sample's layout
/// streamed tile by tile, `p.extrapolation.search.threads` tiles at a time, or a part file of tile range
/// `out.tiles`, or another layout converted in memory — then the report when `out.report` is set.
/// A DFMF sample is matched on its decoded topview images and every channel's rows are copied (no
/// re-compression). Nothing appears under `out.path` unless the run succeeds.
/// \return the report (also written to `out.report` when set)
/// \throws btfx::error errc::invalid_argument for a job that cannot work; whatever reading or writing throws
template <class = void>
extrapolation_report extrapolate_to_file(const btf_file& sample, prepared_scans prepared, const pipeline_params& p,
                                         const extrapolation_output& out) {
  detail::check_extrapolation_job(sample, prepared, p, out);
  const auto start = std::chrono::steady_clock::now();
  extrapolation_report r = detail::begin_report(sample, prepared, p, out);
  if (!out.report.empty() && !out.tiles) r.distance_map = image<float>(r.width, r.height, 1);
  if (p.method == extrapolation_method::texture_optimisation)
    detail::extrapolate_whole(texture_optimisation_extrapolator<detail::pipeline_features>(), sample, prepared, p, out,
                              r);
  else if (p.method == extrapolation_method::knn_regression && p.knn_learned_metric)
    detail::extrapolate_whole(knn_regression_extrapolator<detail::pipeline_features, learned_metric<>>(
                                  p.knn, learned_metric<>(sample.fmf().eigen_textures())),
                              sample, prepared, p, out, r);
  else if (p.method == extrapolation_method::knn_regression)
    detail::extrapolate_whole(knn_regression_extrapolator<detail::pipeline_features>(p.knn), sample, prepared, p, out,
                              r);
  else
    with_search_policy(p.search, p.search_params,
                       [&](auto search) { detail::extrapolate_tiles(sample, prepared, p, out, std::move(search), r); });
  r.total_seconds = out.read_seconds + prepared.seconds + detail::seconds_since(start);
  if (!out.report.empty()) write_extrapolation_report(r, out.report);
  return r;
}

#ifdef BTFX_EXTERN_PIPELINE  // opt-in: instantiated once, in the TU that includes <btfx/pipeline/instances.hpp>
extern template extrapolation_report extrapolate_to_file<>(const btf_file&, prepared_scans, const pipeline_params&,
                                                           const extrapolation_output&);
#endif

BTFX_END_NAMESPACE
