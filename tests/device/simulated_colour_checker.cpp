// The simulated ColorChecker scan: layout, Table 1a greys, the scanner's response.
#include <btfx/device/simulated_colour_checker.hpp>

#include <catch2/catch.hpp>

using btfx::index_t;

TEST_CASE("the simulated chart shows Table 1a's greys through the scanner's response", "[sim][calibration]") {
  btfx::sim::colour_checker_params p;
  p.noise = false;
  const auto img = btfx::sim::colour_checker_scan(p);
  CHECK(img.width() == btfx::sim::colour_checker_card_width(p) + 2 * p.margin_px);
  CHECK(img.height() == btfx::sim::colour_checker_card_height(p) + 2 * p.margin_px);
  // Patch (3, 0) is white, (3, 5) black: the centres of the bottom row.
  const index_t y = p.margin_px + p.gap_px + 3 * (p.patch_px + p.gap_px) + p.patch_px / 2;
  for (index_t col = 0; col < 6; ++col) {
    const index_t x = p.margin_px + p.gap_px + col * (p.patch_px + p.gap_px) + p.patch_px / 2;
    const double rho = btfx::colour_checker_grey_reflectance[size_t(5 - col)];
    for (index_t c = 0; c < 3; ++c)
      CHECK(img(x, y, c) == Approx(btfx::colour_response::encode(p.response, c, rho)).margin(1.0 / 65535));
  }
  // The lid and the card.
  CHECK(img(1, 1, 0) == Approx(btfx::colour_response::encode(p.response, 0, p.background)).margin(1.0 / 65535));
  CHECK(img(p.margin_px + 1, p.margin_px + 1, 2) ==
        Approx(btfx::colour_response::encode(p.response, 2, p.card)).margin(1.0 / 65535));
  // Colour patches are not grey: red (2, 2) has R > G.
  CHECK(btfx::colour_checker_patch(2, 2)[0] > 3 * btfx::colour_checker_patch(2, 2)[1]);
}

TEST_CASE("the simulated chart's noise follows the seed", "[sim][calibration]") {
  btfx::sim::colour_checker_params p;
  const auto a = btfx::sim::colour_checker_scan(p), b = btfx::sim::colour_checker_scan(p);
  CHECK(a.planes() == b.planes());
  p.seed = 2;
  const auto c = btfx::sim::colour_checker_scan(p);
  CHECK(a.planes() != c.planes());
  CHECK_THROWS_AS(btfx::sim::colour_checker_scan([] {
                    btfx::sim::colour_checker_params q;
                    q.patch_px = 1;
                    return q;
                  }()),
                  btfx::error);
}
