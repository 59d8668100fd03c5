// K nearest neighbours (KnnSearchPolicy) against the naive reference, and K-nearest regression of eigen-texture rows.
#include "search_support.hpp"

#include <btfx/btfx.hpp>

#include <catch2/catch.hpp>

#include <algorithm>
#include <numeric>

using btfx::index_t;
using namespace btfx_test;

namespace {
template <class Search>
btfx::knn_result knn_with(Search& s, const btfx::constraint_matrix& data, const btfx::constraint_matrix& q, index_t k,
                          unsigned threads = 1) {
  s.build(data);
  btfx::search_params p;
  p.threads = threads;
  btfx::knn_result r;
  s.query_knn(q, k, p, r);
  return r;
}
template <class Search>
void require_knn_equals_naive(Search s, const btfx::constraint_matrix& data, const btfx::constraint_matrix& q,
                              index_t k) {
  btfx::naive_search naive;
  const auto ref = knn_with(naive, data, q, k);
  for (unsigned threads : {1u, 2u, 3u}) {
    const auto got = knn_with(s, data, q, k, threads);
    CHECK(got.k == ref.k);
    CHECK(got.index == ref.index);
    CHECK(got.distance == ref.distance);
  }
}
}  // namespace

TEST_CASE("naive k nearest: sorted by distance, ties to the lower index, k clamped to the sample", "[extrap][knn]") {
  btfx::constraint_matrix data(5, 1);
  data << 3, 1, 1, 0, 5;  // texels 1 and 2 tie
  btfx::constraint_matrix q(1, 1);
  q << 1;
  btfx::naive_search naive;
  const auto r = knn_with(naive, data, q, 3);
  CHECK(r.index == std::vector<index_t>{1, 2, 3});
  CHECK(r.distance == std::vector<double>{0, 0, 1});
  CHECK(knn_with(naive, data, q, 50).k == 5);
  CHECK_THROWS_AS(knn_with(naive, data, q, 0), btfx::error);
}

TEST_CASE("kd and default k nearest equal the naive reference", "[extrap][knn]") {
  for (index_t k : {1, 4, 16}) {
    require_knn_equals_naive(btfx::kd_search{}, random_points(700, 12, 1), random_points(200, 12, 2), k);
    require_knn_equals_naive(btfx::kd_search{}, random_points(500, 6, 5, 0.25f), random_points(200, 6, 6, 0.25f), k);
    require_knn_equals_naive(btfx::kd_search{}, leather_vectors(24, 0, 0), leather_vectors(24, 0, 100), k);
    require_knn_equals_naive(btfx::default_search{}, random_points(300, 40, 7, 0.5f), random_points(60, 40, 8, 0.5f),
                             k);
  }
  // The nearest of the k nearest is the policy's 1-NN.
  btfx::kd_search kd;
  const auto data = random_points(400, 12, 3), q = random_points(100, 12, 4);
  const auto knn = knn_with(kd, data, q, 8);
  const auto one = search_with(kd, data, q);
  for (index_t j = 0; j < q.rows(); ++j) CHECK(knn.index[size_t(8 * j)] == one.index[size_t(j)]);
}

TEST_CASE("knn weights sum to 1, favour the nearest, and degrade to Eq. 6 and to the plain mean", "[extrap][knn]") {
  std::vector<double> w;
  const double d[4] = {0.5, 1.0, 1.5, 4.0};
  btfx::detail::knn_weights(d, 4, 1.0, w);
  CHECK(std::accumulate(w.begin(), w.end(), 0.0) == Approx(1.0));
  CHECK(std::is_sorted(w.rbegin(), w.rend()));
  btfx::detail::knn_weights(d, 4, 0.0, w);
  CHECK(w == std::vector<double>{1, 0, 0, 0});
  btfx::detail::knn_weights(d, 4, 1e6, w);
  for (double x : w) CHECK(x == Approx(0.25).epsilon(1e-6));
  const double same[3] = {2, 2, 2};  // no spread: equal shares, no division by it
  btfx::detail::knn_weights(same, 3, 1.0, w);
  for (double x : w) CHECK(x == Approx(1.0 / 3));
  const double huge[2] = {1e200, 2e200};  // the squares overflow: still finite weights
  btfx::detail::knn_weights(huge, 2, 1.0, w);
  for (double x : w) CHECK(std::isfinite(x));
}

TEST_CASE("K-nearest regression: K = 1 is Eq. 6, rows are exact weighted means, tiles and threads do not matter",
          "[extrap][knn]") {
  const auto g = small_ground_truth();
  btfx::extrapolation_params p;
  btfx::pixel_extrapolator<> eq6;
  const auto one = eq6.run(g.sample, g.scans, p);
  btfx::knn_regression_params kp;
  kp.neighbours = 1;
  const auto k1 = btfx::knn_regression_extrapolator<>(kp).run(g.sample, g.scans, p);
  CHECK(k1.btf.eigen_textures() == one.btf.eigen_textures());

  kp.neighbours = 6;
  const auto k6 = btfx::knn_regression_extrapolator<>(kp).run(g.sample, g.scans, p);
  CHECK(k6.matches.index == one.matches.index);  // the nearest is reported
  btfx::extrapolation_params tiled = p;
  tiled.tile_width = tiled.tile_height = 17;
  tiled.search.threads = 2;
  CHECK(btfx::knn_regression_extrapolator<>(kp).run(g.sample, g.scans, tiled).btf.eigen_textures() ==
        k6.btf.eigen_textures());
  // Each row is a convex combination of sample rows: inside their per-component range, and not Eq. 6's row
  // everywhere (the neighbours do get weight).
  const auto& s = g.sample.eigen_textures();
  const Eigen::RowVectorXf lo = s.colwise().minCoeff(), hi = s.colwise().maxCoeff();
  index_t differs = 0;
  for (index_t j = 0; j < k6.btf.texels(); ++j) {
    CHECK((k6.btf.eigen_textures().row(j).array() >= lo.array() - 1e-5f).all());
    CHECK((k6.btf.eigen_textures().row(j).array() <= hi.array() + 1e-5f).all());
    differs += k6.btf.eigen_textures().row(j) != one.btf.eigen_textures().row(j) ? 1 : 0;
  }
  CHECK(differs > k6.btf.texels() / 2);
  CHECK_THROWS_AS(btfx::knn_regression_extrapolator<>(btfx::knn_regression_params{0, 1.0}), btfx::error);
}
