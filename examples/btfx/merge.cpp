// btfx merge: joins the parts of a split extrapolation (btfx extrapolate --tiles I/N) into one .btf file.
#include "cli.hpp"

#include <btfx/io/progressive_btf.hpp>

#include <cstdio>

namespace cli {

int merge(const std::vector<std::string>& argv) {
  const args a(argv, {"out"});
  const std::string out = a.required("out");
  if (a.positional().empty())
    btfx::fail(btfx::errc::invalid_argument,
               "usage: btfx merge PART... --out OUT.btf (the files of btfx extrapolate --tiles I/N)");
  btfx::require_not_an_input(out, a.positional());
  btfx::merge_btf_parts(a.positional(), out);
  std::printf("merged %zu parts -> %s\n", a.positional().size(), out.c_str());
  return 0;
}

namespace {
const command_registrar merge_registrar{{"merge", "PART... --out OUT.btf", &merge}};
}  // namespace

}  // namespace cli
