// What the MPI test files share: the job's communicator, a folder every rank sees, a file's bytes, and a small
// simulated leather BTF.
#pragma once

#include <btfx/btf.hpp>
#include <btfx/mpi/communicator.hpp>
#include <btfx/sim/dome_simulator.hpp>
#include <btfx/sim/leather.hpp>
#include <btfx/sim/surface_map.hpp>

#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

namespace btfx_mpi_test {

inline const btfx::mpi::communicator& world() {
  static const btfx::mpi::communicator c;
  return c;
}

inline std::vector<char> file_bytes(const std::string& path) {
  std::ifstream f(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(f), std::istreambuf_iterator<char>()};
}

/// A folder every rank sees: rank 0 makes it (empty), the others wait.
inline std::string shared_folder(const std::string& name) {
  const std::string dir = "mpi_" + name + "_" + std::to_string(world().size());
  if (world().rank() == 0) std::filesystem::remove_all(dir), std::filesystem::create_directories(dir);
  world().barrier();
  return dir;
}

/// The exact k-component TSVD of a w × h leather under the virtual dome (coarse sampling): the same on every rank.
inline btfx::tsvd_btf<float> leather_btf(btfx::index_t w, btfx::index_t h, btfx::index_t k) {
  const auto smp = btfx::angular_sampling::coarse();
  const auto map = btfx::sim::surface_map::of(btfx::sim::leather{}, 0, 0, w, h);
  btfx::compression_params p;
  p.components = k;
  return btfx::make_tsvd_btf<float>(btfx::exact_svd::compress(btfx::sim::dome_simulator<>(map, smp, 1), p), smp, w, h);
}

}  // namespace btfx_mpi_test
