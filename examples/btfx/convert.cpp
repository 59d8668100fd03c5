// btfx convert: FMF ↔ DFMF, precision and component count (docs/cli.md#convert).
#include "convert_job.hpp"

namespace cli {

int convert(const std::vector<std::string>& argv) {
  const convert_job job = parse_convert_job(argv);
  const btfx::btf_file b = btfx::btf_file::read(job.in);
  b.write(job.out, job.o);
  print_convert_summary(job, b.kind(), b.colour());
  return 0;
}

namespace {
const command_registrar convert_registrar{{"convert", convert_usage, &convert}};
}  // namespace

}  // namespace cli
