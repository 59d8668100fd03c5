// The job of `btfx convert` and `btfx-mpi convert`: options and the summary.
#include "convert_job.hpp"

#include "bonn_files.hpp"

#include <cstdio>

namespace cli {

const char* const convert_usage =
    "IN.btf OUT.btf [--format fmf|dfmf] [--precision f16|f32|f64] [--k K] [--colour rgb|ylog_u_over_y]";

convert_job parse_convert_job(const std::vector<std::string>& argv) {
  const args a(argv, {"format", "precision", "k", "colour"});
  if (a.positional().size() != 2) btfx::fail(btfx::errc::invalid_argument, "usage: btfx convert ", convert_usage);
  convert_job job;
  job.in = a.positional()[0], job.out = a.positional()[1];
  btfx::require_not_an_input(job.out, {job.in});
  job.precision = a.get("precision", "f32");
  job.o.format = parse_format(a);
  job.o.scalar_size = parse_precision(job.precision);
  job.o.components = index_t(a.integer("k", 0, 1, 1 << 30));
  if (a.has("colour")) job.o.colour = parse_colour_model(a.get("colour", ""));
  return job;
}

void print_convert_summary(const convert_job& job, btfx::btf_kind from, btfx::colour_model from_colour) {
  const btfx::btf_kind to = job.o.format.value_or(from);
  const bool dfmf = to == btfx::btf_kind::dfmf;
  std::printf("converted %s (%s) -> %s (%s, %s%s%s)\n", job.in.c_str(), btfx::to_string(from), job.out.c_str(),
              btfx::to_string(to), job.precision.c_str(), dfmf ? ", colour " : "",
              dfmf ? btfx::to_string(job.o.colour.value_or(from_colour)) : "");
}

}  // namespace cli
