// pca_reduced<Search>: the PCA reduction of the constraint vectors (basis fitted on C^B, applied to C^B and
// C^S). With every component it is the exact search; reduced, it matches in a few dimensions and reports
// the full distance; constant data and bad parameters are handled.
#include "search_support.hpp"
#include "../test_support.hpp"

#include <btfx/extrap/pca_reduced.hpp>

#include <limits>

using btfx::index_t;
using namespace btfx_test;

TEST_CASE("pca_reduced keeping every component equals the exact search", "[extrap][pca_reduced]") {
  // Leather vectors, R = 1 (126 dimensions): a rotation preserves distances, so only rounding can differ.
  const auto data = leather_vectors(24, 1, 0), q = leather_vectors(24, 1, 40);
  btfx::pca_reduction_params all;
  all.components = data.cols();
  btfx::pca_reduced<btfx::brute_force_search> reduced(all);
  btfx::naive_search naive;
  const auto got = search_with(reduced, data, q), ref = search_with(naive, data, q);
  CHECK(reduced.components() == data.cols());
  CHECK(reduced.retained_variance() == Approx(1.0));
  CHECK(recall_by_distance(got, ref) == 1.0);
  for (size_t j = 0; j < got.index.size(); ++j) CHECK(got.distance[j] == Approx(ref.distance[j]).epsilon(1e-6));
}

TEST_CASE("pca_reduced to 99 % of the variance matches in few dimensions, reporting full distances",
          "[extrap][pca_reduced]") {
  const auto data = leather_vectors(32, 2, 0), q = leather_vectors(32, 2, 40);  // 350 dimensions
  btfx::pca_reduced<> reduced;  // kd_search on the components holding 99 % of C^B's variance
  btfx::naive_search naive;
  const auto got = search_with(reduced, data, q), ref = search_with(naive, data, q);
  INFO("components " << reduced.components() << " of " << data.cols() << ", variance " << reduced.retained_variance()
                     << ", recall " << recall_by_distance(got, ref));
  CHECK(reduced.components() < data.cols() / 4);
  CHECK(reduced.retained_variance() >= 0.99);
  CHECK(recall_by_distance(got, ref) >= 0.9);  // measured 0.967 with 62 components
  for (size_t j = 0; j < got.index.size(); ++j) {
    // The reported distance is the full one of the chosen pair, never below the exact nearest.
    const double full = std::sqrt(btfx::detail::squared_distance(data.row(got.index[j]), q.row(index_t(j))));
    CHECK(got.distance[j] == Approx(full).epsilon(1e-12));
    CHECK(got.distance[j] >= ref.distance[j] * (1 - 1e-9));
  }
  // A fixed count is honoured.
  btfx::pca_reduction_params eight;
  eight.components = 8;
  btfx::pca_reduced<> fixed(eight);
  search_with(fixed, data, q);
  CHECK(fixed.components() == 8);
}

TEST_CASE("pca_reduced on constant vectors and with bad parameters", "[extrap][pca_reduced][hard]") {
  // Every sample vector alike: no variance; one axis is kept, every query matches index 0 at a finite distance.
  const btfx::constraint_matrix flat = btfx::constraint_matrix::Constant(50, 6, 3.0f);
  const auto q = random_points(20, 6, 1);
  btfx::pca_reduced<btfx::brute_force_search> reduced;
  const auto got = search_with(reduced, flat, q);
  CHECK(reduced.components() == 1);
  for (size_t j = 0; j < got.index.size(); ++j) {
    CHECK(got.index[j] == 0);
    CHECK(std::isfinite(got.distance[j]));
  }
  btfx::pca_reduction_params bad;
  bad.variance = 0;
  btfx::pca_reduced<> r0(bad);
  CHECK_THROWS_WITH(r0.build(flat), Catch::Contains("variance = 0"));
  bad.variance = 0.9;
  bad.components = -1;
  btfx::pca_reduced<> r1(bad);
  CHECK_THROWS_WITH(r1.build(flat), Catch::Contains("components = -1"));
  // NaN in C^B or C^S: the shared refusals of every policy.
  btfx::constraint_matrix nan_data = random_points(30, 6, 2), nan_q = q;
  {
    btfx_test::fp_traps_off guard;
    nan_data(3, 2) = std::numeric_limits<float>::quiet_NaN();
    nan_q(5, 1) = std::numeric_limits<float>::infinity();
  }
  btfx::pca_reduced<> r2;
  CHECK_THROWS_WITH(r2.build(nan_data), Catch::Contains("not finite"));
  const btfx::constraint_matrix finite = random_points(30, 6, 2);  // kept alive: build keeps a reference
  btfx::pca_reduced<> r3;
  r3.build(finite);
  btfx::match_result mq;
  CHECK_THROWS_WITH(r3.query(nan_q, {}, mq), Catch::Contains("query constraint vector 5 is not finite"));
  btfx::pca_reduced<> unbuilt;
  btfx::match_result m;
  CHECK_THROWS_WITH(unbuilt.query(q, {}, m), Catch::Contains("before build"));
}

TEST_CASE("pixel_extrapolator with pca_reduced: R = 2 matched on the reduced vectors", "[extrap][pca_reduced]") {
  // The sample's own topviews as scans: the reduced search must still find (nearly) every texel itself.
  const auto topviews = leather_topviews(32, 0);
  btfx::extrapolation_params p;
  p.features.radius = 2;
  p.features.w_s = 1;
  p.features.w_c = 10;
  btfx::pixel_extrapolator<btfx::features<btfx::surface_descriptor, btfx::colour>, btfx::pca_reduced<>> ex;
  ex.prepare(topviews, topviews, p);
  const auto m = ex.match(topviews, btfx::tile{0, 0, 32, 32}, p);
  index_t self = 0;
  for (size_t j = 0; j < m.index.size(); ++j) self += m.index[j] == index_t(j) ? 1 : 0;
  CHECK(double(self) / double(m.index.size()) >= 0.99);
}
