#include <btfx/btfx.hpp>

#include <catch2/catch.hpp>

#include <random>

using btfx::index_t;

namespace {
btfx::sim::ground_truth<float> small_truth(index_t size = 48, index_t sample = 24) {
  btfx::sim::ground_truth_params p;
  p.size = size;
  p.sample_size = sample;
  p.compression.components = 8;
  p.compression.block_columns = 512;
  return btfx::sim::simulate_ground_truth(btfx::sim::leather{}, p);
}
}  // namespace

TEST_CASE("extrapolating a sample onto its own constraint images reproduces it", "[extrap]") {
  const auto g = small_truth();
  const auto own = btfx::topview_images(g.sample, g.topview);
  btfx::pixel_extrapolator<> ex;
  const auto r = ex.run(g.sample, own);
  const auto e = btfx::relative_error(g.sample, r.btf);
  CHECK(e.path == "compressed-shared-U");
  CHECK(e.percent < 1e-3);
  for (size_t j = 0; j < r.matches.index.size(); ++j) CHECK(r.matches.distance[j] < 1e-5);
}

TEST_CASE("extrapolation from the scans beats random assignment", "[extrap]") {
  const auto g = small_truth(64, 32);
  btfx::pixel_extrapolator<> ex;
  const auto r = ex.run(g.sample, g.scans);
  REQUIRE(r.btf.width() == 64);
  const double e = btfx::relative_error(g.reference, r.btf).percent;

  std::mt19937 rng(7);
  std::uniform_int_distribution<index_t> pick(0, g.sample.texels() - 1);
  auto vs = g.sample.eigen_textures();
  btfx::tsvd_btf<float>::matrix random_rows(g.reference.texels(), g.sample.components());
  for (index_t j = 0; j < random_rows.rows(); ++j) random_rows.row(j) = vs.row(pick(rng));
  const double e_random = btfx::relative_error(g.reference, g.sample.with_eigen_textures(random_rows, 64, 64)).percent;
  INFO("e = " << e << "%, random = " << e_random << "%");
  WARN("e = " << e << "%, random = " << e_random << "%");
  CHECK(e < 0.75 * e_random);
}
