// The viewer's textures (render/viewer_data.hpp) and the charts (core/plot.hpp).
#include <btfx/btfx.hpp>

#include <catch2/catch.hpp>

#include "fixtures.hpp"

#include <cmath>

using btfx::index_t;

namespace {
float half_value(std::uint16_t bits) { return float(Eigen::numext::bit_cast<btfx::half>(bits)); }
/// Σ_j U(row, j) VΣ(texel, j) from the packed textures (what the fragment shader sums).
double packed_value(const btfx::viewer_data& d, index_t row, index_t texel) {
  double s = 0;
  const index_t stride = 4 * d.layers(), texels = d.width * d.height;
  for (index_t j = 0; j < d.components; ++j)
    s += double(half_value(d.u[size_t(row * stride + j)])) *
         double(half_value(d.vs[size_t(((j / 4) * texels + texel) * 4 + j % 4)]));
  return s;
}
}  // namespace

TEST_CASE("viewer_data packs U and VΣ as half textures whose products are the BTF's values", "[render][viewer]") {
  const auto btf = render_test::leather(12, 10, 6);
  const btfx::viewer_data d = btfx::prepare_viewer_data(btf);
  CHECK(d.components == 6);
  CHECK(d.mip == 0);
  CHECK(d.width == 12);
  CHECK(d.layers() == 2);
  CHECK(d.u.size() % (4 * btfx::viewer_u_texture_width) == 0);
  CHECK(d.vs.size() == size_t(2 * 12 * 10 * 4));
  double worst = 0, peak = 0;
  for (index_t row = 0; row < btf.rows(); row += 7)
    for (index_t t = 0; t < btf.texels(); t += 5) {
      const double exact = double(btf.eigen_abrdfs().row(row).dot(btf.eigen_textures().row(t)));
      worst = std::max(worst, std::abs(packed_value(d, row, t) - exact)), peak = std::max(peak, std::abs(exact));
    }
  CHECK(worst <= 4e-3 * peak);  // binary16: 11 significant bits per factor
  // The padding lanes of the last layer stay 0, so the shader's 4-wide dot adds nothing there.
  CHECK(d.vs[size_t((1 * 120 + 3) * 4 + 2)] == 0);
}

TEST_CASE("viewer level of detail: components first, then mip levels, within the budget", "[render][viewer]") {
  const index_t rows = 3 * 151 * 151;  // Dome I
  btfx::viewer_lod_params p;
  const auto [k_all, mip_all] = btfx::viewer_level_of_detail(rows, 512, 512, 100, p);  // the 96 MB default
  CHECK(k_all == 100);
  CHECK(mip_all == 0);
  CHECK(btfx::detail::viewer_bytes(rows, 512, 512, 100, 0) < 70.0 * (1 << 20));
  p.budget_bytes = 32.0 * (1 << 20);
  const auto [k, mip] = btfx::viewer_level_of_detail(rows, 512, 512, 100, p);
  CHECK(k < 100);
  CHECK(k >= 32);
  CHECK(btfx::detail::viewer_bytes(rows, 512, 512, k, mip) <= p.budget_bytes);
  p.budget_bytes = 8.0 * (1 << 20);
  const auto [k8, mip8] = btfx::viewer_level_of_detail(rows, 512, 512, 100, p);
  CHECK(k8 == 32);
  CHECK(mip8 >= 1);
  CHECK(btfx::detail::viewer_bytes(rows, 512, 512, k8, mip8) <= p.budget_bytes);
  p.mip = 2, p.max_components = 10;
  CHECK(btfx::viewer_level_of_detail(rows, 512, 512, 100, p) == std::pair<index_t, int>(10, 2));
  p.budget_bytes = -1;
  CHECK_THROWS_AS(btfx::viewer_level_of_detail(rows, 512, 512, 100, p), btfx::error);
}

TEST_CASE("viewer_data at a mip level holds the box-filtered eigen-textures", "[render][viewer]") {
  const auto btf = render_test::leather(8, 8, 4);
  btfx::viewer_lod_params p;
  p.mip = 1;
  const btfx::viewer_data d = btfx::prepare_viewer_data(btf, p);
  REQUIRE(d.width == 4);
  REQUIRE(d.height == 4);
  const index_t row = 5;
  for (index_t y = 0; y < 4; ++y)
    for (index_t x = 0; x < 4; ++x) {
      double mean = 0, peak = 0;
      for (index_t dy = 0; dy < 2; ++dy)
        for (index_t dx = 0; dx < 2; ++dx) {
          const double v =
              double(btf.eigen_abrdfs().row(row).dot(btf.eigen_textures().row(2 * x + dx + 8 * (2 * y + dy))));
          mean += v / 4, peak = std::max(peak, std::abs(v));
        }
      CHECK(std::abs(packed_value(d, row, x + 4 * y) - mean) <= 4e-3 * peak + 1e-6);
    }
}

TEST_CASE("viewer_data_script carries the textures as base64 and never closes a script tag", "[render][viewer]") {
  auto btf = render_test::leather(4, 4, 2);
  btfx::viewer_data d = btfx::prepare_viewer_data(btf);
  btfx::image<float> err(4, 4, 1, 0.25f);
  btfx::set_viewer_error(d, err);
  CHECK(half_value(d.error[3]) == 0.25f);
  const std::string js = btfx::viewer_data_script(d, "a", "</script><b>");
  CHECK(js.find("</script>") == std::string::npos);
  CHECK(js.find("components: 2") != std::string::npos);
  CHECK(js.find("cosineIncluded: true") != std::string::npos);
  const std::uint16_t bits[2] = {0x3C00, 0x0001};  // 1.0 and the smallest subnormal, little-endian bytes 00 3C 01 00
  CHECK(btfx::detail::base64(bits, 2) == "ADwBAA==");
  CHECK_THROWS_AS(btfx::set_viewer_error(d, btfx::image<float>(3, 4, 1)), btfx::error);
}

TEST_CASE("plot: titled axes, tick labels and a legend, as SVG text and as pixels", "[render][plot]") {
  btfx::plot p;
  p.x.title = "time (s, log scale)";
  p.x.log10 = true;
  p.y.title = "relative error e (%)";
  btfx::plot_series a;
  a.name = "pixel-wise R = 0";
  a.x = {0.05, 2.0, 40.0}, a.y = {12, 9.5, 8}, a.labels = {"1", "2", "3"};
  btfx::plot_series f;
  f.name = "Pareto front";
  f.kind = btfx::plot_series::style::line;
  f.x = {0.05, 40.0}, f.y = {12, 8};
  p.series = {a, f};
  const std::string svg = btfx::plot_svg(p);
  for (const char* s :
       {"time (s, log scale)", "relative error e (%)", "pixel-wise R = 0", "Pareto front", ">0.01<", ">100<", ">12<"})
    CHECK(svg.find(s) != std::string::npos);
  CHECK(svg.find("rotate(-90") != std::string::npos);  // the y title runs upwards
  const auto img = btfx::plot_image(p);
  CHECK(img.width() == 900);
  index_t dark = 0;
  for (index_t t = 0; t < img.texels(); ++t) dark += img.planes()(t, 1) < 0.5f ? 1 : 0;
  CHECK(dark > 2000);  // axes, ticks, text
  p.series[0].y.pop_back();
  CHECK_THROWS_AS(btfx::plot_svg(p), btfx::error);
}

TEST_CASE("histogram_plot: Fig. 2 as three outlines in % of each set's pixels", "[render][plot][figures]") {
  btfx::image_set s;
  for (auto& im : s) {
    im = btfx::image<float>(8, 8, 3, 0.f);
    for (index_t t = 0; t < im.texels(); ++t) im.planes()(t, 0) = float(t % 8) / 8;
  }
  const btfx::plot fig = btfx::histogram_plot(s, s, s);
  REQUIRE(fig.series.size() == 3);
  double total = 0;
  for (const double v : fig.series[2].y) total += v;
  CHECK(total == Approx(100).margin(1e-9));
  CHECK(fig.series[0].x.size() == fig.series[0].y.size() + 1);
  CHECK(btfx::plot_svg(fig).find("scans after alignment") != std::string::npos);
}
