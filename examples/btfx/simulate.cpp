// btfx simulate: the ground-truth setting of Sec. 4.1 for a built-in material.
#include "cli.hpp"

#include <btfx/sim/catalogue.hpp>
#include <btfx/sim/photo_material.hpp>

#include <cstdio>
#include <type_traits>

namespace cli {

const std::vector<std::string> simulate_options{
    "material", "size",          "sample-size", "k",           "sampling", "seed", "threads",
    "effects",  "supersampling", "photo",       "photo-scale", "relief",   "out"};

simulation simulate_into(const args& a, const std::string& dir) {
  btfx::sim::ground_truth_params p;
  p.size = a.integer("size", 128, 1, 1 << 16);
  p.sample_size = a.integer("sample-size", std::max<long long>(1, p.size / 4), 1, p.size);
  p.compression.components = a.integer("k", 16, 1, 4096);
  p.sampling = btfx::angular_sampling::by_name(a.get("sampling", "coarse"));
  p.threads = unsigned(a.integer("threads", 0, 0, 1024));
  // Each texel integrates the resampling footprint over an S× finer rendering (docs/calibration.md#footprint).
  p.supersampling = a.integer("supersampling", 1, 1, 16);
  // The cut-out sits in the middle of the large sample, as a region chosen to show its patterns.
  p.sample_x = p.sample_y = (p.size - p.sample_size) / 2;
  simulation s;
  s.material = a.get("material", "leather");
  const auto seed = std::uint64_t(a.integer("seed", 1, 0, (1ll << 62)));
  // --effects picks one of a few configurations compiled into the program: the scene's own list, the
  // local terms only, or every effect (templates are chosen at compile time; the choice among them at run time).
  const std::string effects = a.get("effects", "scene");
  auto simulate_scene = [&](const auto& scene) {
    using scene_type = std::decay_t<decltype(scene)>;
    return btfx::sim::visit_effects<scene_type>(effects, [&](auto config) {
      return btfx::sim::simulate_ground_truth<typename decltype(config)::type>(scene, p);
    });
  };
  if (s.material == btfx::sim::photo_material::name()) {
    // A texture photograph (PNG, JPEG, PNM, PFM or a GIMP .pat) as albedo and relief (docs/simulation.md#photographs).
    btfx::sim::photo_params pp;
    pp.texels_per_pixel = a.real("photo-scale", pp.texels_per_pixel);
    pp.relief = a.real("relief", pp.relief);
    s.truth = simulate_scene(btfx::sim::photo_material(btfx::read_display_image(a.required("photo")), pp));
  } else {
    if (a.has("photo")) btfx::fail(btfx::errc::invalid_argument, "--photo needs --material photo");
    s.truth = btfx::sim::visit_scene(s.material, seed, simulate_scene);
  }
  make_folder(dir);
  btfx::write_fmf(s.truth.reference, dir + "/reference.btf");
  btfx::write_fmf(s.truth.sample, dir + "/sample.btf");
  for (size_t o = 0; o < 4; ++o) {
    char name[32];
    std::snprintf(name, sizeof name, "/scan_%03d", int(btfx::scan_orientations_deg[o]));
    btfx::write_image(s.truth.scans[o], dir + name + ".png");
    btfx::write_image(s.truth.scans[o], dir + name + ".pfm");
    s.scan_paths.push_back(dir + name + ".png");
  }
  return s;
}

int simulate(const std::vector<std::string>& argv) {
  const args a(argv, simulate_options, {"list"});
  if (a.has("list")) {
    for (const auto& n : btfx::sim::scene_names()) std::printf("%s\n", n.c_str());
    std::printf("%s (with --photo FILE)\n", btfx::sim::photo_material::name().c_str());
    return 0;
  }
  const std::string dir = a.required("out");
  const simulation s = simulate_into(a, dir);
  const auto& t = s.truth;
  std::printf("simulated %s: reference %lldx%lld, sample %lldx%lld, k = %lld, sampling %s (%lld directions)\n",
              s.material.c_str(), (long long)t.reference.width(), (long long)t.reference.height(),
              (long long)t.sample.width(), (long long)t.sample.height(), (long long)t.reference.components(),
              t.reference.sampling().name.c_str(), (long long)t.reference.sampling().light_count());
  std::printf(
      "scans at theta_i = %.1f deg under the topmost view; wrote %s/{reference.btf,sample.btf,scan_*.png,scan_*.pfm}\n",
      btfx::rad_to_deg(t.topview.light_theta), dir.c_str());
  return 0;
}

namespace {
const command_registrar simulate_registrar{
    {"simulate",
     "--material NAME|photo --photo FILE [--photo-scale S] [--relief R] [--size N] [--sample-size M] [--k K] "
     "[--sampling coarse|dome1|ubo2003] [--effects scene|local|all] [--supersampling S] [--seed S] --out DIR | --list",
     &simulate}};
}  // namespace

}  // namespace cli
