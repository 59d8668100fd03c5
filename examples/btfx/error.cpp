// btfx error: e of Sec. 4.1 between two .btf files, and SSIM of their renderings.
#include "pictures.hpp"

#include <btfx/btf/decoded_error.hpp>
#include <btfx/btf/relative_error.hpp>
#include <btfx/extrap/copy_oracle.hpp>
#include <btfx/extrap/search.hpp>
#include <btfx/render/perceptual_error.hpp>

#include <cstdio>
#include <variant>

namespace cli {

int error(const std::vector<std::string>& argv) {
  const args a(argv, {"threads", "sample"}, {"no-perceptual"});
  if (a.positional().size() != 2)
    btfx::fail(btfx::errc::invalid_argument,
               "usage: btfx error REF.btf TEST.btf [--sample SAMPLE.btf] [--no-perceptual]");
  const btfx::btf_file ref = btfx::btf_file::read(a.positional()[0]);
  const btfx::btf_file test = btfx::btf_file::read(a.positional()[1]);
  // Linear pairs are compared in the compressed domain; a log-encoded FMF, a DFMF colour model other than
  // RGB, or an FMF/DFMF pair is decoded texel block by texel block (path decoded-stream).
  const btfx::relative_error_result e =
      std::visit([](auto* r, auto* t) { return btfx::relative_error_any(*r, *t); }, pointer_to(ref), pointer_to(test));
  std::printf("relative_error_percent: %.6f\n", e.percent);
  std::printf("error_path: %s\n", e.path.c_str());
  if (a.has("sample")) {
    // The two bounds every texel copy lies between, for reading e (docs/fidelity.md#bounds).
    btfx::search_params sp;
    sp.threads = unsigned(a.integer("threads", 0, 0, 1024));
    const auto b = btfx::copy_bounds(ref.to_tsvd(), btfx::btf_file::read(a.get("sample", "")).to_tsvd(), sp);
    std::printf("copy_oracle_percent: %.6f\n", b.oracle_percent);
    std::printf("random_copy_percent: %.6f\n", b.random_percent);
  }
  if (!a.has("no-perceptual")) {
    // SSIM of tone-mapped renderings under the standard lights and views (docs/rendering.md#perceptual-error).
    btfx::perceptual_params p;
    p.threads = unsigned(a.integer("threads", 0, 0, 1024));
    const auto s = std::visit([&](auto* r, auto* t) { return btfx::perceptual_error(*r, *t, p); }, pointer_to(ref),
                              pointer_to(test));
    std::printf("perceptual_ssim: %.6f\n", s.mean_ssim);
    std::printf("perceptual_ssim_min: %.6f\n", s.min_ssim);
    std::printf("perceptual_conditions: %zu\n", s.per_condition.size());
    std::printf("detail_ratio: %.6f\n", s.detail_ratio);
  }
  return 0;
}

namespace {
const command_registrar error_registrar{
    {"error", "REF.btf TEST.btf [--sample SAMPLE.btf] [--no-perceptual] [--threads T]", &error}};
}  // namespace

}  // namespace cli
