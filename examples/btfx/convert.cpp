// btfx convert: FMF ↔ DFMF, precision and component count (docs/cli.md#convert).
#include "bonn_files.hpp"

#include <cstdio>

namespace cli {

int convert(const std::vector<std::string>& argv) {
  const args a(argv, {"format", "precision", "k", "colour"});
  if (a.positional().size() != 2)
    btfx::detail::fail(btfx::errc::invalid_argument,
                       "usage: btfx convert IN.btf OUT.btf [--format fmf|dfmf] [--precision f16|f32|f64] [--k K] [--colour rgb|ylog_u_over_y]");
  const std::string in = a.positional()[0], out = a.positional()[1];
  const any_btf b = read_any_btf(in);
  const std::string format = a.get("format", b.kind);
  const int size = parse_precision(a.get("precision", "f32"));
  const auto k = index_t(a.integer("k", 0, 1, 1 << 30));
  const btfx::colour_model colour = parse_colour_model(
      a.get("colour", b.kind == "dfmf" ? std::to_string(int(b.dfmf.colour().model)) : std::string("rgb")));
  write_any_btf(b, out, format, size, colour, k);
  std::printf("converted %s (%s) -> %s (%s, %s%s%s)\n", in.c_str(), b.kind.c_str(), out.c_str(), format.c_str(),
              a.get("precision", "f32").c_str(), format == "dfmf" ? ", colour " : "",
              format == "dfmf" ? btfx::to_string(colour) : "");
  return 0;
}

namespace {
const command_registrar convert_registrar{{"convert", "IN.btf OUT.btf [--format fmf|dfmf] [--precision f16|f32|f64] [--k K] [--colour rgb|ylog_u_over_y]", &convert}};
}  // namespace

}  // namespace cli
