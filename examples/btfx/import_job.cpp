// The job of `btfx import-images` and `btfx-mpi import-images`: options, the folder, the summary.
#include "import_job.hpp"

#include "bonn_files.hpp"

#include <cstdio>
#include <filesystem>

namespace cli {

const char* const import_usage =
    "DIR --sampling ubo2003|dome1|coarse|FILE --out OUT.btf [--k K] [--power-iterations Q] [--format fmf|dfmf] "
    "[--precision f16|f32|f64] [--scratch DIR]";

import_job parse_import_job(const std::vector<std::string>& argv) {
  import_job job;
  job.start = std::chrono::steady_clock::now();
  const args a(argv, {"sampling", "out", "k", "format", "precision", "scratch", "power-iterations"});
  if (a.positional().size() != 1)
    btfx::fail(btfx::errc::invalid_argument,
               "usage: btfx import-images DIR --sampling ubo2003|dome1|coarse|FILE --out OUT.btf [--k K]");
  job.dir = a.positional()[0], job.out = a.required("out"), job.scratch = a.get("scratch", "");
  const std::string sampling = a.required("sampling");
  // A sampling that names an existing file is a sampling list; otherwise a built-in sampling with UBO2003 names.
  job.folder = std::filesystem::is_regular_file(sampling)
                   ? btfx::read_sampling_list(sampling)
                   : btfx::find_ubo2003_images(job.dir, btfx::angular_sampling::by_name(sampling));
  job.p.components = index_t(a.integer("k", 16, 1, 1 << 20));
  job.p.power_iterations = int(a.integer("power-iterations", 2, 0, 16));
  job.meta.measurement_setup = "imported from " + std::filesystem::path(job.dir).filename().string();
  std::vector<std::string> inputs = job.folder.paths;
  if (std::filesystem::is_regular_file(sampling)) inputs.push_back(sampling);
  btfx::require_not_an_input(job.out, inputs);
  job.o.format = parse_format(a).value_or(btfx::btf_kind::fmf);
  job.o.scalar_size = parse_precision(a.get("precision", "f32"));
  return job;
}

void print_import_summary(const import_job& job, index_t width, index_t height, index_t components) {
  const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - job.start).count();
  std::printf("imported %zu images (%lld lights x %lld views, %lldx%lld) with k = %lld in %.3f s -> %s\n",
              job.folder.paths.size(), (long long)job.folder.sampling.light_count(),
              (long long)job.folder.sampling.view_count(), (long long)width, (long long)height, (long long)components,
              s, job.out.c_str());
}

}  // namespace cli
