#include <btfx/btfx.hpp>

#include <catch2/catch.hpp>

using btfx::index_t;

namespace {
btfx::tsvd_btf<float> small_btf() {
  const auto map = btfx::sim::surface_map::of(btfx::sim::leather{}, 0, 0, 6, 5);
  const btfx::sim::dome_simulator<btfx::sim::shading<btfx::sim::lambert, btfx::sim::ggx_specular>> dome(map, btfx::angular_sampling::coarse());
  btfx::compression_params p;
  p.components = 6;
  return btfx::make_tsvd_btf<float>(btfx::exact_svd::compress(dome, p), dome.sampling(), 6, 5);
}
Eigen::Vector3d vec(const btfx::direction& d) { return d.vector(); }
double centre_u(index_t x, index_t w) { return (double(x) + 0.5) / double(w); }
}  // namespace

TEST_CASE("evaluation reproduces stored values at measured directions and texel centres", "[btf][eval]") {
  const auto btf = small_btf();
  const btfx::btf_evaluator<float, btfx::nearest_direction, btfx::bilinear_texels> nearest(btf);
  const btfx::btf_evaluator<float, btfx::knn_directions<3>, btfx::nearest_texel> knn(btf);
  const auto& s = btf.sampling();
  for (index_t l = 0; l < s.light_count(); l += 3)
    for (index_t v = 0; v < s.view_count(); v += 4)
      for (index_t t : {index_t(0), index_t(7), index_t(29)}) {
        const index_t x = t % 6, y = t / 6;
        const double u = centre_u(x, 6), w = centre_u(y, 5);
        const auto a = nearest.eval(u, w, vec(s.lights[size_t(l)]), vec(s.views[size_t(v)]));
        const auto b = knn.eval(u, w, vec(s.lights[size_t(l)]), vec(s.views[size_t(v)]));
        for (index_t c = 0; c < 3; ++c) {
          const double ref = btf.value(x, y, c, l, v);
          CHECK(a(c) == Approx(ref).margin(1e-5));
          CHECK(b(c) == Approx(ref).margin(1e-5));
        }
      }
}

TEST_CASE("bilinear lookup blends neighbours and wraps", "[btf][eval]") {
  const auto btf = small_btf();
  const btfx::btf_evaluator<float> ev(btf);
  const Eigen::Vector3d wi = vec(btf.sampling().lights[3]), wo = vec(btf.sampling().views[0]);
  const index_t mid = btfx::angular_sampling::nearest(btf.sampling().lights, btf.sampling().lights[3]);
  REQUIRE(mid == 3);
  // halfway between texels (0, 0) and (1, 0)
  const auto half = ev.eval(1.0 / 6.0, centre_u(0, 5), wi, wo);
  // u = 0 is halfway between the last and the first texel of the row (wrapping)
  const auto wrap = ev.eval(0.0, centre_u(0, 5), wi, wo);
  for (index_t c = 0; c < 3; ++c) {
    CHECK(half(c) == Approx(0.5 * (btf.value(0, 0, c, 3, 0) + btf.value(1, 0, c, 3, 0))).margin(1e-5));
    CHECK(wrap(c) == Approx(0.5 * (btf.value(5, 0, c, 3, 0) + btf.value(0, 0, c, 3, 0))).margin(1e-5));
  }
  CHECK((ev.eval(1.25, -0.5, wi, wo) - ev.eval(0.25, 0.5, wi, wo)).abs().maxCoeff() == 0.f);
}

TEST_CASE("k-nearest interpolation is continuous between measured directions", "[btf][eval]") {
  const auto btf = small_btf();
  const btfx::btf_evaluator<float, btfx::knn_directions<3>> ev(btf);
  const Eigen::Vector3d wo(0, 0, 1);
  float worst_step = 0, prev = -1;
  // Sweep the light's azimuth at θ = 35° in 0.05° steps: no jumps larger than a smooth change allows.
  for (int i = 0; i <= 7200; ++i) {
    const auto wi = btfx::direction::from_degrees(35, 0.05 * i).vector();
    const float val = ev.eval(0.3, 0.6, wi, wo).sum();
    if (prev >= 0) worst_step = std::max(worst_step, std::abs(val - prev));
    prev = val;
  }
  const btfx::btf_evaluator<float, btfx::nearest_direction> nn(btf);
  float nn_step = 0;
  prev = -1;
  for (int i = 0; i <= 7200; ++i) {
    const float val = nn.eval(0.3, 0.6, btfx::direction::from_degrees(35, 0.05 * i).vector(), wo).sum();
    if (prev >= 0) nn_step = std::max(nn_step, std::abs(val - prev));
    prev = val;
  }
  INFO("largest step: knn " << worst_step << ", nearest " << nn_step);
  CHECK(worst_step < 0.1f * nn_step);
}

TEST_CASE("directions below the horizon are clamped to it, results stay finite", "[btf][eval][hard]") {
  const auto btf = small_btf();
  const btfx::btf_evaluator<float, btfx::knn_directions<2>> ev(btf);
  const auto r = ev.eval(0.5, 0.5, Eigen::Vector3d(1, 0, -0.3), Eigen::Vector3d(0, 0, 0));
  CHECK(r.allFinite());
}
