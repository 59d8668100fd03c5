// btfx demo: simulate -> extrapolate -> error -> pictures, on the built-in default material.
#include "pictures.hpp"

#include <btfx/btf/decoded_error.hpp>
#include <btfx/core/image_montage.hpp>
#include <btfx/extrap/pixel_extrapolator.hpp>
#include <btfx/extrap/random_search.hpp>
#include <btfx/features/colour.hpp>
#include <btfx/features/features.hpp>
#include <btfx/features/surface_descriptor.hpp>
#include <btfx/render/texture_view.hpp>

#include <chrono>
#include <cstdio>

namespace cli {

int demo(const std::vector<std::string>& argv) {
  std::vector<std::string> options = simulate_options;
  const args a(argv, options);
  const std::string dir = a.get("out", "btfx-demo");
  const auto t0 = std::chrono::steady_clock::now();
  std::printf("btfx demo: simulating the material, its cut-out and four scans ...\n");
  const simulation s = simulate_into(a, dir);
  const auto& g = s.truth;
  const auto t1 = std::chrono::steady_clock::now();

  std::printf("btfx demo: extrapolating (R = 0, w_s = 0, w_c = 1) ...\n");
  btfx::image_set scans;
  for (size_t o = 0; o < 4; ++o) scans[o] = btfx::read_image(s.scan_paths[o]);
  btfx::pixel_extrapolator<> ex;
  const auto r = ex.run(g.sample, std::move(scans));
  btfx::write_fmf(r.btf, dir + "/extrapolated.btf");
  const auto t2 = std::chrono::steady_clock::now();

  const auto e = btfx::relative_error(g.reference, r.btf);
  // Baseline: every output texel copies a random sample texel (the random_search policy).
  const auto e_random = btfx::relative_error(
      g.reference,
      btfx::pixel_extrapolator<btfx::features<btfx::surface_descriptor, btfx::colour>, btfx::random_search>()
          .run(g.sample, g.scans)
          .btf);

  // Pictures: reference | extrapolated under three lights, the scans, the sample.
  const btfx::direction view = btfx::direction::from_degrees(0, 0);
  for (double phi : {0.0, 90.0, 225.0}) {
    const auto light = btfx::direction::from_degrees(45, phi);
    const auto pair =
        btfx::side_by_side({btfx::texture_view(g.reference, light, view), btfx::texture_view(r.btf, light, view)});
    char name[64];
    std::snprintf(name, sizeof name, "/render_light45_%03d.png", int(phi));
    write_preview(pair, dir + name);
  }
  comparison_input in;
  for (size_t o = 0; o < 4; ++o) {
    char name[64];
    std::snprintf(name, sizeof name, "preview_scan_%03d.png", int(btfx::scan_orientations_deg[o]));
    write_preview(g.scans[o], dir + "/" + name);
    in.extra_images.emplace_back(
        name, "constraint image I^S lit from φ = " + std::to_string(int(btfx::scan_orientations_deg[o])) +
                  "° (the scan, linear, auto-exposed)");
  }
  for (auto& f : write_feature_figures(dir, btfx::topview_images(g.sample, r.topview), g.scans))
    in.extra_images.push_back(std::move(f));
  write_preview(btfx::texture_view(g.sample, btfx::direction::from_degrees(45, 0), view), dir + "/preview_sample.png");
  in.extra_images.emplace_back("preview_sample.png", "the measured cut-out (sample.btf) under a light from (45°, 0°)");
  // The comparison page: renderings on a plane, sphere and roll, the per-texel error and the match distances.
  btfx::image<float> distance(r.btf.width(), r.btf.height(), 1);
  for (index_t t = 0; t < distance.texels(); ++t) distance.planes()(t, 0) = float(r.matches.distance[size_t(t)]);
  in.match_distance = std::move(distance);
  in.reference = &g.reference, in.test = &r.btf;
  in.reference_name = "reference", in.test_name = "extrapolated";
  char baseline[64];
  std::snprintf(baseline, sizeof baseline, "%.3f %%", e_random.percent);
  in.extra_numbers.emplace_back("random assignment e (baseline)", baseline);
  const comparison_summary cs = write_comparison(dir, in);
  const auto t3 = std::chrono::steady_clock::now();

  btfx::json_writer j;
  j.begin_object()
      .value("material", s.material)
      .value("size", (long long)g.reference.width())
      .value("sample_size", (long long)g.sample.width())
      .value("k", (long long)g.reference.components())
      .value("sampling", g.reference.sampling().name)
      .value("relative_error_percent", e.percent)
      .value("random_assignment_error_percent", e_random.percent)
      .value("error_path", e.path)
      .value("perceptual_ssim", cs.perceptual.mean_ssim)
      .value("perceptual_ssim_min", cs.perceptual.min_ssim);
  j.begin_object("seconds")
      .value("simulate", std::chrono::duration<double>(t1 - t0).count())
      .value("extrapolate", std::chrono::duration<double>(t2 - t1).count())
      .value("error_and_pictures", std::chrono::duration<double>(t3 - t2).count())
      .end();
  j.end();
  write_text(dir + "/report.json", j.str());
  std::printf("relative_error_percent: %.3f (random assignment: %.3f)\n", e.percent, e_random.percent);
  std::printf("perceptual_ssim: %.4f (worst view %.4f)\n", cs.perceptual.mean_ssim, cs.perceptual.min_ssim);
  std::printf(
      "btfx demo: wrote %s/ (index.html, report.json, view_*.png, sphere.png, cylinder.png: reference | extrapolated, "
      "error_map.png, match_distance.png, preview_*.png, *.btf) in %.1f s\n",
      dir.c_str(), std::chrono::duration<double>(t3 - t0).count());
  return 0;
}

namespace {
const command_registrar demo_registrar{{"demo", "[--out DIR] [simulate options]", &demo}};
}  // namespace

}  // namespace cli
