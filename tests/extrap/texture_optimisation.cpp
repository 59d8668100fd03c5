// texture_optimisation_extrapolator: runs on simulated scenes, deterministic for any thread count, finite,
// every output row a convex combination of sample rows, better than random assignment.
#include <btfx/btf/relative_error.hpp>
#include <btfx/extrap.hpp>
#include <btfx/sim/catalogue.hpp>
#include <btfx/sim/ground_truth.hpp>

#include <catch2/catch.hpp>

#include <random>

using btfx::index_t;

namespace {
btfx::sim::ground_truth<float> small_truth(const std::string& scene, index_t size, index_t sample) {
  btfx::sim::ground_truth_params p;
  p.size = size;
  p.sample_size = sample;
  p.sample_x = p.sample_y = (size - sample) / 2;
  p.compression.components = 8;
  p.compression.block_columns = 512;
  return btfx::sim::visit_scene(scene, 1, [&](const auto& s) { return btfx::sim::simulate_ground_truth(s, p); });
}
btfx::extrapolation_params with_threads(unsigned t) {
  btfx::extrapolation_params p;
  p.search.threads = t;
  return p;
}
}  // namespace

TEST_CASE("texture optimisation: deterministic, finite, convex combinations of sample rows",
          "[extrap][texture_optimisation]") {
  for (const std::string scene : {"leather", "woven_cloth"}) {
    const auto g = small_truth(scene, 64, 32);
    btfx::texture_optimisation_extrapolator<> to;
    const auto r1 = to.run(g.sample, g.scans, with_threads(1));
    const auto r3 = to.run(g.sample, g.scans, with_threads(3));
    REQUIRE(r1.btf.width() == 64);
    REQUIRE(r1.btf.height() == 64);
    const auto& vs = r1.btf.eigen_textures();
    CHECK(vs.allFinite());
    CHECK(vs == r3.btf.eigen_textures());
    // Averaging copies of sample texels never leaves the sample's per-column range.
    const auto& s = g.sample.eigen_textures();
    const Eigen::RowVectorXf lo = s.colwise().minCoeff(), hi = s.colwise().maxCoeff(), slack = 1e-5f * (hi - lo);
    for (index_t j = 0; j < vs.rows(); ++j) {
      CHECK(((vs.row(j) - lo + slack).array() >= 0).all());
      CHECK(((hi + slack - vs.row(j)).array() >= 0).all());
    }
    // Stages: features, the pixel-wise start, then each scale coarse to fine.
    REQUIRE(r1.stage_seconds.size() == 5);
    CHECK(r1.stage_seconds[2].first == "scale 4");
    CHECK(r1.stage_seconds[4].first == "scale 1");
  }
}

TEST_CASE("texture optimisation beats random assignment and moves off the pixel-wise start",
          "[extrap][texture_optimisation]") {
  const auto g = small_truth("leather", 64, 32);
  btfx::texture_optimisation_extrapolator<> to;
  const auto r = to.run(g.sample, g.scans);
  const double e = btfx::relative_error(g.reference, r.btf).percent;
  btfx::pixel_extrapolator<> px;
  const auto p0 = px.run(g.sample, g.scans);
  const double e0 = btfx::relative_error(g.reference, p0.btf).percent;
  CHECK(p0.matches.index == r.matches.index);  // the reported matches are the R = 0 start
  CHECK(r.btf.eigen_textures() != p0.btf.eigen_textures());
  std::mt19937 rng(7);
  std::uniform_int_distribution<index_t> pick(0, g.sample.texels() - 1);
  btfx::tsvd_btf<float>::matrix random_rows(g.reference.texels(), g.sample.components());
  for (index_t j = 0; j < random_rows.rows(); ++j) random_rows.row(j) = g.sample.eigen_textures().row(pick(rng));
  const double e_random = btfx::relative_error(g.reference, g.sample.with_eigen_textures(random_rows, 64, 64)).percent;
  WARN("e: texture optimisation " << e << " %, pixel-wise R = 0 " << e0 << " %, random " << e_random << " %");
  CHECK(e < 0.75 * e_random);
}

TEST_CASE("texture optimisation rejects bad parameters", "[extrap][texture_optimisation]") {
  const auto g = small_truth("leather", 24, 12);
  auto bad = [&](auto edit) {
    btfx::texture_optimisation_params p;
    edit(p);
    btfx::texture_optimisation_extrapolator<> to(p);
    CHECK_THROWS_AS(to.run(g.sample, g.scans), btfx::error);
  };
  bad([](auto& p) { p.scales = {4, 2}; });
  bad([](auto& p) { p.scales = {2, 4, 1}; });
  bad([](auto& p) { p.scales = {3, 2, 1}; });
  bad([](auto& p) { p.radius = 0; });
  bad([](auto& p) { p.irls_exponent = 3; });
  bad([](auto& p) { p.guidance_weight = -1; });
  btfx::texture_optimisation_params tiny;
  tiny.scales = {2, 1};
  btfx::texture_optimisation_extrapolator<> ok(tiny);  // a 12² sample: patches shrink to fit
  CHECK(ok.run(g.sample, g.scans).btf.eigen_textures().allFinite());
}
