// render with a mip_pyramid material: each sample's ray footprint from ray differentials (docs/rendering.md#filtering).
#include "fixtures.hpp"

#include <catch2/catch.hpp>

using btfx::index_t;

namespace {
/// Mean squared difference of two renderings over rows [y0, y1).
double filtered_band_mse(const btfx::image<float>& a, const btfx::image<float>& b, index_t y0, index_t y1) {
  double sum = 0;
  for (index_t y = y0; y < y1; ++y)
    for (index_t x = 0; x < a.width(); ++x)
      for (index_t c = 0; c < 3; ++c) sum += std::pow(double(a(x, y, c)) - double(b(x, y, c)), 2);
  return sum / double((y1 - y0) * a.width() * 3);
}
/// The first row whose every pixel shows the plane (not the black sky).
index_t first_ground_row(const btfx::image<float>& img) {
  for (index_t y = 0; y < img.height(); ++y) {
    bool ground = true;
    for (index_t x = 0; x < img.width() && ground; ++x) ground = img(x, y, 0) + img(x, y, 1) + img(x, y, 2) > 0;
    if (ground) return y;
  }
  return img.height();
}
}  // namespace

TEST_CASE("a plane to the horizon: the mip pyramid removes the far texture's aliasing, and leaves the near alone",
          "[render][filter]") {
  const auto btf = render_test::leather(32, 32);
  const btfx::btf_evaluator<float> ev(btf);
  const btfx::mip_pyramid<btfx::btf_evaluator<float>> pyramid(ev);
  // One unit above a plane 1000 tiles across, looking 5.7° down: the horizon a third of the way down the image,
  // the bottom rows under half a texel per pixel, the rows just below the horizon tens of texels per pixel.
  const btfx::perspective_camera camera({0, 0, 1}, {0, 10, 0}, {0, 0, 1}, 40);
  const btfx::plane ground{4000, 4000};
  const std::vector<btfx::scene_light> light{
      btfx::directional_light{Eigen::Vector3d(0.3, -0.4, 0.85).normalized(), Eigen::Array3d::Constant(1.0)}};
  btfx::render_params p;
  p.width = 96, p.height = 64, p.tile_width = 4;
  const btfx::image<float> plain = btfx::render(ev, camera, ground, light, p);
  const btfx::image<float> filtered = btfx::render(pyramid, camera, ground, light, p);
  p.supersampling = 16;  // 256 samples per pixel: the pixel's mean, what filtering stands in for
  const btfx::image<float> reference = btfx::render(ev, camera, ground, light, p);
  REQUIRE(filtered.all_finite());

  const index_t horizon = first_ground_row(reference);
  REQUIRE(horizon > 8);
  REQUIRE(horizon < 40);
  const double far_plain = filtered_band_mse(plain, reference, horizon, horizon + 12);
  const double far_filtered = filtered_band_mse(filtered, reference, horizon, horizon + 12);
  CAPTURE(horizon, far_plain, far_filtered);
  CHECK(far_filtered < 0.25 * far_plain);
  // Near the camera a pixel covers under a texel: level 0, the evaluator's own bilinear value.
  for (index_t y = p.height - 6; y < p.height; ++y)
    for (index_t x = 0; x < p.width; ++x)
      for (index_t c = 0; c < 3; ++c) REQUIRE(filtered(x, y, c) == Approx(plain(x, y, c)).epsilon(1e-4).margin(1e-7));
}

TEST_CASE("ray differentials: the footprint of a sample is the next samples' offset on the tangent plane",
          "[render][filter]") {
  // Straight down from 2 units with a 90° field of view over 100 × 100 pixels: one pixel is 0.04 units on the
  // plane, along +s to the right and along +r downwards (the plane's r grows down the texture, against +y).
  const btfx::perspective_camera camera({0, 0, 2}, {0, 0, 0}, {0, 1, 0}, 90);
  btfx::surface_hit hit;
  const btfx::ray q = camera.generate(50, 50, 100, 100);
  REQUIRE(btfx::plane{10, 10}.intersect(q, hit));
  const Eigen::Vector2d dx = btfx::detail::tangent_plane_offset(camera, 51, 50, 100, 100, hit);
  const Eigen::Vector2d dy = btfx::detail::tangent_plane_offset(camera, 50, 51, 100, 100, hit);
  CHECK(dx.x() == Approx(0.04).epsilon(1e-9));
  CHECK(dx.y() == Approx(0).margin(1e-12));
  CHECK(dy.x() == Approx(0).margin(1e-12));
  CHECK(dy.y() == Approx(0.04).epsilon(1e-9));
  // A ray parallel to the plane gives no footprint (0: the unfiltered level), never a non-finite one.
  const btfx::orthographic_camera side({0, -5, 0}, {0, 0, 0}, {0, 0, 1}, 1, 1);
  const Eigen::Vector2d none = btfx::detail::tangent_plane_offset(side, 3, 3, 8, 8, hit);
  CHECK(none.isZero());
}
