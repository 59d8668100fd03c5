// Rendering effects: physics invariants, the cut-out/whole agreement, and what a configuration compiles in.
#include <btfx/btfx.hpp>
#include <btfx/sim.hpp>

#include <catch2/catch.hpp>

using btfx::index_t;
namespace sim = btfx::sim;

namespace {
/// A scene made white and Lambertian (albedo 1, no specular), keeping another scene's relief.
template <class Scene>
struct white_relief {
  Scene base;
  static std::string name() { return "white_" + Scene::name(); }
  sim::surface_point at(double x, double y) const noexcept {
    sim::surface_point p = base.at(x, y);
    p.albedo = Eigen::Array3d::Ones();
    p.specular = 0;
    return p;
  }
};

template <class Shading, class Scene>
btfx::image<float> render(const Scene& s, index_t n, double theta_i, double phi_i, double theta_o = 0, double phi_o = 0,
                          sim::effect_params ep = {}, index_t x0 = 0, index_t y0 = 0) {
  const auto map = sim::surface_map::of(s, x0, y0, n, n, 0, Shading::halo(ep));
  const sim::dome_simulator<Shading> dome(map, btfx::angular_sampling{}, 0, ep);
  return dome.render(btfx::direction::from_degrees(theta_i, phi_i), btfx::direction::from_degrees(theta_o, phi_o));
}
double mean(const btfx::image<float>& img) { return img.planes().cast<double>().mean(); }

using lam = sim::shading<sim::lambert>;
using lam_shadow = sim::shading<sim::lambert, sim::self_shadowing>;
using lam_shadow_bounce = sim::shading<sim::lambert, sim::self_shadowing, sim::interreflection>;
using lam_shadow_blur = sim::shading<sim::lambert, sim::self_shadowing, sim::subsurface_blur>;
}  // namespace

TEST_CASE("a white Lambertian scene reflects on average no more than it receives", "[sim][effects][physics]") {
  const white_relief<sim::cobblestones> deep{};
  const white_relief<sim::leather> grain{};
  for (double theta : {0.0, 30.0, 60.0}) {
    const double received = std::cos(btfx::deg_to_rad(theta));
    INFO("theta_i = " << theta);
    CHECK(mean(render<lam_shadow>(deep, 64, theta, 20)) <= received);
    CHECK(mean(render<lam_shadow_bounce>(deep, 64, theta, 20)) <= received);
    CHECK(mean(render<lam_shadow_blur>(deep, 64, theta, 20)) <= received);
    CHECK(mean(render<lam>(grain, 64, theta, 20)) <= received * 1.001);
  }
  // A single tilted facet may exceed cos θ_i: a ramp facing the light.
  struct ramp {
    static std::string name() { return "ramp"; }
    sim::surface_point at(double x, double) const noexcept {
      sim::surface_point p;
      p.height = -0.5 * x;
      p.albedo = Eigen::Array3d::Ones();
      return p;
    }
  };
  CHECK(mean(render<lam>(ramp{}, 8, 45, 0)) > std::cos(btfx::deg_to_rad(45.0)));
}

TEST_CASE("self-shadowing only darkens, and darkens more at grazing light", "[sim][effects][physics]") {
  const sim::cobblestones s;
  for (double theta : {23.5, 45.0, 67.5}) {
    const auto lit = render<lam>(s, 48, theta, 135), shadowed = render<lam_shadow>(s, 48, theta, 135);
    CHECK(((shadowed.planes().array() - lit.planes().array()) <= 1e-6f).all());
  }
  const double at45 = mean(render<lam_shadow>(s, 48, 45, 135)) / mean(render<lam>(s, 48, 45, 135));
  const double at75 = mean(render<lam_shadow>(s, 48, 75, 135)) / mean(render<lam>(s, 48, 75, 135));
  CHECK(at75 < at45);
  CHECK(at45 < 1.0);
}

TEST_CASE("interreflection brightens occluded texels; the blur keeps the area sum", "[sim][effects]") {
  const sim::cobblestones s;
  const auto direct = render<lam_shadow>(s, 48, 30, 0), bounced = render<lam_shadow_bounce>(s, 48, 30, 0);
  CHECK(((bounced.planes().array() - direct.planes().array()) >= -1e-6f).all());
  CHECK(mean(bounced) > 1.02 * mean(direct));
  // On a periodic-free interior the blur moves light but keeps its sum (up to the border renormalisation).
  const white_relief<sim::woven_cloth> cloth{};
  sim::effect_params ep;
  ep.blur_sigma = 1.5;
  const auto sharp = render<lam_shadow>(cloth, 64, 30, 0, 0, 0, ep),
             soft = render<lam_shadow_blur>(cloth, 64, 30, 0, 0, 0, ep);
  CHECK(mean(soft) == Approx(mean(sharp)).epsilon(0.01));
  CHECK((soft.planes() - sharp.planes()).cwiseAbs().maxCoeff() > 0.05f);
}

TEST_CASE("masking: a grazing view sees the occluders, a top view sees every texel", "[sim][effects]") {
  using lam_mask = sim::shading<sim::lambert, sim::masking>;
  const sim::cobblestones s;
  const auto top_masked = render<lam_mask>(s, 32, 30, 0, 0, 0), top_plain = render<lam>(s, 32, 30, 0, 0, 0);
  CHECK(top_masked.planes() == top_plain.planes());
  const auto side_masked = render<lam_mask>(s, 32, 30, 0, 67.5, 90), side_plain = render<lam>(s, 32, 30, 0, 67.5, 90);
  CHECK((side_masked.planes() - side_plain.planes()).cwiseAbs().maxCoeff() > 0.05f);
}

TEST_CASE("local terms are reciprocal: f_r(wi, wo) = f_r(wo, wi)", "[sim][effects][physics]") {
  const sim::leather s;
  const auto map = sim::surface_map::of(s, 0, 0, 16, 16);
  for (size_t t = 0; t < map.points.size(); t += 7)
    for (double a : {10.0, 35.0, 60.0})
      for (double b : {5.0, 50.0, 70.0}) {
        const Eigen::Vector3d wi = btfx::direction::from_degrees(a, 30).vector(),
                              wo = btfx::direction::from_degrees(b, 200).vector();
        const Eigen::Vector3d& n = map.normals[t];
        const Eigen::Array3d f1 = sim::default_shading::eval(map.points[t], n, wi, wo),
                             f2 = sim::default_shading::eval(map.points[t], n, wo, wi);
        if (!(n.dot(wi) > 0) || !(n.dot(wo) > 0)) continue;
        // The value contains (n·wi): divide it out to compare BRDFs.
        CHECK((f1 / n.dot(wi) - f2 / n.dot(wo)).abs().maxCoeff() < 1e-9);
      }
}

TEST_CASE("with a halo, a cut-out is shaded exactly as inside the whole", "[sim][effects]") {
  const sim::cobblestones s;
  using cfg = sim::all_effects;
  const sim::effect_params ep = sim::scene_effect_params(s);
  const auto smp = btfx::angular_sampling::coarse();
  const auto whole = sim::surface_map::of(s, 0, 0, 40, 40, 0, cfg::halo(ep));
  const auto cut = sim::surface_map::of(s, 13, 9, 10, 12, 0, cfg::halo(ep));
  const sim::dome_simulator<cfg> dw(whole, smp, 0, ep), dc(cut, smp, 0, ep);
  Eigen::MatrixXd a(dw.rows(), 40 * 40), b(dc.rows(), 10 * 12);
  dw.read_columns(0, 40 * 40, a);
  dc.read_columns(0, 10 * 12, b);
  double worst = 0;
  for (index_t y = 0; y < 12; ++y)
    for (index_t x = 0; x < 10; ++x)
      worst = std::max(worst, (b.col(x + 10 * y) - a.col((x + 13) + 40 * (y + 9))).cwiseAbs().maxCoeff());
  CHECK(worst == 0.0);
  CHECK(a.allFinite());
}

TEST_CASE("the same seed gives the same scene, another seed another one, for every scene", "[sim][scenes]") {
  for (const auto& name : sim::scene_names())
    sim::visit_scene(name, 7, [&](const auto& scene) {
      INFO(name);
      auto again = scene;
      auto other = scene;
      other.seed = 8;
      double diff = 0;
      for (double x = -20; x < 60; x += 3.7)
        for (double y = -10; y < 50; y += 2.9) {
          const auto p = scene.at(x, y), q = again.at(x, y), r = other.at(x, y);
          CHECK(p.height == q.height);
          CHECK((p.albedo == q.albedo).all());
          CHECK(std::isfinite(p.height));
          CHECK((p.albedo >= 0).all());
          CHECK((p.albedo <= 1).all());
          diff += std::abs(p.height - r.height) + (p.albedo - r.albedo).abs().sum();
        }
      CHECK(diff > 0);
      return 0;
    });
  CHECK(sim::scene_names().size() >= 5);
  CHECK_THROWS_WITH(sim::visit_scene("velvet", 1, [](const auto&) { return 0; }),
                    Catch::Contains("unknown material 'velvet'"));
}

// --- Only the effects a configuration lists are compiled in. ---
static_assert(!sim::has_effect_v<sim::default_shading, sim::self_shadowing>);
static_assert(!sim::has_effect_v<sim::default_shading, sim::interreflection>);
static_assert(sim::has_effect_v<sim::scene_effects_t<sim::cobblestones>, sim::interreflection>);
static_assert(!sim::has_effect_v<sim::scene_effects_t<sim::finished_wood>, sim::masking>);
static_assert(sim::default_shading::local_only && !sim::all_effects::local_only);
// A local configuration keeps no neighbourhood state: the effects holder is an empty base.
static_assert(std::is_empty_v<btfx::sim::detail::effects_holder<sim::default_shading>>);
static_assert(sizeof(sim::dome_simulator<sim::default_shading>) ==
              sizeof(sim::dome_simulator<sim::shading<sim::lambert>>));
static_assert(sizeof(sim::dome_simulator<sim::default_shading>) < sizeof(sim::dome_simulator<lam_shadow>));

TEST_CASE("a configuration without neighbourhood effects renders exactly the local terms", "[sim][effects]") {
  const sim::leather s;
  const auto map = sim::surface_map::of(s, 0, 0, 12, 12);
  const sim::dome_simulator<> dome(map, btfx::angular_sampling::coarse());
  Eigen::MatrixXd m(dome.rows(), 144);
  dome.read_columns(0, 144, m);
  const auto& smp = dome.sampling();
  const index_t nl = smp.light_count();
  for (index_t t = 0; t < 144; t += 11)
    for (index_t v = 0; v < smp.view_count(); v += 3)
      for (index_t l = 0; l < nl; l += 2) {
        const Eigen::Array3d ref = sim::lambert::radiance(
            {map.points[size_t(t)], map.normals[size_t(t)], smp.lights[size_t(l)].vector(),
             smp.views[size_t(v)].vector(), map.normals[size_t(t)].dot(smp.lights[size_t(l)].vector()),
             map.normals[size_t(t)].dot(smp.views[size_t(v)].vector())});
        const double nl_ = map.normals[size_t(t)].dot(smp.lights[size_t(l)].vector()),
                     nv = map.normals[size_t(t)].dot(smp.views[size_t(v)].vector());
        if (!(nl_ > 0) || !(nv > 0)) continue;
        const Eigen::Array3d spec =
            sim::ggx_specular::radiance({map.points[size_t(t)], map.normals[size_t(t)], smp.lights[size_t(l)].vector(),
                                         smp.views[size_t(v)].vector(), nl_, nv});
        CHECK((m.block<3, 1>(3 * (l + nl * v), t).array() - (ref + spec)).abs().maxCoeff() < 1e-12);
      }
}
