// Every exact search policy against the naive reference, on random, texture-like and duplicate-heavy data.
#include "search_support.hpp"

#include <btfx/btfx.hpp>

#include <catch2/catch.hpp>

#include <cmath>
#include <optional>
#include <random>

using btfx::index_t;

using namespace btfx_test;

TEST_CASE("exact policies equal the naive reference on random data", "[extrap][search]") {
  const auto data = random_points(700, 12, 1), q = random_points(300, 12, 2);
  require_equals_naive(btfx::kd_search{}, data, q);
  require_equals_naive(btfx::brute_force_search(64, 100), data, q);
  require_equals_naive(btfx::default_search{}, data, q);
  const auto data_hi = random_points(400, 126, 3), q_hi = random_points(100, 126, 4);
  require_equals_naive(btfx::brute_force_search(32, 128), data_hi, q_hi);
  require_equals_naive(btfx::default_search{}, data_hi, q_hi);
}

TEST_CASE("exact policies equal the naive reference on duplicate-heavy data (ties to the lower index)",
          "[extrap][search]") {
  const auto data = random_points(500, 6, 5, 0.25f), q = random_points(300, 6, 6, 0.25f);
  require_equals_naive(btfx::kd_search{}, data, q);
  require_equals_naive(btfx::brute_force_search(50, 64), data, q);
  const auto data_hi = random_points(300, 40, 7, 0.5f), q_hi = random_points(80, 40, 8, 0.5f);
  require_equals_naive(btfx::brute_force_search(16, 50), data_hi, q_hi);
}

TEST_CASE("exact policies equal the naive reference on texture-like data, R = 0 and R = 1", "[extrap][search]") {
  const auto data = leather_vectors(24, 0, 0), q = leather_vectors(24, 0, 100);
  require_equals_naive(btfx::kd_search{}, data, q);
  require_equals_naive(btfx::brute_force_search{}, data, q);
  const auto data1 = leather_vectors(20, 1, 0), q1 = leather_vectors(16, 1, 100);
  require_equals_naive(btfx::brute_force_search(64, 128), data1, q1);
  require_equals_naive(btfx::default_search{}, data1, q1);
}

TEST_CASE("PCA search keeping all components equals the exact search", "[extrap][search][pca]") {
  const auto data = random_points(600, 20, 9), q = random_points(200, 20, 10);
  btfx::pca_params all;
  all.components = 20;
  all.candidates = 4;
  require_equals_naive(btfx::pca_search(all), data, q);
}

TEST_CASE("certified PCA search is exact with few components", "[extrap][search][pca]") {
  const auto data = leather_vectors(20, 1, 0), q = leather_vectors(16, 1, 100);
  btfx::pca_params pp;
  pp.components = 6;
  pp.candidates = 4;
  pp.exact = true;
  require_equals_naive(btfx::pca_search(pp), data, q);
  const auto dup = random_points(400, 30, 11, 0.5f), qd = random_points(100, 30, 12, 0.5f);
  require_equals_naive(btfx::pca_search(pp), dup, qd);
}

TEST_CASE("approximate policies: recall is measured and meets the documented floor", "[extrap][search]") {
  const auto data = leather_vectors(24, 1, 0), q = leather_vectors(24, 1, 100);
  btfx::naive_search naive;
  const auto exact = search_with(naive, data, q);
  btfx::pca_params pp;
  pp.components = 24;
  pp.candidates = 32;
  btfx::pca_search pca(pp);
  const double r_pca = recall_by_distance(search_with(pca, data, q), exact);
  btfx::kd_search kd;
  kd.build(data);
  btfx::match_result approx;
  btfx::search_params sp;
  sp.eps = 0.5;
  kd.query(q, sp, approx);
  const double r_kd = recall_by_distance(approx, exact);
  WARN("recall: pca(24 of " << data.cols() << ", 32 candidates) = " << r_pca << ", kd eps 0.5 = " << r_kd);
  CHECK(r_pca >= 0.95);
  CHECK(r_kd >= 0.5);
  for (size_t j = 0; j < approx.distance.size(); ++j) CHECK(approx.distance[j] <= (1 + 0.5) * exact.distance[j] + 1e-9);
}

TEST_CASE("built search policies survive moves and copies (the KD-tree refers to its points)", "[extrap][search]") {
  const auto data = random_points(400, 12, 31), q = random_points(90, 12, 32);
  // Data scaled by 2^60: kd_search indexes a scaled copy, which must move with the tree.
  const btfx::constraint_matrix huge = data * std::ldexp(1.f, 60), huge_q = q * std::ldexp(1.f, 60);
  btfx::naive_search naive;
  for (const auto* d : {&data, &huge}) {
    const auto& queries = d == &data ? q : huge_q;
    const auto ref = search_with(naive, *d, queries);
    // The originals are destroyed before the moved and copied ones are queried.
    std::optional<btfx::kd_search> built(std::in_place);
    built->build(*d);
    std::optional<btfx::default_search> chooser(std::in_place);
    chooser->build(*d);
    const btfx::kd_search moved(std::move(*built));
    built.reset();
    std::optional<btfx::kd_search> original_copy(moved);
    const btfx::kd_search copied = *original_copy;
    original_copy.reset();
    const btfx::default_search chooser_moved(std::move(*chooser));
    chooser.reset();
    btfx::search_params sp;
    for (const auto* s : {&moved, &copied}) {
      btfx::match_result m;
      s->query(queries, sp, m);
      CHECK(m.index == ref.index);
      CHECK(m.distance == ref.distance);
    }
    btfx::match_result m;
    chooser_moved.query(queries, sp, m);
    CHECK(m.index == ref.index);
  }
  // A prepared extrapolator moved into another object, the original destroyed, still matches.
  const auto g = btfx_test::leather_topviews(24, 0);
  using extrapolator =
      btfx::pixel_extrapolator<btfx::features<btfx::surface_descriptor, btfx::colour>, btfx::kd_search>;
  std::optional<extrapolator> first(std::in_place);
  first->prepare(g, g);
  const extrapolator ex(std::move(*first));
  first.reset();
  const auto r = ex.match(g, btfx::tile{0, 0, 24, 24}, btfx::extrapolation_params{});
  REQUIRE(r.distance.size() == 24 * 24);
  for (size_t j = 0; j < r.distance.size(); ++j) CHECK(r.distance[j] == 0.0);  // the sample onto itself
}
