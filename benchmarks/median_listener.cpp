// Catch2 v2 reports means; this listener adds the median of every benchmark's samples, on stdout and,
// when BTFX_BENCH_CSV names a file, as a CSV row (name, median_ns, mean_ns, samples) for docs/performance.md.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <vector>

namespace {
struct median_listener : Catch::TestEventListenerBase {
  using TestEventListenerBase::TestEventListenerBase;
  void benchmarkEnded(Catch::BenchmarkStats<> const& stats) override {
    std::vector<double> ns;
    for (const auto& s : stats.samples) ns.push_back(s.count());
    if (ns.empty()) return;
    std::sort(ns.begin(), ns.end());
    const size_t n = ns.size();
    const double median = n % 2 ? ns[n / 2] : 0.5 * (ns[n / 2 - 1] + ns[n / 2]);
    std::printf("median %-60s %12.3f ms  (%zu samples)\n", stats.info.name.c_str(), median * 1e-6, n);
    if (const char* csv = std::getenv("BTFX_BENCH_CSV")) {
      if (std::FILE* f = std::fopen(csv, "a")) {
        std::fprintf(f, "\"%s\",%.0f,%.0f,%zu\n", stats.info.name.c_str(), median, stats.mean.point.count(), n);
        std::fclose(f);
      }
    }
  }
};
}  // namespace
CATCH_REGISTER_LISTENER(median_listener)
