#pragma once
// A small simulated job for the pipeline tests: an FMF sample on disk and its four scans on the texel grid.
#include <btfx/pipeline.hpp>
#include <btfx/sim/ground_truth.hpp>
#include <btfx/sim/leather.hpp>

#include "../test_support.hpp"

#include <fstream>
#include <iterator>
#include <string>

namespace btfx_test {

inline const btfx::sim::ground_truth<float>& pipeline_truth() {
  static const btfx::sim::ground_truth<float> g = [] {
    btfx::sim::ground_truth_params p;
    p.size = 30;
    p.sample_size = 12;
    p.compression.components = 5;
    return btfx::sim::simulate_ground_truth(btfx::sim::leather{}, p);
  }();
  return g;
}

/// The simulated sample written to the test data folder as FMF (and DFMF with `dfmf`), read back as a btf_file.
inline btfx::btf_file pipeline_sample(bool dfmf = false) {
  const std::string path = data_path(dfmf ? "pipeline_sample_dfmf.btf" : "pipeline_sample.btf");
  btfx::btf_write_options o;
  o.format = dfmf ? btfx::btf_kind::dfmf : btfx::btf_kind::fmf;
  btfx::btf_file(pipeline_truth().sample).write(path, o);
  return btfx::btf_file::read(path);
}

inline btfx::raw_scans pipeline_scans() {
  btfx::raw_scans s;
  s.images = pipeline_truth().scans;
  return s;
}

inline std::string file_bytes(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), {});
}

/// The message of the btfx::error `f` throws, or "" when it does not throw.
template <class F>
std::string error_of(F&& f) {
  try {
    f();
  } catch (const btfx::error& e) {
    return e.what();
  }
  return {};
}

}  // namespace btfx_test
