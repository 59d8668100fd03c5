#include <btfx/btf/decoded_error.hpp>
#include <btfx/btf/dfmf_btf.hpp>
#include <btfx/btf/exact_svd.hpp>

#include <catch2/catch.hpp>

#include <cmath>
#include <random>

using btfx::index_t;
using Catch::Matchers::Contains;

namespace {

btfx::angular_sampling four_dirs() {
  // Contains a topview ring: θ = 22° at φ = 0, 90, 180, 270° plus the top view.
  return btfx::angular_sampling::symmetric(
      "five",
      {btfx::direction::from_degrees(0, 0), btfx::direction::from_degrees(22, 0), btfx::direction::from_degrees(22, 90),
       btfx::direction::from_degrees(22, 180), btfx::direction::from_degrees(22, 270)});
}

/// A random rank-k TSVD BTF with positive values (an offset component), from an exact SVD.
btfx::tsvd_btf<double> random_tsvd(index_t k, index_t w, index_t h, unsigned seed) {
  const auto s = four_dirs();
  const index_t rows = 3 * s.light_count() * s.view_count();
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> uni(0.0, 1.0);
  Eigen::MatrixXd a(rows, k), b(w * h, k);
  for (index_t i = 0; i < a.size(); ++i) a.data()[i] = uni(rng);
  for (index_t i = 0; i < b.size(); ++i) b.data()[i] = uni(rng);
  const Eigen::MatrixXd m = a * b.transpose() / double(k);
  btfx::compression_params p;
  p.components = k;
  return btfx::make_tsvd_btf<double>(btfx::exact_svd::compress(btfx::make_matrix_source(m), p), s, w, h, 3);
}

Eigen::MatrixXd dense(const btfx::tsvd_btf<double>& b) { return b.eigen_abrdfs() * b.eigen_textures().transpose(); }
Eigen::MatrixXd dense_decoded(const btfx::dfmf_btf<double>& d) {
  const btfx::dfmf_column_source<double> src(d);
  Eigen::MatrixXd m(src.rows(), src.cols());
  src.read_columns(0, src.cols(), m);
  return m;
}

}  // namespace

TEST_CASE("colour models decode to known values and model 11 round-trips", "[btf][dfmf]") {
  using btfx::colour_model;
  btfx::colour_transform t;
  auto dec = [&](colour_model m, std::array<double, 3> c) {
    t.model = m;
    return btfx::decode_colour(t, c);
  };
  CHECK(dec(colour_model::rgb, {0.5, -1, 2}) == std::array<double, 3>{0.5, -1, 2});
  // Y alone is grey in YUV, YCoCg and the YUV-log models.
  for (double y : {0.25, 1.0}) {
    auto g = dec(colour_model::yuv, {y, 0, 0});
    for (double x : g) CHECK(x == Approx(y));
    g = dec(colour_model::ycocg, {y, 0, 0});
    for (double x : g) CHECK(x == Approx(y));
    g = dec(colour_model::ylog_uv, {std::log(y + 1e-5), 0, 0});
    for (double x : g) CHECK(x == Approx(y));
    g = dec(colour_model::log_rgb, {std::log(y + 1e-5), std::log(y + 1e-5), std::log(y + 1e-5)});
    for (double x : g) CHECK(x == Approx(y));
  }
  // YUV: the sheet's matrix, column by column.
  const auto u = dec(colour_model::yuv, {0, 1, 0});
  CHECK(u[0] == 0);
  CHECK(u[1] == Approx(-0.39465));
  CHECK(u[2] == Approx(2.03211));
  // Lab: L = 100, a = b = 0 is the D65 white, linear (1, 1, 1).
  for (double x : dec(colour_model::lab, {100, 0, 0})) CHECK(x == Approx(1.0).epsilon(1e-4));
  // PCA: M · c + mean.
  t.matrix = {1, 2, 0, 0, 1, 0, 0, 0, 3};
  t.mean = {0.5f, 0.25f, 0};
  const auto p = dec(colour_model::pca, {1, 1, 1});
  CHECK(p == std::array<double, 3>{3.5, 1.25, 3});
  // Model 11: encode then decode is the identity for Y > 0, to rounding.
  t.model = colour_model::ylog_u_over_y;
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> uni(0.0, 2.0);
  for (int i = 0; i < 200; ++i) {
    const std::array<double, 3> rgb{uni(rng), uni(rng), uni(rng)};
    const auto back = btfx::decode_colour(t, btfx::encode_colour(t, rgb));
    for (size_t c = 0; c < 3; ++c) CHECK(back[c] == Approx(rgb[c]).margin(1e-12));
  }
  // Black decodes to ε-sized U, V, not to a division by zero.
  for (double x : btfx::decode_colour(t, btfx::encode_colour(t, {0, 0, 0}))) CHECK(std::abs(x) < 1e-4);
  // Huge stored logs stay finite.
  for (double x : dec(colour_model::log_rgb, {1e6, 1e6, 1e6})) CHECK(std::isfinite(x));
  t.model = colour_model::lab;
  CHECK_THROWS_WITH(btfx::encode_colour(t, {1, 1, 1}), Contains("not written"));
}

TEST_CASE("TSVD → DFMF (RGB) is exact and its truncation is Eckart–Young per channel", "[btf][dfmf]") {
  const auto tsvd = random_tsvd(4, 6, 5, 1);
  const Eigen::MatrixXd s = dense(tsvd);
  const auto d = btfx::to_dfmf(tsvd);
  REQUIRE(d.channels() == 3);
  CHECK(d.colour().model == btfx::colour_model::rgb);
  CHECK((dense_decoded(d) - s).norm() < 1e-12 * s.norm());
  for (index_t c = 0; c < 3; ++c) {
    const auto& p = d.channel(c);
    // Orthonormal U_c, and SxV columns of norm σ.
    CHECK((p.eigen_abrdfs().transpose() * p.eigen_abrdfs() - Eigen::MatrixXd::Identity(p.components(), p.components()))
              .norm() < 1e-12);
    for (index_t i = 0; i < p.components(); ++i) CHECK(p.eigen_textures().col(i).norm() == Approx(p.sigma()(i)));
  }
  btfx::dfmf_conversion_params cp;
  cp.components = 2;
  const auto d2 = btfx::to_dfmf(tsvd, cp);
  const Eigen::MatrixXd s2 = dense_decoded(d2);
  for (index_t c = 0; c < 3; ++c) {
    Eigen::MatrixXd sc(d.rows(), d.texels()), s2c(d.rows(), d.texels());
    for (index_t r = 0; r < d.rows(); ++r) sc.row(r) = s.row(c + 3 * r), s2c.row(r) = s2.row(c + 3 * r);
    const auto sv = Eigen::JacobiSVD<Eigen::MatrixXd>(sc).singularValues();
    CHECK((sc - s2c).norm() == Approx(sv.tail(sv.size() - 2).norm()).epsilon(1e-9));
  }
}

TEST_CASE("DFMF → TSVD (RGB) stacks the channels exactly; other models re-compress", "[btf][dfmf]") {
  const auto d = btfx::to_dfmf(random_tsvd(3, 5, 4, 2));
  const auto t = btfx::to_tsvd(d);
  CHECK(t.components() == d.components(0) + d.components(1) + d.components(2));
  CHECK((dense(t) - dense_decoded(d)).norm() < 1e-12 * dense(t).norm());

  // A model-11 DFMF with rank-1 stored planes: full-rank TSVD of its decoded values is exact, and encoding
  // that back into model 11 with K = 1 recovers the rank-1 planes.
  const auto s = four_dirs();
  const index_t rows = s.light_count() * s.view_count(), w = 4, h = 3;
  std::vector<btfx::tsvd_btf<double>> planes;
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> uni(0.5, 1.0);
  for (int c = 0; c < 3; ++c) {
    btfx::tsvd_btf<double>::matrix u(rows, 1), vs(w * h, 1);
    for (index_t r = 0; r < rows; ++r) u(r, 0) = uni(rng);
    for (index_t x = 0; x < w * h; ++x) vs(x, 0) = c == 0 ? -uni(rng) : 0.1 * uni(rng);  // log Y < 0, small U/Y, V/Y
    const double n = u.norm();
    u /= n;
    vs *= n;
    btfx::tsvd_btf<double>::vector sigma(1);
    sigma(0) = vs.norm();
    planes.emplace_back(u, sigma, vs, s, w, h, 1);
  }
  btfx::colour_transform ct;
  ct.model = btfx::colour_model::ylog_u_over_y;
  const btfx::dfmf_btf<double> d11(planes, ct);
  btfx::dfmf_conversion_params full;
  full.components = w * h;
  const auto t11 = btfx::to_tsvd(d11, full);
  CHECK((dense(t11) - dense_decoded(d11)).norm() < 1e-9 * dense(t11).norm());
  btfx::dfmf_conversion_params back;
  back.colour = ct;
  back.components = 1;
  const auto d11b = btfx::to_dfmf(t11, back);
  for (int c = 0; c < 3; ++c) {
    const Eigen::MatrixXd a = d11.channel(c).eigen_abrdfs() * d11.channel(c).eigen_textures().transpose();
    const Eigen::MatrixXd b = d11b.channel(c).eigen_abrdfs() * d11b.channel(c).eigen_textures().transpose();
    CHECK((a - b).norm() < 1e-8 * a.norm());
  }
  CHECK(btfx::relative_error(d11, d11b).path == "decoded-stream");
  CHECK(btfx::relative_error(d11, d11b).percent < 1e-6);
}

TEST_CASE("DFMF topview images are the decoded values at the topview directions", "[btf][dfmf]") {
  const auto tsvd = random_tsvd(3, 5, 4, 7);
  btfx::dfmf_conversion_params p;
  p.colour.model = btfx::colour_model::ylog_u_over_y;
  const auto d = btfx::to_dfmf(tsvd, p);
  const auto sel = btfx::find_topview(d.sampling());
  const auto img = btfx::topview_images(d, sel);
  for (index_t o = 0; o < 4; ++o)
    for (index_t t = 0; t < d.texels(); ++t) {
      double rgb[3];
      d.decode(t, sel.lights[size_t(o)], sel.view, rgb);
      for (index_t c = 0; c < 3; ++c) CHECK(double(img[size_t(o)].planes()(t, c)) == Approx(rgb[c]).epsilon(1e-6));
    }
  // For an RGB DFMF made exactly from a TSVD, the topview images equal the TSVD's.
  const auto drgb = btfx::to_dfmf(tsvd);
  const auto a = btfx::topview_images(drgb, sel), b = btfx::topview_images(tsvd, sel);
  for (size_t o = 0; o < 4; ++o) CHECK((a[o].planes() - b[o].planes()).norm() < 1e-5 * b[o].planes().norm());
}

TEST_CASE("decoded-stream error matches a dense reference and does not depend on the block", "[btf][error]") {
  auto ref = random_tsvd(3, 6, 5, 11), test = random_tsvd(2, 6, 5, 12);
  ref.metadata().dynamic_range_log = true;  // values are log(x + 1e-5)
  const auto e = btfx::relative_error_any(ref, test);
  CHECK(e.path == "decoded-stream");
  const Eigen::MatrixXd a = dense(ref).unaryExpr([](double v) { return std::exp(v) - 1e-5; });
  const Eigen::MatrixXd b = dense(test);
  CHECK(e.percent == Approx(100.0 * (a - b).norm() / a.norm()).epsilon(1e-12));
  for (index_t block : {1, 7, 1000}) {
    const auto eb = btfx::decoded_relative_error(btfx::tsvd_linear_source<double>(ref),
                                                 btfx::tsvd_linear_source<double>(test), block);
    CHECK(eb.percent == Approx(e.percent).epsilon(1e-12));
  }
  // Linear pairs keep the compressed-domain path; DFMF RGB pairs go channel by channel.
  test.metadata().dynamic_range_log = false;
  ref.metadata().dynamic_range_log = false;
  CHECK(btfx::relative_error_any(ref, test).path.rfind("compressed", 0) == 0);
  const auto dr = btfx::to_dfmf(ref), dt = btfx::to_dfmf(test);
  const auto ed = btfx::relative_error(dr, dt);
  CHECK(ed.path == "compressed-per-channel");
  CHECK(ed.percent == Approx(btfx::relative_error(ref, test).percent).epsilon(1e-9));
  CHECK(btfx::relative_error(ref, dt).percent == Approx(ed.percent).epsilon(1e-9));
  CHECK(btfx::relative_error(dr, dr).percent == 0);
  CHECK_THROWS_WITH(btfx::relative_error(ref, btfx::to_dfmf(random_tsvd(2, 5, 5, 1))), Contains("layouts differ"));
}
