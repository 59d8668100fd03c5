// btfx view: a self-contained WebGL2 relighting viewer of one BTF, or of two side by side (docs/viewer.md).
#include "pictures.hpp"

#include <viewer_html.hpp>

#include <btfx/render/texel_error.hpp>
#include <btfx/render/viewer_data.hpp>

#include <cstdio>

namespace cli {

namespace {
const std::string viewer_data_marker = "<!--BTFX_DATA_SCRIPTS-->";
}  // namespace

std::string write_viewer(const std::string& dir, const viewer_input& in) {
  make_folder(dir);
  std::string html = viewer_html, scripts, summary;
  const auto at = html.find(viewer_data_marker);
  if (at == std::string::npos) btfx::fail(btfx::errc::invalid_input, "the viewer template has no ", viewer_data_marker);
  const std::vector<std::pair<const btfx::tsvd_btf<float>*, std::string>> btfs{{in.a, in.a_name}, {in.b, in.b_name}};
  for (size_t i = 0; i < btfs.size() && btfs[i].first; ++i) {
    btfx::viewer_data d = btfx::prepare_viewer_data(*btfs[i].first, in.lod);
    if (i == 1 && in.error) btfx::set_viewer_error(d, *in.error);
    const std::string key(1, char('a' + i)), file = "btf_" + key + ".js";
    write_text(dir + "/" + file, btfx::viewer_data_script(d, key, btfs[i].second));
    scripts += "<script src=\"" + file + "\"></script>\n";
    char buf[256];
    std::snprintf(buf, sizeof buf, "%s%s: %lld of %lld components, mip %d (%lldx%lld), %.1f MiB of textures",
                  i ? "; " : "", key.c_str(), (long long)d.components, (long long)d.source_components, d.mip,
                  (long long)d.width, (long long)d.height, d.texture_bytes() / (1 << 20));
    summary += buf;
  }
  html.replace(at, viewer_data_marker.size(), scripts);
  write_text(dir + "/index.html", html);
  return summary;
}

int view(const std::vector<std::string>& argv) {
  const args a(argv, {"out", "components", "mip", "budget-mb", "threads"});
  if (a.positional().empty() || a.positional().size() > 2)
    btfx::fail(btfx::errc::invalid_argument,
               "usage: btfx view A.btf [B.btf] --out DIR [--components K] [--mip L] [--budget-mb M]");
  const std::string dir = a.required("out");
  viewer_input in;
  in.lod.max_components = index_t(a.integer("components", 0, 0, 4096));
  in.lod.mip = int(a.integer("mip", -1, -1, 20));
  in.lod.budget_bytes = a.real("budget-mb", 96) * (1 << 20);
  if (!(in.lod.budget_bytes > 0)) btfx::fail(btfx::errc::invalid_argument, "--budget-mb must be positive");
  const auto ta = btfx::btf_file::read(a.positional()[0]).to_tsvd();
  in.a = &ta, in.a_name = a.positional()[0];
  btfx::tsvd_btf<float> tb;
  std::optional<btfx::image<float>> error;
  if (a.positional().size() == 2) {
    tb = btfx::btf_file::read(a.positional()[1]).to_tsvd();
    in.b = &tb, in.b_name = a.positional()[1];
    if (ta.width() == tb.width() && ta.height() == tb.height() && ta.rows() == tb.rows()) {
      error = btfx::texel_relative_error(ta, tb, unsigned(a.integer("threads", 0, 0, 1024)));
      in.error = &*error;
    } else {
      std::printf("note: the BTFs differ in layout, so the viewer has no per-texel error overlay\n");
    }
  }
  const std::string summary = write_viewer(dir, in);
  std::printf("viewer: %s\nwrote %s/index.html (open it in a browser with WebGL2; no network needed)\n",
              summary.c_str(), dir.c_str());
  return 0;
}

namespace {
const command_registrar view_registrar{
    {"view", "A.btf [B.btf] --out DIR [--components K] [--mip L] [--budget-mb M] [--threads T]", &view}};
}  // namespace

}  // namespace cli
