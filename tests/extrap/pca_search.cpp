// pca_search and its PCA basis: the certified screen equals the naive reference on random, texture-like and
// duplicate-heavy data for 1, 2, 3 threads, also with all components and one candidate; approximate recall.
// (Approximate PCA keeping all components equals exact: tests/extrap/search.cpp.)
#include "search_support.hpp"
#include "../test_support.hpp"

#include <btfx/features/principal_components.hpp>

using btfx::index_t;
using namespace btfx_test;

namespace {
btfx::pca_search certified(index_t components, index_t candidates = 4, index_t block = 16,
                           index_t sample_block = 1024) {
  btfx::pca_params p;
  p.components = components;
  p.candidates = candidates;
  p.query_block = block;
  p.sample_block = sample_block;
  p.exact = true;
  return btfx::pca_search(p);
}
}  // namespace

TEST_CASE("principal components: orthonormal, ordered, and the variance of known axes", "[features][pca]") {
  // Points spread 3 : 2 : 1 along three orthogonal directions of R^5, offset far from 0.
  std::mt19937 rng(3);
  std::normal_distribution<double> g(0, 1);
  Eigen::MatrixXd axes = Eigen::MatrixXd::Random(5, 3);
  axes = Eigen::HouseholderQR<Eigen::MatrixXd>(axes).householderQ() * Eigen::MatrixXd::Identity(5, 3);
  btfx::constraint_matrix pts(4000, 5);
  for (index_t i = 0; i < pts.rows(); ++i) {
    const Eigen::Vector3d c(3 * g(rng), 2 * g(rng), g(rng));
    pts.row(i) = (axes * c).transpose().cast<float>().array() + 1000.f;
  }
  const auto pc = btfx::fit_principal_components(pts, 3);
  REQUIRE(pc.components() == 3);
  CHECK((pc.basis.transpose() * pc.basis - Eigen::Matrix3d::Identity()).norm() < 1e-12);
  CHECK(pc.variance(0) == Approx(9).epsilon(0.08));
  CHECK(pc.variance(1) == Approx(4).epsilon(0.08));
  CHECK(pc.variance(2) == Approx(1).epsilon(0.08));
  for (index_t k = 0; k < 3; ++k) CHECK(std::abs(pc.basis.col(k).dot(axes.col(k))) > 0.99);
  CHECK(pc.mean(0) == Approx(1000).epsilon(1e-3));
  // Projection never lengthens a difference.
  const Eigen::MatrixXd proj = pc.project(pts.topRows(50));
  for (index_t i = 1; i < 50; ++i)
    CHECK((proj.row(i) - proj.row(0)).norm() <= (pts.row(i) - pts.row(0)).cast<double>().norm() * (1 + 1e-9));
  CHECK(btfx::fit_principal_components(pts, 99).components() == 5);
  CHECK_THROWS_AS(btfx::fit_principal_components(pts, 0), btfx::error);
  btfx::constraint_matrix bad = pts.topRows(4);
  {
    fp_traps_off guard;
    bad(2, 3) = std::numeric_limits<float>::quiet_NaN();
  }
  CHECK_THROWS_AS(btfx::fit_principal_components(bad, 2), btfx::error);
}

TEST_CASE("certified PCA search equals the naive reference on random data", "[extrap][search][pca]") {
  const auto data = random_points(700, 40, 21), q = random_points(150, 40, 22);
  require_equals_naive(certified(4), data, q);
  require_equals_naive(certified(40, 1, 7), data, q);      // all components, one candidate, odd block
  require_equals_naive(certified(4, 4, 16, 45), data, q);  // sample blocks that split the 64-bound chunks
  const auto data_hi = random_points(300, 350, 23), q_hi = random_points(60, 350, 24);
  require_equals_naive(certified(16), data_hi, q_hi);
}

TEST_CASE("certified PCA search equals the naive reference on texture-like data, R = 1 and R = 2",
          "[extrap][search][pca]") {
  const auto data1 = leather_vectors(20, 1, 0), q1 = leather_vectors(16, 1, 100);
  require_equals_naive(certified(8), data1, q1);
  const auto data2 = leather_vectors(20, 2, 0), q2 = leather_vectors(14, 2, 100);
  REQUIRE(data2.cols() == 350);
  require_equals_naive(certified(16, 8, 32), data2, q2);
  require_equals_naive(certified(16, 8, 32, 100), data2, q2);
  require_equals_naive(btfx::default_search{}, data2, q2);
  // The sample onto itself: every match is the point itself (distance 0) or an identical lower one.
  btfx::default_search chooser;
  const auto self = search_with(chooser, data2, data2);
  CHECK(std::string(chooser.chosen()) == "pca_search (certified)");
  for (size_t j = 0; j < self.index.size(); ++j) CHECK(self.distance[j] == 0.0);
}

TEST_CASE("certified PCA search equals the naive reference on duplicate-heavy data (ties to the lower index)",
          "[extrap][search][pca]") {
  const auto data = random_points(500, 30, 25, 0.5f), q = random_points(120, 30, 26, 0.5f);
  require_equals_naive(certified(3), data, q);
  // Every sample row repeated: the lower copy must win.
  btfx::constraint_matrix twice(2 * data.rows(), data.cols());
  twice << data, data;
  require_equals_naive(certified(6, 2), twice, q);
}

TEST_CASE("certified PCA search: a query far outside the sample's range is still exact", "[extrap][search][pca]") {
  const auto data = random_points(200, 24, 29);
  btfx::constraint_matrix q = random_points(20, 24, 30);
  q.row(3).setConstant(1e25f);  // its squared norm overflows float
  q.row(7) *= -1e18f;
  require_equals_naive(certified(4), data, q);
}

TEST_CASE("approximate PCA search: recall by distance on texture-like data", "[extrap][search][pca]") {
  const auto data = leather_vectors(24, 2, 0), q = leather_vectors(20, 2, 100);
  btfx::naive_search naive;
  const auto exact = search_with(naive, data, q);
  btfx::pca_params pp;
  pp.components = 16;
  pp.candidates = 16;
  btfx::pca_search approx(pp);
  const auto got = search_with(approx, data, q);
  const double r = recall_by_distance(got, exact);
  WARN("recall pca 16/16 at R = 2: " << r);
  CHECK(r >= 0.99);
  for (size_t j = 0; j < got.distance.size(); ++j) CHECK(got.distance[j] >= exact.distance[j]);
  btfx::pca_search approx_again(pp);
  CHECK(search_with(approx_again, data, q, 3).index == got.index);
  pp.sample_block = 77;  // the screen in small blocks: the same bounds, so the same candidates up to rounding
  btfx::pca_search small_blocks(pp);
  CHECK(recall_by_distance(search_with(small_blocks, data, q), exact) >= 0.99);
}
