// btfx convert: FMF ↔ DFMF, precision and component count (docs/cli.md#convert).
#include "bonn_files.hpp"

#include <cstdio>

namespace cli {

int convert(const std::vector<std::string>& argv) {
  const args a(argv, {"format", "precision", "k", "colour"});
  if (a.positional().size() != 2)
    btfx::fail(btfx::errc::invalid_argument,
               "usage: btfx convert IN.btf OUT.btf [--format fmf|dfmf] [--precision f16|f32|f64] [--k K] [--colour "
               "rgb|ylog_u_over_y]");
  const std::string in = a.positional()[0], out = a.positional()[1];
  btfx::require_not_an_input(out, {in});
  const btfx::btf_file b = btfx::btf_file::read(in);
  btfx::btf_write_options o;
  o.format = parse_format(a).value_or(b.kind());
  o.scalar_size = parse_precision(a.get("precision", "f32"));
  o.components = index_t(a.integer("k", 0, 1, 1 << 30));
  o.colour = a.has("colour") ? parse_colour_model(a.get("colour", "")) : b.colour();
  b.write(out, o);
  const bool dfmf = *o.format == btfx::btf_kind::dfmf;
  std::printf("converted %s (%s) -> %s (%s, %s%s%s)\n", in.c_str(), btfx::to_string(b.kind()), out.c_str(),
              btfx::to_string(*o.format), a.get("precision", "f32").c_str(), dfmf ? ", colour " : "",
              dfmf ? btfx::to_string(*o.colour) : "");
  return 0;
}

namespace {
const command_registrar convert_registrar{
    {"convert", "IN.btf OUT.btf [--format fmf|dfmf] [--precision f16|f32|f64] [--k K] [--colour rgb|ylog_u_over_y]",
     &convert}};
}  // namespace

}  // namespace cli
