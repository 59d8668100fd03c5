// btfx compare: two .btf files side by side, where they differ, and (with the extrapolation report) how well each
// texel was matched; an index.html shows it together.
#include "pictures.hpp"

#include <btfx/io/json_reader.hpp>
#include <btfx/pipeline/extrapolation_report.hpp>

#include <cstdio>
#include <filesystem>

namespace cli {

namespace {
/// Per-texel match distances of an extrapolation: `match_distance.per_texel` (w·h numbers) or `match_distance.map`
/// (an image file, relative to the report) in the report, else a side file `<report stem>.match_distance.pfm`.
/// Empty with `note` set when none is there.
std::optional<btfx::image<float>> match_distances(const std::string& report, index_t w, index_t h, std::string& note) {
  const btfx::json_value doc = btfx::read_json_file(report);
  const btfx::json_value* md = doc.is_object() ? doc.find("match_distance") : nullptr;
  const std::filesystem::path folder = std::filesystem::path(report).parent_path();
  auto checked = [&](btfx::image<float> img, const std::string& from) {
    if (img.width() != w || img.height() != h)
      btfx::fail(btfx::errc::invalid_input, "'", from, "': match distances are ", img.width(), "x", img.height(),
                 " but the test BTF is ", w, "x", h);
    btfx::require_finite(img, from);
    return img;
  };
  if (md && md->is_object()) {
    if (const btfx::json_value* per = md->find("per_texel")) {
      if (per->size() != size_t(w * h))
        btfx::fail(btfx::errc::invalid_input, "'", report, "': match_distance.per_texel has ", per->size(),
                   " values, the test BTF ", w * h, " texels");
      btfx::image<float> img(w, h, 1);
      for (index_t t = 0; t < w * h; ++t) img.planes()(t, 0) = float((*per)[size_t(t)].as_number());
      return checked(std::move(img), report);
    }
    if (const btfx::json_value* map = md->find("map")) {
      const std::string path = (folder / map->as_string()).string();
      return checked(btfx::read_image(path), path);
    }
  }
  const std::filesystem::path side = btfx::match_distance_file(report);
  if (std::filesystem::exists(side)) return checked(btfx::read_image(side.string()), side.string());
  note =
      "not shown: the report has only match-distance statistics; per-texel distances need match_distance.per_texel "
      "or match_distance.map in it, or a side file " +
      side.filename().string();
  return std::nullopt;
}
}  // namespace

int compare(const std::vector<std::string>& argv) {
  const args a(argv, {"out", "report", "threads"});
  if (a.positional().size() != 2)
    btfx::fail(btfx::errc::invalid_argument, "usage: btfx compare REF.btf TEST.btf --out DIR [--report R.json]");
  const std::string dir = a.required("out");
  // FMF or DFMF, each evaluated as it is (no conversion).
  const btfx::btf_file ref = btfx::btf_file::read(a.positional()[0]);
  const btfx::btf_file test = btfx::btf_file::read(a.positional()[1]);
  if (ref.width() != test.width() || ref.height() != test.height() || ref.rows() != test.rows())
    btfx::fail(btfx::errc::invalid_argument, "btfx compare: the BTFs differ in layout (", ref.width(), "x",
               ref.height(), ", ", ref.rows(), " rows vs ", test.width(), "x", test.height(), ", ", test.rows(),
               " rows)");
  comparison_input in;
  in.reference = pointer_to(ref), in.test = pointer_to(test);
  in.reference_name = a.positional()[0], in.test_name = a.positional()[1];
  in.threads = unsigned(a.integer("threads", 0, 0, 1024));
  if (a.has("report"))
    in.match_distance = match_distances(a.get("report", ""), test.width(), test.height(), in.match_note);
  const comparison_summary s = write_comparison(dir, in);
  std::printf("relative_error_percent: %.6f\nperceptual_ssim: %.6f\nperceptual_ssim_min: %.6f\n",
              s.relative_error_percent, s.perceptual.mean_ssim, s.perceptual.min_ssim);
  std::printf("texel_error_median_percent: %.6f\ntexel_error_p99_percent: %.6f\n", s.texel_error_median_percent,
              s.texel_error_p99_percent);
  std::printf("match_distance_map: %s\n", in.match_distance ? "yes" : "no");
  if (!in.match_note.empty()) std::printf("note: match distances %s\n", in.match_note.c_str());
  std::printf("wrote %s/index.html\n", dir.c_str());
  return 0;
}

namespace {
const command_registrar compare_registrar{
    {"compare", "REF.btf TEST.btf --out DIR [--report R.json] [--threads T]", &compare}};
}  // namespace

}  // namespace cli
