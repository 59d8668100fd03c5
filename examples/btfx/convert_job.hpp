// The job of `btfx convert` (and of `btfx-mpi convert`, which takes the same arguments).
#pragma once

#include "cli.hpp"

#include <btfx/io/btf_file.hpp>

#include <string>
#include <vector>

namespace cli {

/// The options of one `btfx convert` run, its output checked against its input.
struct convert_job {
  std::string in, out, precision;
  btfx::btf_write_options o;  ///< `format` and `colour` unset keep the input's
};
convert_job parse_convert_job(const std::vector<std::string>& argv);
/// The line `btfx convert` prints: from what (of layout `from`) into what.
void print_convert_summary(const convert_job& job, btfx::btf_kind from, btfx::colour_model from_colour);

extern const char* const convert_usage;

}  // namespace cli
