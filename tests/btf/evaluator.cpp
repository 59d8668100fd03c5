#include <btfx/btfx.hpp>

#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <memory>
#include <random>
#include <string>
#include <vector>

using btfx::index_t;

namespace {
btfx::tsvd_btf<float> small_btf() {
  const auto map = btfx::sim::surface_map::of(btfx::sim::leather{}, 0, 0, 6, 5);
  const btfx::sim::dome_simulator<btfx::sim::shading<btfx::sim::lambert, btfx::sim::ggx_specular>> dome(
      map, btfx::angular_sampling::coarse());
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

namespace {
/// A BTF with random factors on any sampling (values are arbitrary, only their interpolation matters).
btfx::tsvd_btf<float> random_btf(const btfx::angular_sampling& smp, index_t w, index_t h, index_t k, unsigned seed) {
  std::srand(seed);
  using M = btfx::tsvd_btf<float>::matrix;
  M u = M::Random(3 * smp.light_count() * smp.view_count(), k), vs = M::Random(w * h, k);
  return btfx::tsvd_btf<float>(u, btfx::tsvd_btf<float>::vector::Ones(k), vs, smp, w, h);
}
/// An irregular custom list: 40 directions from a fixed seed, θ up to 70°.
btfx::angular_sampling custom_sampling() {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> th(0, 70), ph(-180, 180);
  std::vector<btfx::direction> d;
  for (int i = 0; i < 40; ++i) d.push_back(btfx::direction::from_degrees(th(rng), ph(rng)));
  return btfx::angular_sampling::symmetric("custom40", d);
}
std::vector<btfx::angular_sampling> samplings() {
  return {btfx::angular_sampling::dome1(), btfx::angular_sampling::ubo2003(), btfx::angular_sampling::coarse(),
          custom_sampling()};
}
Eigen::Vector2d parabolic(const Eigen::Vector3d& w) { return {w.x() / (1 + w.z()), w.y() / (1 + w.z())}; }
double cross2(const Eigen::Vector2d& a, const Eigen::Vector2d& b, const Eigen::Vector2d& c) {
  return (b - a).x() * (c - a).y() - (b - a).y() * (c - a).x();
}
/// Convex hull (Andrew's monotone chain), counter-clockwise: an independent reference for the mesh.
std::vector<Eigen::Vector2d> convex_hull(std::vector<Eigen::Vector2d> p) {
  std::sort(p.begin(), p.end(),
            [](const auto& a, const auto& b) { return a.x() < b.x() || (a.x() == b.x() && a.y() < b.y()); });
  std::vector<Eigen::Vector2d> h(2 * p.size());
  size_t k = 0;
  for (size_t i = 0; i < p.size(); ++i) {
    while (k >= 2 && cross2(h[k - 2], h[k - 1], p[i]) <= 1e-15) --k;
    h[k++] = p[i];
  }
  for (size_t i = p.size() - 1, t = k + 1; i-- > 0;) {
    while (k >= t && cross2(h[k - 2], h[k - 1], p[i]) <= 1e-15) --k;
    h[k++] = p[i];
  }
  h.resize(k - 1);
  return h;
}
Eigen::Vector2d nearest_on_polygon(const std::vector<Eigen::Vector2d>& poly, const Eigen::Vector2d& q) {
  Eigen::Vector2d best = poly[0];
  for (size_t i = 0; i < poly.size(); ++i) {
    const Eigen::Vector2d a = poly[i], d = poly[(i + 1) % poly.size()] - a;
    const Eigen::Vector2d c = a + std::clamp((q - a).dot(d) / d.squaredNorm(), 0.0, 1.0) * d;
    if ((c - q).norm() < (best - q).norm()) best = c;
  }
  return best;
}
}  // namespace

TEST_CASE("the direction lookup grid finds the same nearest directions as a full search", "[btf][eval]") {
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u01(0, 1);
  for (const auto& smp : samplings()) {
    const btfx::knn_directions<3>::table knn(smp.lights);
    const btfx::nearest_direction::table nearest(smp.lights);
    int mismatches = 0;
    for (int i = 0; i < 3000; ++i) {
      // uniform on the hemisphere, some exactly on the horizon
      const double z = i % 10 == 0 ? 0.0 : u01(rng), phi = 2 * btfx::pi * u01(rng), s = std::sqrt(1 - z * z);
      const Eigen::Vector3d w(s * std::cos(phi), s * std::sin(phi), z);
      std::vector<std::pair<double, int>> all;
      for (int j = 0; j < int(smp.lights.size()); ++j) all.push_back({(w - smp.lights[size_t(j)].vector()).norm(), j});
      std::sort(all.begin(), all.end());
      const auto r = nearest.weigh(w);
      // ties within float rounding may pick either
      if (r.idx[0] != all[0].second && all[1].first - all[0].first > 1e-5) ++mismatches;
      const auto k = knn.weigh(w);
      for (int a = 0; a < k.used; ++a)
        if ((w - smp.lights[size_t(k.idx[size_t(a)])].vector()).norm() > all[size_t(k.used - 1)].first + 1e-5)
          ++mismatches;
    }
    INFO(smp.name);
    CHECK(mismatches == 0);
  }
}

TEST_CASE("barycentric: the mesh is a Delaunay triangulation covering the hull", "[btf][eval][barycentric]") {
  for (const auto& smp : samplings()) {
    INFO(smp.name);
    const btfx::barycentric_directions::table t(smp.lights);
    const auto& mesh = t.mesh();
    std::vector<Eigen::Vector2d> pts;
    for (const auto& d : smp.lights) pts.push_back(parabolic(d.vector()));
    double area = 0;
    int not_delaunay = 0;
    for (const auto& tri : mesh.triangles()) {
      const Eigen::Vector2d a = pts[size_t(tri[0])], b = pts[size_t(tri[1])], c = pts[size_t(tri[2])];
      REQUIRE(cross2(a, b, c) > 0);
      area += 0.5 * cross2(a, b, c);
      // circumcentre; no point strictly inside the circumcircle (co-circular rings sit on it)
      const double dd = 2 * (a.x() * (b.y() - c.y()) + b.x() * (c.y() - a.y()) + c.x() * (a.y() - b.y()));
      const Eigen::Vector2d o(
          (a.squaredNorm() * (b.y() - c.y()) + b.squaredNorm() * (c.y() - a.y()) + c.squaredNorm() * (a.y() - b.y())) /
              dd,
          (a.squaredNorm() * (c.x() - b.x()) + b.squaredNorm() * (a.x() - c.x()) + c.squaredNorm() * (b.x() - a.x())) /
              dd);
      const double r = (a - o).norm();
      for (const auto& p : pts)
        if ((p - o).norm() < r * (1 - 1e-7)) ++not_delaunay;
    }
    const auto hull = convex_hull(pts);
    double hull_area = 0;
    for (size_t i = 0; i < hull.size(); ++i)
      hull_area += 0.5 * cross2(Eigen::Vector2d(0, 0), hull[i], hull[(i + 1) % hull.size()]);
    CHECK(not_delaunay == 0);
    CHECK(area == Approx(hull_area).epsilon(1e-9));
    CHECK(mesh.hull_edges().size() == hull.size());
  }
}

TEST_CASE("barycentric weights: non-negative, sum to 1, reproduce the point, clamp to the hull",
          "[btf][eval][barycentric]") {
  std::mt19937 rng(4);
  std::uniform_real_distribution<double> u01(0, 1);
  for (const auto& smp : samplings()) {
    INFO(smp.name);
    const btfx::barycentric_directions::table t(smp.lights);
    std::vector<Eigen::Vector2d> pts;
    for (const auto& d : smp.lights) pts.push_back(parabolic(d.vector()));
    const auto hull = convex_hull(pts);
    double worst_sum = 0, worst_point = 0, worst_clamp = 0;
    float lowest = 1;
    for (int i = 0; i < 4000; ++i) {
      const double z = u01(rng), phi = 2 * btfx::pi * u01(rng), s = std::sqrt(1 - z * z);
      const Eigen::Vector3d w(s * std::cos(phi), s * std::sin(phi), z);
      const auto r = t.weigh(w);
      double sum = 0;
      Eigen::Vector2d at(0, 0);
      for (int a = 0; a < r.used; ++a) {
        lowest = std::min(lowest, r.w[size_t(a)]);
        sum += r.w[size_t(a)];
        at += double(r.w[size_t(a)]) * pts[size_t(r.idx[size_t(a)])];
      }
      worst_sum = std::max(worst_sum, std::abs(sum - 1));
      const Eigen::Vector2d q = parabolic(w);
      bool inside = true;
      for (size_t e = 0; e < hull.size(); ++e) inside = inside && cross2(hull[e], hull[(e + 1) % hull.size()], q) >= 0;
      if (inside) worst_point = std::max(worst_point, (at - q).norm());                     // barycentric
      else worst_clamp = std::max(worst_clamp, (at - nearest_on_polygon(hull, q)).norm());  // nearest hull point
    }
    CHECK(lowest >= 0.f);
    CHECK(worst_sum < 1e-6);
    CHECK(worst_point < 1e-6);
    CHECK(worst_clamp < 1e-6);
  }
}

TEST_CASE("barycentric evaluation reproduces stored values at measured directions", "[btf][eval][barycentric]") {
  for (const auto& smp : samplings()) {
    INFO(smp.name);
    const btfx::barycentric_directions::table t(smp.lights);
    int not_alone = 0;  // a measured direction (and one a little off it) weighs that direction alone, weight 1
    for (size_t l = 0; l < smp.lights.size(); ++l)
      for (const double off : {0.0, 2e-8}) {
        const Eigen::Vector3d w = (vec(smp.lights[l]) + Eigen::Vector3d(off, -off, 0)).normalized();
        const auto r = t.weigh(w);
        if (!(r.used == 1 && r.w[0] == 1.f && vec(smp.lights[size_t(r.idx[0])]) == vec(smp.lights[l]))) ++not_alone;
      }
    CHECK(not_alone == 0);
    const auto btf = random_btf(smp, 3, 2, 5, 11);
    const btfx::btf_evaluator<float, btfx::barycentric_directions, btfx::nearest_texel> ev(btf);
    const index_t n = smp.light_count();
    for (index_t l = 0; l < n; l += 7)
      for (index_t v = 3; v < n; v += 11) {
        const auto r = ev.eval(centre_u(2, 3), centre_u(1, 2), vec(smp.lights[size_t(l)]), vec(smp.views[size_t(v)]));
        for (index_t c = 0; c < 3; ++c) CHECK(r(c) == Approx(btf.value(2, 1, c, l, v)).margin(1e-5));
      }
  }
}

TEST_CASE("barycentric interpolation is continuous, also across the hull boundary", "[btf][eval][barycentric]") {
  const auto btf = small_btf();
  const btfx::btf_evaluator<float, btfx::barycentric_directions> ev(btf);
  const btfx::btf_evaluator<float, btfx::nearest_direction> nn(btf);
  const Eigen::Vector3d wo = btfx::direction::from_degrees(30, 45).vector();
  auto largest_step = [&](const auto& e, auto dir) {
    float worst = 0, prev = 0;
    for (int i = 0; i <= 7200; ++i) {
      const float val = e.eval(0.3, 0.6, dir(i), wo).sum();
      if (i > 0) worst = std::max(worst, std::abs(val - prev));
      prev = val;
    }
    return worst;
  };
  auto azimuth = [](int i) { return btfx::direction::from_degrees(35, 0.05 * i).vector(); };
  auto elevation = [](int i) {
    return btfx::direction::from_degrees(-89.9 + 0.025 * i, 10).vector();
  };  // through the pole, past 67.5°
  const float az = largest_step(ev, azimuth), el = largest_step(ev, elevation);
  const float az_nn = largest_step(nn, azimuth), el_nn = largest_step(nn, elevation);
  INFO("azimuth sweep " << az << " vs nearest " << az_nn << "; elevation sweep " << el << " vs nearest " << el_nn);
  CHECK(az < 0.05f * az_nn);
  CHECK(el < 0.05f * el_nn);
  // Beyond the hull (θ > 67.5° on the coarse sampling) the value is that of the hull boundary point, faded
  // by cos θ_i / cos 67.5° (the values include the cosine), down to 0 on the horizon.
  const auto rim = ev.eval(0.3, 0.6, btfx::direction::from_degrees(89, 0).vector(), wo);
  const auto edge = ev.eval(0.3, 0.6, btfx::direction::from_degrees(67.5, 0).vector(), wo);
  const float fade = float(std::cos(89 * btfx::pi / 180) / std::cos(67.5 * btfx::pi / 180));
  CHECK((rim - edge * fade).abs().maxCoeff() < 1e-5f);
  CHECK((ev.eval(0.3, 0.6, Eigen::Vector3d(1, 0, 0), wo) == 0.f).all());
}

TEST_CASE("half storage evaluates like its float copy", "[btf][eval][half]") {
  const auto btf = random_btf(btfx::angular_sampling::coarse(), 5, 4, 7, 12);
  const auto h = btf.with_storage<btfx::half>();
  const auto back = h.with_storage<float>();
  const btfx::btf_evaluator<float, btfx::barycentric_directions, btfx::bilinear_texels, btfx::half> eh(h);
  const btfx::btf_evaluator<float, btfx::barycentric_directions, btfx::bilinear_texels> ef(back);
  const btfx::btf_evaluator<float, btfx::barycentric_directions, btfx::bilinear_texels> orig(btf);
  float worst = 0, rounding = 0;
  for (int i = 0; i < 200; ++i) {
    const Eigen::Vector3d wi = btfx::direction::from_degrees(0.3 * i, 7.0 * i).vector(),
                          wo = btfx::direction::from_degrees(60 - 0.25 * i, -3.0 * i).vector();
    const double u = 0.013 * i, v = 0.7 - 0.011 * i;
    worst = std::max(worst, (eh.eval(u, v, wi, wo) - ef.eval(u, v, wi, wo)).abs().maxCoeff());
    rounding = std::max(rounding, (eh.eval(u, v, wi, wo) - orig.eval(u, v, wi, wo)).abs().maxCoeff());
  }
  CHECK(worst < 1e-5f);
  CHECK(rounding > 0.f);    // f16 did round …
  CHECK(rounding < 7e-3f);  // … by about 2^-11 of each of the 7 products
  CHECK(sizeof(btfx::half) == 2);
  // The half evaluator keeps its own widened U: a copy that outlives the original still evaluates it, and
  // hoisted directions (pointing into that U) give the per-sample result bit for bit.
  using half_nearest = btfx::btf_evaluator<float, btfx::nearest_direction, btfx::nearest_texel, btfx::half>;
  auto original = std::make_unique<half_nearest>(h);
  const half_nearest copy = *original;
  original.reset();
  const btfx::btf_evaluator<float, btfx::nearest_direction, btfx::nearest_texel> nf(back);
  const Eigen::Vector3d wi = btfx::direction::from_degrees(35, 80).vector(),
                        wo = btfx::direction::from_degrees(10, 190).vector();
  const auto d = copy.directions(wi, wo);
  for (int i = 0; i < 20; ++i) {
    const double u = 0.05 * i, v = 0.9 - 0.04 * i;
    CHECK((copy.eval(u, v, wi, wo) - nf.eval(u, v, wi, wo)).abs().maxCoeff() < 1e-5f);
    CHECK((copy.eval(d, u, v) == copy.eval(u, v, wi, wo)).all());
  }
}

TEST_CASE("grazing light: a Lambertian BTF stays albedo · cos θ_i beyond the lowest ring, continuously",
          "[btf][eval][grazing]") {
  // A flat Lambertian sample on the coarse sampling (lowest ring 67.5°): every measured value is a · cos θ_l.
  struct flat {
    btfx::sim::surface_point at(double, double) const {
      btfx::sim::surface_point p;
      p.albedo = Eigen::Array3d(0.6, 0.5, 0.4);
      return p;
    }
    static std::string name() { return "flat"; }
  };
  const auto map = btfx::sim::surface_map::of(flat{}, 0, 0, 2, 2);
  const btfx::sim::dome_simulator<btfx::sim::shading<btfx::sim::lambert>> dome(map, btfx::angular_sampling::coarse());
  btfx::compression_params p;
  p.components = 2;
  const auto btf = btfx::make_tsvd_btf<float>(btfx::exact_svd::compress(dome, p), dome.sampling(), 2, 2);
  REQUIRE(btf.metadata().cosine_included);
  const btfx::btf_evaluator<float, btfx::barycentric_directions> bary(btf);
  const btfx::btf_evaluator<float, btfx::nearest_direction> nearest(btf);
  const Eigen::Vector3d wo = btfx::direction::from_degrees(20, 100).vector();
  for (double theta : {70.0, 75.0, 80.0, 85.0, 89.5}) {
    const double expect = 0.6 * std::cos(theta * btfx::pi / 180);
    INFO("θ_i = " << theta);
    CHECK(bary.eval(0.5, 0.5, btfx::direction::from_degrees(theta, 0).vector(), wo)(0) == Approx(expect).epsilon(1e-4));
    CHECK(nearest.eval(0.5, 0.5, btfx::direction::from_degrees(theta, 45).vector(), wo)(0) ==
          Approx(expect).epsilon(1e-4));
  }
  // A sweep across the lowest ring and on to the horizon, between two ring lights (φ = 20°): steps as small
  // as the cosine's own (0.6 · sin θ · Δθ ≤ 1.1e-4 per 0.01°), no jump where the clamp begins.
  float worst = 0, prev = 0;
  for (int i = 0; i <= 4000; ++i) {
    const float val = bary.eval(0.5, 0.5, btfx::direction::from_degrees(50 + 0.01 * i, 20).vector(), wo)(0);
    if (i > 0) worst = std::max(worst, std::abs(val - prev));
    prev = val;
  }
  CHECK(worst < 2e-4f);
  CHECK(prev == Approx(0).margin(1e-6));
}
