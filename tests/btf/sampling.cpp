#include <btfx/btf/evaluator.hpp>
#include <btfx/btf/exact_svd.hpp>
#include <btfx/btf/detail/octant_trig.hpp>
#include <btfx/btf/sampling.hpp>
#include <btfx/sim/dome_simulator.hpp>
#include <btfx/sim/shading.hpp>
#include <btfx/sim/surface_map.hpp>

#include <catch2/catch.hpp>

#include <Eigen/Geometry>  // cross()

#include <algorithm>
#include <cmath>
#include <functional>
#include <random>
#include <vector>

using btfx::index_t;

namespace {
/// A glossy material: dark diffuse, F0 = 0.5, GGX α = 0.15 … 0.25, a gentle bump.
struct glossy_scene {
  btfx::sim::surface_point at(double x, double y) const {
    btfx::sim::surface_point p;
    p.height = 0.3 * std::sin(0.9 * x) * std::cos(0.7 * y);
    p.albedo = Eigen::Array3d(0.08, 0.06, 0.05);
    p.specular = 0.5;
    p.roughness = 0.15 + 0.1 * (0.5 + 0.5 * std::sin(1.3 * x + 0.4 * y));
    return p;
  }
  static std::string name() { return "glossy"; }
};

btfx::tsvd_btf<float> glossy_btf(const btfx::angular_sampling& smp, bool cosine_included = true) {
  const auto map = btfx::sim::surface_map::of(glossy_scene{}, 0, 0, 6, 6);
  const btfx::sim::dome_simulator<btfx::sim::shading<btfx::sim::lambert, btfx::sim::ggx_specular>> dome(map, smp);
  btfx::compression_params p;
  p.components = 8;
  btfx::btf_metadata meta;
  meta.cosine_included = cosine_included;
  return btfx::make_tsvd_btf<float>(btfx::exact_svd::compress(dome, p), dome.sampling(), 6, 6, 3, meta);
}
/// Random factors (negative values included: the proposal must cope), cosine flag clear.
btfx::tsvd_btf<float> random_btf(const btfx::angular_sampling& smp, unsigned seed) {
  std::srand(seed);
  using M = btfx::tsvd_btf<float>::matrix;
  M u = M::Random(3 * smp.light_count() * smp.view_count(), 5), vs = M::Random(4 * 3, 5);
  btfx::btf_metadata meta;
  meta.cosine_included = false;
  return btfx::tsvd_btf<float>(u, btfx::tsvd_btf<float>::vector::Ones(5), vs, smp, 4, 3, 3, meta);
}

/// Q(a, x), the regularised upper incomplete gamma function (series / continued fraction).
double gamma_q(double a, double x) {
  if (x <= 0) return 1;
  const double ln_pre = -x + a * std::log(x) - std::lgamma(a);
  if (x < a + 1) {
    double sum = 1 / a, term = sum;
    for (int n = 1; n < 100000 && std::abs(term) > 1e-16 * std::abs(sum); ++n) term *= x / (a + n), sum += term;
    return 1 - sum * std::exp(ln_pre);
  }
  double b = x + 1 - a, c = 1e300, d = 1 / b, h = d;  // Lentz
  for (int i = 1; i < 100000; ++i) {
    const double an = -i * (i - a);
    b += 2;
    d = an * d + b, c = b + an / c;
    d = std::abs(d) < 1e-300 ? 1e300 : 1 / d;
    if (std::abs(c) < 1e-300) c = 1e-300;
    const double del = d * c;
    h *= del;
    if (std::abs(del - 1) < 1e-15) break;
  }
  return std::exp(ln_pre) * h;
}

/// \brief Mitsuba-style χ² goodness of fit of directions drawn by `sample` against the density `pdf` on a
/// (cos θ, φ) grid of the hemisphere (equal-area cells): expected counts by integrating pdf over each cell
/// (midpoint rule on sub × sub points), cells expecting fewer than 5 pooled. Returns the p-value.
/// sub = 32: the tabulated density jumps inside a cell, and the midpoint rule's error there is ∝ 1 / sub; at
/// 12 a correct sampler on random factors failed (p = 1e-89) at 4 M samples, at 32 it passes at 4 M.
double chi2_p_value(const std::function<Eigen::Vector3d(double, double)>& sample,
                    const std::function<double(const Eigen::Vector3d&)>& pdf, int samples, unsigned seed,
                    double* stat_out = nullptr) {
  constexpr int nz = 24, nphi = 48, sub = 32;
  std::vector<double> observed(nz * nphi, 0), expected(nz * nphi, 0);
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u01(0, 1);
  int outside = 0;
  for (int i = 0; i < samples; ++i) {
    const double xi1 = u01(rng), xi2 = u01(rng);  // in this order: argument evaluation order is the compiler's
    const Eigen::Vector3d w = sample(xi1, xi2);
    if (!(w.z() > 0)) {  // a failed sample counts against the fit
      ++outside;
      continue;
    }
    const double phi = std::atan2(w.y(), w.x()) + btfx::pi;
    const int iz = std::min(nz - 1, int(w.z() * nz)), ip = std::min(nphi - 1, int(phi / (2 * btfx::pi) * nphi));
    observed[size_t(iz * nphi + ip)] += 1;
  }
  const double dz = 1.0 / nz, dphi = 2 * btfx::pi / nphi;
  for (int iz = 0; iz < nz; ++iz)
    for (int ip = 0; ip < nphi; ++ip) {
      double sum = 0;
      for (int a = 0; a < sub; ++a)
        for (int b = 0; b < sub; ++b) {
          const double z = (iz + (a + 0.5) / sub) * dz, phi = (ip + (b + 0.5) / sub) * dphi - btfx::pi;
          const double s = std::sqrt(1 - z * z);
          sum += pdf(Eigen::Vector3d(s * std::cos(phi), s * std::sin(phi), z));
        }
      expected[size_t(iz * nphi + ip)] = sum / (sub * sub) * dz * dphi * samples;
    }
  std::vector<size_t> order(expected.size());
  for (size_t i = 0; i < order.size(); ++i) order[i] = i;
  std::sort(order.begin(), order.end(), [&](size_t a, size_t b) { return expected[a] < expected[b]; });
  double stat = 0, pool_e = 0, pool_o = double(outside);
  int dof = -1;
  for (size_t i : order) {
    if (expected[i] < 5) {
      pool_e += expected[i], pool_o += observed[i];
      continue;
    }
    stat += (observed[i] - expected[i]) * (observed[i] - expected[i]) / expected[i];
    ++dof;
  }
  if (pool_e > 0 || pool_o > 0) {
    if (pool_e < 1e-9) return pool_o > 0 ? 0.0 : 1.0;  // samples where the pdf says there are none
    stat += (pool_o - pool_e) * (pool_o - pool_e) / pool_e;
    ++dof;
  }
  if (stat_out) *stat_out = stat;
  return gamma_q(0.5 * dof, 0.5 * stat);
}

/// Šidák-corrected significance for `tests` χ² tests at overall level 1 %.
double sidak(int tests) { return 1 - std::pow(0.99, 1.0 / tests); }

std::vector<Eigen::Vector3d> test_views() {
  return {btfx::direction::from_degrees(0, 0).vector(), btfx::direction::from_degrees(40, 30).vector(),
          btfx::direction::from_degrees(72, 200).vector()};
}

template <class Sampler>
void check_chi2(const Sampler& sampler, const char* what, int tests) {
  unsigned seed = 1;
  for (const Eigen::Vector3d& wo : test_views()) {
    double stat = 0;
    const double p =
        chi2_p_value([&](double a, double b) { return sampler.sample(0.3, 0.6, wo, a, b).wi; },
                     [&](const Eigen::Vector3d& wi) { return sampler.pdf(0.3, 0.6, wi, wo); }, 400000, seed++, &stat);
    INFO(what << ", view " << wo.transpose() << ": χ² = " << stat << ", p = " << p);
    CHECK(p > sidak(tests));
  }
}
}  // namespace

TEST_CASE("the equal-area map's octant sin, cos and atan agree with libm to 3 ulps", "[btf][sampling]") {
  const auto ulps = [](double got, double want) {  // |got − want| in units of want's ulp
    const double a = std::abs(want), ulp = std::nextafter(a, INFINITY) - a;
    return std::abs(got - want) / ulp;
  };
  double worst_sin = 0, worst_cos = 0, worst_atan = 0;
  const int n = 200000;
  for (int i = 0; i <= n; ++i) {
    const double x = btfx::pi / 4 * (2.0 * i / n - 1);
    double s = 0, c = 0;
    btfx::detail::sin_cos_octant(x, s, c);
    if (x != 0) worst_sin = std::max(worst_sin, ulps(s, std::sin(x)));
    worst_cos = std::max(worst_cos, ulps(c, std::cos(x)));
    const double t = 2.0 * i / n - 1;
    if (t != 0) worst_atan = std::max(worst_atan, ulps(btfx::detail::atan_octant(t), std::atan(t)));
  }
  // tiny arguments, and the range reduction's seams: the c_k and the midpoints between them
  for (double t : {1e-300, 3e-9, 0.098491403357164248, 0.19891236737965801, 0.3033466836073424, 0.41421356237309503,
                   0.53451113595079169, 0.66817863791929888, 0.82067879082866035, 1.0})
    for (double sign : {1.0, -1.0})
      worst_atan = std::max(worst_atan, ulps(btfx::detail::atan_octant(sign * t), std::atan(sign * t)));
  CHECK(btfx::detail::atan_octant(0.0) == 0);
  CHECK(worst_sin <= 3);
  CHECK(worst_cos <= 3);
  CHECK(worst_atan <= 3);
}

TEST_CASE("equal-area map: square ↔ hemisphere round trip, constant Jacobian 2π", "[btf][sampling]") {
  double worst = 0, worst_jacobian = 0;
  const double h = 1e-5;
  for (int j = 0; j < 40; ++j)
    for (int i = 0; i < 40; ++i) {
      const double s = (i + 0.37) / 40, t = (j + 0.61) / 40;
      const Eigen::Vector3d w = btfx::detail::square_to_hemisphere(s, t);
      REQUIRE(std::abs(w.norm() - 1) < 1e-12);
      REQUIRE(w.z() >= 0);
      worst = std::max(worst, (btfx::detail::hemisphere_to_square(w) - Eigen::Vector2d(s, t)).norm());
      const Eigen::Vector3d ds = btfx::detail::square_to_hemisphere(s + h, t) - w,
                            dt = btfx::detail::square_to_hemisphere(s, t + h) - w;
      worst_jacobian = std::max(worst_jacobian, std::abs(ds.cross(dt).norm() / (h * h) / (2 * btfx::pi) - 1));
    }
  CHECK(worst < 1e-12);
  CHECK(worst_jacobian < 1e-3);
}

TEST_CASE("the tabulated density integrates to 1 and samples by its own CDFs", "[btf][sampling]") {
  std::vector<double> v(16 * 16);
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> u01(0, 1);
  for (double& x : v) x = u01(rng) < 0.3 ? 0.0 : u01(rng);
  const btfx::detail::piecewise_constant_2d d(v, 16);
  double integral = 0;
  for (int t = 0; t < 16; ++t)
    for (int s = 0; s < 16; ++s) integral += d.density((s + 0.5) / 16, (t + 0.5) / 16) / 256.0;
  CHECK(integral == Approx(1).epsilon(1e-6));
  for (int i = 0; i < 2000; ++i) {  // samples never land in an empty cell
    double s = 0, t = 0;
    const double xi1 = u01(rng), xi2 = u01(rng);
    d.sample(xi1, xi2, s, t);
    REQUIRE(d.density(s, t) > 0);
  }
}

TEST_CASE("the tabulated density's inversion lands where its CDFs equal ξ, empty rows and cells included",
          "[btf][sampling]") {
  // Rows 3–5 empty, a spike, zeros scattered: the guided search must find the same cells a bisection would.
  constexpr int n = 32;
  std::vector<double> v(n * n);
  std::mt19937 rng(9);
  std::uniform_real_distribution<double> u01(0, 1);
  for (int t = 0; t < n; ++t)
    for (int s = 0; s < n; ++s)
      v[size_t(t * n + s)] = (t >= 3 && t <= 5) || u01(rng) < 0.4 ? 0.0 : (t == 20 && s == 7 ? 500.0 : u01(rng));
  const btfx::detail::piecewise_constant_2d d(v, n);
  double total = 0;
  std::vector<double> row(n, 0.0);
  for (int t = 0; t < n; ++t)
    for (int s = 0; s < n; ++s) row[size_t(t)] += v[size_t(t * n + s)], total += v[size_t(t * n + s)];
  const auto cdf_at = [&](const double* cells, int count, double sum, double x) {  // the exact CDF, in double
    const int i = std::min(int(x * count), count - 1);
    double c = 0;
    for (int j = 0; j < i; ++j) c += cells[j];
    return (c + (x * count - i) * cells[i]) / sum;
  };
  double worst = 0, prev_t = 0;
  for (int k = 0; k <= 4 * n * 16; ++k) {
    const double xi1 = std::min(k / (4.0 * n * 16), 0x1.fffffffffffffp-1), xi2 = std::fmod(k * 0.618034, 1.0);
    double s = 0, t = 0;
    d.sample(xi1, xi2, s, t);
    REQUIRE(d.density(s, t) > 0);
    REQUIRE(t >= prev_t);  // the marginal's inverse is monotone
    prev_t = t;
    const int r = std::min(int(t * n), n - 1);
    worst = std::max({worst, std::abs(cdf_at(row.data(), n, total, t) - xi1),
                      std::abs(cdf_at(v.data() + r * n, n, row[size_t(r)], s) - xi2)});
  }
  CHECK(worst < 1e-5);  // float CDFs; a wrong cell is off by the mass between it and the right one
}

TEST_CASE("χ²: BTF sampling draws directions with the density pdf reports", "[btf][sampling][chi2]") {
  constexpr int tests = 4 * 3;  // the cases below × their views
  const auto coarse = glossy_btf(btfx::angular_sampling::coarse());
  const btfx::btf_evaluator<float, btfx::barycentric_directions> bary(coarse);
  check_chi2(btfx::btf_sampler<decltype(bary)>(bary), "glossy, coarse, barycentric", tests);
  const auto ubo = glossy_btf(btfx::angular_sampling::ubo2003(), false);
  const btfx::btf_evaluator<float, btfx::nearest_direction, btfx::nearest_texel> nearest(ubo);
  check_chi2(btfx::btf_sampler<decltype(nearest)>(nearest), "glossy, ubo2003, nearest, cosine flag clear", tests);
  const auto rnd = random_btf(btfx::angular_sampling::coarse(), 3);
  const btfx::btf_evaluator<float, btfx::knn_directions<3>> knn(rnd);
  btfx::sampling_params p;
  p.resolution = 16, p.cosine_fraction = 0.05;
  check_chi2(btfx::btf_sampler<decltype(knn)>(knn, p), "random factors, coarse, knn<3>, n = 16, c = 0.05", tests);
  p.cosine_fraction = 1;
  check_chi2(btfx::btf_sampler<decltype(knn)>(knn, p), "cosine only", tests);
}

TEST_CASE("χ²: the test rejects a sampler whose pdf is off by a little", "[btf][sampling][chi2]") {
  const auto btf = glossy_btf(btfx::angular_sampling::coarse());
  const btfx::btf_evaluator<float, btfx::barycentric_directions> ev(btf);
  const btfx::btf_sampler<decltype(ev)> s(ev);
  const Eigen::Vector3d wo = btfx::direction::from_degrees(40, 30).vector();
  // the true pdf tilted by ±10 % towards +x (still normalised: the tilt integrates to 0); at ±5 % one seed in
  // eight gives p ≈ 1e-6, at ±10 % every seed tried gives p < 1e-77
  const double p =
      chi2_p_value([&](double a, double b) { return s.sample(0.3, 0.6, wo, a, b).wi; },
                   [&](const Eigen::Vector3d& wi) { return s.pdf(0.3, 0.6, wi, wo) * (1 + 0.10 * wi.x()); }, 400000, 9);
  CHECK(p < 1e-6);
}

TEST_CASE("pdf integrates to 1 over the hemisphere (Monte Carlo), 0 below it", "[btf][sampling]") {
  const auto btf = glossy_btf(btfx::angular_sampling::coarse());
  const btfx::btf_evaluator<float, btfx::barycentric_directions> ev(btf);
  const btfx::btf_sampler<decltype(ev)> s(ev);
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> u01(0, 1);
  for (const Eigen::Vector3d& wo : test_views()) {
    constexpr int n = 1000000;
    double sum = 0, sum2 = 0;
    for (int i = 0; i < n; ++i) {  // uniform on the hemisphere: estimate 2π · pdf
      const double z = u01(rng), phi = 2 * btfx::pi * u01(rng), r = std::sqrt(1 - z * z);
      const double e = 2 * btfx::pi * s.pdf(0.5, 0.5, Eigen::Vector3d(r * std::cos(phi), r * std::sin(phi), z), wo);
      sum += e, sum2 += e * e;
    }
    const double mean = sum / n, se = std::sqrt((sum2 / n - mean * mean) / n);
    INFO("view " << wo.transpose() << ": ∫ pdf = " << mean << " ± " << se);
    CHECK(std::abs(mean - 1) < 4 * se);
    CHECK(se < 0.005);
    CHECK(s.pdf(0.5, 0.5, Eigen::Vector3d(0.3, 0.2, -0.5), wo) == 0);
  }
}

TEST_CASE("sample: weight = eval_cos / pdf to float rounding, pdf = pdf(ω_i)", "[btf][sampling]") {
  for (bool cos_in : {true, false}) {
    const auto btf = glossy_btf(btfx::angular_sampling::coarse(), cos_in);
    const btfx::btf_evaluator<float, btfx::barycentric_directions> ev(btf);
    const btfx::btf_sampler<decltype(ev)> s(ev);
    std::mt19937_64 rng(12);
    std::uniform_real_distribution<double> u01(0, 1);
    double worst = 0, worst_pdf = 0;
    int failed = 0;
    for (int i = 0; i < 20000; ++i) {
      const double u = u01(rng), v = u01(rng);
      const double theta = 85 * u01(rng), phi = 360 * u01(rng), xi1 = u01(rng), xi2 = u01(rng);
      const Eigen::Vector3d wo = btfx::direction::from_degrees(theta, phi).vector();
      const auto r = s.sample(u, v, wo, xi1, xi2);
      if (!(r.pdf > 0)) {
        ++failed;
        continue;
      }
      REQUIRE(std::abs(r.wi.norm() - 1) < 1e-9);
      const Eigen::Array3f f = ev.eval_cos(u, v, r.wi, wo);
      const Eigen::Array3f cos_free = ev.eval(u, v, r.wi, wo) * float(cos_in ? 1.0 : r.wi.z());
      REQUIRE((f == cos_free).all());
      const float scale = std::max(1e-30f, f.abs().maxCoeff() / float(r.pdf));
      worst = std::max(worst, double(((f / float(r.pdf)) - r.weight).abs().maxCoeff() / scale));
      worst_pdf = std::max(worst_pdf, std::abs(r.pdf - s.pdf(u, v, r.wi, wo)) / r.pdf);
    }
    CHECK(failed == 0);
    CHECK(worst < 4e-7);
    CHECK(worst_pdf < 1e-12);
  }
}

TEST_CASE("BTF sampling lowers pixel variance against cosine sampling on a glossy material", "[btf][sampling]") {
  // A plane under a uniform white sky: pixel = ∫ f·cos dω, one estimate per sample, equal sample counts.
  const auto btf = glossy_btf(btfx::angular_sampling::dome1());
  const btfx::btf_evaluator<float, btfx::barycentric_directions, btfx::bilinear_texels> ev(btf);
  const btfx::btf_sampler<decltype(ev)> bs(ev);
  btfx::sampling_params cp;
  cp.cosine_fraction = 1;
  const btfx::btf_sampler<decltype(ev)> cs(ev, cp);
  std::mt19937_64 rng(13);
  std::uniform_real_distribution<double> u01(0, 1);
  constexpr int pixels = 64, spp = 4096;
  double var_btf = 0, var_cos = 0, worst_mean_gap = 0;
  for (int px = 0; px < pixels; ++px) {
    const double u = (px % 8 + 0.5) / 8, v = (px / 8 + 0.5) / 8;
    const double theta = 10 + 60 * u01(rng), phi = 360 * u01(rng);
    const Eigen::Vector3d wo = btfx::direction::from_degrees(theta, phi).vector();
    auto stats = [&](const auto& s, double& var) {
      double sum = 0, sum2 = 0;
      for (int i = 0; i < spp; ++i) {
        const double xi1 = u01(rng), xi2 = u01(rng);
        const double e = double(s.sample(u, v, wo, xi1, xi2).weight.sum()) / 3;
        sum += e, sum2 += e * e;
      }
      const double mean = sum / spp;
      var += (sum2 / spp - mean * mean) / spp / pixels;  // the pixel's variance at spp samples
      return std::pair<double, double>(mean, std::sqrt(std::max(0.0, sum2 / spp - mean * mean) / spp));
    };
    const auto [mb, sb] = stats(bs, var_btf);
    const auto [mc, sc] = stats(cs, var_cos);
    worst_mean_gap = std::max(worst_mean_gap, std::abs(mb - mc) / std::sqrt(sb * sb + sc * sc + 1e-30));
  }
  WARN("glossy (F0 0.5, GGX α 0.15–0.25), Dome I, barycentric + bilinear, "
       << pixels << " pixels × " << spp << " samples: mean pixel variance BTF " << var_btf << ", cosine " << var_cos
       << ", reduction " << var_cos / var_btf << "×; largest mean gap " << worst_mean_gap << " σ");
  CHECK(var_btf < 0.5 * var_cos);
  CHECK(worst_mean_gap < 5);  // both estimate the same integral
}
