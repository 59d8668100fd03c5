// Out-of-focus spots in registered scans (extrap/defocus_repair.hpp): found where one scan has less detail than
// the others, and repaired from the sharp scans and the sample's topview images.
#include <btfx/btf/relative_error.hpp>
#include <btfx/btf/topview.hpp>
#include <btfx/device/simulated_scanner.hpp>
#include <btfx/extrap/defocus_repair.hpp>
#include <btfx/extrap/kd_search.hpp>
#include <btfx/extrap/pixel_extrapolator.hpp>
#include <btfx/sim/ground_truth.hpp>
#include <btfx/sim/leather.hpp>

#include <catch2/catch.hpp>

#include "../test_support.hpp"

#include <limits>

using btfx::index_t;

namespace {
struct scan_pair {
  btfx::image_set sharp, blurred;
};

// Leather scanned at the texel pitch, with and without a defocus spot, in the sample frame. The spot (radius
// 0.8 + 0.7 mm feather) lies 2.2 mm from the sample's centre, so its four turned copies do not overlap.
scan_pair scan_leather(const btfx::sim::leather& scene, index_t size) {
  btfx::simulated_scanner_params sp;
  sp.size = size;
  btfx::simulated_scanner<btfx::sim::leather> sharp(scene, sp);
  btfx::simulated_scanner<btfx::sim::leather, btfx::defocus> blurred(scene, sp);
  auto& d = blurred.effect_params<btfx::defocus>();
  d.centre_x_mm = 4.4;
  d.centre_y_mm = 1.3;
  d.radius_mm = 0.8;
  btfx::scan_request req;
  req.dpi = sp.texel_dpi;
  scan_pair s;
  for (size_t o = 0; o < 4; ++o) {
    sharp.place(btfx::scan_orientations_deg[o]);
    blurred.place(btfx::scan_orientations_deg[o]);
    s.sharp[o] = btfx::to_sample_frame(sharp.acquire(req), btfx::scan_orientations_deg[o]);
    s.blurred[o] = btfx::to_sample_frame(blurred.acquire(req), btfx::scan_orientations_deg[o]);
  }
  return s;
}

double luminance_change(const btfx::image<float>& a, const btfx::image<float>& b, index_t t) {
  const double la = double(a.planes().row(t).sum()), lb = double(b.planes().row(t).sum());
  return std::abs(la - lb) / std::max(lb, 1e-6);
}
}  // namespace

TEST_CASE("defocus detection finds the spot in each scan and nothing in sharp scans", "[features][defocus]") {
  btfx::sim::leather scene;
  const index_t n = 64;
  const auto s = scan_leather(scene, n);
  const auto none = btfx::detect_defocus(s.sharp);
  for (index_t b : none.blurred) CHECK(b == 0);

  const auto d = btfx::detect_defocus(s.blurred);
  for (size_t o = 0; o < 4; ++o) {
    // The reference: texels the blur changed by > 15 % (must be found), texels it changed at all, grown by the
    // detector's window (may be found).
    std::vector<char> strong(size_t(n * n), 0), touched(size_t(n * n), 0);
    for (index_t y = 0; y < n; ++y)
      for (index_t x = 0; x < n; ++x) {
        const index_t t = x + n * y;
        strong[size_t(t)] = luminance_change(s.blurred[o], s.sharp[o], t) > 0.15;
        for (index_t dy = -4; dy <= 4; ++dy)
          for (index_t dx = -4; dx <= 4; ++dx) {
            const index_t xx = std::clamp<index_t>(x + dx, 0, n - 1), yy = std::clamp<index_t>(y + dy, 0, n - 1);
            if (luminance_change(s.blurred[o], s.sharp[o], xx + n * yy) > 1e-5) touched[size_t(t)] = 1;
          }
      }
    index_t found = 0, strong_count = 0, strong_found = 0, outside = 0;
    for (index_t t = 0; t < n * n; ++t) {
      const bool hit = (d.mask[size_t(t)] >> o) & 1u;
      found += hit;
      strong_count += strong[size_t(t)];
      strong_found += hit && strong[size_t(t)];
      outside += hit && !touched[size_t(t)];
    }
    CAPTURE(o, found, strong_count, strong_found, outside);
    CHECK(found == d.blurred[o]);
    CHECK(strong_count > 30);
    CHECK(double(strong_found) >= 0.9 * double(strong_count));
    CHECK(double(outside) <= 0.05 * double(found));
  }
}

TEST_CASE("defocus repair restores the extrapolation error of sharp scans and leaves the rest", "[features][defocus]") {
  btfx::sim::leather scene;
  btfx::sim::ground_truth_params gp;
  gp.size = 64;
  gp.sample_size = 24;
  gp.sample_x = gp.sample_y = 20;
  gp.compression.components = 8;
  const auto truth = btfx::sim::simulate_ground_truth(scene, gp);
  const auto topviews = btfx::topview_images(truth.sample, truth.topview);
  auto s = scan_leather(scene, gp.size);
  const btfx::image_set before = s.blurred;
  const auto d = btfx::repair_defocus<btfx::kd_search>(s.blurred, topviews);
  for (size_t o = 0; o < 4; ++o) {
    CHECK(d.blurred[o] > 100);
    bool untouched = true;
    for (index_t t = 0; t < gp.size * gp.size; ++t)
      if (!d.mask[size_t(t)])
        untouched = untouched && (s.blurred[o].planes().row(t) - before[o].planes().row(t)).norm() == 0;
    CHECK(untouched);
    CHECK(s.blurred[o].all_finite());
  }
  using eq5 = btfx::features<btfx::surface_descriptor, btfx::colour>;
  auto error = [&](const btfx::image_set& scans) {
    return btfx::relative_error(truth.reference, btfx::pixel_extrapolator<eq5>().run(truth.sample, scans, {}).btf)
        .percent;
  };
  const double sharp = error(s.sharp), blurred = error(before), repaired = error(s.blurred);
  CAPTURE(sharp, blurred, repaired);
  CHECK(blurred > 1.2 * sharp);  // the spot matters
  CHECK(repaired < sharp + 0.25 * (blurred - sharp));
}

TEST_CASE("defocus detection refuses bad knobs and non-finite scans", "[features][defocus][hard]") {
  btfx::image_set s;
  for (auto& im : s) im = btfx::image<float>(8, 8, 3, 0.5f);
  const auto flat = btfx::detect_defocus(s);  // no detail anywhere: nothing is less sharp than the rest
  for (index_t b : flat.blurred) CHECK(b == 0);
  btfx::defocus_params p;
  p.threshold = 1.5;
  CHECK_THROWS_AS(btfx::detect_defocus(s, p), btfx::error);
  p = {};
  p.window_sigma = 0;
  CHECK_THROWS_AS(btfx::detect_defocus(s, p), btfx::error);
  {
    btfx_test::fp_traps_off guard;
    s[2](3, 3, 1) = std::numeric_limits<float>::quiet_NaN();
  }
  CHECK_THROWS_AS(btfx::detect_defocus(s), btfx::error);
}
