// The job of `btfx import-images` (and of `btfx-mpi import-images`, which takes the same arguments).
#pragma once

#include "cli.hpp"

#include <btfx/btf/metadata.hpp>
#include <btfx/io/btf_file.hpp>
#include <btfx/io/image_folder.hpp>

#include <chrono>
#include <string>
#include <vector>

namespace cli {

/// The options of one `btfx import-images` run, its folder found and its output checked against its inputs.
struct import_job {
  std::chrono::steady_clock::time_point start;
  std::string dir, out, scratch;
  btfx::image_folder folder;
  btfx::compression_params p;
  btfx::btf_metadata meta;
  btfx::btf_write_options o;
};
import_job parse_import_job(const std::vector<std::string>& argv);
/// The line `btfx import-images` prints: what was imported, into what, in how long.
void print_import_summary(const import_job& job, index_t width, index_t height, index_t components);

extern const char* const import_usage;

}  // namespace cli
