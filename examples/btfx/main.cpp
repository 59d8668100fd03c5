// btfx: the command-line program. Every failure is one line on stderr and a non-zero exit.
#include "cli.hpp"

#include <cstdio>
#include <exception>
#include <new>

namespace {
const char* usage =
    "usage: btfx COMMAND [options]   (docs/cli.md)\n"
    "  simulate --material NAME --size N --sample-size M --k K [--sampling coarse|dome1|ubo2003] --out DIR | --list\n"
    "  extrapolate --sample S.btf --scans A B C D [--radius R] [--ws W] [--wc W] --out OUT.btf [--report R.json]\n"
    "  error REF.btf TEST.btf\n"
    "  render IN.btf --light THETA,PHI --view THETA,PHI --out IMG.png [--exposure E]\n"
    "  info IN.btf\n"
    "  demo [--out DIR]\n";
}

int main(int argc, char** argv) {
  if (argc < 2) {
    std::fputs(usage, stderr);
    return 2;
  }
  const std::string cmd = argv[1];
  const std::vector<std::string> rest(argv + 2, argv + argc);
  try {
    if (cmd == "simulate") return cli::simulate(rest);
    if (cmd == "extrapolate") return cli::extrapolate(rest);
    if (cmd == "error") return cli::error(rest);
    if (cmd == "render") return cli::render(rest);
    if (cmd == "info") return cli::info(rest);
    if (cmd == "demo") return cli::demo(rest);
    if (cmd == "help" || cmd == "--help" || cmd == "-h") {
      std::fputs(usage, stdout);
      return 0;
    }
    std::fprintf(stderr, "btfx: error: unknown command '%s' (btfx help lists the commands)\n", cmd.c_str());
    return 2;
  } catch (const btfx::error& e) {
    std::fprintf(stderr, "btfx %s: error: %s\n", cmd.c_str(), e.what());
    return e.code() == btfx::errc::invalid_argument ? 2 : 1;
  } catch (const std::bad_alloc&) {
    std::fprintf(stderr, "btfx %s: error: out of memory\n", cmd.c_str());
    return 1;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "btfx %s: error: %s\n", cmd.c_str(), e.what());
    return 1;
  }
}
