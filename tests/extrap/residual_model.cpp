// The cross-validated ridge and the residual model of K-nearest regression: they recover linear structure, stay
// defined for duplicate and constant data, do not depend on the thread count, and lower e on a photograph.
#include "search_support.hpp"

#include <btfx/btfx.hpp>
#include <btfx/io/image_io.hpp>

#include <catch2/catch.hpp>

#include <cmath>
#include <filesystem>
#include <random>

using btfx::index_t;

namespace {
Eigen::MatrixXd normal_matrix(index_t rows, index_t cols, unsigned seed) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> z;
  Eigen::MatrixXd m(rows, cols);
  for (index_t i = 0; i < m.size(); ++i) m.data()[i] = z(rng);
  return m;
}
/// The regression's kernel, as knn_regression_extrapolator passes it.
void weigh(const double* d, index_t k, std::vector<double>& w) { btfx::detail::knn_weights(d, k, 1.0, w); }
}  // namespace

TEST_CASE("cross-validated ridge: recovers a linear map, damps noise, stays defined for degenerate columns",
          "[extrap][residual]") {
  const Eigen::MatrixXd x = normal_matrix(500, 5, 1), a = normal_matrix(5, 3, 2);
  const Eigen::MatrixXd y = x * a + 0.01 * normal_matrix(500, 3, 3);
  const double scale = (x.transpose() * x).trace() / 5;
  const auto fit = btfx::detail::cross_validated_ridge(x, y);
  CHECK((fit.w - a).norm() < 0.01 * a.norm());
  CHECK(fit.lambda < 0.01 * scale);
  CHECK(fit.held_out_error < 1e-3);
  // Targets that x does not predict: the largest λ of the grid, the smoothest fit.
  const auto noise = btfx::detail::cross_validated_ridge(x, normal_matrix(500, 3, 4));
  CHECK(noise.lambda == Approx(10 * scale));
  // Duplicate columns (a singular XᵀX): finite, and the prediction still holds.
  Eigen::MatrixXd dup(500, 7);
  dup << x, x.col(0), x.col(0);
  const auto d = btfx::detail::cross_validated_ridge(dup, y);
  CHECK(btfx::detail::all_finite(d.w));
  CHECK((dup * d.w - y).norm() < 0.05 * y.norm());
  // Nothing to learn from: no model.
  CHECK(btfx::detail::cross_validated_ridge(Eigen::MatrixXd::Zero(500, 4), y).w.size() == 0);
  CHECK(btfx::detail::cross_validated_ridge(x.topRows(9), y.topRows(9)).w.size() == 0);
}

TEST_CASE(
    "residual model: rows linear in the constraints are recovered beyond the neighbours' mean, for any "
    "thread count",
    "[extrap][residual]") {
  // Rows that are a linear function of the constraint vectors: the K nearest rows' mean misses (c − c̄) A,
  // which the model learns leave-one-out on the sample.
  const auto c = btfx_test::random_points(800, 4, 1), q = btfx_test::random_points(200, 4, 2);
  const Eigen::MatrixXd a = normal_matrix(4, 6, 3);
  const Eigen::MatrixXd rows = c.cast<double>() * a, truth = q.cast<double>() * a;
  btfx::kd_search s;
  s.build(c);
  const btfx::residual_model m = btfx::detail::fit_residual_model(s, c, rows, 4, weigh, {});
  REQUIRE(!m.empty());
  CHECK((m.a * m.b - a).norm() < 0.01 * a.norm());
  btfx::knn_result nn;
  s.query_knn(q, 4, {}, nn);
  double mean_only = 0, corrected = 0;
  std::vector<double> w;
  for (index_t j = 0; j < q.rows(); ++j) {
    weigh(nn.distance.data() + j * 4, 4, w);
    Eigen::RowVectorXd y = Eigen::RowVectorXd::Zero(6), cm = Eigen::RowVectorXd::Zero(4);
    for (index_t r = 0; r < 4; ++r) {
      y += w[size_t(r)] * rows.row(nn.index[size_t(j * 4 + r)]);
      cm += w[size_t(r)] * c.row(nn.index[size_t(j * 4 + r)]).cast<double>();
    }
    mean_only += (y - truth.row(j)).squaredNorm();
    corrected += (y + (q.row(j).cast<double>() - cm) * m.a * m.b - truth.row(j)).squaredNorm();
  }
  CHECK(corrected < 1e-3 * mean_only);
  for (unsigned threads : {2u, 3u}) {
    btfx::search_params sp;
    sp.threads = threads;
    const auto mt = btfx::detail::fit_residual_model(s, c, rows, 4, weigh, sp);
    CHECK(mt.a == m.a);
    CHECK(mt.b == m.b);
  }
  // Duplicate-heavy constraints (a texel's twins rank before it): finite; too few texels: no model.
  const auto dup = btfx_test::random_points(600, 3, 4, 0.25f);
  btfx::kd_search sd;
  sd.build(dup);
  const Eigen::MatrixXd dup_rows = normal_matrix(600, 5, 5);
  const auto md = btfx::detail::fit_residual_model(sd, dup, dup_rows, 4, weigh, {});
  CHECK(btfx::detail::all_finite(md.a));
  CHECK(btfx::detail::all_finite(md.b));
  const btfx::constraint_matrix nine = c.topRows(9);
  btfx::kd_search few;
  few.build(nine);
  CHECK(btfx::detail::fit_residual_model(few, nine, rows.topRows(9), 4, weigh, {}).empty());
}

TEST_CASE(
    "K-nearest regression with the residual model: lower e than without on a gimp-data photograph, tiles and "
    "threads do not matter",
    "[extrap][residual][photo]") {
  const std::string path = "/usr/share/gimp/2.0/patterns/Stone/cracked.pat";
  if (!std::filesystem::exists(path)) {
    WARN("gimp-data is not installed (scripts/install-deps installs it): skipped");
    return;
  }
  btfx::sim::ground_truth_params gp;
  gp.size = 96;
  gp.sample_size = 48;
  gp.sample_x = gp.sample_y = 24;
  gp.compression.components = 8;
  btfx::sim::photo_params pp;
  pp.texels_per_pixel = 1;
  const auto g = btfx::sim::simulate_ground_truth(btfx::sim::photo_material(btfx::read_image(path), pp), gp);
  using features = btfx::features<btfx::surface_descriptor, btfx::colour>;
  btfx::extrapolation_params p;
  p.features.radius = 1;
  p.features.w_s = 1;
  const auto run = [&](bool residual, const btfx::extrapolation_params& q) {
    btfx::knn_regression_params kp;
    kp.residual = residual;
    btfx::knn_regression_extrapolator<features, btfx::learned_metric<>> ex(
        kp, btfx::learned_metric<>(g.sample.eigen_textures()));
    auto r = ex.run(g.sample, g.scans, q);
    CHECK(ex.model().empty() == !residual);
    return r.btf;
  };
  const auto with = run(true, p), without = run(false, p);
  const double e_with = btfx::relative_error(g.reference, with).percent,
               e_without = btfx::relative_error(g.reference, without).percent;
  const double e_eq6 =
      btfx::relative_error(g.reference, btfx::pixel_extrapolator<>().run(g.sample, g.scans).btf).percent;
  INFO("e: residual " << e_with << ", without " << e_without << ", Eq. 6 " << e_eq6);
  CHECK(e_with < 0.97 * e_without);
  CHECK(e_with < 0.9 * e_eq6);
  CHECK(btfx::detail::all_finite(with.eigen_textures()));
  btfx::extrapolation_params tiled = p;
  tiled.tile_width = tiled.tile_height = 29;
  tiled.search.threads = 2;
  CHECK(run(true, tiled).eigen_textures() == with.eigen_textures());
}
