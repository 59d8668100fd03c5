// Scanner-side effects: the colour response inverts exactly, noise statistics, quantisation, falloff, defocus.
#include <btfx/device/scanner_effects.hpp>

#include <catch2/catch.hpp>

using btfx::index_t;

TEST_CASE("the colour response is the inverse of the Table 1b correction", "[device][scanner_effects]") {
  const btfx::colour_response::params p;
  CHECK(p.gamma[1] == Approx(1.83));
  for (index_t c = 0; c < 3; ++c)
    for (double v : {0.0, 0.001, 0.031, 0.2, 0.5, 0.9476}) {
      const double raw = btfx::colour_response::encode(p, c, v);
      CHECK(btfx::colour_response::correct(p, c, raw) == Approx(v).margin(1e-12));
    }
  // A device gamma near 1.8 brightens mid-greys: raw > linear.
  CHECK(btfx::colour_response::encode(p, 1, 0.2) > 0.3);
}

TEST_CASE("sensor noise has the shot + read variance and zero mean", "[device][scanner_effects]") {
  btfx::image<float> img(200, 200, 3, 0.25f);
  btfx::sensor_noise::params p;
  p.full_well = 2000;
  btfx::glass_frame g;
  g.scan_seed = 3;
  btfx::sensor_noise::apply(p, g, img);
  const double m = img.planes().cast<double>().mean();
  const double var = (img.planes().cast<double>().array() - m).square().mean();
  CHECK(m == Approx(0.25).margin(5e-4));
  CHECK(var == Approx(0.25 / 2000 + p.read_sigma * p.read_sigma).epsilon(0.05));
}

TEST_CASE("quantisation clips and rounds to the depth", "[device][scanner_effects]") {
  btfx::image<float> img(3, 1, 1);
  img(0, 0, 0) = -0.2f;
  img(1, 0, 0) = 0.3f;
  img(2, 0, 0) = 1.7f;
  btfx::quantisation::apply({}, {}, img, 8);
  CHECK(img(0, 0, 0) == 0.0f);
  CHECK(img(1, 0, 0) == Approx(77.0 / 255));
  CHECK(img(2, 0, 0) == 1.0f);
}

TEST_CASE("falloff only darkens, most at the line ends; defocus blurs only its disc", "[device][scanner_effects]") {
  btfx::glass_frame g;
  const btfx::illumination_falloff::params f;
  CHECK(btfx::illumination_falloff::gain(f, g, 108, 0) == Approx(1.0));
  CHECK(btfx::illumination_falloff::gain(f, g, 0, 0) == Approx(1 - f.edge_loss));
  CHECK(btfx::illumination_falloff::gain(f, g, 50, 200) < 1.0);
  g.pitch_mm = 0.1;
  btfx::image<float> img(200, 120, 1);
  for (index_t y = 0; y < 120; ++y)
    for (index_t x = 0; x < 200; ++x) img(x, y, 0) = float((x / 2 + y / 2) % 2);  // a fine checkerboard
  const auto before = img;
  btfx::defocus::params d;
  d.centre_x_mm = 8, d.centre_y_mm = 6, d.radius_mm = 3, d.feather_mm = 1;  // pixels (80, 60) ± 30
  btfx::defocus::apply(d, g, img);
  CHECK(img(80, 60, 0) == Approx(0.5).margin(0.1));
  CHECK(img(5, 5, 0) == before(5, 5, 0));
  CHECK(img(195, 115, 0) == before(195, 115, 0));
}
