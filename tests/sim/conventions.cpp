// docs/conventions.md: x = increasing column, y = towards image row 0, φ from +x towards +y.
#include <btfx/btfx.hpp>

#include <catch2/catch.hpp>

using btfx::index_t;

namespace {
/// A plane tilted so that it faces direction (gx, gy) of the local frame; `gy_rows` is in image rows.
struct ramp {
  double slope_x = 0, slope_rows = 0;  ///< height = slope_x · x + slope_rows · row
  static std::string name() { return "ramp"; }
  btfx::sim::surface_point at(double x, double y) const noexcept {
    btfx::sim::surface_point p;
    p.height = slope_x * x + slope_rows * y;
    p.albedo = Eigen::Array3d::Constant(0.5);
    return p;
  }
};
using lambert_only = btfx::sim::shading<btfx::sim::lambert>;

double mean_value(const btfx::image<float>& img) { return img.planes().cast<double>().mean(); }

/// Mean topview brightness for φ = 0, 90, 180, 270 of the compressed BTF of `scene`.
std::array<double, 4> topview_brightness(const ramp& scene) {
  const auto smp = btfx::angular_sampling::coarse();
  const auto map = btfx::sim::surface_map::of(scene, 0, 0, 8, 8);
  const btfx::sim::dome_simulator<lambert_only> dome(map, smp);
  btfx::compression_params p;
  p.components = 4;
  const auto btf = btfx::make_tsvd_btf<float>(btfx::exact_svd::compress(dome, p), smp, 8, 8);
  const auto tv = btfx::topview_images(btf, btfx::find_topview(smp));
  return {mean_value(tv[0]), mean_value(tv[1]), mean_value(tv[2]), mean_value(tv[3])};
}
}  // namespace

TEST_CASE("phi = 0 lights a ramp that faces +x (increasing column)", "[sim][conventions]") {
  const auto b = topview_brightness(ramp{-0.5, 0});  // descends towards +x: faces +x
  CHECK(b[0] > 1.2 * b[2]);
  CHECK(b[1] == Approx(b[3]).epsilon(1e-4));
}

TEST_CASE("phi = 90 lights a ramp that faces the top of the image (row 0)", "[sim][conventions]") {
  const auto b = topview_brightness(ramp{0, 0.5});  // rises with the row index: faces row 0
  CHECK(b[1] > 1.2 * b[3]);
  CHECK(b[0] == Approx(b[2]).epsilon(1e-4));
}

TEST_CASE("topview directions are found in the real samplings", "[btf][topview]") {
  const auto d1 = btfx::find_topview(btfx::angular_sampling::dome1());
  CHECK(btfx::rad_to_deg(d1.light_theta) == Approx(23.5));
  const auto u = btfx::find_topview(btfx::angular_sampling::ubo2003());
  CHECK(btfx::rad_to_deg(u.light_theta) == Approx(30));
  const auto& l = btfx::angular_sampling::ubo2003().lights;
  for (size_t o = 0; o < 4; ++o)
    CHECK(std::abs(btfx::wrap_phi(l[size_t(u.lights[o])].phi - btfx::deg_to_rad(90.0 * double(o)))) < 1e-9);
  btfx::angular_sampling none =
      btfx::angular_sampling::symmetric("tilted", btfx::angular_sampling::from_rings({{0, 1, 0}, {30, 6, 0}}));
  CHECK_THROWS_AS(btfx::find_topview(none), btfx::error);
}

TEST_CASE("the same seed gives the same material, a cut-out matches the whole", "[sim]") {
  const btfx::sim::leather s;
  const auto whole = btfx::sim::surface_map::of(s, 0, 0, 40, 40);
  const auto cut = btfx::sim::surface_map::of(s, 10, 20, 12, 8);
  for (index_t y = 0; y < 8; ++y)
    for (index_t x = 0; x < 12; ++x) {
      CHECK(cut.normals[size_t(x + 12 * y)] == whole.normals[size_t((x + 10) + 40 * (y + 20))]);
      CHECK(cut.points[size_t(x + 12 * y)].height == whole.points[size_t((x + 10) + 40 * (y + 20))].height);
    }
  btfx::sim::leather other;
  other.seed = 2;
  CHECK(btfx::sim::surface_map::of(other, 0, 0, 40, 40).points[5].height != whole.points[5].height);
}
