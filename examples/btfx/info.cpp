// btfx info: every header field of a Bonn .btf file.
#include "bonn_files.hpp"

#include <cstdio>

namespace cli {

namespace {
void print_common(const std::string& path, const std::string& signature, std::uint32_t meta_size, std::uint32_t version,
                  const btfx::btf_metadata& m, const btfx::angular_sampling& s, index_t w, index_t h) {
  std::printf("file: %s\nsignature: %s\nmeta_size: %u\nversion: %u\n", path.c_str(), signature.c_str(), meta_size,
              version);
  std::printf("measurement_setup: %s\nimage_sensor: %s\nlight_source: %s\n", m.measurement_setup.c_str(),
              m.image_sensor.c_str(), m.light_source.c_str());
  std::printf("ppmm: %g\nrgb_scale: %g %g %g\ncosine_flag: %d\n", double(m.ppmm), double(m.rgb_scale[0]),
              double(m.rgb_scale[1]), double(m.rgb_scale[2]), m.cosine_included ? 1 : 0);
  std::printf("xml_bytes: %zu\nxml: %s\nchannel_names: %zu (", m.xml.size(), m.xml.c_str(), m.channel_names.size());
  for (size_t c = 0; c < m.channel_names.size(); ++c) std::printf("%s%s", c ? ", " : "", m.channel_names[c].c_str());
  std::printf(")\nviews: %lld\nlights: %lld\n", (long long)s.view_count(), (long long)s.light_count());
  std::printf("width: %lld\nheight: %lld\nrotations: %zu\n", (long long)w, (long long)h, m.rotations.size());
  for (size_t r = 0; r < m.rotations.size(); ++r) {
    std::printf("rotation %zu:", r);
    for (float x : m.rotations[r]) std::printf(" %g", double(x));
    std::printf("\n");
  }
  for (size_t v = 0; v < s.views.size(); ++v)
    std::printf("view %zu: theta %.4f phi %.4f deg\n", v, btfx::rad_to_deg(s.views[v].theta),
                btfx::rad_to_deg(s.views[v].phi));
  for (size_t l = 0; l < s.lights.size(); ++l)
    std::printf("light %zu: theta %.4f phi %.4f deg\n", l, btfx::rad_to_deg(s.lights[l].theta),
                btfx::rad_to_deg(s.lights[l].phi));
}
}  // namespace

int info(const std::vector<std::string>& argv) {
  const args a(argv, {});
  if (a.positional().size() != 1) btfx::fail(btfx::errc::invalid_argument, "usage: btfx info IN.btf");
  const std::string path = a.positional()[0];
  if (btfx::btf_file::kind_of(path) == btfx::btf_kind::dfmf) {
    const btfx::dfmf_info h = btfx::read_dfmf_info(path);
    std::printf("format: dfmf\nfile_size: %llu\n", (unsigned long long)h.file_size);
    print_common(path, h.signature, h.meta_size, h.version, h.meta, h.sampling, h.width, h.height);
    std::printf("max_components: %u\ncolour_model: %d (%s)\n", h.max_components_field, int(h.colour_model_field),
                btfx::to_string(h.colour.model));
    std::printf("colour_mean: %g %g %g\ncolour_matrix:", double(h.colour.mean[0]), double(h.colour.mean[1]),
                double(h.colour.mean[2]));
    for (float x : h.colour.matrix) std::printf(" %g", double(x));
    std::printf("\nchannels: %lld\nscalar_size: %d\n", (long long)h.channels, h.scalar_size);
    for (size_t c = 0; c < h.channel_blocks.size(); ++c) {
      const auto& ch = h.channel_blocks[c];
      std::printf("channel %zu: scalar_size %d components %lld rows %lld cols %lld at byte %llu\n", c, ch.scalar_size,
                  (long long)ch.components, (long long)ch.rows, (long long)ch.cols,
                  (unsigned long long)ch.header_offset);
    }
    return 0;
  }
  const btfx::fmf_info h = btfx::read_fmf_info(path);
  const btfx::btf_metadata& m = h.meta;
  std::printf("format: fmf\nfile_size: %llu\n", (unsigned long long)h.file_size);
  print_common(path, h.signature, h.meta_size, h.version, m, h.sampling, h.width, h.height);
  if (h.header_version >= 0)
    std::printf("header_version: %d\ndynamic_range_log: %d\nheight_map: %lldx%lld\n", h.header_version,
                m.dynamic_range_log ? 1 : 0, (long long)m.height_map_width, (long long)m.height_map_height);
  std::printf(
      "components: %lld (fields %u, %u)\nscalar_size: %d\nchannels: %lld\nrows: %lld\ncols: %lld\ndata_offset: %llu\n",
      (long long)h.components, h.component_fields[0], h.component_fields[1], h.scalar_size, (long long)h.channels,
      (long long)h.rows, (long long)h.cols, (unsigned long long)h.data_offset);
  return 0;
}

namespace {
const command_registrar info_registrar{{"info", "IN.btf", &info}};
}  // namespace

}  // namespace cli
