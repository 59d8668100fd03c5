// Scene photo_material: a photograph as albedo and relief; tiling, ranges, and a real gimp-data photograph.
#include <btfx/btfx.hpp>
#include <btfx/io/image_io.hpp>

#include <catch2/catch.hpp>

#include <cmath>
#include <filesystem>
#include <limits>

using btfx::index_t;

namespace {
btfx::image<float> photo_stripes(index_t w, index_t h) {
  btfx::image<float> img(w, h, 3);
  for (index_t y = 0; y < h; ++y)
    for (index_t x = 0; x < w; ++x)
      for (index_t c = 0; c < 3; ++c) img(x, y, c) = x % 4 < 2 ? 0.9f : 0.1f * float(c + 1);
  return img;
}
}  // namespace

TEST_CASE("photo_material: albedo decoded from sRGB, height from lightness, the pattern tiles", "[sim][photo]") {
  btfx::sim::photo_params p;
  p.texels_per_pixel = 2;
  p.relief = 3;
  p.relief_blur = 0;
  const btfx::sim::photo_material m(photo_stripes(8, 6), p);
  // Texel (1, 1) is the centre of photo pixel (0, 0): bright, high.
  const auto bright = m.at(1, 1), dark = m.at(5, 1);
  CHECK(bright.albedo[0] == Approx(btfx::srgb_decode(0.9)).epsilon(1e-5));
  CHECK(dark.albedo[2] == Approx(btfx::srgb_decode(0.3)).epsilon(1e-5));
  CHECK(bright.height == Approx(3.0));
  CHECK(dark.height == Approx(0.0));
  // One period is 16 × 12 texels.
  const auto again = m.at(1 + 16, 1 + 12 * 3), before = m.at(1 - 16, 1 - 12);
  CHECK(again.height == bright.height);
  CHECK((again.albedo == bright.albedo).all());
  CHECK((before.albedo == bright.albedo).all());
  CHECK(m.effect_settings().march_reach >= 12);
}

TEST_CASE("photo_material: a flat photo is a flat surface, bad photos and parameters are refused", "[sim][photo]") {
  const btfx::sim::photo_material flat(btfx::image<float>(5, 5, 1, 0.5f));
  CHECK(flat.at(2.3, 7.9).height == 0.0);
  CHECK(flat.at(2.3, 7.9).albedo[1] == Approx(btfx::srgb_decode(0.5)));
  CHECK_THROWS_AS(btfx::sim::photo_material(btfx::image<float>()), btfx::error);
  CHECK_THROWS_AS(btfx::sim::photo_material(btfx::image<float>(4, 4, 2)), btfx::error);
  auto nan = photo_stripes(4, 4);
  nan(1, 1, 1) = std::numeric_limits<float>::quiet_NaN();
  CHECK_THROWS_AS(btfx::sim::photo_material(nan), btfx::error);
  btfx::sim::photo_params bad;
  bad.texels_per_pixel = 0;
  CHECK_THROWS_AS(btfx::sim::photo_material(photo_stripes(4, 4), bad), btfx::error);
}

TEST_CASE("a gimp-data photograph simulates and extrapolates better than a random copy", "[sim][photo]") {
  const std::string path = "/usr/share/gimp/2.0/patterns/Stone/cracked.pat";
  if (!std::filesystem::exists(path)) {
    WARN("gimp-data is not installed (scripts/install-deps installs it): skipped");
    return;
  }
  btfx::sim::ground_truth_params gp;
  gp.size = 64;
  gp.sample_size = 32;
  gp.compression.components = 8;
  gp.compression.block_columns = 512;
  btfx::sim::photo_params pp;
  pp.texels_per_pixel = 0.5;  // 144 px → a 72-texel period, beyond the 32² cut-out
  const auto g = btfx::sim::simulate_ground_truth(btfx::sim::photo_material(btfx::read_image(path), pp), gp);
  btfx::pixel_extrapolator<> ex;
  const double eq6 = btfx::relative_error(g.reference, ex.run(g.sample, g.scans).btf).percent;
  const auto b = btfx::copy_bounds(g.reference, g.sample);
  CHECK(std::isfinite(eq6));
  CHECK(b.oracle_percent < eq6);
  CHECK(eq6 < 0.8 * b.random_percent);
}
