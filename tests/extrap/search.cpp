// Every exact search policy against the naive reference, on random, texture-like and duplicate-heavy data.
#include <btfx/btfx.hpp>

#include <catch2/catch.hpp>

#include <random>

using btfx::index_t;

namespace {
btfx::constraint_matrix uniform_points(index_t n, index_t d, unsigned seed, float quantum = 0) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<float> u(0.f, 1.f);
  btfx::constraint_matrix m(n, d);
  for (index_t i = 0; i < m.size(); ++i) {
    const float v = u(rng);
    m.data()[i] = quantum > 0 ? std::round(v / quantum) * quantum : v;
  }
  return m;
}
/// Constraint vectors of a simulated leather (texture-like: correlated, clustered, with neighbourhood).
btfx::constraint_matrix texture_data(index_t size, index_t radius, index_t x0) {
  btfx::sim::leather scene;
  const auto map = btfx::sim::surface_map::of(scene, x0, 0, size, size);
  const btfx::sim::dome_simulator<> dome(map, btfx::angular_sampling::coarse());
  btfx::image_set s;
  for (size_t o = 0; o < 4; ++o) s[o] = dome.render(btfx::direction::from_degrees(23.5, 90.0 * double(o)), {});
  btfx::feature_params p;
  p.radius = radius;
  p.w_s = 1;
  p.w_c = 10;
  return btfx::features<btfx::surface_descriptor, btfx::colour>::compute(s, p);
}
template <class Search>
btfx::match_result run(Search& s, const btfx::constraint_matrix& data, const btfx::constraint_matrix& q, unsigned threads = 2) {
  s.build(data);
  btfx::match_result r;
  btfx::search_params p;
  p.threads = threads;
  s.query(q, p, r);
  return r;
}
/// Recall by distance: a match counts when d ≤ (1 + 1e-6) · d_exact.
double recall(const btfx::match_result& got, const btfx::match_result& exact) {
  size_t ok = 0;
  for (size_t j = 0; j < got.distance.size(); ++j) ok += got.distance[j] <= (1 + 1e-6) * exact.distance[j] ? 1 : 0;
  return double(ok) / double(got.distance.size());
}
template <class Search>
void check_exact(Search s, const btfx::constraint_matrix& data, const btfx::constraint_matrix& q) {
  btfx::naive_search naive;
  const auto ref = run(naive, data, q);
  for (unsigned threads : {1u, 2u, 3u}) {
    const auto got = run(s, data, q, threads);
    CHECK(got.index == ref.index);
    CHECK(got.distance == ref.distance);
  }
}
}  // namespace

TEST_CASE("exact policies equal the naive reference on random data", "[extrap][search]") {
  const auto data = uniform_points(700, 12, 1), q = uniform_points(300, 12, 2);
  check_exact(btfx::kd_search{}, data, q);
  check_exact(btfx::brute_force_search(64, 100), data, q);
  check_exact(btfx::default_search{}, data, q);
  const auto data_hi = uniform_points(400, 126, 3), q_hi = uniform_points(100, 126, 4);
  check_exact(btfx::brute_force_search(32, 128), data_hi, q_hi);
  check_exact(btfx::default_search{}, data_hi, q_hi);
}

TEST_CASE("exact policies equal the naive reference on duplicate-heavy data (ties to the lower index)", "[extrap][search]") {
  const auto data = uniform_points(500, 6, 5, 0.25f), q = uniform_points(300, 6, 6, 0.25f);
  check_exact(btfx::kd_search{}, data, q);
  check_exact(btfx::brute_force_search(50, 64), data, q);
  const auto data_hi = uniform_points(300, 40, 7, 0.5f), q_hi = uniform_points(80, 40, 8, 0.5f);
  check_exact(btfx::brute_force_search(16, 50), data_hi, q_hi);
}

TEST_CASE("exact policies equal the naive reference on texture-like data, R = 0 and R = 1", "[extrap][search]") {
  const auto data = texture_data(24, 0, 0), q = texture_data(24, 0, 100);
  check_exact(btfx::kd_search{}, data, q);
  check_exact(btfx::brute_force_search{}, data, q);
  const auto data1 = texture_data(20, 1, 0), q1 = texture_data(16, 1, 100);
  check_exact(btfx::brute_force_search(64, 128), data1, q1);
  check_exact(btfx::default_search{}, data1, q1);
}

TEST_CASE("PCA search keeping all components equals the exact search", "[extrap][search][pca]") {
  const auto data = uniform_points(600, 20, 9), q = uniform_points(200, 20, 10);
  btfx::pca_params all;
  all.components = 20;
  all.candidates = 4;
  check_exact(btfx::pca_search(all), data, q);
}

TEST_CASE("certified PCA search is exact with few components", "[extrap][search][pca]") {
  const auto data = texture_data(20, 1, 0), q = texture_data(16, 1, 100);
  btfx::pca_params pp;
  pp.components = 6;
  pp.candidates = 4;
  pp.exact = true;
  check_exact(btfx::pca_search(pp), data, q);
  const auto dup = uniform_points(400, 30, 11, 0.5f), qd = uniform_points(100, 30, 12, 0.5f);
  check_exact(btfx::pca_search(pp), dup, qd);
}

TEST_CASE("approximate policies: recall is measured and meets the documented floor", "[extrap][search]") {
  const auto data = texture_data(24, 1, 0), q = texture_data(24, 1, 100);
  btfx::naive_search naive;
  const auto exact = run(naive, data, q);
  btfx::pca_params pp;
  pp.components = 24;
  pp.candidates = 32;
  btfx::pca_search pca(pp);
  const double r_pca = recall(run(pca, data, q), exact);
  btfx::kd_search kd;
  kd.build(data);
  btfx::match_result approx;
  btfx::search_params sp;
  sp.eps = 0.5;
  kd.query(q, sp, approx);
  const double r_kd = recall(approx, exact);
  WARN("recall: pca(24 of " << data.cols() << ", 32 candidates) = " << r_pca << ", kd eps 0.5 = " << r_kd);
  CHECK(r_pca >= 0.95);
  CHECK(r_kd >= 0.5);
  for (size_t j = 0; j < approx.distance.size(); ++j) CHECK(approx.distance[j] <= (1 + 0.5) * exact.distance[j] + 1e-9);
}
