// btfx import-images: a folder of measured images (UBO2003 names or a sampling list) to a .btf
// (docs/cli.md#import-images).
#include "bonn_files.hpp"

#include <btfx/io/image_folder.hpp>

#include <chrono>
#include <cstdio>
#include <filesystem>

namespace cli {

int import_images(const std::vector<std::string>& argv) {
  const auto start = std::chrono::steady_clock::now();
  const args a(argv, {"sampling", "out", "k", "format", "precision", "scratch", "power-iterations"});
  if (a.positional().size() != 1)
    btfx::fail(btfx::errc::invalid_argument,
               "usage: btfx import-images DIR --sampling ubo2003|dome1|coarse|FILE --out OUT.btf [--k K]");
  const std::string dir = a.positional()[0], sampling = a.required("sampling"), out = a.required("out");
  // A sampling that names an existing file is a sampling list; otherwise a built-in sampling with UBO2003 names.
  const btfx::image_folder folder = std::filesystem::is_regular_file(sampling)
                                        ? btfx::read_sampling_list(sampling)
                                        : btfx::find_ubo2003_images(dir, btfx::angular_sampling::by_name(sampling));
  btfx::compression_params p;
  p.components = index_t(a.integer("k", 16, 1, 1 << 20));
  p.power_iterations = int(a.integer("power-iterations", 2, 0, 16));
  btfx::btf_metadata meta;
  meta.measurement_setup = "imported from " + std::filesystem::path(dir).filename().string();
  std::vector<std::string> inputs = folder.paths;
  if (std::filesystem::is_regular_file(sampling)) inputs.push_back(sampling);
  btfx::require_not_an_input(out, inputs);
  btfx::btf_write_options o;
  o.format = parse_format(a).value_or(btfx::btf_kind::fmf);
  o.scalar_size = parse_precision(a.get("precision", "f32"));
  const btfx::btf_file b(btfx::import_image_folder<float>(folder, p, meta, a.get("scratch", "")));
  b.write(out, o);
  const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  std::printf("imported %zu images (%lld lights x %lld views, %lldx%lld) with k = %lld in %.3f s -> %s\n",
              folder.paths.size(), (long long)folder.sampling.light_count(), (long long)folder.sampling.view_count(),
              (long long)b.fmf().width(), (long long)b.fmf().height(), (long long)b.fmf().components(), s, out.c_str());
  return 0;
}

namespace {
const command_registrar import_registrar{
    {"import-images",
     "DIR --sampling ubo2003|dome1|coarse|FILE --out OUT.btf [--k K] [--format fmf|dfmf] [--precision f16|f32|f64]",
     &import_images}};
}  // namespace

}  // namespace cli
