// Fig. 2 / Fig. 3-style pictures: sizes, bars where the values are, descriptors as grey.
#include <btfx/features/feature_figures.hpp>

#include <catch2/catch.hpp>

#include "../test_support.hpp"

#include <limits>

using btfx::index_t;

namespace {
btfx::image_set ramp_set(float scale) {
  btfx::image_set s;
  for (size_t o = 0; o < 4; ++o) {
    s[o] = btfx::image<float>(16, 8, 3);
    for (index_t y = 0; y < 8; ++y)
      for (index_t x = 0; x < 16; ++x)
        for (index_t c = 0; c < 3; ++c)
          s[o](x, y, c) = scale * (0.2f + 0.01f * float(x) + 0.02f * float(o == 0 ? x : y));
  }
  return s;
}
}  // namespace

TEST_CASE("histogram_figure draws three panels on one value axis", "[render][figures]") {
  const auto btf = ramp_set(1), before = ramp_set(0.5f), after = ramp_set(1);
  btfx::histogram_figure_params p;
  const auto fig = btfx::histogram_figure(btf, before, after, p);
  CHECK(fig.width() == 3 * p.bins * p.bin_width + 2 * 8);
  CHECK(fig.height() == p.height);
  CHECK(fig.all_finite());
  // The "before" scans are half as bright: their bars sit left of the BTF's, which the "after" bars match.
  auto first_bar = [&](index_t panel) {
    for (index_t x = 0; x < p.bins * p.bin_width; ++x)
      if (fig(panel * (p.bins * p.bin_width + 8) + x, p.height - 3, 1) < 0.5f) return x;
    return index_t(-1);
  };
  CHECK(first_bar(1) < first_bar(0));
  CHECK(first_bar(2) == first_bar(0));
  CHECK((fig.planes().array() >= 0).all());
  CHECK((fig.planes().array() <= 1).all());
}

TEST_CASE("histogram_figure skips non-finite values; descriptor_figure shows n as grey", "[render][figures][hard]") {
  auto s = ramp_set(1);
  {
    btfx_test::fp_traps_off guard;
    s[1](2, 2, 0) = std::numeric_limits<float>::quiet_NaN();
  }
  CHECK(btfx::histogram_figure(s, s, s).all_finite());
  const auto d = btfx::descriptor_figure(ramp_set(1));
  CHECK(d.width() == 3 * 16 + 2 * 4);
  CHECK(d.all_finite());
  // n₁ = L(0°) − L(180°) grows with x here (image 0° brightens along x): the n₁ panel gets lighter to the right.
  CHECK(d(16 + 4 + 15, 4, 0) > d(16 + 4 + 0, 4, 0));
  // A flat set gives n = 0: mid grey.
  btfx::image_set flat;
  for (auto& im : flat) im = btfx::image<float>(8, 8, 3, 0.3f);
  CHECK(btfx::descriptor_figure(flat)(8 + 4 + 3, 3, 0) == Approx(0.5f));
  CHECK_THROWS_AS(btfx::descriptor_figure(s), btfx::error);  // the NaN pixel is named
}
