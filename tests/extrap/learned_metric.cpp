// The ridge metric learned on the sample: it finds what the informative constraints say, is stable for constant
// and duplicate features, and does not depend on the thread count.
#include "search_support.hpp"

#include <btfx/btfx.hpp>

#include <catch2/catch.hpp>

#include <cmath>
#include <random>

using btfx::index_t;

namespace {
/// n texels: dims 0–1 of the constraint vectors determine the rows (3 components), dims 2–5 are loud noise.
struct metric_problem {
  btfx::constraint_matrix c;
  Eigen::MatrixXf rows;
};
metric_problem informative_and_noise(index_t n, unsigned seed) {
  std::mt19937 rng(seed);
  std::normal_distribution<float> z;
  metric_problem p{btfx::constraint_matrix(n, 6), Eigen::MatrixXf(n, 3)};
  for (index_t i = 0; i < n; ++i) {
    const float a = z(rng), b = z(rng);
    p.c.row(i) << a, b, 3 * z(rng), 3 * z(rng), 3 * z(rng), 3 * z(rng);
    p.rows.row(i) << a + b, a - b, 0.5f * a;
  }
  return p;
}
/// Mean squared row error of copying rows by `m` (queries' true rows against the copied sample rows).
double copy_error(const btfx::match_result& m, const Eigen::MatrixXf& sample_rows, const Eigen::MatrixXf& query_rows) {
  double s = 0;
  for (index_t j = 0; j < query_rows.rows(); ++j)
    s += (sample_rows.row(m.index[size_t(j)]) - query_rows.row(j)).cast<double>().squaredNorm();
  return s / double(query_rows.rows());
}
}  // namespace

TEST_CASE("learned metric: matching follows the constraints that predict the rows", "[extrap][learned_metric]") {
  const auto sample = informative_and_noise(2000, 1), queries = informative_and_noise(500, 2);
  btfx::kd_search euclid;
  euclid.build(sample.c);
  btfx::match_result me;
  euclid.query(queries.c, {}, me);
  btfx::learned_metric<> learned(sample.rows);
  learned.build(sample.c);
  btfx::match_result ml;
  learned.query(queries.c, {}, ml);
  const double e_euclid = copy_error(me, sample.rows, queries.rows),
               e_learned = copy_error(ml, sample.rows, queries.rows);
  CHECK(e_learned < 0.1 * e_euclid);
  CHECK(learned.metric().lambda > 0);
  CHECK(learned.metric().transform.rows() == 6);
  // The same in any thread count, for one and for k neighbours.
  for (unsigned t : {2u, 3u}) {
    btfx::search_params sp;
    sp.threads = t;
    btfx::match_result m;
    learned.query(queries.c, sp, m);
    CHECK(m.index == ml.index);
    btfx::knn_result k1, kt;
    learned.query_knn(queries.c, 4, {}, k1);
    learned.query_knn(queries.c, 4, sp, kt);
    CHECK(kt.index == k1.index);
  }
}

TEST_CASE("learned metric: constant and duplicate features stay finite, wrong sizes are refused",
          "[extrap][learned_metric]") {
  auto p = informative_and_noise(300, 3);
  btfx::constraint_matrix dup(300, 8);
  dup << p.c, p.c.col(0), p.c.col(0);  // two copies of an informative feature: a singular Gram matrix
  btfx::learned_metric<> a(p.rows);
  a.build(dup);
  CHECK(btfx::detail::all_finite(a.metric().transform));
  btfx::constraint_matrix flat = btfx::constraint_matrix::Constant(300, 4, 0.5f);
  btfx::learned_metric<> b(p.rows);
  b.build(flat);  // nothing varies: the Euclidean metric, no division by a zero variance
  CHECK(b.metric().transform.isIdentity());
  btfx::match_result m;
  b.query(flat.topRows(5), {}, m);
  CHECK(m.index == std::vector<index_t>(5, 0));  // all tie: the lowest index
  btfx::learned_metric<> c(p.rows.topRows(10));
  CHECK_THROWS_AS(c.build(p.c), btfx::error);
}

TEST_CASE("learned metric behind Eq. 6 and K-nearest regression on a simulated material", "[extrap][learned_metric]") {
  const auto g = btfx_test::small_ground_truth();
  using features = btfx::features<btfx::surface_descriptor, btfx::colour>;
  btfx::pixel_extrapolator<features, btfx::learned_metric<>> ex{btfx::learned_metric<>(g.sample.eigen_textures())};
  const auto r = ex.run(g.sample, g.scans);
  btfx::knn_regression_extrapolator<features, btfx::learned_metric<>> kx(
      {}, btfx::learned_metric<>(g.sample.eigen_textures()));
  const auto rk = kx.run(g.sample, g.scans);
  const auto bounds = btfx::copy_bounds(g.reference, g.sample);
  for (double e :
       {btfx::relative_error(g.reference, r.btf).percent, btfx::relative_error(g.reference, rk.btf).percent}) {
    CHECK(std::isfinite(e));
    CHECK(e > bounds.oracle_percent);
    CHECK(e < 0.8 * bounds.random_percent);
  }
}
