// Registration of four differently lit, misplaced scans of relief (Sec. 3.2.1), and dpi → texel resampling.
#include <btfx/device/four_orientation_scan.hpp>
#include <btfx/device/simulated_colour_checker.hpp>
#include <btfx/device/simulated_scanner.hpp>
#include <btfx/features/feature_figures.hpp>
#include <btfx/features/registration.hpp>
#include <btfx/sim/cobblestones.hpp>
#include <btfx/sim/leather.hpp>
#include <btfx/sim/woven_cloth.hpp>

#include <catch2/catch.hpp>

#include "../test_support.hpp"
#include "true_placement.hpp"

#include <cstdio>
#include <limits>

using btfx::index_t;

namespace {
// Where reference pixel q of scan 0 lies in scan o, from the scanner's placements.
Eigen::Vector2d expected(const btfx::sample_placement& p0, const btfx::sample_placement& po, const Eigen::Vector2d& q,
                         const Eigen::Vector2d& centre, double pitch_mm) {
  return btfx_test::expected_position(p0, po, q, centre, pitch_mm);
}

// Leather's relief under a uniform grey albedo: no hue to register on.
struct grey_leather {
  btfx::sim::leather base;
  using effects = btfx::sim::leather::effects;
  static std::string name() { return "grey_leather"; }
  btfx::sim::effect_params effect_settings() const noexcept { return base.effect_settings(); }
  btfx::sim::surface_point at(double x, double y) const noexcept {
    btfx::sim::surface_point p = base.at(x, y);
    p.albedo = Eigen::Array3d::Constant(0.3);
    return p;
  }
};

// Neither hue nor relief: a uniformly grey, flat sheet.
struct flat_sheet {
  using effects = btfx::sim::leather::effects;
  static std::string name() { return "flat_sheet"; }
  btfx::sim::effect_params effect_settings() const noexcept { return {}; }
  btfx::sim::surface_point at(double, double) const noexcept {
    btfx::sim::surface_point p;
    p.albedo = Eigen::Array3d::Constant(0.3);
    p.specular = 0.04;
    return p;
  }
};

/// Four misplaced (unless `misplaced` is false), noisy 1200 dpi scans of `scene` and where the scanner placed them;
/// `Extra` effects on top. With `width_fraction` < 1 the scan area is that fraction of the sample's square wide,
/// centred: a portrait glass, whose 90° and 270° scans are landscape in the sample frame.
template <class Scene, class... Extra>
btfx::image_set placed_scans(const Scene& scene, std::uint64_t seed, index_t texels,
                             std::array<btfx::sample_placement, 4>& placed, bool misplaced = true,
                             double misplacement_scale = 1, double width_fraction = 1) {
  btfx::simulated_scanner_params sp;
  sp.size = texels;
  sp.seed = seed;
  btfx::simulated_scanner<Scene, btfx::misplacement, btfx::illumination_falloff, btfx::sensor_noise, Extra...> scanner(
      scene, sp);
  auto& m = scanner.template effect_params<btfx::misplacement>();
  if (!misplaced) m = {0, 0};
  m.rotation_sigma_deg *= misplacement_scale, m.shift_sigma_mm *= misplacement_scale;
  btfx::scan_request req;
  req.dpi = 1200;
  if (width_fraction < 1) {
    const double side = scanner.sample_mm();
    req.x_mm = 0.5 * (1 - width_fraction) * side, req.width_mm = width_fraction * side, req.height_mm = side;
  }
  btfx::image_set raw;
  for (size_t o = 0; o < 4; ++o) {
    scanner.place(btfx::scan_orientations_deg[o]);
    placed[o] = scanner.placement();
    raw[o] = scanner.acquire(req);
  }
  return raw;
}

/// The largest distance (scan pixels) between where `r` and the placements put nine pixels of scan 0 in scan o.
double worst_error(const btfx::registration_result& r, const std::array<btfx::sample_placement, 4>& placed,
                   const btfx::image<float>& first, size_t o) {
  const double pitch = 25.4 / 1200;
  const Eigen::Vector2d c(0.5 * double(first.width() - 1), 0.5 * double(first.height() - 1));
  double worst = 0;
  for (double fx : {0.2, 0.5, 0.8})
    for (double fy : {0.2, 0.5, 0.8}) {
      const Eigen::Vector2d q(fx * double(first.width()), fy * double(first.height()));
      worst = std::max(worst, (r.transforms[o].apply(q, c) - expected(placed[0], placed[o], q, c, pitch)).norm());
    }
  return worst;
}

template <class Scene>
void check_registration(const Scene& scene, std::uint64_t seed) {
  std::array<btfx::sample_placement, 4> placed;
  const btfx::image_set raw = placed_scans(scene, seed, 48, placed);
  btfx::registration_params three_threads;
  three_threads.threads = 3;
  const auto r = btfx::register_scans(raw, 1200, 300, three_threads);
  for (size_t o = 1; o < 4; ++o) {
    const double worst = worst_error(r, placed, raw[0], o);
    INFO(Scene::name() << " scan " << o * 90 << "°: rotation " << r.transforms[o].rotation_deg << "°, shift ("
                       << r.transforms[o].dx << ", " << r.transforms[o].dy << ") px, NCC " << r.correlation[o]
                       << ", worst error " << worst << " px");
    // Measured: 0.05 px on ideal scans; 0.2–1.0 px with misplacement and noise (docs/calibration.md): within a
    // quarter of a texel at 300 dpi, the grid the features are matched on.
    CHECK(worst <= 0.3 * r.factor);
    CHECK(r.correlation[o] > 0.5);
  }
  // The Gauss–Newton sums are added in row order: the thread count does not change a bit.
  btfx::registration_params one_thread;
  one_thread.threads = 1;
  const auto r1 = btfx::register_scans(raw, 1200, 300, one_thread);
  for (size_t o = 1; o < 4; ++o) {
    CHECK(r1.transforms[o].rotation_deg == r.transforms[o].rotation_deg);
    CHECK(r1.transforms[o].dx == r.transforms[o].dx);
    CHECK(r1.transforms[o].dy == r.transforms[o].dy);
  }
  // Cropped to the common area, at the texel pitch.
  CHECK(r.factor == 4);
  CHECK(r.images[0].width() <= 48);
  CHECK(r.images[0].width() >= 36);
  CHECK(r.images[0].width() + r.crop_x <= 48);
  for (const auto& im : r.images) CHECK(im.all_finite());
}
/// The four turns of one scanner at 1200 dpi, placed as it places them.
template <class Scanner>
btfx::image_set scans_at_1200_dpi(Scanner& a) {
  btfx::scan_request req;
  req.dpi = 1200;
  btfx::image_set raw;
  for (size_t o = 0; o < 4; ++o) {
    a.place(btfx::scan_orientations_deg[o]);
    raw[o] = a.acquire(req);
  }
  return raw;
}

}  // namespace

TEST_CASE("registration recovers the misplacement of relief scans lit from four sides within 0.3 texel",
          "[features][registration]") {
  SECTION("leather") { check_registration(btfx::sim::leather{}, 7u); }
  SECTION("cobblestones") { check_registration(btfx::sim::cobblestones{}, 3u); }
}

// The weave repeats every 32 scan pixels, less than the 38 px the search spans: shifted by one period the threads
// match about as well (coarse NCC within 0.01 of the true shift's, often above it), so the search takes the
// smallest shift among near-equal peaks. Without that (peak_tolerance = 0) scans lock one period off.
TEST_CASE("scans of a portrait glass register on the square all four share, also estimated on halved scans",
          "[features][registration]") {
  std::array<btfx::sample_placement, 4> placed;
  const btfx::image_set raw = placed_scans(btfx::sim::leather{}, 4, 64, placed, true, 1, 0.75);
  REQUIRE((raw[0].width() == 192 && raw[0].height() == 256));  // portrait on the glass
  const double pitch = 25.4 / 1200;
  // Where pixel q of the cut scan 0 lies in the uncut scan o, from the placements (each scan about its own centre).
  auto worst = [&](const btfx::registration_result& r, size_t o) {
    double w = 0;
    const btfx::image<float> s0 = btfx::to_sample_frame(raw[0], 0), so = btfx::to_sample_frame(raw[o], double(o) * 90);
    const Eigen::Vector2d c0(0.5 * double(s0.width() - 1), 0.5 * double(s0.height() - 1)),
        co(0.5 * double(so.width() - 1), 0.5 * double(so.height() - 1)),
        cc(0.5 * double(r.cut_width - 1), 0.5 * double(r.cut_height - 1));
    for (double fx : {0.1, 0.5, 0.9})
      for (double fy : {0.1, 0.5, 0.9}) {
        const Eigen::Vector2d q(fx * double(r.cut_width), fy * double(r.cut_height));
        const Eigen::Vector2d full0 = q + Eigen::Vector2d(double(r.cut_x[0]), double(r.cut_y[0]));
        const Eigen::Vector2d truth = co + (expected(placed[0], placed[o], full0, c0, pitch) - c0);
        const Eigen::Vector2d found =
            Eigen::Vector2d(double(r.cut_x[o]), double(r.cut_y[o])) + r.transforms[o].apply(q, cc);
        w = std::max(w, (found - truth).norm());
      }
    return w;
  };
  const auto r = btfx::register_scans(raw, 1200, 300);
  CHECK((r.cut_width == 192 && r.cut_height == 192));
  // In the sample frame the 0° and 180° scans are landscape (the lamp's side is up), the others portrait.
  CHECK((r.cut_x[0] == 32 && r.cut_y[0] == 0 && r.cut_x[1] == 0 && r.cut_y[1] == 32 && r.cut_x[2] == 32));
  CHECK(r.halvings == 0);
  CHECK(r.images[0].width() <= 48);
  CHECK(r.images[0].width() >= 36);
  btfx::registration_params small;
  small.coarse_size = 16, small.max_pixels = 192 * 192 / 4;  // one halving: estimated at 600 dpi
  const auto h = btfx::register_scans(raw, 1200, 300, small);
  CHECK(h.halvings == 1);
  for (size_t o = 1; o < 4; ++o) {
    INFO("scan " << o * 90 << "°: worst error " << worst(r, o) << " px, estimated on halved scans " << worst(h, o)
                 << " px");
    CHECK(worst(r, o) <= 0.15 * r.factor);  // measured 0.07–0.26 px, 0.17–0.43 px halved (seed 4)
    CHECK(worst(h, o) <= 0.15 * r.factor);
  }
  // resample_registered takes the uncut scans and resamples them as the registration did; only where the
  // low-pass reaches across the cut (2 texels) do the pixels beyond it enter.
  for (size_t o = 0; o < 4; ++o) {
    const btfx::image<float> again =
        btfx::resample_registered(btfx::to_sample_frame(raw[o], btfx::scan_orientations_deg[o]), o, r);
    REQUIRE((again.width() == r.images[o].width() && again.height() == r.images[o].height()));
    float differs = 0;
    for (index_t y = 2; y + 2 < again.height(); ++y)
      for (index_t x = 2; x + 2 < again.width(); ++x)
        for (index_t c = 0; c < 3; ++c) differs = std::max(differs, std::abs(again(x, y, c) - r.images[o](x, y, c)));
    CHECK(differs == 0.0f);
  }
}

TEST_CASE("a periodic weave registers at the smallest of its equally good shifts", "[features][registration]") {
  std::array<btfx::sample_placement, 4> placed;
  const btfx::image_set raw = placed_scans(btfx::sim::woven_cloth{}, 1, 64, placed);
  const auto r = btfx::register_scans(raw, 1200, 300);
  btfx::registration_params greedy;
  greedy.peak_tolerance = 0;
  const auto locked = btfx::register_scans(raw, 1200, 300, greedy);
  double worst_locked = 0;
  for (size_t o = 1; o < 4; ++o) {
    const double worst = worst_error(r, placed, raw[0], o);
    CAPTURE(o, worst, r.transforms[o].dx, r.transforms[o].dy);
    // Cloth's hue moves with the light by up to 1.2 px (docs/calibration.md#periodic): half a texel.
    CHECK(worst <= 0.5 * r.factor);
    worst_locked = std::max(worst_locked, worst_error(locked, placed, raw[0], o));
  }
  CHECK(worst_locked > 20);  // one period is 32 px
}

// A user who placed the sample carefully (a third of the default misplacement) bounds the search to what the
// placement allows (`btfx extrapolate --max-shift MM`): within half a period of the truth even the search that
// takes the best peak (peak_tolerance = 0) cannot lock a period off.
TEST_CASE("a carefully placed weave registers with a bounded search", "[features][registration]") {
  std::array<btfx::sample_placement, 4> placed;
  const btfx::image_set raw = placed_scans(btfx::sim::woven_cloth{}, 1, 64, placed, true, 1.0 / 3);
  btfx::registration_params greedy;
  greedy.peak_tolerance = 0;
  const auto free = btfx::register_scans(raw, 1200, 300, greedy);
  btfx::registration_params careful = greedy;
  careful.max_shift = 8.0 / double(std::min(raw[0].width(), raw[0].height()));  // 8 px: a quarter period
  const auto bounded = btfx::register_scans(raw, 1200, 300, careful);
  double worst_free = 0;
  for (size_t o = 1; o < 4; ++o) {
    CAPTURE(o, worst_error(free, placed, raw[0], o), bounded.transforms[o].dx, bounded.transforms[o].dy);
    CHECK(worst_error(bounded, placed, raw[0], o) <= 0.5 * bounded.factor);
    worst_free = std::max(worst_free, worst_error(free, placed, raw[0], o));
  }
  CHECK(worst_free > 20);  // measured 46 px: unbounded, the best peak is a period or more off
}

// Relief under one grey albedo has no hue: the hue pass finds nothing (NCC ~0.05), and the same-light pass
// (docs/calibration.md#same-light) registers it from a luminance start, which alone is biased by 2.2–2.4 px ·
// (l_φ − l_0°). Measured (48 texels at 1200 dpi, noise and falloff on, seeds 1–3): without misplacement
// 0.05–0.09 px (the residual bias: ≤ 0.023 texel), with every scan misplaced 0.02–0.09 px.
TEST_CASE("a uniformly grey material registers on the same-light cue", "[features][registration]") {
  const std::uint64_t seed = GENERATE(1u, 2u);
  const bool misplaced = GENERATE(false, true);
  std::array<btfx::sample_placement, 4> placed;
  const btfx::image_set raw = placed_scans(grey_leather{}, seed, 48, placed, misplaced);
  const auto r = btfx::register_scans(raw, 1200, 300);
  for (size_t o = 1; o < 4; ++o) {
    const double worst = worst_error(r, placed, raw[0], o);
    CAPTURE(seed, misplaced, o, worst, r.transforms[o].dx, r.transforms[o].dy, r.transforms[o].rotation_deg,
            r.correlation[o]);
    CHECK_FALSE(r.hue[o]);
    CHECK(worst <= (misplaced ? 0.15 : 0.1) * r.factor);  // the targets: 0.15 texel, a bias of 0.1 texel
    CHECK(r.correlation[o] > 0.9);
  }
  // Hue alone refuses it with the clear message.
  btfx::registration_params hue_only;
  hue_only.same_light = btfx::registration_params::same_light_use::never;
  CHECK_THROWS_WITH(btfx::register_scans(raw, 1200, 300, hue_only),
                    Catch::Contains("hue correlation") && Catch::Contains("do not overlap"));
}

// The realistic scanner's defocus spot (radius 1.5 + 0.7 mm on a 5.4 mm sample) blurs most pixels in one of the four
// scans, and a blurred scan is not its sharp prediction under its light. Blurring the other scans there to the
// spot's blur restores the same-light relation (docs/calibration.md#same-light, "Defocus equalisation").
TEST_CASE("the same-light pass equalises a defocus spot", "[features][registration]") {
  const std::uint64_t seed = GENERATE(1u, 2u);
  std::array<btfx::sample_placement, 4> placed;
  const btfx::image_set raw = placed_scans<grey_leather, btfx::defocus>(grey_leather{}, seed, 64, placed);
  const auto r = btfx::register_scans(raw, 1200, 300);
  CAPTURE(seed, r.defocus_sigma_px);
  CHECK(r.same_light);
  // The spot's σ is 0.12 mm, 5.7 px; the mix of sharp and blurred at its rim asks for a little more.
  CHECK(r.defocus_sigma_px >= 4);
  CHECK(r.defocus_sigma_px <= 10);
  btfx::registration_params unequalised;
  unequalised.equalise_defocus = false;
  double worst_off = 0;
  try {
    const auto u = btfx::register_scans(raw, 1200, 300, unequalised);
    for (size_t o = 1; o < 4; ++o) worst_off = std::max(worst_off, worst_error(u, placed, raw[0], o));
  } catch (const btfx::error&) {
    worst_off = std::numeric_limits<double>::infinity();  // refused: the correlation fell below 0.25
  }
  double worst = 0;
  for (size_t o = 1; o < 4; ++o) {
    worst = std::max(worst, worst_error(r, placed, raw[0], o));
    CAPTURE(o, worst, worst_off, r.correlation[o]);
    CHECK(worst <= 0.15 * r.factor);
    CHECK(r.correlation[o] > 0.5);
  }
  std::printf("defocus equalisation, seed %llu: sigma %.1f px, worst %.2f px, without %.2f px\n",
              (unsigned long long)seed, r.defocus_sigma_px, worst, worst_off);
  CHECK(worst_off > 1.5 * worst);
  // Without a spot the pass leaves the features as they are.
  const btfx::image_set sharp = placed_scans(grey_leather{}, seed, 64, placed);
  CHECK(btfx::register_scans(sharp, 1200, 300).defocus_sigma_px == 0);
}

// --debug-dir's registration picture: on registered scans the same-light residual is small; one scan a texel off
// leaves the relief in it.
TEST_CASE("the registration figure shows the same-light residual of the registered scans", "[features][registration]") {
  std::array<btfx::sample_placement, 4> placed;
  const btfx::image_set raw = placed_scans(grey_leather{}, 1, 48, placed);
  const auto r = btfx::register_scans(raw, 1200, 300);
  const index_t w = r.images[0].width(), h = r.images[0].height();
  const btfx::image<float> fig = btfx::registration_figure(r.images);
  const index_t m = (128 + std::min(w, h) - 1) / std::min(w, h);
  CHECK(fig.width() == 4 * m * w + 3 * 4);
  CHECK(fig.height() == 4 * m * h + 3 * 4);
  CHECK(fig.channels() == 3);
  CHECK(fig.all_finite());
  CHECK(fig.planes().minCoeff() >= 0);
  CHECK(fig.planes().maxCoeff() <= 1);
  auto mean_abs = [](const btfx::image<float>& img, index_t x0, index_t x1) {  // over columns [x0, x1)
    double sum = 0;
    for (index_t y = 1; y + 1 < img.height(); ++y)
      for (index_t x = x0; x < x1; ++x)
        for (index_t c = 0; c < img.channels(); ++c) sum += std::abs(double(img(x, y, c)));
    return sum / double((img.height() - 2) * (x1 - x0) * img.channels());
  };
  btfx::image_set shifted = r.images;  // the 180° scan one texel to the left
  for (index_t y = 0; y < h; ++y)
    for (index_t x = 0; x + 1 < w; ++x)
      for (index_t c = 0; c < 3; ++c) shifted[2](x, y, c) = r.images[2](x + 1, y, c);
  for (size_t o = 0; o < 4; ++o) {
    const double good = mean_abs(btfx::same_light_residual(r.images, o), 1, w - 2),
                 bad = mean_abs(btfx::same_light_residual(shifted, o), 1, w - 2),
                 signal = mean_abs(r.images[o], 1, w - 2);
    CAPTURE(o, good, bad, signal);
    CHECK(good < 0.05 * signal);  // measured 0.015 of it (seed 1)
    CHECK(bad > 5 * good);        // measured 15×
  }
}

// Neither hue nor relief: nothing to register on, refused rather than registered anywhere.
TEST_CASE("a flat uniform sheet is refused as not matching", "[features][registration][hard]") {
  btfx::simulated_scanner_params sp;
  sp.size = 48;
  btfx::simulated_scanner<flat_sheet, btfx::illumination_falloff, btfx::sensor_noise> a(flat_sheet{}, sp);
  btfx::image_set raw = scans_at_1200_dpi(a);
  CHECK_THROWS_WITH(btfx::register_scans(raw, 1200, 300),
                    Catch::Contains("same-light correlation") && Catch::Contains("do not overlap"));
}

TEST_CASE("registration refuses scans that do not show the same area", "[features][registration][hard]") {
  btfx::simulated_scanner_params sp;
  sp.size = 48;
  btfx::simulated_scanner<btfx::sim::leather> a(btfx::sim::leather{}, sp);
  btfx::image_set raw = scans_at_1200_dpi(a);
  SECTION("another material in one of the scans") {
    btfx::simulated_scanner<btfx::sim::cobblestones> b(btfx::sim::cobblestones{}, sp);
    btfx::scan_request req;
    req.dpi = 1200;
    b.place(90);
    raw[1] = b.acquire(req);
    CHECK_THROWS_WITH(btfx::register_scans(raw, 1200, 300), Catch::Contains("do not overlap"));
  }
  SECTION("scans in the wrong order are named") {
    std::swap(raw[1], raw[3]);
    CHECK_THROWS_WITH(btfx::register_scans(raw, 1200, 300),
                      Catch::Contains("scan 90° matches scan 0° when turned as the 270° scan") &&
                          Catch::Contains("not in the order 0°, 90°, 180°, 270°"));
  }
  SECTION("a chart's scan among the material's is named") {
    btfx::sim::colour_checker_params cp;
    cp.patch_px = 18;  // 184 × 140 px with its margin, placed on 192² px of lid
    const btfx::image<float> chart = btfx::sim::colour_checker_scan(cp);
    btfx::image<float> scan(raw[0].width(), raw[0].height(), 3);
    const index_t ox = (scan.width() - chart.width()) / 2, oy = (scan.height() - chart.height()) / 2;
    for (index_t c = 0; c < 3; ++c)
      for (index_t y = 0; y < scan.height(); ++y)
        for (index_t x = 0; x < scan.width(); ++x)
          scan(x, y, c) = chart(std::clamp<index_t>(x - ox, 0, chart.width() - 1),
                                std::clamp<index_t>(y - oy, 0, chart.height() - 1), c);
    CHECK(btfx::colour_checker_likeness(scan) > 0.95);
    CHECK(btfx::colour_checker_likeness(raw[0]) < 0.5);  // a material's "patches" rank as noise
    btfx::image_set other_size = raw;                    // scanned on its own, as a smaller area
    other_size[3] = chart;
    CHECK_THROWS_WITH(btfx::register_scans(other_size, 1200, 300),
                      Catch::Contains("scan 270° is a scan of a ColorChecker chart"));
    for (size_t k : {size_t(0), size_t(2)}) {
      btfx::image_set mixed = raw;
      mixed[k] = k == 0 ? scan : btfx::to_sample_frame(scan, 0);  // either way up on the glass
      CHECK_THROWS_WITH(btfx::register_scans(mixed, 1200, 300),
                        Catch::Contains("scan " + std::to_string(k * 90) + "° is a scan of a ColorChecker chart") &&
                            Catch::Contains("calibrate with it"));
    }
  }
  SECTION("scans of different sizes") {
    raw[2] = btfx::image<float>(raw[0].width() - 4, raw[0].height(), 3, 0.5f);
    CHECK_THROWS_WITH(btfx::register_scans(raw, 1200, 300),
                      Catch::Contains("scan 180° is") && Catch::Contains("one area of the glass"));
  }
  SECTION("a flat scan has nothing to register on") {
    raw[3] = btfx::image<float>(raw[0].width(), raw[0].height(), 3, 0.5f);
    CHECK_THROWS_WITH(btfx::register_scans(raw, 1200, 300), Catch::Contains("do not overlap"));
  }
  SECTION("NaN pixels are named") {
    {
      btfx_test::fp_traps_off guard;
      raw[1](3, 4, 2) = std::numeric_limits<float>::quiet_NaN();
    }
    CHECK_THROWS_WITH(btfx::register_scans(raw, 1200, 300),
                      Catch::Contains("scan 90°: pixel (3, 4) channel 2 is not finite"));
  }
  SECTION("a chroma knee out of range") {
    btfx::registration_params p;
    p.chroma_knee = -0.1;
    CHECK_THROWS_WITH(btfx::register_scans(raw, 1200, 300, p), Catch::Contains("chroma knee -0.1"));
  }
  SECTION("texels finer than the scan") {
    CHECK_THROWS_WITH(btfx::register_scans(raw, 300, 1200), Catch::Contains("at least as fine"));
  }
  SECTION("without misplacement the transforms are the identity") {
    const auto r = btfx::register_scans(raw, 1200, 300);
    for (size_t o = 1; o < 4; ++o) {
      CHECK(std::abs(r.transforms[o].dx) < 0.1);
      CHECK(std::abs(r.transforms[o].dy) < 0.1);
      CHECK(std::abs(r.transforms[o].rotation_deg) < 0.03);
    }
    CHECK(r.images[0].width() >= 46);  // a texel at most lost to the 0.05 px residual
  }
}

TEST_CASE("resampling to the texel pitch low-passes and keeps constants", "[features][registration]") {
  // A constant stays constant; a pattern at the input's Nyquist frequency is removed, a slow ramp kept.
  btfx::image<float> img(64, 32, 1);
  for (index_t y = 0; y < 32; ++y)
    for (index_t x = 0; x < 64; ++x) img(x, y, 0) = float(0.5 + 0.25 * ((x + y) % 2 ? 1 : -1) + 0.002 * double(x));
  const auto r = btfx::resample(img, 1200, 300);
  REQUIRE(r.width() == 16);
  REQUIRE(r.height() == 8);
  for (index_t y = 1; y < 7; ++y)
    for (index_t x = 1; x < 15; ++x)
      CHECK(r(x, y, 0) == Approx(0.5 + 0.002 * ((double(x) + 0.5) * 4 - 0.5)).margin(2e-3));
  const btfx::image<float> flat(10, 10, 3, 0.3f);
  const auto f = btfx::resample(flat, 600, 200);
  CHECK(f.width() == 3);
  CHECK((f.planes().array() - 0.3f).abs().maxCoeff() < 1e-6f);
  CHECK_THROWS_AS(btfx::resample(flat, 0, 300), btfx::error);
}
