#pragma once
/// \file
/// \brief `extrapolation_report`: what a run of `extrapolate_to_file` did and measured, and its JSON form
/// (`write_extrapolation_report`, the one writer of that schema; `btfx compare` reads it back, docs/cli.md).

#include <btfx/core/atomic_file.hpp>
#include <btfx/core/direction.hpp>
#include <btfx/core/parallel.hpp>
#include <btfx/extrap/defocus_repair.hpp>
#include <btfx/features/registration.hpp>
#include <btfx/io/btf_file.hpp>
#include <btfx/io/pfm.hpp>
#include <btfx/core/json_writer.hpp>
#include <btfx/pipeline/pipeline_params.hpp>

#include <filesystem>
#include <optional>
#include <string>
#include <utility>
#include <vector>

BTFX_BEGIN_NAMESPACE

/// The report of one extrapolation job (`match_report`'s f_c, dimensions and stage times; `matches` stays
/// empty: the streamed run keeps only the distance statistics and, when asked, their map).
struct extrapolation_report : match_report {
  std::string sample, output;      ///< the files
  std::vector<std::string> scans;  ///< the scans' files
  std::string calibration;         ///< the calibration's file, or empty
  btf_kind sample_format = btf_kind::fmf, output_format = btf_kind::fmf;
  pipeline_params params;         ///< the settings of the run
  index_t width = 0, height = 0;  ///< the output, texels
  index_t sample_width = 0, sample_height = 0;
  bool split = false;                               ///< a part file of a split job
  index_t part = 1, parts = 1;                      ///< tile range `part` of `parts`
  index_t tile_count = 0, grid_tiles = 1;           ///< tiles written, tiles of the whole output
  index_t ranks = 1;                                ///< MPI ranks that wrote the file (btfx/mpi)
  topview_selection topview;                        ///< the sample directions paired with the scans
  std::optional<double> scan_dpi;                   ///< the raw scans' resolution, when given
  index_t scan_binning = 1;                         ///< the raw scans were binned by this as they were read
  double texel_dpi = 0;                             ///< the texel pitch
  std::optional<registration_result> registration;  ///< with register_scans (no images)
  std::optional<defocus_map> defocus;               ///< with repair_defocus
  double distance_mean = 0, distance_max = 0;       ///< of the matches' constraint distances
  image<float> distance_map;  ///< per output texel, when a report file was asked for (a whole file)
  double read_seconds = 0, prepare_seconds = 0, write_seconds = 0, total_seconds = 0;
};

/// `<report stem>.match_distance.pfm`: the per-texel distances beside a report (`btfx compare` looks there).
inline std::string match_distance_file(const std::string& report) {
  std::filesystem::path map(report);
  map.replace_extension(".match_distance.pfm");
  return map.string();
}

/// \brief The report as JSON; `map` is the per-texel distance map's file name relative to the report (empty:
/// none, as for a part of a split job).
template <class = void>
std::string extrapolation_report_json(const extrapolation_report& r, const std::string& map = {}) {
  const pipeline_params& p = r.params;
  json_writer j;
  j.begin_object();
  j.value("sample", r.sample)
      .value("sample_format", to_string(r.sample_format))
      .value("output_format", to_string(r.output_format));
  j.values("scans", r.scans).value("output", r.output);
  j.begin_object("parameters")
      .value("radius", (long long)p.extrapolation.features.radius)
      .value("w_s", p.extrapolation.features.w_s)
      .value("w_c", p.extrapolation.features.w_c)
      .value("method", to_string(p.method));
  if (p.method == extrapolation_method::knn_regression)
    j.value("neighbours", (long long)p.knn.neighbours)
        .value("bandwidth", p.knn.bandwidth)
        .value("metric", p.knn_learned_metric ? "learned" : "euclidean")
        .value("residual", p.knn.residual);
  j.value("search", to_string(p.search))
      .value("fine_descriptors", p.preparation.fine_descriptors)
      .value("threads", resolve_threads(p.extrapolation.search.threads))
      .value("tile_size", (long long)p.extrapolation.tile_width)
      .end();
  j.value("dimensions", (long long)r.dimensions)
      .value("width", (long long)r.width)
      .value("height", (long long)r.height);
  j.begin_object("tiles")
      .value("part", (long long)r.part)
      .value("parts", (long long)r.parts)
      .value("count", (long long)r.tile_count)
      .value("ranks", (long long)r.ranks)
      .end();
  j.begin_object("topview")
      .value("view", (long long)r.topview.view)
      .value("light_theta_deg", rad_to_deg(r.topview.light_theta))
      .values("lights", std::vector<long long>(r.topview.lights.begin(), r.topview.lights.end()))
      .end();
  j.values("histogram_alignment", r.alignment);
  if (!r.calibration.empty()) j.value("calibration", r.calibration);
  if (r.registration) {
    const registration_result& reg = *r.registration;
    j.begin_object("registration").value("scan_dpi", r.scan_dpi.value_or(0.0)).value("texel_dpi", r.texel_dpi);
    j.value("crop_x_texels", (long long)reg.crop_x).value("crop_y_texels", (long long)reg.crop_y);
    j.value("cue", reg.same_light ? "same-light" : "hue").value("defocus_sigma_px", reg.defocus_sigma_px);
    j.value("scan_binning", (long long)r.scan_binning).value("estimated_halved", (long long)reg.halvings);
    j.values("cut_px", std::vector<long long>{reg.cut_x[0], reg.cut_y[0], reg.cut_width, reg.cut_height});
    j.begin_array("scans");
    for (size_t o = 0; o < 4; ++o) {
      j.begin_object()
          .value("orientation_deg", (long long)(o * 90))
          .value("rotation_deg", reg.transforms[o].rotation_deg)
          .value("dx_px", reg.transforms[o].dx)
          .value("dy_px", reg.transforms[o].dy)
          .value("feature_correlation", reg.correlation[o]);
      if (r.defocus) j.value("defocus_repaired_texels", (long long)r.defocus->blurred[o]);
      j.end();
    }
    j.end().end();
  }
  j.begin_object("match_distance").value("mean", r.distance_mean).value("max", r.distance_max);
  if (!map.empty()) j.value("map", map);
  j.end();
  j.begin_object("seconds").value("read", r.read_seconds).value("prepare_scans", r.prepare_seconds);
  for (const auto& [name, sec] : r.stage_seconds) j.value(name, sec);
  j.value("write", r.write_seconds).value("total", r.total_seconds).end();
  j.end();
  return j.str();
}

/// \brief Writes the JSON report at `path` and, for a whole output with a distance map, the map beside it
/// (`match_distance_file`), each atomically.
template <class = void>
void write_extrapolation_report(const extrapolation_report& r, const std::string& path) {
  std::string map;
  if (!r.split && !r.distance_map.empty()) {
    const std::string file = match_distance_file(path);
    write_pfm(r.distance_map, file);
    map = std::filesystem::path(file).filename().string();
  }
  const std::string text = extrapolation_report_json(r, map);
  atomic_file f(path);
  f.write(text.data(), text.size());
  f.commit();
}

BTFX_END_NAMESPACE
