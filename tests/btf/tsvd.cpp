#include <btfx/btf.hpp>

#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <type_traits>

using btfx::index_t;
namespace {
/// A matrix with a known, decaying spectrum: U diag(σ) Vᵀ with random orthonormal U, V.
Eigen::MatrixXd with_spectrum(index_t rows, index_t cols, const Eigen::VectorXd& sigma, unsigned seed) {
  std::srand(seed);
  Eigen::HouseholderQR<Eigen::MatrixXd> qu(Eigen::MatrixXd::Random(rows, sigma.size()));
  Eigen::HouseholderQR<Eigen::MatrixXd> qv(Eigen::MatrixXd::Random(cols, sigma.size()));
  const Eigen::MatrixXd u = qu.householderQ() * Eigen::MatrixXd::Identity(rows, sigma.size());
  const Eigen::MatrixXd v = qv.householderQ() * Eigen::MatrixXd::Identity(cols, sigma.size());
  return u * sigma.asDiagonal() * v.transpose();
}
}  // namespace

TEST_CASE("exact TSVD of a low-rank matrix reproduces it", "[btf][tsvd]") {
  Eigen::VectorXd sigma(4);
  sigma << 10, 5, 2, 1;
  const Eigen::MatrixXd s = with_spectrum(60, 80, sigma, 1);
  btfx::compression_params p;
  p.components = 4;
  const auto f = btfx::exact_svd::compress(btfx::make_matrix_source(s), p);
  CHECK((s - f.u * f.sigma.asDiagonal() * f.v.transpose()).norm() < 1e-10 * s.norm());
  CHECK(f.sigma(0) == Approx(10).epsilon(1e-12));
}

TEST_CASE("exact TSVD error equals the tail of the spectrum (Eckart-Young)", "[btf][tsvd]") {
  Eigen::VectorXd sigma(20);
  for (index_t i = 0; i < 20; ++i) sigma(i) = std::pow(0.7, double(i));
  const Eigen::MatrixXd s = with_spectrum(50, 70, sigma, 2);
  for (index_t k : {1, 5, 12}) {
    btfx::compression_params p;
    p.components = k;
    const auto f = btfx::exact_svd::compress(btfx::make_matrix_source(s), p);
    const double err = (s - f.u * f.sigma.asDiagonal() * f.v.transpose()).norm();
    CHECK(err == Approx(sigma.tail(20 - k).norm()).epsilon(1e-9));
  }
}

TEST_CASE("randomized TSVD is near-optimal; in-memory and streamed agree for any block size", "[btf][tsvd]") {
  Eigen::VectorXd sigma(40);
  for (index_t i = 0; i < 40; ++i) sigma(i) = std::pow(0.8, double(i));
  const Eigen::MatrixXd s = with_spectrum(120, 300, sigma, 3);
  btfx::compression_params p;
  p.components = 10;
  p.power_iterations = 2;
  const auto src = btfx::make_matrix_source(s);
  static_assert(btfx::has_column_view_v<decltype(src)>, "a MatrixXd source is read in place");
  const auto whole = btfx::randomized_svd::compress(src, p);  // one GEMM per pass on s itself
  const double optimal = sigma.tail(30).norm();
  const double err = (s - whole.u * whole.sigma.asDiagonal() * whole.v.transpose()).norm();
  CHECK(err <= 1.01 * optimal);
  CHECK(err >= optimal * (1 - 1e-12));  // Eckart–Young: nothing beats the truncated SVD
  for (index_t block : {300, 37, 1}) {
    INFO("block " << block);
    p.block_columns = block;
    const auto streamed = btfx::randomized_svd::compress(btfx::as_streamed(src), p);
    CHECK((whole.u - streamed.u).norm() < 1e-9);
    CHECK((whole.v - streamed.v).norm() < 1e-9);
    CHECK((whole.sigma - streamed.sigma).norm() < 1e-9);
  }
  // A float matrix has no view (its values need widening) and is streamed; same result to float rounding.
  const Eigen::MatrixXf sf = s.cast<float>();
  static_assert(!btfx::has_column_view_v<btfx::matrix_source<Eigen::MatrixXf>>, "float sources are copied");
  const auto from_float = btfx::randomized_svd::compress(btfx::make_matrix_source(sf), p);
  CHECK((whole.sigma - from_float.sigma).norm() < 1e-5 * sigma(0));
}

TEST_CASE("randomized TSVD: automatic oversampling is max(10, k / 2), and it pays on a slow spectrum", "[btf][tsvd]") {
  btfx::compression_params p;
  CHECK(p.oversampling == btfx::auto_oversampling);
  CHECK(btfx::oversampling_for(p, 4) == 10);
  CHECK(btfx::oversampling_for(p, 20) == 10);
  CHECK(btfx::oversampling_for(p, 100) == 50);
  p.oversampling = 3;
  CHECK(btfx::oversampling_for(p, 100) == 3);
  p.oversampling = -2;
  const Eigen::MatrixXd small = Eigen::MatrixXd::Identity(4, 4);
  CHECK_THROWS_AS(btfx::randomized_svd::compress(btfx::make_matrix_source(small), p), btfx::error);

  // σ_i = (1 + i/8)^-1.2 (the benchmark's BTF-like spectrum), k = 40, q = 1: the automatic choice is p = 20,
  // and its excess over the optimal error is clearly below p = 10's.
  Eigen::VectorXd sigma(150);
  for (index_t i = 0; i < 150; ++i) sigma(i) = std::pow(1 + double(i) / 8, -1.2);
  const Eigen::MatrixXd s = with_spectrum(400, 300, sigma, 5);
  const auto src = btfx::make_matrix_source(s);
  auto error = [&](index_t over) {
    btfx::compression_params c;
    c.components = 40, c.power_iterations = 1, c.oversampling = over;
    const auto f = btfx::randomized_svd::compress(src, c);
    return (s - f.u * f.sigma.asDiagonal() * f.v.transpose()).norm();
  };
  const double optimal = sigma.tail(110).norm(), fixed10 = error(10), automatic = error(btfx::auto_oversampling);
  CHECK(automatic == error(20));
  CHECK(automatic - optimal < 0.75 * (fixed10 - optimal));  // measured 0.56
}

TEST_CASE("tsvd_btf checks its layout and truncates", "[btf][tsvd]") {
  const auto smp = btfx::angular_sampling::coarse();
  const index_t rows = 3 * smp.light_count() * smp.view_count();
  Eigen::MatrixXd s = Eigen::MatrixXd::Random(rows, 4 * 3);
  btfx::compression_params p;
  p.components = 5;
  const auto f = btfx::exact_svd::compress(btfx::make_matrix_source(s), p);
  auto btf = btfx::make_tsvd_btf<float>(f, smp, 4, 3);
  CHECK(btf.components() == 5);
  btf.truncate(2);
  CHECK(btf.components() == 2);
  CHECK_THROWS_AS(btfx::make_tsvd_btf<float>(f, smp, 5, 3), btfx::error);
}

TEST_CASE("relative error in the compressed domain matches the decompressed one", "[btf][error]") {
  const auto smp = btfx::angular_sampling::coarse();
  const index_t rows = 3 * smp.light_count() * smp.view_count();
  Eigen::MatrixXd a = Eigen::MatrixXd::Random(rows, 6) * Eigen::MatrixXd::Random(6, 64);
  Eigen::MatrixXd b = a + 0.1 * Eigen::MatrixXd::Random(rows, 64);
  btfx::compression_params p;
  p.components = 6;
  const auto fa = btfx::exact_svd::compress(btfx::make_matrix_source(a), p);
  const auto fb = btfx::exact_svd::compress(btfx::make_matrix_source(b), p);
  const auto ba = btfx::make_tsvd_btf<double>(fa, smp, 8, 8), bb = btfx::make_tsvd_btf<double>(fb, smp, 8, 8);
  const Eigen::MatrixXd da = fa.u * fa.sigma.asDiagonal() * fa.v.transpose();
  const Eigen::MatrixXd db = fb.u * fb.sigma.asDiagonal() * fb.v.transpose();
  const auto e = btfx::relative_error(ba, bb);
  CHECK(e.path == "compressed-QR");
  CHECK(e.percent == Approx(100.0 * (da - db).norm() / da.norm()).epsilon(1e-9));
  const auto same = btfx::relative_error(ba, ba);
  CHECK(same.path == "compressed-shared-U");
  CHECK(same.percent == 0.0);
}

TEST_CASE("half storage: U and VΣ in f16, values within f16 rounding, half the memory", "[btf][tsvd][half]") {
  Eigen::VectorXd sigma(6);
  sigma << 8, 4, 2, 1, 0.5, 0.25;
  const auto smp = btfx::angular_sampling::coarse();
  const index_t rows = 3 * smp.light_count() * smp.view_count();
  const Eigen::MatrixXd s = with_spectrum(rows, 6 * 5, sigma, 5);
  btfx::compression_params p;
  p.components = 6;
  const auto f = btfx::exact_svd::compress(btfx::make_matrix_source(s), p);
  const auto full = btfx::make_tsvd_btf<float>(f, smp, 6, 5);
  const auto h = btfx::make_tsvd_btf<float, btfx::half>(f, smp, 6, 5);
  static_assert(std::is_same_v<decltype(h)::storage, btfx::half>);
  CHECK(sizeof(*h.eigen_abrdfs().data()) == 2);
  CHECK(h.with_storage<btfx::half>().eigen_textures().cast<float>() == h.eigen_textures().cast<float>());
  double worst = 0, bound = 0;
  for (index_t r = 0; r < rows; r += 13)
    for (index_t t = 0; t < 30; ++t) {
      worst = std::max(worst, std::abs(h.value(r, t) - full.value(r, t)));
      // each factor rounds by ≤ 2^-11 relative
      bound = std::max(bound, 2.1 * std::ldexp(1.0, -11) *
                                  (full.eigen_abrdfs().row(r).cwiseAbs().cast<double>().dot(
                                      full.eigen_textures().row(t).cwiseAbs().cast<double>())));
    }
  CHECK(worst > 0);
  CHECK(worst <= bound);
  CHECK(h.with_storage<float>().value(3, 4) == h.value(3, 4));  // widening is exact
}

TEST_CASE("crop keeps the region's eigen-texture rows, U and Σ", "[btf][tsvd][crop]") {
  const auto smp = btfx::angular_sampling::coarse();
  const index_t rows = 3 * smp.light_count() * smp.view_count();
  std::srand(9);
  using M = btfx::tsvd_btf<double>::matrix;
  btfx::btf_metadata meta;
  meta.height_map_width = 7, meta.height_map_height = 5;
  for (int i = 0; i < 35; ++i) meta.height_map.push_back(float(i));
  const btfx::tsvd_btf<double> btf(M::Random(rows, 3), Eigen::Vector3d(3, 2, 1), M::Random(35, 3), smp, 7, 5, 3, meta);
  const auto c = btf.crop(2, 1, 4, 3);
  CHECK(c.width() == 4);
  CHECK(c.height() == 3);
  CHECK(c.eigen_abrdfs() == btf.eigen_abrdfs());
  CHECK(c.sigma() == btf.sigma());
  for (index_t y = 0; y < 3; ++y)
    for (index_t x = 0; x < 4; ++x) {
      CHECK(c.value(x, y, 1, 5, 7) == btf.value(x + 2, y + 1, 1, 5, 7));
      CHECK(c.metadata().height_map[size_t(x + 4 * y)] == float(x + 2 + 7 * (y + 1)));
    }
  CHECK(c.metadata().height_map_width == 4);
  CHECK(btf.crop(0, 0, 7, 5).eigen_textures() == btf.eigen_textures());
  CHECK_THROWS_AS(btf.crop(4, 0, 4, 5), btfx::error);  // 4 + 4 > 7
  CHECK_THROWS_AS(btf.crop(0, -1, 2, 2), btfx::error);
  CHECK_THROWS_AS(btf.crop(0, 0, 0, 2), btfx::error);
  CHECK_THROWS_WITH(btf.crop(0, 3, 2, 3), Catch::Contains("7×5"));
}
