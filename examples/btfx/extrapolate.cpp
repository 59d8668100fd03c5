// btfx extrapolate: Sec. 3.2.2–3.3, from a sample .btf and four scans to the large sample's .btf.
#include "cli.hpp"

#include <chrono>
#include <cstdio>

namespace cli {

int extrapolate(const std::vector<std::string>& argv) {
  const auto start = std::chrono::steady_clock::now();
  const args a(argv, {"sample", "radius", "ws", "wc", "out", "report", "threads", "search", "seed"}, {}, {"scans"});
  const std::string sample_path = a.required("sample"), out = a.required("out");
  if (!a.has("scans")) btfx::detail::fail(btfx::errc::invalid_argument, "missing --scans A B C D (0°, 90°, 180°, 270°)");
  btfx::extrapolation_params p;
  p.features.radius = a.integer("radius", 0, 0, 64);
  p.features.w_s = a.real("ws", 0.0);
  p.features.w_c = a.real("wc", 1.0);
  p.search.threads = unsigned(a.integer("threads", 0, 0, 1024));
  btfx::features<btfx::surface_descriptor, btfx::colour>::check(p.features);

  const auto sample = btfx::read_fmf<float>(sample_path);
  btfx::image_set scans;
  for (size_t o = 0; o < 4; ++o) scans[o] = btfx::read_image(a.list("scans")[o]);
  const double read_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();

  // The search policy is a compile-time choice; the CLI instantiates the ones it offers.
  const std::string search = a.get("search", "kd");
  btfx::extrapolation_result<float> r;
  using default_features = btfx::features<btfx::surface_descriptor, btfx::colour>;
  if (search == "kd") {
    r = btfx::pixel_extrapolator<default_features, btfx::kd_search>().run(sample, std::move(scans), p);
  } else if (search == "naive") {
    r = btfx::pixel_extrapolator<default_features, btfx::naive_search>().run(sample, std::move(scans), p);
  } else if (search == "random") {
    const btfx::random_search baseline(std::uint64_t(a.integer("seed", 1, 0, 1ll << 62)));
    r = btfx::pixel_extrapolator<default_features, btfx::random_search>(baseline).run(sample, std::move(scans), p);
  } else {
    btfx::detail::fail(btfx::errc::invalid_argument, "--search must be kd, naive or random, got '", search, "'");
  }
  const auto t_write = std::chrono::steady_clock::now();
  btfx::write_fmf(r.btf, out);
  const double write_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t_write).count();
  const double total = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();

  if (a.has("report")) {
    btfx::json_writer j;
    j.begin_object();
    j.value("sample", sample_path).values("scans", a.list("scans")).value("output", out);
    j.begin_object("parameters")
        .value("radius", (long long)p.features.radius)
        .value("w_s", p.features.w_s)
        .value("w_c", p.features.w_c)
        .value("search", search)
        .value("threads", btfx::resolve_threads(p.search.threads))
        .end();
    j.value("dimensions", (long long)r.dimensions).value("width", (long long)r.btf.width()).value("height", (long long)r.btf.height());
    j.begin_object("topview")
        .value("view", (long long)r.topview.view)
        .value("light_theta_deg", btfx::rad_to_deg(r.topview.light_theta))
        .values("lights", std::vector<long long>(r.topview.lights.begin(), r.topview.lights.end()))
        .end();
    j.values("histogram_alignment", r.alignment);
    double sum = 0, worst = 0;
    for (double d : r.matches.distance) sum += d, worst = std::max(worst, d);
    j.begin_object("match_distance").value("mean", sum / double(r.matches.distance.size())).value("max", worst).end();
    j.begin_object("seconds").value("read", read_s);
    for (const auto& [name, s] : r.stage_seconds) j.value(name, s);
    j.value("write", write_s).value("total", total).end();
    j.end();
    write_text(a.get("report", ""), j.str());
  }
  std::printf("extrapolated %lldx%lld texels from a %lldx%lld sample (R = %lld, w_s = %g, w_c = %g, %lld dimensions) in %.3f s -> %s\n",
              (long long)r.btf.width(), (long long)r.btf.height(), (long long)sample.width(), (long long)sample.height(),
              (long long)p.features.radius, p.features.w_s, p.features.w_c, (long long)r.dimensions, total, out.c_str());
  return 0;
}

namespace {
const command_registrar extrapolate_registrar{{"extrapolate", "--sample S.btf --scans A B C D [--radius R] [--ws W] [--wc W] [--search kd|naive|random] --out OUT.btf [--report R.json]", &extrapolate}};
}  // namespace

}  // namespace cli
