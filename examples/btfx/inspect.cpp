// btfx error, render and info: looking at .btf files.
#include "cli.hpp"

#include <cstdio>

namespace cli {

int error(const std::vector<std::string>& argv) {
  const args a(argv, {});
  if (a.positional().size() != 2) btfx::detail::fail(btfx::errc::invalid_argument, "usage: btfx error REF.btf TEST.btf");
  const auto ref = btfx::read_fmf<float>(a.positional()[0]);
  const auto test = btfx::read_fmf<float>(a.positional()[1]);
  const auto e = btfx::relative_error(ref, test);
  std::printf("relative_error_percent: %.6f\n", e.percent);
  std::printf("error_path: %s\n", e.path.c_str());
  return 0;
}

int render(const std::vector<std::string>& argv) {
  const args a(argv, {"light", "view", "out", "exposure", "threads"});
  if (a.positional().size() != 1)
    btfx::detail::fail(btfx::errc::invalid_argument, "usage: btfx render IN.btf --light THETA,PHI --view THETA,PHI --out IMG.png");
  const auto light = args::parse_direction(a.get("light", "23.5,0"), "--light");
  const auto view = args::parse_direction(a.get("view", "0,0"), "--view");
  const std::string out = a.required("out");
  const auto btf = btfx::read_fmf<float>(a.positional()[0]);
  const auto img = btfx::texture_view(btf, light, view, unsigned(a.integer("threads", 0, 0, 1024)));
  btfx::write_png_srgb8(img, out, a.real("exposure", 1.0));
  std::printf("rendered %s (%lldx%lld, nearest measured light and view) -> %s\n", a.positional()[0].c_str(),
              (long long)img.width(), (long long)img.height(), out.c_str());
  return 0;
}

int info(const std::vector<std::string>& argv) {
  const args a(argv, {});
  if (a.positional().size() != 1) btfx::detail::fail(btfx::errc::invalid_argument, "usage: btfx info IN.btf");
  const btfx::fmf_info h = btfx::read_fmf_info(a.positional()[0]);
  const btfx::btf_metadata& m = h.meta;
  std::printf("file: %s (%llu bytes)\n", a.positional()[0].c_str(), (unsigned long long)h.file_size);
  std::printf("signature: %s\nmeta_size: %u\nversion: %u\n", h.signature.c_str(), h.meta_size, h.version);
  std::printf("measurement_setup: %s\nimage_sensor: %s\nlight_source: %s\n", m.measurement_setup.c_str(),
              m.image_sensor.c_str(), m.light_source.c_str());
  std::printf("ppmm: %g\nrgb_scale: %g %g %g\ncosine_flag: %d\n", double(m.ppmm), double(m.rgb_scale[0]),
              double(m.rgb_scale[1]), double(m.rgb_scale[2]), m.cosine_included ? 1 : 0);
  std::printf("xml_bytes: %zu\nchannels: %lld (", m.xml.size(), (long long)h.channels);
  for (size_t c = 0; c < m.channel_names.size(); ++c) std::printf("%s%s", c ? ", " : "", m.channel_names[c].c_str());
  std::printf(")\nviews: %lld\nlights: %lld\n", (long long)h.sampling.view_count(), (long long)h.sampling.light_count());
  std::printf("width: %lld\nheight: %lld\nrotations: %zu\n", (long long)h.width, (long long)h.height, m.rotations.size());
  if (h.header_version >= 0)
    std::printf("header_version: %d\ndynamic_range_log: %d\nheight_map: %lldx%lld\n", h.header_version,
                m.dynamic_range_log ? 1 : 0, (long long)m.height_map_width, (long long)m.height_map_height);
  std::printf("components: %lld (fields %u, %u)\nscalar_size: %d\nrows: %lld\ncols: %lld\n", (long long)h.components,
              h.component_fields[0], h.component_fields[1], h.scalar_size, (long long)h.rows, (long long)h.cols);
  for (size_t v = 0; v < h.sampling.views.size(); ++v)
    std::printf("view %zu: theta %.4f phi %.4f deg\n", v, btfx::rad_to_deg(h.sampling.views[v].theta),
                btfx::rad_to_deg(h.sampling.views[v].phi));
  return 0;
}

namespace {
const command_registrar error_registrar{{"error", "REF.btf TEST.btf", &error}};
const command_registrar render_registrar{{"render", "IN.btf --light THETA,PHI --view THETA,PHI --out IMG.png [--exposure E]", &render}};
const command_registrar info_registrar{{"info", "IN.btf", &info}};
}  // namespace

}  // namespace cli
