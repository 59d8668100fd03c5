// [hard] BTF factors through the public API: NaN/Inf in U or VΣ (extrapolator, evaluator, error), k larger
// than the rank, badly scaled measurement matrices (compression), 1×1 and 1-direction BTFs, identical
// reference and test, float and double giving the same matches. Expected behaviour: docs/hard_cases.md.
#include "hard_support.hpp"
#include "../test_support.hpp"

#include <limits>

using btfx::errc;
using btfx::index_t;

namespace {
/// The sample's topview images with the texels permuted (t → perm[t]): scans whose exact matches are known.
template <class Real>
btfx::image_set permuted_topviews(const btfx::tsvd_btf<Real>& b, const std::vector<index_t>& perm) {
  const auto tv = btfx::topview_images(b, btfx::find_topview(b.sampling()));
  btfx::image_set out = tv;
  for (size_t o = 0; o < 4; ++o)
    for (index_t t = 0; t < b.texels(); ++t) out[o].planes().row(t) = tv[o].planes().row(perm[size_t(t)]);
  return out;
}
std::vector<index_t> reversed(index_t n) {
  std::vector<index_t> p(static_cast<size_t>(n));
  for (index_t t = 0; t < n; ++t) p[size_t(t)] = n - 1 - t;
  return p;
}
Eigen::MatrixXd rank_two(index_t rows, index_t cols) {
  Eigen::MatrixXd s(rows, cols);
  for (index_t r = 0; r < rows; ++r)
    for (index_t c = 0; c < cols; ++c) s(r, c) = 1.0 + 0.5 * std::sin(0.1 * double(r)) * std::cos(0.3 * double(c));
  return s;
}
}  // namespace

TEST_CASE("hard: NaN or Inf in BTF factors", "[hard][btf]") {
  const auto good = hard::random_btf(6, 6, 4, 1);
  const auto scans = permuted_topviews(good, reversed(good.texels()));
  const float bad_values[] = {std::numeric_limits<float>::quiet_NaN(), std::numeric_limits<float>::infinity()};
  for (float bad : bad_values) {
    for (bool in_u : {true, false}) {
      INFO((in_u ? "U" : "VΣ") << " holds " << bad);
      auto u = good.eigen_abrdfs();
      auto vs = good.eigen_textures();
      {
        btfx_test::fp_traps_off guard;
        (in_u ? u(good.row(0, 0, 0), 1) : vs(5, 2)) = bad;
      }
      const btfx::tsvd_btf<float> b(u, good.sigma(), vs, good.sampling(), 6, 6, 3);
      btfx::pixel_extrapolator<> ex;
      // The extrapolator finds it in the sample's topview images (row 0 is the topmost view's first light,
      // not a topview direction, so a bad U entry there is refused only by relative_error below).
      {
        // topview_images multiplies the factors before the images are screened: Inf · 0 raises FE_INVALID
        // (reported in docs/hard_cases.md), so the outcome is checked with the traps off.
        btfx_test::fp_traps_off guard;
        if (!in_u) {
          const auto e = hard::error_of([&] { ex.run(b, scans); });
          CHECK(e.first == errc::invalid_input);
          CHECK_THAT(e.second, Catch::Contains("sample topview") && Catch::Contains("not finite"));
        }
        const auto e = hard::error_of([&] { btfx::relative_error(good, b); });
        CHECK(e.first == errc::invalid_input);
        CHECK_THAT(e.second, Catch::Contains("non-finite"));
        CHECK(hard::error_of([&] { btfx::relative_error(b, good); }).first == errc::invalid_input);
      }
    }
  }
}

TEST_CASE("hard: btf_evaluator refuses non-finite factors", "[hard][btf]") {
  auto vs = hard::random_btf(4, 4, 3, 2).eigen_textures();
  const auto good = hard::random_btf(4, 4, 3, 2);
  {
    btfx_test::fp_traps_off guard;
    vs(0, 0) = std::numeric_limits<float>::quiet_NaN();
  }
  const btfx::tsvd_btf<float> b(good.eigen_abrdfs(), good.sigma(), vs, good.sampling(), 4, 4, 3);
  btfx_test::fp_traps_off guard;
  CHECK_THROWS_AS(btfx::btf_evaluator<float>(b), btfx::error);
}

TEST_CASE("hard: k larger than the rank", "[hard][btf]") {
  const Eigen::MatrixXd s = rank_two(75, 40);  // rank 2
  btfx::compression_params p;
  p.components = 12;
  const auto src = btfx::make_matrix_source(s);
  for (const auto& f : {btfx::exact_svd::compress(src, p), btfx::randomized_svd::compress(src, p)}) {
    CHECK(f.sigma.size() == 12);
    CHECK(f.u.allFinite());
    CHECK(f.v.allFinite());
    CHECK(f.sigma.tail(10).maxCoeff() < 1e-12 * f.sigma(0));  // the components beyond the rank are ~0
    const Eigen::MatrixXd rec = f.u * f.sigma.asDiagonal() * f.v.transpose();
    CHECK((rec - s).norm() < 1e-10 * s.norm());
  }
  p.components = 500;  // beyond min(rows, cols): clamped
  CHECK(btfx::exact_svd::compress(src, p).sigma.size() == 40);
  CHECK(btfx::randomized_svd::compress(src, p).sigma.size() == 40);
  auto b = hard::random_btf(3, 3, 4, 3);
  b.truncate(99);  // keeps all
  CHECK(b.components() == 4);
}

TEST_CASE("hard: badly scaled measurement matrices through compression", "[hard][btf]") {
  Eigen::MatrixXd s = rank_two(75, 50);  // 3 channels × 5 lights × 5 views, 10 × 5 texels
  s +=
      0.01 * Eigen::MatrixXd::NullaryExpr(75, 50, [](index_t r, index_t c) { return std::cos(double(r * 7 + c * 3)); });
  btfx::compression_params p;
  p.components = 6;
  const auto ref = btfx::exact_svd::compress(btfx::make_matrix_source(s), p);
  for (double scale : {1e-30, 1e30}) {
    INFO("scale " << scale);
    const Eigen::MatrixXd t = s * scale;
    const auto src = btfx::make_matrix_source(t);
    for (const auto& f : {btfx::exact_svd::compress(src, p), btfx::randomized_svd::compress(src, p)}) {
      REQUIRE(f.sigma.allFinite());
      CHECK(f.u.allFinite());
      for (index_t i = 0; i < 3; ++i) CHECK(f.sigma(i) == Approx(ref.sigma(i) * scale).epsilon(1e-6));
      // As a float BTF (VΣ holds σ ≈ 1e30 · 50: inside float range) the error against itself is 0.
      const auto b = btfx::make_tsvd_btf<float>(
          f, btfx::angular_sampling::symmetric("x", btfx::angular_sampling::from_rings({{0, 1, 0}, {30, 4, 0}})), 10, 5,
          3);
      CHECK(b.eigen_textures().allFinite());
      CHECK(btfx::relative_error(b, b).percent == 0.0);
    }
  }
  // HDR highlights: a few entries 1e4 × the median; the truncation error still equals the spectral tail.
  Eigen::MatrixXd h = s;
  h(3, 4) *= 1e4, h(40, 20) *= 1e4, h(74, 49) *= 1e4;
  const auto f = btfx::exact_svd::compress(btfx::make_matrix_source(h), p);
  const Eigen::VectorXd all = Eigen::BDCSVD<Eigen::MatrixXd>(h).singularValues();
  const Eigen::MatrixXd rec = f.u * f.sigma.asDiagonal() * f.v.transpose();
  CHECK((rec - h).norm() == Approx(all.tail(all.size() - 6).norm()).epsilon(1e-6));
}

TEST_CASE("hard: 1x1 and 1-direction BTFs", "[hard][btf]") {
  // A single texel: every scan texel matches it; the output repeats its row; eval and error are finite.
  const auto one = hard::random_btf(1, 1, 3, 4);
  auto scans = btfx::topview_images(one, btfx::find_topview(one.sampling()));
  btfx::image_set big;
  for (size_t o = 0; o < 4; ++o) big[o] = btfx::image<float>(5, 3, 3, scans[o](0, 0, 0));
  btfx::pixel_extrapolator<> ex;
  const auto r = ex.run(one, big);
  for (index_t i : r.matches.index) CHECK(i == 0);
  CHECK(r.btf.texels() == 15);
  for (index_t t = 0; t < 15; ++t) CHECK(r.btf.eigen_textures().row(t) == one.eigen_textures().row(0));
  const btfx::btf_evaluator<float, btfx::knn_directions<3>, btfx::bilinear_texels> ev(one);
  const auto rgb = ev.eval(0.7, 0.2, btfx::direction::from_degrees(30, 40).vector(),
                           btfx::direction::from_degrees(10, 200).vector());
  CHECK(rgb.isFinite().all());
  CHECK(btfx::relative_error(one, one).percent == 0.0);

  // A single direction: eval returns that direction's value anywhere; there are no topview images to
  // match scans against, which is a clear error.
  const auto dir = btfx::angular_sampling::symmetric("one", {btfx::direction::from_degrees(0, 0)});
  btfx::tsvd_btf<float>::matrix u(3, 2), vs(4, 2);
  u << 0.5f, 0.1f, 0.4f, 0.2f, 0.3f, 0.3f;
  vs << 1, 0, 0, 1, 1, 1, 2, 0;
  const btfx::tsvd_btf<float> b(u, Eigen::VectorXf::Ones(2), vs, dir, 2, 2, 3);
  for (const auto& ev1 : {btfx::btf_evaluator<float, btfx::knn_directions<3>, btfx::nearest_texel>(b)}) {
    const auto v = ev1.eval(0.75, 0.25, btfx::direction::from_degrees(60, 10).vector(),
                            btfx::direction::from_degrees(80, -90).vector());
    CHECK(v.isFinite().all());
    CHECK(v(0) == Approx(b.value(0, 1)));  // texel (1, 0)
  }
  const auto e = hard::error_of([&] { ex.run(b, big); });
  CHECK(e.first == errc::invalid_input);
  CHECK_THAT(e.second, Catch::Contains("no ring of measured lights"));
}

TEST_CASE("hard: identical reference and test BTFs give an error of exactly 0", "[hard][btf]") {
  const auto a = hard::random_btf(7, 5, 6, 5);
  const auto copy = a;  // another object with equal factors
  CHECK(btfx::relative_error(a, a).percent == 0.0);
  CHECK(btfx::relative_error(a, copy).percent == 0.0);
  CHECK(btfx::relative_error(a, copy).path == "compressed-shared-U");
  const auto d = hard::random_btf<double>(7, 5, 6, 5);
  CHECK(btfx::relative_error(d, d).percent == 0.0);
}

TEST_CASE("hard: float and double BTFs give the same matches on well-separated data", "[hard][btf]") {
  const auto f = hard::random_btf<float>(9, 7, 5, 6);
  const auto d = hard::random_btf<double>(9, 7, 5, 6);
  std::vector<index_t> perm(static_cast<size_t>(f.texels()));
  for (index_t t = 0; t < f.texels(); ++t) perm[size_t(t)] = (t * 17 + 3) % f.texels();
  btfx::pixel_extrapolator<> ex;
  const auto rf = ex.run(f, permuted_topviews(f, perm));
  const auto rd = ex.run(d, permuted_topviews(d, perm));
  CHECK(rf.matches.index == perm);
  CHECK(rd.matches.index == perm);
  CHECK(btfx::relative_error(
            rd.btf, d.with_eigen_textures(btfx::copy_eigen_texture_rows<double>(d.eigen_textures(), rd.matches), 9, 7))
            .percent == 0.0);
}

TEST_CASE("hard: bad directions and coordinates for eval, eval_cos, sample and pdf", "[hard][btf][sampling]") {
  // Under the suite's FP traps: no input below may raise FE_INVALID, FE_DIVBYZERO or FE_OVERFLOW inside btfx.
  const auto b = hard::random_btf(4, 3, 5, 31);
  const btfx::btf_evaluator<float, btfx::barycentric_directions> ev(b);
  const btfx::btf_sampler<decltype(ev)> s(ev);
  const double nan = std::numeric_limits<double>::quiet_NaN(), inf = std::numeric_limits<double>::infinity();
  const Eigen::Vector3d good = btfx::direction::from_degrees(30, 40).vector(), normal(0, 0, 1);
  const std::vector<Eigen::Vector3d> bad{{nan, 0, 1}, {0, 0, nan},      {inf, 0, 1}, {0, 0, inf},
                                         {0, 0, 0},   {0.3, 0.2, -0.5}, {1, 0, 0},   {0, 0, -inf}};
  for (const Eigen::Vector3d& w : bad) {
    INFO("direction " << w.transpose());
    CHECK(ev.eval(0.3, 0.4, w, good).allFinite());  // eval: the normal's value for non-finite or zero ω
    CHECK(ev.eval(0.3, 0.4, good, w).allFinite());
    CHECK((ev.eval_cos(0.3, 0.4, w, good) == 0.f).all());  // eval_cos: 0 for anything not strictly above
    CHECK((ev.eval_cos(0.3, 0.4, good, w) == 0.f).all());
    CHECK(s.pdf(0.3, 0.4, w, good) == 0);
    CHECK(s.pdf(0.3, 0.4, good, w) == 0);
    const auto r = s.sample(0.3, 0.4, w, 0.5, 0.5);
    CHECK(r.pdf == 0);
    CHECK((r.weight == 0.f).all());
    CHECK(r.wi == normal);
  }
  // A zero-length or huge ω above the horizon is a direction like any other (normalised).
  CHECK(s.pdf(0.3, 0.4, good * 1e-300, good) == Approx(s.pdf(0.3, 0.4, good, good)));
  CHECK(s.pdf(0.3, 0.4, good * 1e200, good) == Approx(s.pdf(0.3, 0.4, good, good)));
  // Non-finite (u, v) read as (0, 0); ξ outside [0, 1) is clamped, NaN ξ reads as 0. Those land on the
  // square's edge, which both maps send to the horizon: no sample (a measure-zero event), never a NaN.
  CHECK((ev.eval(nan, inf, good, good) == ev.eval(0, 0, good, good)).all());
  for (double xi : {nan, -inf, -1.0, 1.0, 2.0, inf}) {
    INFO("ξ = " << xi);
    for (double xi2 : {xi, 0.5}) {
      const auto r = s.sample(nan, 0.2, good, xi, xi2);
      CHECK(s.sample(nan, 0.2, good, 0.5, xi2).weight.allFinite());
      CHECK(r.pdf >= 0);
      CHECK(r.weight.allFinite());
      CHECK((r.pdf > 0 ? r.wi.z() > 0 : (r.weight == 0.f).all()));
    }
  }
}
