// btfx error: e of Sec. 4.1 between two .btf files, and SSIM of their renderings.
#include "pictures.hpp"

#include <cstdio>

namespace cli {

int error(const std::vector<std::string>& argv) {
  const args a(argv, {"threads"}, {"no-perceptual"});
  if (a.positional().size() != 2)
    btfx::detail::fail(btfx::errc::invalid_argument, "usage: btfx error REF.btf TEST.btf [--no-perceptual]");
  const any_btf ref = read_any_btf(a.positional()[0]);
  const any_btf test = read_any_btf(a.positional()[1]);
  // Linear pairs are compared in the compressed domain; a log-encoded FMF, a DFMF colour model other than
  // RGB, or an FMF/DFMF pair is decoded texel block by texel block (path decoded-stream).
  btfx::relative_error_result e;
  if (ref.kind == "fmf" && test.kind == "fmf") e = btfx::relative_error_any(ref.tsvd, test.tsvd);
  else if (ref.kind == "dfmf" && test.kind == "dfmf") e = btfx::relative_error(ref.dfmf, test.dfmf);
  else if (ref.kind == "fmf") e = btfx::relative_error(ref.tsvd, test.dfmf);
  else e = btfx::relative_error(ref.dfmf, test.tsvd);
  std::printf("relative_error_percent: %.6f\n", e.percent);
  std::printf("error_path: %s\n", e.path.c_str());
  if (!a.has("no-perceptual")) {
    // SSIM of tone-mapped renderings under the standard lights and views (docs/rendering.md#perceptual-error).
    btfx::perceptual_params p;
    p.threads = unsigned(a.integer("threads", 0, 0, 1024));
    const auto s = btfx::perceptual_error(as_tsvd(ref), as_tsvd(test), p);
    std::printf("perceptual_ssim: %.6f\n", s.mean_ssim);
    std::printf("perceptual_ssim_min: %.6f\n", s.min_ssim);
    std::printf("perceptual_conditions: %zu\n", s.per_condition.size());
  }
  return 0;
}

namespace {
const command_registrar error_registrar{{"error", "REF.btf TEST.btf [--no-perceptual] [--threads T]", &error}};
}  // namespace

}  // namespace cli
