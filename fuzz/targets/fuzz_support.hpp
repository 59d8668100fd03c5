#pragma once
// Shared by the fuzz targets: a btfx::error is the expected answer to bad bytes; anything else (another
// exception, a sanitizer report, a broken invariant) is a finding.
#include <btfx/core/error.hpp>

#include <cstdio>
#include <cstdlib>

namespace btfx_fuzz {
/// Stops the run with a message: libFuzzer saves the input as a crash artifact.
[[noreturn]] inline void finding(const char* what) {
  std::fprintf(stderr, "btfx fuzz finding: %s\n", what);
  std::abort();
}
inline void require(bool ok, const char* what) {
  if (!ok) finding(what);
}
}  // namespace btfx_fuzz
