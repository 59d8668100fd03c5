// The job of `btfx extrapolate` (and of `btfx-mpi extrapolate`, which takes the same arguments): its options
// parsed, its inputs read and the scans prepared, its summary printed.
#pragma once

#include "cli.hpp"

#include <btfx/pipeline/extrapolate_to_file.hpp>

#include <chrono>
#include <functional>
#include <string>
#include <vector>

namespace cli {

/// The options of one `btfx extrapolate` run.
struct extrapolate_job {
  std::chrono::steady_clock::time_point start;
  std::string sample_path, debug_dir;
  btfx::pipeline_params p;
  btfx::extrapolation_output out;
  btfx::raw_scans raw;  ///< the scans' file names (images read by `read_and_prepare`)
  bool threads_given = false;
  /// How `read_and_prepare` reads a scan (default `btfx::read_image`) and, for a row share of the scans
  /// (btfx-mpi), which rows of how many they are.
  std::function<btfx::image<float>(const std::string&)> read_scan;
  btfx::index_t first_row = 0, whole_rows = 0;
};
/// Parses `btfx extrapolate`'s options; refuses an output that is one of the inputs, before any work.
extrapolate_job parse_extrapolate_job(const std::vector<std::string>& argv);

/// The sample read and the scans prepared (`btfx::prepare_scans`).
struct prepared_job {
  btfx::btf_file sample;
  btfx::prepared_scans prepared;
};
/// Reads the sample, the scans and the calibration and prepares the scans; with `pictures`, prints the defocus
/// repair and writes the --debug-dir pictures.
prepared_job read_and_prepare(extrapolate_job& job, bool pictures = true);

/// The lines `btfx extrapolate` prints after a run.
void print_extrapolation_summary(const extrapolate_job& job, const btfx::extrapolation_report& r);

extern const char* const extrapolate_usage;

}  // namespace cli
