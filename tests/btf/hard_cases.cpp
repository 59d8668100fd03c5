// Hard cases of compression and evaluation (issue 3 item 6): rank-deficient input, k larger than the rank or
// than the matrix, 1-texel and 1-direction BTFs, an all-zero matrix.
#include <btfx/btf.hpp>

#include <catch2/catch.hpp>

#include <limits>
#include <random>
#include <string>

#include "../test_support.hpp"

using btfx::index_t;

namespace {
Eigen::MatrixXd rank_r(index_t rows, index_t cols, index_t r, unsigned seed) {
  std::srand(seed);
  return Eigen::MatrixXd::Random(rows, r) * Eigen::MatrixXd::Random(r, cols);
}
Eigen::MatrixXd reconstruction(const btfx::svd_factors& f) { return f.u * f.sigma.asDiagonal() * f.v.transpose(); }
double reconstruction_error(const Eigen::MatrixXd& s, const btfx::svd_factors& f) {
  return (s - reconstruction(f)).norm();
}
/// Compresses in memory (the zero-copy view) and streamed in blocks of 7 columns; both must agree.
template <class Policy>
btfx::svd_factors compress(const Eigen::MatrixXd& s, index_t k) {
  btfx::compression_params p;
  p.components = k;
  p.oversampling = 4;
  p.block_columns = 7;
  const auto src = btfx::make_matrix_source(s);
  const btfx::svd_factors f = Policy::compress(src, p), g = Policy::compress(btfx::as_streamed(src), p);
  CHECK(f.sigma.size() == g.sigma.size());
  CHECK((reconstruction(f) - reconstruction(g)).norm() <= 1e-10 * s.norm());
  return f;
}
bool orthonormal(const Eigen::MatrixXd& q) {
  return (q.transpose() * q - Eigen::MatrixXd::Identity(q.cols(), q.cols())).norm() < 1e-10;
}
}  // namespace

TEMPLATE_TEST_CASE("rank-deficient input and k above the rank: exact reconstruction, orthonormal factors",
                   "[btf][hard]", btfx::exact_svd, btfx::randomized_svd) {
  const Eigen::MatrixXd s = rank_r(40, 60, 3, 1);
  const auto f = compress<TestType>(s, 8);  // rank 3 < k = 8
  CHECK(f.sigma.size() == 8);
  CHECK(reconstruction_error(s, f) < 1e-10 * s.norm());
  CHECK(f.sigma.tail(5).maxCoeff() < 1e-10 * f.sigma(0));
  CHECK(orthonormal(f.u));
  CHECK(orthonormal(f.v));
  for (index_t i = 1; i < f.sigma.size(); ++i) CHECK(f.sigma(i) <= f.sigma(i - 1));
}

TEST_CASE("randomized_svd refuses NaN or Inf in the measurement matrix, naming the entry, in memory and streamed",
          "[btf][hard]") {
  Eigen::MatrixXd s = rank_r(12, 30, 3, 5);
  btfx::compression_params p;
  p.components = 2;
  p.block_columns = 7;
  for (const double bad : {std::numeric_limits<double>::quiet_NaN(), std::numeric_limits<double>::infinity()}) {
    {
      btfx_test::fp_traps_off guard;
      s(4, 17) = bad;
    }
    const auto src = btfx::make_matrix_source(s);
    for (int streamed = 0; streamed < 2; ++streamed) {
      INFO("streamed " << streamed);
      try {
        if (streamed) (void)btfx::randomized_svd::compress(btfx::as_streamed(src), p);
        else (void)btfx::randomized_svd::compress(src, p);
        FAIL("no error");
      } catch (const btfx::error& e) {
        CHECK(e.code() == btfx::errc::invalid_input);
        CHECK_THAT(std::string(e.what()), Catch::Contains("row 4, texel column 17"));
      }
    }
  }
}

TEMPLATE_TEST_CASE("k larger than the matrix is clamped to min(rows, cols)", "[btf][hard]", btfx::exact_svd,
                   btfx::randomized_svd) {
  const Eigen::MatrixXd s = rank_r(6, 9, 6, 2);
  const auto f = compress<TestType>(s, 50);
  CHECK(f.u.cols() == 6);
  CHECK(f.v.rows() == 9);
  CHECK(reconstruction_error(s, f) < 1e-10 * s.norm());
}

TEMPLATE_TEST_CASE("an all-zero matrix gives σ = 0 and finite factors", "[btf][hard]", btfx::exact_svd,
                   btfx::randomized_svd) {
  const Eigen::MatrixXd s = Eigen::MatrixXd::Zero(12, 10);
  const auto f = compress<TestType>(s, 3);
  CHECK(f.sigma.isZero(0));
  CHECK(f.u.allFinite());
  CHECK(f.v.allFinite());
}

TEMPLATE_TEST_CASE("a 1-texel BTF compresses, reconstructs and evaluates", "[btf][hard]", btfx::exact_svd,
                   btfx::randomized_svd) {
  const auto smp = btfx::angular_sampling::coarse();
  const Eigen::MatrixXd s = rank_r(3 * smp.light_count() * smp.view_count(), 1, 1, 3).cwiseAbs();
  const auto f = compress<TestType>(s, 4);
  REQUIRE(f.sigma.size() == 1);
  CHECK(reconstruction_error(s, f) < 1e-10 * s.norm());
  const auto btf = btfx::make_tsvd_btf<float>(f, smp, 1, 1);
  const btfx::btf_evaluator<float, btfx::barycentric_directions, btfx::bilinear_texels> ev(btf);
  // bilinear wraps onto the one texel everywhere
  const auto r = ev.eval(0.9, 0.1, smp.lights[5].vector(), smp.views[9].vector());
  for (index_t c = 0; c < 3; ++c) CHECK(r(c) == Approx(s(smp.row(3, c, 5, 9), 0)).epsilon(1e-5));
}

TEMPLATE_TEST_CASE("a 1-direction BTF: every query gives the one measured direction", "[btf][hard]", btfx::exact_svd,
                   btfx::randomized_svd) {
  const auto smp = btfx::angular_sampling::symmetric("one", {btfx::direction::from_degrees(10, 30)});
  const Eigen::MatrixXd s = rank_r(3, 16, 2, 4);  // 3 rows (channels) × 16 texels
  const auto f = compress<TestType>(s, 5);
  REQUIRE(f.sigma.size() == 3);
  const auto btf = btfx::make_tsvd_btf<double>(f, smp, 4, 4);
  const btfx::btf_evaluator<double, btfx::barycentric_directions, btfx::nearest_texel> bary(btf);
  const btfx::btf_evaluator<double, btfx::knn_directions<3>, btfx::nearest_texel> knn(btf);
  for (const auto& w : {Eigen::Vector3d(0, 0, 1), Eigen::Vector3d(1, 0, 0.1), Eigen::Vector3d(-1, -1, -1)}) {
    const auto a = bary.eval(0.6, 0.3, w, w), b = knn.eval(0.6, 0.3, w, w);
    for (index_t c = 0; c < 3; ++c) {
      CHECK(a(c) == Approx(s(c, 2 + 4 * 1)).margin(1e-6));
      CHECK(b(c) == Approx(s(c, 2 + 4 * 1)).margin(1e-6));
    }
  }
}

TEST_CASE("two or three collinear directions: barycentric clamps to the line through them",
          "[btf][hard][barycentric]") {
  // θ = 20°, 40°, 60° at φ = 0: collinear in parabolic coordinates, no triangle.
  const std::vector<btfx::direction> d{btfx::direction::from_degrees(20, 0), btfx::direction::from_degrees(40, 0),
                                       btfx::direction::from_degrees(60, 0)};
  const btfx::barycentric_directions::table t(d);
  CHECK(t.mesh().triangles().empty());
  const auto mid = t.weigh(btfx::direction::from_degrees(30, 5).vector());
  REQUIRE(mid.used == 2);
  CHECK(mid.w[0] + mid.w[1] == Approx(1));
  CHECK(std::min(mid.idx[0], mid.idx[1]) == 0);
  CHECK(std::max(mid.idx[0], mid.idx[1]) == 1);
  const auto beyond = t.weigh(btfx::direction::from_degrees(80, 0).vector());
  CHECK(beyond.w[0] * float(beyond.idx[0] == 2) + beyond.w[1] * float(beyond.idx[1] == 2) == Approx(1));
}

TEST_CASE("evaluation with non-finite coordinates and directions stays finite", "[btf][hard]") {
  const auto smp = btfx::angular_sampling::coarse();
  const auto f = compress<btfx::exact_svd>(rank_r(3 * smp.light_count() * smp.view_count(), 9, 2, 5), 2);
  const auto btf = btfx::make_tsvd_btf<float>(f, smp, 3, 3);
  const btfx::btf_evaluator<float, btfx::barycentric_directions, btfx::bilinear_texels> ev(btf);
  double nan = 0, inf = 0;
  {
    btfx_test::fp_traps_off guard;
    nan = std::numeric_limits<double>::quiet_NaN(), inf = std::numeric_limits<double>::infinity();
  }
  // traps are on again: the evaluator must screen before it compares
  const Eigen::Array3f r = ev.eval(nan, inf, Eigen::Vector3d(nan, 0, 1), Eigen::Vector3d(inf, 1, 1));
  CHECK(r.allFinite());
  CHECK((r - ev.eval(0, 0, Eigen::Vector3d(0, 0, 1), Eigen::Vector3d(0, 0, 1))).abs().maxCoeff() == 0.f);
}

TEST_CASE("the evaluator refuses non-finite factors, naming where", "[btf][hard]") {
  const auto smp = btfx::angular_sampling::coarse();
  const auto f = compress<btfx::exact_svd>(rank_r(3 * smp.light_count() * smp.view_count(), 9, 2, 6), 2);
  auto btf = btfx::make_tsvd_btf<float>(f, smp, 3, 3);
  {
    btfx_test::fp_traps_off guard;
    btf.eigen_textures()(4, 1) = std::numeric_limits<float>::infinity();
  }
  using ev = btfx::btf_evaluator<float, btfx::barycentric_directions>;
  CHECK_THROWS_AS(ev(btf), btfx::error);
  CHECK_THROWS_WITH(ev(btf), Catch::Contains("texel 4, component 1"));
}
