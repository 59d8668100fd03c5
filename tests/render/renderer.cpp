#include "fixtures.hpp"
#include "../test_support.hpp"

#include <catch2/catch.hpp>

#include <cmath>
#include <vector>

using btfx::index_t;

namespace {
/// The tile seen straight from above, one pixel per texel: pixel centres land on texel centres.
template <class Eval>
btfx::image<float> top_view(const Eval& ev, const std::vector<btfx::scene_light>& lights, unsigned threads = 1,
                            std::function<void(index_t, index_t)> progress = {}) {
  const auto& b = ev.btf();
  const double w = double(b.width()), h = double(b.height());
  const auto cam = btfx::orthographic_camera::toward_origin(btfx::direction{}, w / 2, h / 2, 10);
  btfx::render_params p;
  p.width = b.width(), p.height = b.height(), p.tile_width = w, p.threads = threads, p.progress = std::move(progress);
  return btfx::render(ev, cam, btfx::plane{w, h}, lights, p);
}
}  // namespace

TEST_CASE("a plane under a directional light, seen orthographically, equals texture_view", "[render]") {
  const auto btf = render_test::leather(12, 10);
  const btfx::btf_evaluator<float, btfx::nearest_direction, btfx::nearest_texel> ev(btf);
  const btfx::direction top{};
  for (const index_t l : {index_t(1), index_t(6), index_t(12), index_t(20)}) {
    const btfx::direction light = btf.sampling().lights[size_t(l)];
    const auto img = top_view(ev, {btfx::directional_light::from(light)});
    const auto ref = btfx::texture_view(btf, light, top);
    REQUIRE(img.width() == ref.width());
    for (index_t t = 0; t < ref.texels(); ++t)
      for (index_t c = 0; c < 3; ++c) CHECK(img.planes()(t, c) == Approx(ref.planes()(t, c)).margin(1e-5));
  }
  // Two lights add up; intensity scales.
  const auto a = btf.sampling().lights[3], b = btf.sampling().lights[9];
  const auto both = top_view(ev, {btfx::directional_light::from(a, 2.0), btfx::directional_light::from(b)});
  const auto sum = (2 * btfx::texture_view(btf, a, top).planes() + btfx::texture_view(btf, b, top).planes()).eval();
  CHECK((both.planes() - sum).cwiseAbs().maxCoeff() < 1e-5f);
}

TEST_CASE("rendering does not depend on the thread count and reports progress to the end", "[render]") {
  const auto btf = render_test::leather(12, 10);
  const btfx::btf_evaluator<float, btfx::knn_directions<3>> ev(btf);
  const std::vector<btfx::scene_light> lights{btfx::directional_light::from(btfx::direction::from_degrees(40, 30))};
  std::vector<index_t> seen;
  const auto one = top_view(ev, lights, 1);
  const auto three = top_view(ev, lights, 3, [&](index_t done, index_t rows) {
    CHECK(rows == 10);
    seen.push_back(done);
  });
  CHECK(one.planes() == three.planes());
  REQUIRE(!seen.empty());
  CHECK(seen.back() == 10);
  for (size_t i = 1; i < seen.size(); ++i) CHECK(seen[i] > seen[i - 1]);
}

TEST_CASE("point lights fall off with the inverse square; the cosine is applied only when the BTF lacks it",
          "[render]") {
  const auto s = btfx::angular_sampling::coarse();
  const auto flat = [](index_t, index_t) { return 0.5; };
  const auto without = render_test::lambertian(s, 5, 5, false, flat),
             with = render_test::lambertian(s, 5, 5, true, flat);
  const btfx::btf_evaluator<float, btfx::nearest_direction> ev_without(without), ev_with(with);
  // A point light straight above the centre texel, at heights 2 and 4: a quarter of the value.
  const auto near = top_view(ev_without, {btfx::point_light{{0, 0, 2}, {1, 1, 1}}});
  const auto far = top_view(ev_without, {btfx::point_light{{0, 0, 4}, {1, 1, 1}}});
  CHECK(near(2, 2, 0) == Approx(0.5 / 4).epsilon(1e-6));
  CHECK(far(2, 2, 0) == Approx(near(2, 2, 0) / 4).epsilon(1e-6));
  // Off-centre texels get less (farther and more oblique): cos θ / d² with d² = h² + r².
  const double r2 = 1 + 1, d2 = 4 + r2;
  CHECK(near(3, 3, 1) == Approx(0.5 * (2 / std::sqrt(d2)) / d2).epsilon(1e-5));
  // Directional light at θ = 60°: the renderer applies cos θ when the flag is clear ...
  const auto dir60 = btfx::direction::from_degrees(60, 10);
  CHECK(top_view(ev_without, {btfx::directional_light::from(dir60)})(1, 1, 2) == Approx(0.25).epsilon(1e-6));
  // ... and not again when the BTF holds it (at a measured light the value is albedo · cos θ_l).
  const auto measured = s.lights[12];
  CHECK(top_view(ev_with, {btfx::directional_light::from(measured)})(4, 0, 0) ==
        Approx(0.5 * std::cos(measured.theta)).epsilon(1e-6));
  // Below the horizon: nothing.
  CHECK(top_view(ev_with, {btfx::directional_light::from(btfx::direction::from_degrees(100, 0))}).planes().maxCoeff() ==
        0.f);
}

TEST_CASE("a Lambertian sphere lit from the eye: centre 1, mean over the disk 2/3, background untouched", "[render]") {
  // Rings every 7.5° up to the horizon, so grazing lights near the silhouette are measured too.
  std::vector<btfx::angular_sampling::ring> rings{{0, 1, 0}};
  for (int i = 1; i <= 12; ++i) rings.push_back({7.5 * i, std::min(36, 6 * i), 3.75 * (i % 2)});
  const auto s = btfx::angular_sampling::symmetric("fine", btfx::angular_sampling::from_rings(rings));
  const auto white = render_test::lambertian(s, 4, 4, true, [](index_t, index_t) { return 1.0; });
  const btfx::btf_evaluator<float, btfx::knn_directions<3>> ev(white);
  const auto cam = btfx::orthographic_camera::toward_origin(btfx::direction{}, 1, 1, 5);
  btfx::render_params p;
  p.width = p.height = 101;
  p.background = {0.25f, 0.25f, 0.25f};
  p.tile_width = 0.5;
  const auto img = btfx::render(ev, cam, btfx::sphere{}, {btfx::directional_light::from(btfx::direction{})}, p);
  CHECK(img(50, 50, 0) == Approx(1).margin(1e-4));
  double sum = 0;
  index_t n = 0;
  for (index_t y = 0; y < 101; ++y)
    for (index_t x = 0; x < 101; ++x) {
      const double px = (double(x) + 0.5) / 101 * 2 - 1, py = 1 - (double(y) + 0.5) / 101 * 2;
      if (px * px + py * py < 1) {
        sum += img(x, y, 1), ++n;
        // n · l; knn Shepard weights between rings 7.5° apart are off by up to ~0.042 (flat spots at samples)
        CHECK(img(x, y, 1) == Approx(std::sqrt(1 - px * px - py * py)).margin(0.05));
      } else {
        CHECK(img(x, y, 0) == 0.25f);
      }
    }
  CHECK(sum / double(n) == Approx(2.0 / 3.0).epsilon(0.01));
}

TEST_CASE("tangent frames are orthonormal, right-handed and follow the texture coordinates", "[render]") {
  const btfx::sphere ball{{0.1, -0.2, 0.3}, 1.5};
  const btfx::cylinder roll{{0, 0, 0}, 0.8, 3};
  const btfx::plane sheet{4, 3};
  // s is arc length along the tangent, except on the sphere, where it is R·longitude: ds = step / sin(colatitude).
  auto check = [](const auto& shape, const Eigen::Vector3d& eye, const Eigen::Vector3d& aim, bool latlong) {
    btfx::surface_hit h, g;
    REQUIRE(shape.intersect(btfx::ray{eye, (aim - eye).normalized()}, h));
    CHECK(h.tangent.norm() == Approx(1).epsilon(1e-12));
    CHECK(h.normal.norm() == Approx(1).epsilon(1e-12));
    CHECK(std::abs(h.tangent.dot(h.normal)) < 1e-12);
    CHECK((h.bitangent - h.normal.cross(h.tangent)).norm() < 1e-12);
    // A step ε along the tangent raises s by ε; a step along the bitangent lowers r by ε (towards texture row 0).
    const double eps = 1e-5;
    for (int axis = 0; axis < 2; ++axis) {
      const Eigen::Vector3d step = (axis == 0 ? h.tangent : h.bitangent) * eps;
      REQUIRE(shape.intersect(btfx::ray{h.point + step + 0.5 * h.normal, -h.normal}, g));
      const double stretch = axis == 0 && latlong ? 1 / std::sqrt(1 - h.normal.y() * h.normal.y()) : 1.0;
      CHECK((axis == 0 ? g.s - h.s : h.r - g.r) == Approx(eps * stretch).epsilon(1e-3));
      CHECK(std::abs(axis == 0 ? g.r - h.r : g.s - h.s) < 1e-8);
    }
  };
  for (const Eigen::Vector3d& aim :
       {Eigen::Vector3d(0.3, 0.4, 0.5), Eigen::Vector3d(-0.5, 0.9, 0.2), Eigen::Vector3d(0.6, -1.0, 0.4)}) {
    check(ball, Eigen::Vector3d(0.5, 0.3, 6), aim + ball.centre, true);
    check(roll, Eigen::Vector3d(1, 0.5, 6), aim, false);
    check(sheet, Eigen::Vector3d(-1, 0.5, 6), Eigen::Vector3d(aim.x(), aim.y(), 0), false);
  }
  // The plane's frame is the world frame of docs/conventions.md: s grows to the right, r downwards.
  btfx::surface_hit h;
  REQUIRE(sheet.intersect(btfx::ray{{-2 + 0.25, 1.5 - 0.5, 1}, {0, 0, -1}}, h));
  CHECK(h.s == Approx(0.25));
  CHECK(h.r == Approx(0.5));
}

TEST_CASE("cameras: orthographic rays are parallel, perspective rays meet at the eye through the target", "[render]") {
  const btfx::orthographic_camera o({0, 0, 5}, {0, 0, 0}, {0, 1, 0}, 2, 1);
  const auto corner = o.generate(0, 0, 40, 20);  // top-left image corner: x = −2, y = +1
  CHECK((corner.dir - Eigen::Vector3d(0, 0, -1)).norm() < 1e-12);
  CHECK((corner.origin - Eigen::Vector3d(-2, 1, 5)).norm() < 1e-12);
  const btfx::perspective_camera p({3, 4, 5}, {0, 1, 0}, {0, 1, 0}, 40);
  const auto centre = p.generate(50, 50, 100, 100);
  CHECK((centre.dir - (Eigen::Vector3d(0, 1, 0) - Eigen::Vector3d(3, 4, 5)).normalized()).norm() < 1e-12);
  const auto top = p.generate(50, 0, 100, 100), bottom = p.generate(50, 100, 100, 100);
  CHECK(std::acos(top.dir.dot(bottom.dir)) == Approx(btfx::deg_to_rad(40)).epsilon(1e-9));
  CHECK(top.dir.y() > bottom.dir.y());  // row 0 is the top of the picture
  CHECK_THROWS_AS(btfx::perspective_camera({0, 1, 0}, {0, 0, 0}, {0, 1, 0}, 40), btfx::error);  // up ∥ view
  CHECK_THROWS_AS(btfx::orthographic_camera({0, 0, 1}, {0, 0, 0}, {0, 1, 0}, 0, 1), btfx::error);
  CHECK_THROWS_AS(btfx::perspective_camera({0, 0, 1}, {0, 0, 0}, {0, 1, 0}, 180), btfx::error);
}

TEST_CASE("bad render parameters and lights are refused", "[render]") {
  const auto btf = render_test::leather(6, 5);
  const btfx::btf_evaluator<float> ev(btf);
  const auto cam = btfx::orthographic_camera::toward_origin(btfx::direction{}, 1, 1);
  btfx::render_params p;
  p.width = 0;
  CHECK_THROWS_AS(btfx::render(ev, cam, btfx::plane{}, {}, p), btfx::error);
  p.width = 8;
  p.supersampling = 0;
  CHECK_THROWS_AS(btfx::render(ev, cam, btfx::plane{}, {}, p), btfx::error);
  p.supersampling = 2;
  {
    btfx_test::fp_traps_off guard;
    const btfx::point_light bad{{0, 0, std::nan("")}, {1, 1, 1}};
    CHECK_THROWS_AS(btfx::render(ev, cam, btfx::plane{}, {bad}, p), btfx::error);
  }
  CHECK_THROWS_AS(btfx::render(ev, cam, btfx::plane{}, {btfx::directional_light{{0, 0, 0}, {1, 1, 1}}}, p),
                  btfx::error);
  CHECK(btfx::render(ev, cam, btfx::plane{}, {}, p).planes().maxCoeff() == 0.f);  // no light: black
}
