// The resampling footprint (core/resample.hpp): the weights `resample` applies are the low-pass followed by
// linear interpolation, and Keys' cubic interpolation registration warps with.
#include <btfx/core/random.hpp>
#include <btfx/core/resample.hpp>

#include <catch2/catch.hpp>

#include <cmath>

using btfx::index_t;

namespace {
btfx::image<float> random_image(index_t w, index_t h, std::uint64_t seed) {
  btfx::image<float> img(w, h, 2);
  for (index_t t = 0; t < img.texels(); ++t)
    for (index_t c = 0; c < 2; ++c) img.planes()(t, c) = float(btfx::uniform01(seed, std::uint64_t(2 * t + c)));
  return img;
}
}  // namespace

TEST_CASE("resample applies the low-pass followed by linear interpolation at the texel centres",
          "[features][resample]") {
  // Independent reference: the filter as an image (low_pass) sampled bilinearly at (i + ½) f − ½.
  for (const auto& [from, to] : {std::pair<double, double>{1200, 300}, {900, 300}, {600, 400}, {300, 300}}) {
    const auto img = random_image(37, 29, 5);
    const double f = from / to;
    const auto r = btfx::resample(img, from, to);
    const auto blurred = btfx::low_pass(img, f);
    REQUIRE(r.width() == index_t(std::floor(37 / f + 1e-9)));
    double worst = 0;
    for (index_t y = 0; y < r.height(); ++y)
      for (index_t x = 0; x < r.width(); ++x)
        for (index_t c = 0; c < 2; ++c)
          worst =
              std::max(worst, std::abs(double(r(x, y, c)) - btfx::detail::bilinear(blurred, (double(x) + 0.5) * f - 0.5,
                                                                                   (double(y) + 0.5) * f - 0.5, c)));
    CAPTURE(from, to);
    CHECK(worst < 2e-6);
  }
}

TEST_CASE("resampling weights are a partition of unity and refuse bad input", "[features][resample]") {
  for (double f : {1.0, 2.5, 4.0}) {
    const auto w = btfx::resampling_weights(40, index_t(40 / f), f);
    for (const auto& t : w) {
      double sum = 0;
      for (double v : t.weights) sum += v;
      CHECK(sum == Approx(1).margin(1e-12));
      CHECK(t.first >= 0);
      CHECK(t.first + index_t(t.weights.size()) <= 40);
    }
  }
  CHECK_THROWS_AS(btfx::resampling_weights(0, 1, 2), btfx::error);
  CHECK_THROWS_AS(btfx::resampling_weights(10, 5, -2), btfx::error);
}

TEST_CASE("cubic interpolation is exact at samples and for quadratics", "[features][resample]") {
  btfx::image<float> q(12, 10, 1);
  auto poly = [](double x, double y) {
    return 0.3 + 0.02 * x - 0.01 * y + 0.004 * x * x + 0.003 * x * y - 0.002 * y * y;
  };
  for (index_t y = 0; y < 10; ++y)
    for (index_t x = 0; x < 12; ++x) q(x, y, 0) = float(poly(double(x), double(y)));
  for (double x : {2.0, 3.25, 5.5, 7.9})
    for (double y : {2.0, 4.75, 6.1}) CHECK(btfx::detail::bicubic(q, x, y, 0) == Approx(poly(x, y)).margin(1e-6));
  // Half-way between samples, cubic interpolation keeps more contrast of a period-4 pattern than linear does.
  btfx::image<float> line(16, 1, 1);
  for (index_t x = 0; x < 16; ++x) line(x, 0, 0) = float(x % 4 < 2 ? 1 : 0);
  const double cubic = btfx::detail::bicubic(line, 6.5, 0, 0) - btfx::detail::bicubic(line, 4.5, 0, 0);
  const double linear = btfx::detail::bilinear(line, 6.5, 0, 0) - btfx::detail::bilinear(line, 4.5, 0, 0);
  CHECK(std::abs(cubic) > std::abs(linear));
}
