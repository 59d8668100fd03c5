// End to end across devices (Sec. 4.2): raw scans with gamma, noise, falloff, misplacement and defocus →
// calibrate (ColorChecker) → register → repair the out-of-focus spot → extrapolate, against the ground-truth
// setting (scans taken straight from the BTF) and random assignment, on the same texels. Both simulated devices
// integrate the surface over the footprint of core/resample.hpp (sim/footprint.hpp): the dome at 4× per
// texel, the scanner at 1200 dpi, so a texel and a resampled scan pixel see the same surface.
#include <btfx/btfx.hpp>
#include <btfx/extrap/defocus_repair.hpp>
#include <btfx/io/gimp_pattern.hpp>
#include <btfx/sim/photo_material.hpp>

#include "true_placement.hpp"

#include <catch2/catch.hpp>

#include <algorithm>
#include <array>
#include <cstdio>
#include <fstream>
#include <map>
#include <memory>
#include <string>
#include <utility>
#include <vector>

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
  double registration_texels = 0;  // largest distance of a scan corner from its true place, texels
  index_t width = 0;
  std::array<index_t, 4> blurred{};
  std::array<bool, 4> hue{};
};

template <class Scene>
struct scene_setup {
  Scene scene;
  btfx::sim::ground_truth_params gp;
  btfx::sim::ground_truth<float> truth;
};

// One ground truth per material and seed for every case (the supersampled dome is the slow part: ~2.5 CPU-s).
template <class Scene>
const scene_setup<Scene>& setup(const Scene& base, const std::string& label, std::uint64_t seed) {
  static std::map<std::pair<std::string, std::uint64_t>, scene_setup<Scene>> cache;
  auto it = cache.find({label, seed});
  if (it != cache.end()) return it->second;
  scene_setup<Scene>& r = cache[{label, seed}];
  r.scene = base;
  r.scene.seed = seed;
  r.gp.size = 64;
  r.gp.sample_size = 24;
  r.gp.sample_x = r.gp.sample_y = 20;
  r.gp.compression.components = 8;
  r.gp.supersampling = 4;
  r.truth = btfx::sim::simulate_ground_truth(r.scene, r.gp);
  return r;
}

// The materials of issue 18: the built-in leather and woven cloth, and their low-chroma variants.
btfx::sim::leather grey_hide() {
  btfx::sim::leather l;
  l.chroma = 0.05;
  return l;
}
btfx::sim::woven_cloth greige_cloth() {
  btfx::sim::woven_cloth c;
  c.chroma = 0.1;
  return c;
}

template <class Scene>
cross_device_errors run_cross_device(const Scene& base, const std::string& label, double scan_dpi,
                                     std::uint64_t seed = 1, bool descriptors = false,
                                     const btfx::registration_params& rp = {}) {
  const scene_setup<Scene>& S = setup(base, label, seed);
  const auto& gp = S.gp;
  const auto& truth = S.truth;

  // The scanner: Table 1b response, noise, falloff, defocus, 16 bits; every turn misplaced, the first too.
  btfx::simulated_scanner_params sp;
  sp.size = gp.size;
  sp.seed = seed;
  sp.render_dpi = 1200;  // the footprint of the dome's 4× supersampling at 300 dpi
  btfx::realistic_scanner<Scene> scanner(S.scene, sp);
  btfx::scan_request req;
  req.dpi = scan_dpi;
  btfx::image_set raw;
  std::array<btfx::sample_placement, 4> placed;
  for (size_t o = 0; o < 4; ++o) {
    scanner.place(btfx::scan_orientations_deg[o]);
    placed[o] = scanner.placement();
    raw[o] = scanner.acquire(req);
  }

  // The chart at 120 px per patch (a ColorChecker Classic patch is ~40 mm, 470 px at 300 dpi): its noise
  // averages out to offsets within ~3e-4, where the default 20 px chart leaves up to 2e-3 — and the hue the
  // registration matches on drifts with brightness by that error (docs/calibration.md#cross-device).
  btfx::sim::colour_checker_params chart;
  chart.patch_px = chart.margin_px = 120;
  chart.gap_px = 24;
  const auto cal = btfx::calibrate_colour(btfx::sim::colour_checker_scan(chart));
  for (auto& s : raw) cal.correction.apply(s);
  const auto found = btfx::register_scans(raw, req.dpi, sp.texel_dpi, rp);

  // The output frame is the misplaced 0° scan's; the ground truth's is that of a scan placed exactly. Express the
  // registration in the ground truth's frame through the known placement of the 0° scan (A: exact → scan 0) and
  // resample there, so e compares the same texels; the registration error is scan o's corners against the truth.
  btfx::image_set s;
  for (size_t o = 0; o < 4; ++o) s[o] = btfx::to_sample_frame(raw[o], btfx::scan_orientations_deg[o]);
  const double pitch = 25.4 / req.dpi, f = found.factor;
  const Eigen::Vector2d c(0.5 * double(s[0].width() - 1), 0.5 * double(s[0].height() - 1));
  cross_device_errors e;
  e.hue = found.hue;
  for (size_t o = 1; o < 4; ++o)
    for (double x : {0.0, double(s[0].width() - 1)})
      for (double y : {0.0, double(s[0].height() - 1)}) {
        const Eigen::Vector2d q(x, y);
        e.registration_texels = std::max(
            e.registration_texels,
            (found.transforms[o].apply(q, c) - btfx_test::expected_position(placed[0], placed[o], q, c, pitch)).norm() /
                f);
      }
  btfx::registration_result reg = found;
  const btfx::rigid_transform to_scan0 = btfx_test::true_transform(placed[0], c, pitch);
  for (size_t o = 0; o < 4; ++o) reg.transforms[o] = btfx_test::compose(found.transforms[o], to_scan0);
  auto inside = [&](index_t m) {  // texels [m, size − m) land inside every scan
    for (size_t o = 0; o < 4; ++o)
      for (index_t i : {m, gp.size - 1 - m})
        for (index_t j : {m, gp.size - 1 - m}) {
          const Eigen::Vector2d q =
              reg.transforms[o].apply({(double(i) + 0.5) * f - 0.5, (double(j) + 0.5) * f - 0.5}, c);
          if (q.x() < 0 || q.y() < 0 || q.x() > double(s[o].width() - 1) || q.y() > double(s[o].height() - 1))
            return false;
        }
    return true;
  };
  index_t m = 0;
  while (2 * m < gp.size && !inside(m)) ++m;
  reg.crop_x = reg.crop_y = m;
  reg.width = reg.height = gp.size - 2 * m;
  for (size_t o = 0; o < 4; ++o) reg.images[o] = btfx::resample_registered(s[o], o, reg);

  const btfx::image_set unrepaired = reg.images;
  const auto sample_topviews = btfx::topview_images(truth.sample, btfx::find_topview(truth.sample.sampling()));
  const auto defocus = btfx::repair_defocus<btfx::kd_search>(reg.images, sample_topviews);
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
  e.width = w;
  e.blurred = defocus.blurred;
  e.unrepaired =
      btfx::relative_error(reference, btfx::pixel_extrapolator<eq5>().run(truth.sample, unrepaired, p).btf).percent;
  e.cross =
      btfx::relative_error(reference, btfx::pixel_extrapolator<eq5>().run(truth.sample, reg.images, p).btf).percent;
  e.truth = btfx::relative_error(reference, btfx::pixel_extrapolator<eq5>().run(truth.sample, straight, p).btf).percent;
  e.random =
      btfx::relative_error(reference, btfx::pixel_extrapolator<eq5, btfx::random_search>(btfx::random_search(seed))
                                          .run(truth.sample, reg.images, p)
                                          .btf)
          .percent;
  if (descriptors) {
    btfx::image_set fine = reg.images;
    const auto fa = btfx::histogram_alignment_factors(sample_topviews, fine);
    fine.lightness = btfx::fine_lightness(raw, reg, fa);
    btfx::repair_lightness(fine, defocus, fa);
    btfx::extrapolation_params pd;
    pd.features.w_s = 1;
    e.descriptor =
        btfx::relative_error(reference, btfx::pixel_extrapolator<eq5>().run(truth.sample, reg.images, pd).btf).percent;
    e.fine_descriptor =
        btfx::relative_error(reference, btfx::pixel_extrapolator<eq5>().run(truth.sample, fine, pd).btf).percent;
    e.descriptor_truth =
        btfx::relative_error(reference, btfx::pixel_extrapolator<eq5>().run(truth.sample, straight, pd).btf).percent;
    std::printf("  with w_s = 1: e = %.2f %%, L* before downsampling %.2f %%, ground truth %.2f %%\n", e.descriptor,
                e.fine_descriptor, e.descriptor_truth);
  }
  std::printf(
      "cross-device %s at %.0f dpi, seed %llu: %lldx%lld texels, e = %.2f %% (without defocus repair %.2f %%; ground "
      "truth "
      "%.2f %%, random %.2f %%), ratio %.3f, registration error %.3f texel, hue %d%d%d\n",
      label.c_str(), scan_dpi, (unsigned long long)seed, (long long)w, (long long)h, e.cross, e.unrepaired, e.truth,
      e.random, e.cross / e.truth, e.registration_texels, int(e.hue[1]), int(e.hue[2]), int(e.hue[3]));
  return e;
}
}  // namespace

// Measured (docs/calibration.md#materials), every scan misplaced, the 0° one too: at 1200 → 300 dpi
// e = 12.0 % against 10.4 % for the ground-truth setting (1.16×) and 68.8 % for random assignment, without the
// defocus repair 19.6 %; seed 3 1.17×; seeds 1–6 1.14–1.17× (median 1.155×; with `same_light = always`
// 1.16–1.20×). With the 0° scan exact, seeds 1–8 gave 1.12–1.23×; before the weighted registration pass seed 3
// gave 2.18× and seed 7 1.60×.
TEST_CASE("raw 1200 dpi scans → calibrate → register → extrapolate: ≤ 1.25× the ground-truth setting, ≤ 0.6× random",
          "[features][cross_device]") {
  // Seed 3 is the case where noisy hue in dark creases put the 180° scan's rotation off by 0.86° before the
  // weighted pass.
  const std::uint64_t seed = GENERATE(1u, 3u);
  const auto e = run_cross_device(btfx::sim::leather{}, "leather", 1200, seed, true);
  CAPTURE(seed, e.cross, e.unrepaired, e.truth, e.random);
  CHECK(e.width >= 48);
  CHECK(e.cross <= 0.6 * e.random);
  CHECK(e.cross <= 1.25 * e.truth);      // the target of issues 6 and 18 (Sec. 4.2), every scan misplaced
  CHECK(e.registration_texels <= 0.15);  // issue 18: measured 0.08–0.13 on seeds 1–6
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

// Grey leather (chroma 0.05) has no hue to register on: the same-light pass registers it, with the defocus spot
// equalised (docs/calibration.md#materials). Seeds 1–6: 1.17–1.20× the ground-truth setting (median 1.185×),
// registration within 0.05–0.10 texel; before the equalisation 1.45–2.30×, 0.29–1.27 texel.
TEST_CASE("grey leather across devices: the same-light pass under a defocus spot, ≤ 1.25× the ground-truth setting",
          "[features][cross_device]") {
  const std::uint64_t seed = GENERATE(1u, 3u);
  const auto e = run_cross_device(grey_hide(), "grey leather", 1200, seed);
  CAPTURE(seed, e.cross, e.truth, e.registration_texels);
  for (size_t o = 1; o < 4; ++o) CHECK_FALSE(e.hue[o]);
  CHECK(e.cross <= 1.25 * e.truth);
  CHECK(e.registration_texels <= 0.15);
}

// At 300 dpi the registration warps on the texel grid itself (a sub-texel shift interpolates between texels,
// a low-pass the sample's texels do not have): e = 25.3 % against 10.4 % (2.44×; with `same_light = always`
// 18.7 %, 1.80×), 14.6 % with misplacement alone.
TEST_CASE("raw 300 dpi scans → calibrate → register → extrapolate: ≤ 0.6× random assignment",
          "[features][cross_device]") {
  const auto e = run_cross_device(btfx::sim::leather{}, "leather", 300);
  CAPTURE(e.cross, e.unrepaired, e.truth, e.random);
  CHECK(e.width >= 48);
  CHECK(e.cross <= 0.6 * e.random);
  CHECK(e.cross <= 2.6 * e.truth);  // regression guard at the measured 2.44× (2.47× with the 0° scan exact)
}

// The table of docs/calibration.md#materials (seeds 1–6, ~3 s each): ./btfx_tests "[.cross_device_table]"
TEST_CASE("cross-device table: leather, woven cloth, grey leather, greige cloth, seeds 1–6", "[.cross_device_table]") {
  auto table = [](const auto& scene, const char* label) {
    std::vector<double> ratios;
    for (std::uint64_t seed = 1; seed <= 6; ++seed) {
      const auto e = run_cross_device(scene, label, 1200, seed);
      ratios.push_back(e.cross / e.truth);
      CAPTURE(label, seed, e.cross, e.truth, e.registration_texels);
      CHECK(e.cross <= 1.25 * e.truth);
      CHECK(e.registration_texels <= 0.15);
    }
    std::sort(ratios.begin(), ratios.end());
    const double median = 0.5 * (ratios[2] + ratios[3]);
    std::printf("%s: median ratio %.3f\n", label, median);
    CHECK(median <= 1.15);
  };
  table(btfx::sim::leather{}, "leather");
  table(btfx::sim::woven_cloth{}, "woven cloth");
  table(grey_hide(), "grey leather");
  table(greige_cloth(), "greige cloth");
}

// A texture photograph as a scene with the seed `setup` sets (the seed changes the scanner, not the photo).
struct photo_scene {
  std::shared_ptr<const btfx::sim::photo_material> material;
  std::uint64_t seed = 1;
  using effects = btfx::sim::photo_material::effects;
  static std::string name() { return "photo"; }
  btfx::sim::effect_params effect_settings() const noexcept { return material->effect_settings(); }
  btfx::sim::surface_point at(double x, double y) const noexcept { return material->at(x, y); }
};

// The photographs of docs/calibration.md#materials (gimp-data), seeds 1–6, the default registration and
// `same_light = always`: ./btfx_tests "[.cross_device_photos]" (~4 min).
TEST_CASE("cross-device table: gimp-data photographs, seeds 1–6", "[.cross_device_photos]") {
  btfx::registration_params always;
  always.same_light = btfx::registration_params::same_light_use::always;
  for (const char* name : {"Stone/rock", "Stone/cracked", "Fabric/burlap", "Paper/crinklepaper", "Wood/walnut"}) {
    const std::string path = std::string("/usr/share/gimp/2.0/patterns/") + name + ".pat";
    if (!std::ifstream(path)) {
      WARN(path << " is missing (scripts/install-deps installs gimp-data): skipped");
      continue;
    }
    btfx::sim::photo_params pp;
    pp.texels_per_pixel = 1;
    const photo_scene scene{std::make_shared<const btfx::sim::photo_material>(btfx::read_gimp_pattern(path), pp), 1};
    const btfx::registration_params default_params;
    for (const btfx::registration_params* rp :
         std::array<const btfx::registration_params*, 2>{&default_params, &always}) {
      std::vector<double> ratios;
      for (std::uint64_t seed = 1; seed <= 6; ++seed) {
        const auto e = run_cross_device(scene, name, 1200, seed, false, *rp);
        ratios.push_back(e.cross / e.truth);
      }
      std::sort(ratios.begin(), ratios.end());
      std::printf("%s, %s: ratio %.2f–%.2f, median %.3f\n", name, rp == &always ? "always" : "default", ratios.front(),
                  ratios.back(), 0.5 * (ratios[2] + ratios[3]));
    }
  }
}
