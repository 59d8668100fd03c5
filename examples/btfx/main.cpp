// btfx: the command-line program. Every failure is one line on stderr and a non-zero exit.
#include "cli.hpp"

#include <algorithm>
#include <cstdio>
#include <exception>
#include <new>

namespace {
void print_usage(std::FILE* to) {
  auto all = cli::commands();
  std::sort(all.begin(), all.end(), [](const cli::command& a, const cli::command& b) { return a.name < b.name; });
  std::fputs("usage: btfx COMMAND [options]   (docs/cli.md)\n", to);
  for (const auto& c : all) std::fprintf(to, "  %s %s\n", c.name.c_str(), c.usage.c_str());
}
}  // namespace

int main(int argc, char** argv) {
  if (argc < 2) {
    print_usage(stderr);
    return 2;
  }
  const std::string cmd = argv[1];
  const std::vector<std::string> rest(argv + 2, argv + argc);
  if (cmd == "help" || cmd == "--help" || cmd == "-h") {
    print_usage(stdout);
    return 0;
  }
  try {
    for (const auto& c : cli::commands())
      if (c.name == cmd) return c.run(rest);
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
