#include "fixtures.hpp"

#include <catch2/catch.hpp>

using btfx::index_t;

namespace {
/// ‖ABRDF_ref − ABRDF_test‖ / ‖ABRDF_ref‖ of texel t by decompressing both ABRDFs in double.
double direct(const btfx::tsvd_btf<float>& a, const btfx::tsvd_btf<float>& b, index_t t) {
  const Eigen::VectorXd x = a.eigen_abrdfs().cast<double>() * a.eigen_textures().row(t).cast<double>().transpose();
  const Eigen::VectorXd y = b.eigen_abrdfs().cast<double>() * b.eigen_textures().row(t).cast<double>().transpose();
  return (x - y).norm() / x.norm();
}
}  // namespace

TEST_CASE("per-texel relative error from the factors equals decompressing the ABRDFs", "[render][error_map]") {
  const auto ref = render_test::leather(8, 6, 8);
  auto low = ref;
  low.truncate(3);  // a different U (3 of the 8 columns): the general [U_ref U_test] Gram path
  const auto e = btfx::texel_relative_error(ref, low);
  REQUIRE(e.width() == 8);
  for (index_t t = 0; t < ref.texels(); ++t) CHECK(e.planes()(t, 0) == Approx(direct(ref, low, t)).epsilon(1e-4));
  // Shared U (an extrapolation copies rows of VΣ): each texel copies another's row.
  auto moved = ref;
  for (index_t t = 0; t < ref.texels(); ++t)
    moved.eigen_textures().row(t) = ref.eigen_textures().row((t * 7 + 3) % ref.texels());
  const auto m = btfx::texel_relative_error(ref, moved);
  for (index_t t = 0; t < ref.texels(); ++t) CHECK(m.planes()(t, 0) == Approx(direct(ref, moved, t)).epsilon(1e-4));
  CHECK(btfx::texel_relative_error(ref, ref).planes().maxCoeff() == 0.f);  // exactly 0
}

namespace {
/// A DFMF's decoded linear RGB values of texel t (every light, view and channel), in double.
Eigen::VectorXd decoded_texel(const btfx::dfmf_btf<float>& d, index_t t) {
  const index_t nl = index_t(d.sampling().lights.size()), nv = index_t(d.sampling().views.size());
  Eigen::VectorXd x(3 * nl * nv);
  for (index_t v = 0; v < nv; ++v)
    for (index_t l = 0; l < nl; ++l) d.decode(t, l, v, x.data() + 3 * (l + nl * v));
  return x;
}
}  // namespace

TEST_CASE("per-texel relative error of DFMF BTFs: no conversion, the decoded values' error", "[render][error_map]") {
  const auto ref = render_test::leather(8, 6, 8);
  auto low = ref;
  low.truncate(3);
  const btfx::dfmf_btf<float> ref_rgb = btfx::to_dfmf(ref), low_rgb = btfx::to_dfmf(low);
  btfx::dfmf_conversion_params ylog;
  ylog.colour.model = btfx::colour_model::ylog_u_over_y;
  ylog.components = 6;
  const btfx::dfmf_btf<float> low_ylog = btfx::to_dfmf(ref, ylog);
  // RGB pairs go channel by channel through the factors; the ylog one is decoded. Both equal the direct error of
  // the decoded values, and of the TSVD each came from.
  const auto rgb = btfx::texel_relative_error(ref_rgb, low_rgb);
  const auto mixed = btfx::texel_relative_error(ref_rgb, low_ylog);
  const auto tsvd_dfmf = btfx::texel_relative_error(ref, low_ylog);
  const auto dfmf_tsvd = btfx::texel_relative_error(low_ylog, ref);
  REQUIRE(mixed.width() == 8);
  for (index_t t = 0; t < ref.texels(); ++t) {
    CHECK(rgb.planes()(t, 0) == Approx(direct(ref, low, t)).epsilon(1e-3));
    const Eigen::VectorXd a = decoded_texel(ref_rgb, t), b = decoded_texel(low_ylog, t);
    CHECK(mixed.planes()(t, 0) == Approx((a - b).norm() / a.norm()).epsilon(1e-4));
    CHECK(tsvd_dfmf.planes()(t, 0) == Approx(mixed.planes()(t, 0)).epsilon(1e-3));
    CHECK(dfmf_tsvd.planes()(t, 0) == Approx((b - a).norm() / b.norm()).epsilon(1e-3));
  }
  CHECK(mixed.planes().maxCoeff() > 1e-3f);  // the ylog re-compression to 6 components does lose something
  CHECK(btfx::texel_relative_error(low_ylog, low_ylog).planes().maxCoeff() == 0.f);
  CHECK_THROWS_AS(btfx::texel_relative_error(ref_rgb, btfx::to_dfmf(render_test::leather(8, 5, 8))), btfx::error);
}

TEST_CASE("a black reference texel gives a finite, capped error", "[render][error_map]") {
  auto ref = render_test::leather(4, 4, 4);
  auto test = ref;
  ref.eigen_textures().row(5).setZero();
  const auto e = btfx::texel_relative_error(ref, test);
  CHECK(e.all_finite());
  CHECK(e.planes()(5, 0) > 1e3f);
  CHECK(e.planes()(5, 0) <= float(btfx::texel_error_cap));
  CHECK(e.planes()(4, 0) == 0.f);
  test.truncate(2);
  CHECK_THROWS_AS(btfx::texel_relative_error(ref, render_test::leather(4, 3, 4)), btfx::error);
}

TEST_CASE("heat maps: viridis from 0 to the scale, a colour bar and labels", "[render][error_map]") {
  btfx::image<float> v(4, 2, 1);
  for (index_t x = 0; x < 4; ++x) v(x, 0, 0) = float(x) * 0.1f, v(x, 1, 0) = 0.3f;
  btfx::heat_map_params p;
  p.label_scale = 100;
  p.unit = "%";
  CHECK(btfx::heat_map_scale(v, p) == Approx(0.5));  // 99th percentile 0.3 → 0.5
  p.scale = 64;
  const auto img = btfx::heat_map(v, p);
  CHECK(img.width() > 4 * 64 + 20);
  CHECK(img.height() >= 128);
  const auto at = [&](index_t x, index_t y, int c) { return btfx::srgb_encode(img(x, y, c)) * 255; };
  const index_t pad = 4 * 1;                             // font 1 at this height
  CHECK(at(10, pad + 10, 0) == Approx(68).margin(0.6));  // value 0: viridis(0) = (68, 1, 84)
  CHECK(at(10, pad + 10, 2) == Approx(84).margin(0.6));
  const auto mid = btfx::detail::viridis_srgb(0.6);  // 0.3 / 0.5
  CHECK(at(10, pad + 64 + 10, 1) == Approx(mid(1) * 255).margin(0.6));
  index_t black = 0;  // label glyphs
  for (index_t y = 0; y < img.height(); ++y)
    for (index_t x = 4 * 64; x < img.width(); ++x) black += img(x, y, 0) == 0.f ? 1 : 0;
  CHECK(black > 20);
  CHECK(btfx::detail::nice_ceiling(0.031) == Approx(0.05));
  CHECK(btfx::detail::nice_ceiling(2.0) == Approx(2.0));
}
