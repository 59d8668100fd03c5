// The sensor footprint of the simulated devices (sim/footprint.hpp): supersampled measurement, identical
// cut-outs, constants kept, and the scanner's footprint equal to resampling a finer scan.
#include <btfx/core/resample.hpp>
#include <btfx/device/simulated_scanner.hpp>
#include <btfx/sim/footprint.hpp>
#include <btfx/sim/ground_truth.hpp>
#include <btfx/sim/leather.hpp>

#include <catch2/catch.hpp>

using btfx::index_t;

namespace {
using leather_shading = btfx::sim::scene_effects_t<btfx::sim::leather>;

// A flat, uniform Lambertian surface: every footprint sees the same value.
struct flat_grey {
  static std::string name() { return "flat_grey"; }
  btfx::sim::surface_point at(double, double) const noexcept {
    btfx::sim::surface_point p;
    p.height = 0;
    p.albedo = Eigen::Array3d(0.5, 0.4, 0.3);
    p.specular = 0;
    return p;
  }
};
}  // namespace

TEST_CASE("a window measured with a footprint equals the same texels of a larger window, bit for bit",
          "[sim][footprint]") {
  const btfx::sim::leather scene;
  const auto sampling = btfx::angular_sampling::coarse();
  const auto ep = btfx::sim::scene_effect_params(scene);
  const Eigen::MatrixXd whole =
      btfx::sim::measure_with_footprint<leather_shading>(scene, 0, 0, 14, 12, 3, sampling, 0, ep);
  const Eigen::MatrixXd cut = btfx::sim::measure_with_footprint<leather_shading>(scene, 5, 4, 6, 5, 3, sampling, 0, ep);
  REQUIRE(whole.rows() == 3 * sampling.light_count() * sampling.view_count());
  REQUIRE(cut.cols() == 30);
  double worst = 0;
  for (index_t y = 0; y < 5; ++y)
    for (index_t x = 0; x < 6; ++x)
      worst = std::max(worst, (cut.col(x + 6 * y) - whole.col(x + 5 + 14 * (y + 4))).cwiseAbs().maxCoeff());
  CHECK(worst == 0);
  // And the footprint is not a point sample: supersampled texels differ from the plain dome's.
  const Eigen::MatrixXd point =
      btfx::sim::measure_with_footprint<leather_shading>(scene, 0, 0, 14, 12, 1, sampling, 0, ep);
  CHECK((point - whole).norm() > 0.05 * whole.norm());
}

TEST_CASE("supersampling 1 is the plain dome, and a uniform surface keeps its value under any footprint",
          "[sim][footprint]") {
  const btfx::sim::leather scene;
  const auto sampling = btfx::angular_sampling::coarse();
  const auto ep = btfx::sim::scene_effect_params(scene);
  const Eigen::MatrixXd m = btfx::sim::measure_with_footprint<leather_shading>(scene, 2, 3, 8, 6, 1, sampling, 0, ep);
  const auto map = btfx::sim::surface_map::of(scene, 2, 3, 8, 6, 0, leather_shading::halo(ep));
  const btfx::sim::dome_simulator<leather_shading> dome(map, sampling, 0, ep);
  Eigen::MatrixXd direct(dome.rows(), dome.cols());
  dome.read_columns(0, dome.cols(), direct);
  CHECK((m - direct).cwiseAbs().maxCoeff() == 0);

  using lambert_shading = btfx::sim::shading<btfx::sim::lambert>;
  const flat_grey grey;
  const Eigen::MatrixXd one = btfx::sim::measure_with_footprint<lambert_shading>(grey, 0, 0, 5, 4, 1, sampling, 0, {});
  const Eigen::MatrixXd four = btfx::sim::measure_with_footprint<lambert_shading>(grey, 0, 0, 5, 4, 4, sampling, 0, {});
  CHECK((one - four).cwiseAbs().maxCoeff() <= 1e-12 * one.cwiseAbs().maxCoeff());
  CHECK_THROWS_AS(btfx::sim::measure_with_footprint<lambert_shading>(grey, 0, 0, 5, 4, 0, sampling, 0, {}),
                  btfx::error);
}

TEST_CASE("the scanner's footprint at 300 dpi equals a 1200 dpi scan resampled to 300", "[sim][footprint]") {
  const btfx::sim::leather scene;
  btfx::simulated_scanner_params sp;
  sp.size = 24;
  btfx::simulated_scanner<btfx::sim::leather> fine(scene, sp);
  sp.render_dpi = 1200;
  btfx::simulated_scanner<btfx::sim::leather> footprint(scene, sp);
  btfx::scan_request req;
  req.dpi = 1200;
  fine.place(90);
  footprint.place(90);
  const auto reference = btfx::resample(fine.acquire(req), 1200, 300);
  req.dpi = 300;
  const auto scan = footprint.acquire(req);
  REQUIRE(scan.width() == 24);
  REQUIRE(reference.width() == 24);
  // Inside the border the resampling of the whole scan sees the same pixels as the footprint's margin.
  const index_t m = btfx::sim::footprint_margin(4);
  double worst = 0;
  for (index_t y = m; y < 24 - m; ++y)
    for (index_t x = m; x < 24 - m; ++x)
      for (index_t c = 0; c < 3; ++c)
        worst = std::max(worst, std::abs(double(scan(x, y, c)) - double(reference(x, y, c))));
  CHECK(worst < 1e-6);
}

TEST_CASE("a supersampled ground truth keeps the cut-out inside the material and refuses bad supersampling",
          "[sim][footprint]") {
  const btfx::sim::leather scene;
  btfx::sim::ground_truth_params gp;
  gp.size = 16;
  gp.sample_size = 6;
  gp.sample_x = 5;
  gp.sample_y = 7;
  gp.compression.components = 4;
  gp.supersampling = 2;
  const auto g = btfx::sim::simulate_ground_truth(scene, gp);
  CHECK(g.reference.width() == 16);
  CHECK(g.sample.width() == 6);
  const auto tv = btfx::topview_images(g.reference, g.topview);
  for (size_t o = 0; o < 4; ++o) {
    REQUIRE(g.scans[o].width() == 16);
    CHECK(g.scans[o].all_finite());
    // The scans are the uncompressed topview rows: the compressed reference reproduces them closely.
    CHECK((tv[o].planes() - g.scans[o].planes()).norm() < 0.1 * g.scans[o].planes().norm());
  }
  gp.supersampling = 0;
  CHECK_THROWS_AS(btfx::sim::simulate_ground_truth(scene, gp), btfx::error);
}
