// btfx extrapolate: Sec. 3.2.2–3.3, from a sample .btf and four scans to the large sample's .btf
// (btfx::prepare_scans, then btfx::extrapolate_to_file).
#include "extrapolate_job.hpp"

namespace cli {

int extrapolate(const std::vector<std::string>& argv) {
  extrapolate_job job = parse_extrapolate_job(argv);
  prepared_job in = read_and_prepare(job);
  const btfx::extrapolation_report r = btfx::extrapolate_to_file(in.sample, std::move(in.prepared), job.p, job.out);
  print_extrapolation_summary(job, r);
  return 0;
}

namespace {
const command_registrar extrapolate_registrar{{"extrapolate", extrapolate_usage, &extrapolate}};
}  // namespace

}  // namespace cli
