// btfx extrapolate: Sec. 3.2.2–3.3, from a sample .btf and four scans to the large sample's .btf.
#include "bonn_files.hpp"
#include "calibration_file.hpp"
#include "pictures.hpp"

#include <chrono>
#include <cstdio>

namespace cli {

int extrapolate(const std::vector<std::string>& argv) {
  const auto start = std::chrono::steady_clock::now();
  const args a(argv, {"sample", "radius", "ws", "wc", "out", "report", "threads", "search", "seed", "format", "precision",
                      "eps", "pca-components", "pca-candidates", "calibration", "scan-dpi", "texel-dpi", "debug-dir", "method"},
               {"register"}, {"scans"});
  const std::string sample_path = a.required("sample"), out = a.required("out");
  if (!a.has("scans")) btfx::detail::fail(btfx::errc::invalid_argument, "missing --scans A B C D (0°, 90°, 180°, 270°)");
  btfx::extrapolation_params p;
  p.features.radius = a.integer("radius", 0, 0, 64);
  p.features.w_s = a.real("ws", 0.0);
  p.features.w_c = a.real("wc", 1.0);
  p.search.threads = unsigned(a.integer("threads", 0, 0, 1024));
  btfx::features<btfx::surface_descriptor, btfx::colour>::check(p.features);

  const any_btf sample = read_any_btf(sample_path);
  const std::string format = a.get("format", sample.kind);
  btfx::image_set scans;
  for (size_t o = 0; o < 4; ++o) scans[o] = btfx::read_image(a.list("scans")[o]);
  const double read_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();

  // Raw scans (Sec. 3.2.1): linearise with the chart's correction, register and resample to the texel pitch.
  const auto t_prepare = std::chrono::steady_clock::now();
  const std::string debug = a.get("debug-dir", "");
  if (!debug.empty()) make_folder(debug);
  if (a.has("calibration")) {
    const btfx::colour_correction k = read_calibration(a.get("calibration", ""));
    for (size_t o = 0; o < 4; ++o) k.apply(scans[o], "scan " + a.list("scans")[o]);
  }
  const btfx::btf_metadata& meta = sample.kind == "fmf" ? sample.tsvd.metadata() : sample.dfmf.metadata();
  const double texel_dpi = a.has("texel-dpi") ? a.real("texel-dpi", 300)
                           : meta.ppmm > 0 && std::isfinite(meta.ppmm) ? double(meta.ppmm) * 25.4 : 300.0;
  if (!(texel_dpi > 0)) btfx::detail::fail(btfx::errc::invalid_argument, "--texel-dpi must be positive, got ", texel_dpi);
  btfx::registration_result reg;
  const bool registered = a.has("register");
  if (registered || a.has("scan-dpi")) {
    if (!a.has("scan-dpi")) btfx::detail::fail(btfx::errc::invalid_argument, "--register needs --scan-dpi N (the scans' resolution)");
    const double scan_dpi = a.real("scan-dpi", 0);
    if (registered) {
      reg = btfx::register_scans(scans, scan_dpi, texel_dpi);
      scans = reg.images;
    } else {
      for (auto& s : scans) s = btfx::resample(s, scan_dpi, texel_dpi);
    }
  }
  const double prepare_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t_prepare).count();
  if (!debug.empty()) {
    for (size_t o = 0; o < 4; ++o)
      write_preview(scans[o], debug + "/aligned_" + std::to_string(o * 90) + ".png");
    const btfx::topview_selection tv =
        btfx::find_topview(sample.kind == "fmf" ? sample.tsvd.sampling() : sample.dfmf.sampling(), p.topview_theta_deg);
    const btfx::image_set topviews = sample.kind == "fmf" ? btfx::topview_images(sample.tsvd, tv) : btfx::topview_images(sample.dfmf, tv);
    write_feature_figures(debug, topviews, scans);
  }

  // The search policy is a compile-time choice; the CLI instantiates the ones it offers. A TSVD sample runs
  // the whole pipeline; a DFMF sample is matched on its decoded topview images and every channel copies
  // the same texel's eigen-texture rows (Sec. 3.3).
  const std::string search = a.get("search", "default");
  p.search.eps = a.real("eps", 0.0);
  if (p.search.eps < 0) btfx::detail::fail(btfx::errc::invalid_argument, "--eps must be ≥ 0, got ", p.search.eps);
  btfx::pca_params pca;
  pca.components = a.integer("pca-components", 16, 1, 4096);
  pca.candidates = a.integer("pca-candidates", 16, 1, 4096);
  const std::string method = a.get("method", "pixel");
  if (method != "pixel" && method != "texture-optimisation")
    btfx::detail::fail(btfx::errc::invalid_argument, "--method must be pixel or texture-optimisation, got '", method, "'");
  btfx::match_report r;
  btfx::topview_selection topview;
  any_btf result;
  result.kind = sample.kind;
  auto take = [&](auto e) {
    topview = e.topview;
    result.tsvd = std::move(e.btf);
    r = std::move(static_cast<btfx::match_report&>(e));
  };
  auto extrapolate_with = [&](auto extrapolator) {
    if (sample.kind == "fmf") return take(extrapolator.run(sample.tsvd, std::move(scans), p));
    const auto t0 = std::chrono::steady_clock::now();
    topview = btfx::find_topview(sample.dfmf.sampling(), p.topview_theta_deg);
    const btfx::image_set topviews = btfx::topview_images(sample.dfmf, topview);
    const double topview_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    const index_t w = scans[0].width(), h = scans[0].height();
    r = extrapolator.match(topviews, std::move(scans), p);
    r.stage_seconds.insert(r.stage_seconds.begin(), {"topview", topview_s});
    const auto t1 = std::chrono::steady_clock::now();
    std::vector<btfx::tsvd_btf<float>::matrix> rows;
    for (index_t c = 0; c < sample.dfmf.channels(); ++c)
      rows.push_back(btfx::copy_eigen_texture_rows<float>(sample.dfmf.channel(c).eigen_textures(), r.matches));
    result.dfmf = sample.dfmf.with_eigen_textures(std::move(rows), w, h);
    r.stage_seconds.emplace_back("copy", std::chrono::duration<double>(std::chrono::steady_clock::now() - t1).count());
  };
  using default_features = btfx::features<btfx::surface_descriptor, btfx::colour>;
  if (method == "texture-optimisation") {
    // Sec. 4.1's texture optimisation optimises eigen-texture rows, so it needs the TSVD sample itself.
    if (sample.kind != "fmf")
      btfx::detail::fail(btfx::errc::invalid_argument, "--method texture-optimisation needs an FMF (TSVD) sample: btfx convert --format fmf first");
    take(btfx::texture_optimisation_extrapolator<default_features>().run(sample.tsvd, std::move(scans), p));
  } else if (search == "default") {
    extrapolate_with(btfx::pixel_extrapolator<default_features, btfx::default_search>());
  } else if (search == "kd") {
    extrapolate_with(btfx::pixel_extrapolator<default_features, btfx::kd_search>());
  } else if (search == "brute") {
    extrapolate_with(btfx::pixel_extrapolator<default_features, btfx::brute_force_search>());
  } else if (search == "pca" || search == "pca-exact") {
    pca.exact = search == "pca-exact";
    extrapolate_with(btfx::pixel_extrapolator<default_features, btfx::pca_search>(btfx::pca_search(pca)));
  } else if (search == "naive") {
    extrapolate_with(btfx::pixel_extrapolator<default_features, btfx::naive_search>());
  } else if (search == "random") {
    const btfx::random_search baseline(std::uint64_t(a.integer("seed", 1, 0, 1ll << 62)));
    extrapolate_with(btfx::pixel_extrapolator<default_features, btfx::random_search>(baseline));
  } else {
    btfx::detail::fail(btfx::errc::invalid_argument, "--search must be default, kd, brute, pca, pca-exact, naive or random, got '", search, "'");
  }
  const index_t out_w = result.kind == "fmf" ? result.tsvd.width() : result.dfmf.width();
  const index_t out_h = result.kind == "fmf" ? result.tsvd.height() : result.dfmf.height();
  const index_t in_w = sample.kind == "fmf" ? sample.tsvd.width() : sample.dfmf.width();
  const index_t in_h = sample.kind == "fmf" ? sample.tsvd.height() : sample.dfmf.height();
  const auto t_write = std::chrono::steady_clock::now();
  write_any_btf(result, out, format, parse_precision(a.get("precision", "f32")),
                result.kind == "dfmf" ? result.dfmf.colour().model : btfx::colour_model::rgb);
  const double write_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t_write).count();
  const double total = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();

  if (a.has("report")) {
    btfx::json_writer j;
    j.begin_object();
    j.value("sample", sample_path).value("sample_format", sample.kind).value("output_format", format).values("scans", a.list("scans")).value("output", out);
    j.begin_object("parameters")
        .value("radius", (long long)p.features.radius)
        .value("w_s", p.features.w_s)
        .value("w_c", p.features.w_c)
        .value("method", method)
        .value("search", search)
        .value("threads", btfx::resolve_threads(p.search.threads))
        .end();
    j.value("dimensions", (long long)r.dimensions).value("width", (long long)out_w).value("height", (long long)out_h);
    j.begin_object("topview")
        .value("view", (long long)topview.view)
        .value("light_theta_deg", btfx::rad_to_deg(topview.light_theta))
        .values("lights", std::vector<long long>(topview.lights.begin(), topview.lights.end()))
        .end();
    j.values("histogram_alignment", r.alignment);
    if (a.has("calibration")) j.value("calibration", a.get("calibration", ""));
    if (registered) {
      j.begin_object("registration").value("scan_dpi", a.real("scan-dpi", 0)).value("texel_dpi", texel_dpi);
      j.value("crop_x_texels", (long long)reg.crop_x).value("crop_y_texels", (long long)reg.crop_y);
      j.begin_array("scans");
      for (size_t o = 0; o < 4; ++o)
        j.begin_object()
            .value("orientation_deg", (long long)(o * 90))
            .value("rotation_deg", reg.transforms[o].rotation_deg)
            .value("dx_px", reg.transforms[o].dx)
            .value("dy_px", reg.transforms[o].dy)
            .value("feature_correlation", reg.correlation[o])
            .end();
      j.end().end();
    }
    double sum = 0, worst = 0;
    for (double d : r.matches.distance) sum += d, worst = std::max(worst, d);
    j.begin_object("match_distance").value("mean", sum / double(r.matches.distance.size())).value("max", worst).end();
    j.begin_object("seconds").value("read", read_s).value("prepare_scans", prepare_s);
    for (const auto& [name, s] : r.stage_seconds) j.value(name, s);
    j.value("write", write_s).value("total", total).end();
    j.end();
    write_text(a.get("report", ""), j.str());
  }
  if (registered)
    for (size_t o = 1; o < 4; ++o)
      std::printf("registered scan %zu deg: rotation %.3f deg, shift (%.2f, %.2f) px, feature correlation %.3f\n", o * 90,
                  reg.transforms[o].rotation_deg, reg.transforms[o].dx, reg.transforms[o].dy, reg.correlation[o]);
  std::printf("extrapolated %lldx%lld texels from a %lldx%lld sample (R = %lld, w_s = %g, w_c = %g, %lld dimensions) in %.3f s -> %s\n",
              (long long)out_w, (long long)out_h, (long long)in_w, (long long)in_h,
              (long long)p.features.radius, p.features.w_s, p.features.w_c, (long long)r.dimensions, total, out.c_str());
  return 0;
}

namespace {
const command_registrar extrapolate_registrar{{"extrapolate", "--sample S.btf --scans A B C D [--radius R] [--ws W] [--wc W] [--method pixel|texture-optimisation] [--search default|kd|brute|pca|pca-exact|naive|random] [--eps E] [--pca-components P] [--pca-candidates C] --out OUT.btf [--format fmf|dfmf] [--precision f16|f32|f64] [--report R.json] [--calibration calib.json] [--register] [--scan-dpi N] [--texel-dpi N] [--debug-dir DIR]", &extrapolate}};
}  // namespace

}  // namespace cli
