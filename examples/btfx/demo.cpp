// btfx demo: simulate -> extrapolate -> error -> pictures, on the built-in default material.
#include "cli.hpp"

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
      g.reference, btfx::pixel_extrapolator<btfx::features<btfx::surface_descriptor, btfx::colour>, btfx::random_search>()
                       .run(g.sample, g.scans)
                       .btf);

  // Pictures: reference | extrapolated under three lights, the scans, the sample.
  const btfx::direction view = btfx::direction::from_degrees(0, 0);
  for (double phi : {0.0, 90.0, 225.0}) {
    const auto light = btfx::direction::from_degrees(45, phi);
    const auto pair = btfx::side_by_side({btfx::texture_view(g.reference, light, view), btfx::texture_view(r.btf, light, view)});
    char name[64];
    std::snprintf(name, sizeof name, "/render_light45_%03d.png", int(phi));
    write_preview(pair, dir + name);
  }
  for (size_t o = 0; o < 4; ++o) {
    char name[64];
    std::snprintf(name, sizeof name, "/preview_scan_%03d.png", int(btfx::scan_orientations_deg[o]));
    write_preview(g.scans[o], dir + name);
  }
  write_preview(btfx::texture_view(g.sample, btfx::direction::from_degrees(45, 0), view), dir + "/preview_sample.png");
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
      .value("error_path", e.path);
  j.begin_object("seconds")
      .value("simulate", std::chrono::duration<double>(t1 - t0).count())
      .value("extrapolate", std::chrono::duration<double>(t2 - t1).count())
      .value("error_and_pictures", std::chrono::duration<double>(t3 - t2).count())
      .end();
  j.end();
  write_text(dir + "/report.json", j.str());
  std::printf("relative_error_percent: %.3f (random assignment: %.3f)\n", e.percent, e_random.percent);
  std::printf("btfx demo: wrote %s/ (report.json, render_*.png: reference | extrapolated, preview_*.png, *.btf) in %.1f s\n",
              dir.c_str(), std::chrono::duration<double>(t3 - t0).count());
  return 0;
}

namespace {
const command_registrar demo_registrar{{"demo", "[--out DIR] [simulate options]", &demo}};
}  // namespace

}  // namespace cli
