// End to end across devices (Sec. 4.2): raw scans with gamma, noise, falloff, misplacement and defocus →
// calibrate (ColorChecker) → register → repair the out-of-focus spot → extrapolate, against the ground-truth
// setting (scans taken straight from the BTF) and random assignment, on the same texels. Both simulated devices
// integrate the surface over the footprint of core/resample.hpp (sim/footprint.hpp): the dome at 4× per
// texel, the scanner at 1200 dpi, so a texel and a resampled scan pixel see the same surface.
#include <btfx/btfx.hpp>
#include <btfx/extrap/defocus_repair.hpp>

#include <catch2/catch.hpp>

#include <array>
#include <cstdio>
#include <map>

using btfx::index_t;

namespace {
using eq5 = btfx::features<btfx::surface_descriptor, btfx::colour>;

btfx::image<float> crop(const btfx::image<float>& im, index_t x0, index_t y0, index_t w, index_t h) {
  btfx::image<float> out(w, h, im.channels());
  for (index_t y = 0; y < h; ++y)
    for (index_t x = 0; x < w; ++x)
      for (index_t c = 0; c < im.channels(); ++c) out(x, y, c) = im(x0 + x, y0 + y, c);
  return out;
}


struct cross_device_errors {
  double cross = 0, unrepaired = 0, truth = 0, random = 0;
  // With the surface descriptor (w_s = 1): its L̃ from the texels, from the scans before downsampling, and the
  // ground-truth setting's.
  double descriptor = 0, fine_descriptor = 0, descriptor_truth = 0;
  index_t width = 0;
  std::array<index_t, 4> blurred{};
};

struct scene_setup {
  btfx::sim::leather scene;
  btfx::sim::ground_truth_params gp;
  btfx::sim::ground_truth<float> truth;
};

// One ground truth per seed for every case (the supersampled dome is the slow part: ~2.5 CPU-s).
const scene_setup& setup(std::uint64_t seed) {
  static std::map<std::uint64_t, scene_setup> cache;
  auto it = cache.find(seed);
  if (it != cache.end()) return it->second;
  scene_setup& r = cache[seed];
  {
    r.scene.seed = seed;
    r.gp.size = 64;
    r.gp.sample_size = 24;
    r.gp.sample_x = r.gp.sample_y = 20;
    r.gp.compression.components = 8;
    r.gp.supersampling = 4;
    r.truth = btfx::sim::simulate_ground_truth(r.scene, r.gp);
  }
  return r;
}

cross_device_errors run_cross_device(double scan_dpi, std::uint64_t seed = 1) {
  const scene_setup& S = setup(seed);
  const auto& scene = S.scene;
  const auto& gp = S.gp;
  const auto& truth = S.truth;

  // The scanner: Table 1b response, noise, falloff, defocus, 16 bits; every turn misplaced but the first,
  // which defines the output frame (placed exactly, so the result can be compared texel by texel).
  btfx::simulated_scanner_params sp;
  sp.size = gp.size;
  sp.seed = seed;
  sp.render_dpi = 1200;  // the footprint of the dome's 4× supersampling at 300 dpi
  btfx::simulated_scanner<btfx::sim::leather, btfx::illumination_falloff, btfx::defocus, btfx::sensor_noise,
                          btfx::colour_response, btfx::quantisation>
      first(scene, sp);
  btfx::realistic_scanner<btfx::sim::leather> others(scene, sp);
  btfx::scan_request req;
  req.dpi = scan_dpi;
  btfx::image_set raw;
  first.place(0);
  raw[0] = first.acquire(req);
  for (size_t o = 1; o < 4; ++o) {
    others.place(btfx::scan_orientations_deg[o]);
    raw[o] = others.acquire(req);
  }

  // The chart at 120 px per patch (a ColorChecker Classic patch is ~40 mm, 470 px at 300 dpi): its noise
  // averages out to offsets within ~3e-4, where the default 20 px chart leaves up to 2e-3 — and the hue the
  // registration matches on drifts with brightness by that error (docs/calibration.md#cross-device).
  btfx::sim::colour_checker_params chart;
  chart.patch_px = chart.margin_px = 120;
  chart.gap_px = 24;
  const auto cal = btfx::calibrate_colour(btfx::sim::colour_checker_scan(chart));
  for (auto& s : raw) cal.correction.apply(s);
  auto reg = btfx::register_scans(raw, req.dpi, sp.texel_dpi);
  const btfx::image_set unrepaired = reg.images;
  const auto sample_topviews = btfx::topview_images(truth.sample, btfx::find_topview(truth.sample.sampling()));
  const auto defocus = btfx::repair_defocus<btfx::kd_search>(reg.images, sample_topviews);
  btfx::image_set fine = reg.images;
  const auto f = btfx::histogram_alignment_factors(sample_topviews, fine);
  fine.lightness = btfx::fine_lightness(raw, reg, f);
  btfx::repair_lightness(fine, defocus, f);
  const index_t w = reg.images[0].width(), h = reg.images[0].height();

  // The reference and the ground-truth scans on the registered texels.
  btfx::match_result region;
  for (index_t y = 0; y < h; ++y)
    for (index_t x = 0; x < w; ++x) region.index.push_back(reg.crop_x + x + gp.size * (reg.crop_y + y));
  const auto reference = truth.reference.with_eigen_textures(
      btfx::copy_eigen_texture_rows<float>(truth.reference.eigen_textures(), region), w, h);
  btfx::image_set straight;
  for (size_t o = 0; o < 4; ++o) straight[o] = crop(truth.scans[o], reg.crop_x, reg.crop_y, w, h);

  const btfx::extrapolation_params p;  // R = 0, w_s = 0, w_c = 1: the paper's setting for Sec. 4.2
  cross_device_errors e;
  e.width = w;
  e.blurred = defocus.blurred;
  e.unrepaired = btfx::relative_error(reference, btfx::pixel_extrapolator<eq5>().run(truth.sample, unrepaired, p).btf).percent;
  e.cross = btfx::relative_error(reference, btfx::pixel_extrapolator<eq5>().run(truth.sample, reg.images, p).btf).percent;
  e.truth = btfx::relative_error(reference, btfx::pixel_extrapolator<eq5>().run(truth.sample, straight, p).btf).percent;
  e.random = btfx::relative_error(reference, btfx::pixel_extrapolator<eq5, btfx::random_search>(btfx::random_search(seed))
                                                 .run(truth.sample, reg.images, p)
                                                 .btf)
                 .percent;
  btfx::extrapolation_params pd;
  pd.features.w_s = 1;
  e.descriptor = btfx::relative_error(reference, btfx::pixel_extrapolator<eq5>().run(truth.sample, reg.images, pd).btf).percent;
  e.fine_descriptor = btfx::relative_error(reference, btfx::pixel_extrapolator<eq5>().run(truth.sample, fine, pd).btf).percent;
  e.descriptor_truth = btfx::relative_error(reference, btfx::pixel_extrapolator<eq5>().run(truth.sample, straight, pd).btf).percent;
  std::printf("  with w_s = 1: e = %.2f %%, L* before downsampling %.2f %%, ground truth %.2f %%\n", e.descriptor, e.fine_descriptor,
              e.descriptor_truth);
  std::printf("cross-device at %.0f dpi, seed %llu: %lldx%lld texels, e = %.2f %% (without defocus repair %.2f %%; ground truth %.2f %%, "
              "random %.2f %%)\n",
              scan_dpi, (unsigned long long)seed, (long long)w, (long long)h, e.cross, e.unrepaired, e.truth, e.random);
  return e;
}
}  // namespace

// Measured (docs/calibration.md#cross-device): at 1200 → 300 dpi e = 11.8 % against 10.4 % for the ground-truth
// setting (1.14×) and 68.8 % for random assignment (0.17×), without the defocus repair 19.2 %; seed 3 1.14×.
// Over seeds 1–8 1.12–1.23× (with perfect registration 1.12–1.14× on seeds 1–6). Before the weighted
// registration pass seed 3 gave 2.18× and seed 7 1.60×.
TEST_CASE("raw 1200 dpi scans → calibrate → register → extrapolate: ≤ 1.25× the ground-truth setting, ≤ 0.6× random",
          "[features][cross_device]") {
  // Seed 3 is the case where noisy hue in dark creases put the 180° scan's rotation off by 0.86° before the
  // weighted pass.
  const std::uint64_t seed = GENERATE(1u, 3u);
  const auto e = run_cross_device(1200, seed);
  CAPTURE(seed, e.cross, e.unrepaired, e.truth, e.random);
  CHECK(e.width >= 48);
  CHECK(e.cross <= 0.6 * e.random);
  CHECK(e.cross <= 1.25 * e.truth);  // the target of issue 6 (Sec. 4.2)
  // The defocus spot is in every scan and the repair is what meets the bound.
  for (index_t b : e.blurred) CHECK(b > 200);
  CHECK(e.unrepaired > 1.5 * e.truth);
  // The surface descriptor with L̃ from the 1200 dpi scans (as the paper did for its cloth, Sec. 4.2): the sample's
  // L̃ is that of its texels' mean colour, so on these scenes it matches no better than the texels' own L*.
  CAPTURE(e.descriptor, e.fine_descriptor, e.descriptor_truth);
  CHECK(e.fine_descriptor <= 1.25 * e.descriptor_truth);
  CHECK(e.fine_descriptor <= 1.1 * e.descriptor);
  CHECK(e.fine_descriptor != e.descriptor);  // the fine L̃ took effect
}

// At 300 dpi the registration warps on the texel grid itself (a sub-texel shift interpolates between texels,
// a low-pass the sample's texels do not have): e = 25.6 % against 10.4 % (2.47×; 2.35× with one registration
// pass), 14.6 % with misplacement alone.
TEST_CASE("raw 300 dpi scans → calibrate → register → extrapolate: ≤ 0.6× random assignment", "[features][cross_device]") {
  const auto e = run_cross_device(300);
  CAPTURE(e.cross, e.unrepaired, e.truth, e.random);
  CHECK(e.width >= 48);
  CHECK(e.cross <= 0.6 * e.random);
  CHECK(e.cross <= 2.6 * e.truth);  // regression guard at the measured 2.47×
}
