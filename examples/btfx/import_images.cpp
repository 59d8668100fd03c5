// btfx import-images: a folder of measured images (UBO2003 names or a sampling list) to a .btf
// (docs/cli.md#import-images).
#include "import_job.hpp"

namespace cli {

int import_images(const std::vector<std::string>& argv) {
  const import_job job = parse_import_job(argv);
  const btfx::btf_file b(btfx::import_image_folder<float>(job.folder, job.p, job.meta, job.scratch));
  b.write(job.out, job.o);
  print_import_summary(job, b.fmf().width(), b.fmf().height(), b.fmf().components());
  return 0;
}

namespace {
const command_registrar import_registrar{{"import-images", import_usage, &import_images}};
}  // namespace

}  // namespace cli
