// btfx extrapolate: Sec. 3.2.2–3.3, from a sample .btf and four scans to the large sample's .btf.
#include "bonn_files.hpp"
#include "calibration_file.hpp"
#include "pictures.hpp"

#include <btfx/io/progressive_btf.hpp>

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <optional>

namespace cli {

namespace {
/// `--tiles I/N`: tile range I (1 … N) of N.
void parse_tile_range(const std::string& s, index_t& part, index_t& parts) {
  const size_t slash = s.find('/');
  if (slash == std::string::npos)
    btfx::detail::fail(btfx::errc::invalid_argument, "--tiles must be I/N (tile range I of N, 1 ≤ I ≤ N), got '", s, "'");
  parts = index_t(args::parse_integer(s.substr(slash + 1), "--tiles N", 1, 1 << 20));
  part = index_t(args::parse_integer(s.substr(0, slash), "--tiles I", 1, parts));
}
/// What decides the bytes of a split job's output, so `btfx merge` refuses parts of different jobs: every
/// option but the output, report, threads and progress; input files by name and size (paths differ between
/// machines).
std::string job_description(const args& a, index_t parts) {
  auto file = [](const std::string& path) {
    std::error_code ec;
    const auto size = std::filesystem::file_size(path, ec);
    return std::filesystem::path(path).filename().string() + ":" + (ec ? std::string("?") : std::to_string(size));
  };
  std::string job = "btfx extrapolate; parts " + std::to_string(parts) + "; sample " + file(a.required("sample")) + "; scans";
  for (const auto& s : a.list("scans")) job += " " + file(s);
  for (const char* o : {"radius", "ws", "wc", "method", "search", "eps", "pca-components", "pca-candidates", "seed", "format",
                        "precision", "scan-dpi", "texel-dpi", "tile-size"})
    if (a.has(o)) job += std::string("; ") + o + " " + a.get(o, "");
  if (a.has("calibration")) job += "; calibration " + file(a.get("calibration", ""));
  if (a.has("register")) job += "; register";
  if (a.has("fine-descriptors")) job += "; fine-descriptors";
  if (a.has("repair-defocus")) job += "; repair-defocus";
  return job;
}
/// "tile k of n" on stderr, at most twice a second, unless --quiet.
class progress {
 public:
  progress(bool quiet, index_t total) : quiet_(quiet), total_(total) {}
  void step(index_t done) {
    if (quiet_) return;
    const auto now = std::chrono::steady_clock::now();
    if (done < total_ && now - last_ < std::chrono::milliseconds(500)) return;
    last_ = now;
    std::fprintf(stderr, "\rextrapolate: tile %lld of %lld (%.0f%%)%s", (long long)done, (long long)total_,
                 100.0 * double(done) / double(std::max<index_t>(1, total_)), done == total_ ? "\n" : "");
    std::fflush(stderr);
  }

 private:
  bool quiet_;
  index_t total_;
  std::chrono::steady_clock::time_point last_{};
};
}  // namespace

int extrapolate(const std::vector<std::string>& argv) {
  const auto start = std::chrono::steady_clock::now();
  const args a(argv, {"sample", "radius", "ws", "wc", "out", "report", "threads", "search", "seed", "format", "precision",
                      "eps", "pca-components", "pca-candidates", "calibration", "scan-dpi", "texel-dpi", "debug-dir", "method",
                      "tile-size", "tiles"},
               {"register", "repair-defocus", "fine-descriptors", "quiet"}, {"scans"});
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
  std::optional<btfx::defocus_map> defocus;  // with --repair-defocus
  const bool registered = a.has("register"), fine = a.has("fine-descriptors");
  const btfx::topview_selection topview_of_sample =
      btfx::find_topview(sample.kind == "fmf" ? sample.tsvd.sampling() : sample.dfmf.sampling(), p.topview_theta_deg);
  // The sample's topview images, decoded once for whichever step needs them first (a DFMF decodes all four).
  std::optional<btfx::image_set> topviews_once;
  double topview_s = 0;
  auto sample_topviews = [&]() -> const btfx::image_set& {
    if (!topviews_once) {
      const auto t0 = std::chrono::steady_clock::now();
      topviews_once = sample.kind == "fmf" ? btfx::topview_images(sample.tsvd, topview_of_sample)
                                           : btfx::topview_images(sample.dfmf, topview_of_sample);
      topview_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    }
    return *topviews_once;
  };
  if (registered || a.has("scan-dpi")) {
    if (!a.has("scan-dpi")) btfx::detail::fail(btfx::errc::invalid_argument, "--register needs --scan-dpi N (the scans' resolution)");
    if (a.has("repair-defocus") && !registered)
      btfx::detail::fail(btfx::errc::invalid_argument, "--repair-defocus needs --register (it compares the aligned scans)");
    if (fine && !(p.features.w_s > 0))
      btfx::detail::fail(btfx::errc::invalid_argument, "--fine-descriptors needs --ws > 0 (with w_s = 0 the surface descriptor is left out)");
    const double scan_dpi = a.real("scan-dpi", 0);
    const btfx::image_set raw = fine ? scans : btfx::image_set{};  // the scans at their own resolution, for L̃
    if (registered) {
      btfx::registration_params rp;
      rp.threads = p.search.threads;
      reg = btfx::register_scans(scans, scan_dpi, texel_dpi, rp);
      scans = reg.images;
      if (a.has("repair-defocus")) {  // opt-in: cast shadows (cobblestones) can look like defocus spots
        defocus = btfx::repair_defocus<btfx::kd_search>(scans, sample_topviews());
        for (size_t o = 0; o < 4; ++o)
          std::printf("defocus repair, scan %zu deg: %lld texels\n", o * 90, static_cast<long long>(defocus->blurred[o]));
      }
    } else {
      for (auto& s : scans) s = btfx::resample(s, scan_dpi, texel_dpi);
    }
    if (fine) {  // Sec. 4.2: the surface descriptor's L̃ from the scans before downsampling, of the aligned colour (Eq. 1–2)
      const std::vector<double> f = btfx::histogram_alignment_factors(sample_topviews(), scans);
      scans.lightness = registered ? btfx::fine_lightness(raw, reg, f) : btfx::fine_lightness(raw, scan_dpi, texel_dpi, f);
      if (defocus) btfx::repair_lightness(scans, *defocus, f);
    }
  } else if (fine) {
    btfx::detail::fail(btfx::errc::invalid_argument, "--fine-descriptors needs --scan-dpi N (scans finer than the texels)");
  }
  const double prepare_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t_prepare).count();
  if (!debug.empty()) {
    for (size_t o = 0; o < 4; ++o)
      write_preview(scans[o], debug + "/aligned_" + std::to_string(o * 90) + ".png");
    write_feature_figures(debug, sample_topviews(), scans);
  }

  // The search policy is a compile-time choice; the CLI instantiates the ones it offers.
  const std::string search = a.get("search", "default");
  p.search.eps = a.real("eps", 0.0);
  if (p.search.eps < 0) btfx::detail::fail(btfx::errc::invalid_argument, "--eps must be ≥ 0, got ", p.search.eps);
  btfx::pca_params pca;
  pca.components = a.integer("pca-components", 16, 1, 4096);
  pca.candidates = a.integer("pca-candidates", 16, 1, 4096);
  const std::string method = a.get("method", "pixel");
  if (method != "pixel" && method != "texture-optimisation")
    btfx::detail::fail(btfx::errc::invalid_argument, "--method must be pixel or texture-optimisation, got '", method, "'");
  p.tile_width = p.tile_height = a.integer("tile-size", 256, 1, 1 << 20);
  index_t part = 1, parts = 1;
  if (a.has("tiles")) parse_tile_range(a.get("tiles", ""), part, parts);
  const bool partial = a.has("tiles");
  const int scalar_size = parse_precision(a.get("precision", "f32"));
  const bool quiet = a.has("quiet");
  if (partial && format != sample.kind)
    btfx::detail::fail(btfx::errc::invalid_argument, "--tiles writes the sample's format (", sample.kind,
                       "); convert the merged file with btfx convert");

  const index_t out_w = scans[0].width(), out_h = scans[0].height();
  const index_t in_w = sample.kind == "fmf" ? sample.tsvd.width() : sample.dfmf.width();
  const index_t in_h = sample.kind == "fmf" ? sample.tsvd.height() : sample.dfmf.height();
  btfx::match_report r;
  btfx::topview_selection topview;
  btfx::image<float> distances;  // per output texel, for the report's match-distance map
  if (a.has("report")) distances = btfx::image<float>(out_w, out_h, 1);
  // The report's mean and max match distance, summed as the tiles arrive (in texel order): the whole
  // vector of distances would cost 8 bytes per output texel.
  double distance_sum = 0, distance_max = 0;
  std::size_t distance_count = 0;
  const auto add_distances = [&](const std::vector<double>& d) {
    for (double v : d) distance_sum += v, distance_max = std::max(distance_max, v);
    distance_count += d.size();
  };
  double search_s = 0, write_s = 0;
  index_t tiles_done = 0, tile_count = 0, grid_size = 1;
  using default_features = btfx::features<btfx::surface_descriptor, btfx::colour>;

  // Tile by tile (Sec. 3.3 per tile, with the global statistics of the whole output): each finished tile's
  // eigen-texture rows go to disk, so memory is the inputs plus one tile. A format conversion needs the whole
  // result in memory and is done after.
  auto extrapolate_with = [&](auto extrapolator) {
    if (sample.kind == "fmf") {
      extrapolator.prepare(sample.tsvd, scans, p);
      topview = extrapolator.topview();
    } else {
      topview = topview_of_sample;
      extrapolator.prepare(sample_topviews(), scans, p);
      r.stage_seconds.emplace_back("topview", topview_s);
    }
    for (const auto& st : extrapolator.stage_seconds()) r.stage_seconds.push_back(st);
    r.alignment = extrapolator.statistics().alignment;
    r.dimensions = extrapolator.statistics().dimensions;

    const btfx::tile_grid grid = extrapolator.grid(p);
    const auto [first, last] = grid.range(part, parts);
    tile_count = last - first;
    grid_size = grid.size();
    const bool same_format = format == sample.kind;
    std::optional<btfx::btf_file_layout> layout;
    if (same_format) {
      btfx::fmf_write_options fo;
      btfx::dfmf_write_options dfo;
      fo.scalar_size = dfo.scalar_size = scalar_size;
      layout = sample.kind == "fmf" ? btfx::fmf_layout(sample.tsvd, out_w, out_h, fo, out)
                                    : btfx::dfmf_layout(sample.dfmf, out_w, out_h, dfo, out);
    }
    std::optional<btfx::progressive_btf_writer> whole;
    std::optional<btfx::btf_part_writer> piece;
    if (same_format && !partial) whole.emplace(*layout, out);
    if (partial) piece.emplace(*layout, out, part, parts, job_description(a, parts));
    const index_t channels = sample.kind == "fmf" ? 1 : sample.dfmf.channels();
    std::vector<btfx::tsvd_btf<float>::matrix> in_memory;  // only for a format conversion
    if (!same_format)
      for (index_t c = 0; c < channels; ++c)
        in_memory.emplace_back(out_w * out_h, sample.kind == "fmf" ? sample.tsvd.components() : sample.dfmf.components(c));
    progress bar(quiet, tile_count);
    // Tiles are matched --threads at a time while this thread writes the finished ones, in tile order.
    const auto t0 = std::chrono::steady_clock::now();
    extrapolator.match_tiles(scans, first, last, p, [&](const btfx::tile& t, const btfx::match_result& m) {
      const auto t1 = std::chrono::steady_clock::now();
      for (index_t c = 0; c < channels; ++c) {
        const auto& vs = sample.kind == "fmf" ? sample.tsvd.eigen_textures() : sample.dfmf.channel(c).eigen_textures();
        if (whole) {  // gathered from the sample's rows straight into the file
          whole->write_tile_rows(c, t.x, t.y, t.width, t.height, vs, m.index);
          continue;
        }
        const auto rows = btfx::copy_eigen_texture_rows<float>(vs, m);
        if (piece) piece->write_tile(c, t.x, t.y, t.width, t.height, rows);
        if (!same_format)
          for (index_t j = 0; j < t.texels(); ++j) in_memory[size_t(c)].row(t.x + j % t.width + out_w * (t.y + j / t.width)) = rows.row(j);
      }
      for (index_t j = 0; j < t.texels() && !distances.empty(); ++j)
        distances(t.x + j % t.width, t.y + j / t.width, 0) = float(m.distance[size_t(j)]);
      add_distances(m.distance);
      write_s += std::chrono::duration<double>(std::chrono::steady_clock::now() - t1).count();
      bar.step(++tiles_done);
    });
    // Writing overlaps the search; "search" is the wall time of the tile loop not spent in writing.
    search_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count() - write_s;
    const auto t2 = std::chrono::steady_clock::now();
    if (whole) whole->commit();
    if (piece) piece->commit();
    if (!same_format) {
      any_btf result;
      result.kind = sample.kind;
      if (sample.kind == "fmf") result.tsvd = sample.tsvd.with_eigen_textures(std::move(in_memory[0]), out_w, out_h);
      else result.dfmf = sample.dfmf.with_eigen_textures(std::move(in_memory), out_w, out_h);
      write_any_btf(result, out, format, scalar_size, result.kind == "dfmf" ? result.dfmf.colour().model : btfx::colour_model::rgb);
    }
    write_s += std::chrono::duration<double>(std::chrono::steady_clock::now() - t2).count();
  };
  if (method == "texture-optimisation") {
    // Sec. 4.1's texture optimisation optimises eigen-texture rows of the whole output at once, so it needs the
    // TSVD sample itself and runs untiled.
    if (sample.kind != "fmf")
      btfx::detail::fail(btfx::errc::invalid_argument, "--method texture-optimisation needs an FMF (TSVD) sample: btfx convert --format fmf first");
    if (partial) btfx::detail::fail(btfx::errc::invalid_argument, "--tiles needs --method pixel (texture optimisation is not tiled)");
    auto e = btfx::texture_optimisation_extrapolator<default_features>().run(sample.tsvd, std::move(scans), p);
    topview = e.topview;
    for (index_t t = 0; t < e.btf.texels() && !distances.empty(); ++t) distances.planes()(t, 0) = float(e.matches.distance[size_t(t)]);
    const auto t0 = std::chrono::steady_clock::now();
    any_btf result;
    result.kind = "fmf";
    result.tsvd = std::move(e.btf);
    add_distances(e.matches.distance);
    r = std::move(static_cast<btfx::match_report&>(e));
    write_any_btf(result, out, format, scalar_size, btfx::colour_model::rgb);
    write_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    tile_count = tiles_done = 1;
  } else if (search == "default") {
    extrapolate_with(btfx::pixel_extrapolator<default_features, btfx::default_search>());
  } else if (search == "kd") {
    extrapolate_with(btfx::pixel_extrapolator<default_features, btfx::kd_search>());
  } else if (search == "brute") {
    extrapolate_with(btfx::pixel_extrapolator<default_features, btfx::brute_force_search>());
  } else if (search == "pca" || search == "pca-exact") {
    pca.exact = search == "pca-exact";
    extrapolate_with(btfx::pixel_extrapolator<default_features, btfx::pca_search>(btfx::pca_search(pca)));
  } else if (search == "pca-reduced") {
    btfx::pca_reduction_params rp;
    rp.components = pca.components;
    extrapolate_with(btfx::pixel_extrapolator<default_features, btfx::pca_reduced<btfx::kd_search>>(btfx::pca_reduced<btfx::kd_search>(rp)));
  } else if (search == "naive") {
    extrapolate_with(btfx::pixel_extrapolator<default_features, btfx::naive_search>());
  } else if (search == "random") {
    const btfx::random_search baseline(std::uint64_t(a.integer("seed", 1, 0, 1ll << 62)));
    extrapolate_with(btfx::pixel_extrapolator<default_features, btfx::random_search>(baseline));
  } else {
    btfx::detail::fail(btfx::errc::invalid_argument, "--search must be default, kd, brute, pca, pca-exact, pca-reduced, naive or random, got '", search, "'");
  }
  if (method != "texture-optimisation") {
    r.stage_seconds.emplace_back("search", search_s);
  }
  const double total = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();

  if (a.has("report")) {
    const std::string report = a.get("report", "");
    btfx::json_writer j;
    j.begin_object();
    j.value("sample", sample_path).value("sample_format", sample.kind).value("output_format", format).values("scans", a.list("scans")).value("output", out);
    j.begin_object("parameters")
        .value("radius", (long long)p.features.radius)
        .value("w_s", p.features.w_s)
        .value("w_c", p.features.w_c)
        .value("method", method)
        .value("search", search)
        .value("fine_descriptors", fine)
        .value("threads", btfx::resolve_threads(p.search.threads))
        .value("tile_size", (long long)p.tile_width)
        .end();
    j.value("dimensions", (long long)r.dimensions).value("width", (long long)out_w).value("height", (long long)out_h);
    j.begin_object("tiles")
        .value("part", (long long)part)
        .value("parts", (long long)parts)
        .value("count", (long long)tile_count)
        .end();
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
      for (size_t o = 0; o < 4; ++o) {
        j.begin_object()
            .value("orientation_deg", (long long)(o * 90))
            .value("rotation_deg", reg.transforms[o].rotation_deg)
            .value("dx_px", reg.transforms[o].dx)
            .value("dy_px", reg.transforms[o].dy)
            .value("feature_correlation", reg.correlation[o]);
        if (defocus) j.value("defocus_repaired_texels", (long long)defocus->blurred[o]);
        j.end();
      }
      j.end().end();
    }
    j.begin_object("match_distance").value("mean", distance_sum / double(std::max<size_t>(1, distance_count))).value("max", distance_max);
    // The per-texel map beside the report (btfx compare draws it); a part of a split job has only its tiles.
    if (!partial) {
      std::filesystem::path map(report);
      map.replace_extension(".match_distance.pfm");
      btfx::write_pfm(distances, map.string());
      j.value("map", map.filename().string());
    }
    j.end();
    j.begin_object("seconds").value("read", read_s).value("prepare_scans", prepare_s);
    for (const auto& [name, sec] : r.stage_seconds) j.value(name, sec);
    j.value("write", write_s).value("total", total).end();
    j.end();
    write_text(report, j.str());
  }
  if (registered)
    for (size_t o = 1; o < 4; ++o)
      std::printf("registered scan %zu deg: rotation %.3f deg, shift (%.2f, %.2f) px, feature correlation %.3f\n", o * 90,
                  reg.transforms[o].rotation_deg, reg.transforms[o].dx, reg.transforms[o].dy, reg.correlation[o]);
  std::printf("extrapolated %lldx%lld texels from a %lldx%lld sample (R = %lld, w_s = %g, w_c = %g, %lld dimensions) in %.3f s -> %s\n",
              (long long)out_w, (long long)out_h, (long long)in_w, (long long)in_h,
              (long long)p.features.radius, p.features.w_s, p.features.w_c, (long long)r.dimensions, total, out.c_str());
  if (partial)
    std::printf("part %lld of %lld: %lld tiles of %lld; join the parts with btfx merge\n", (long long)part, (long long)parts,
                (long long)tile_count, (long long)grid_size);
  return 0;
}

namespace {
const command_registrar extrapolate_registrar{{"extrapolate", "--sample S.btf --scans A B C D [--radius R] [--ws W] [--wc W] [--method pixel|texture-optimisation] [--search default|kd|brute|pca|pca-exact|pca-reduced|naive|random] [--eps E] [--pca-components P] [--pca-candidates C] --out OUT.btf [--format fmf|dfmf] [--precision f16|f32|f64] [--report R.json] [--calibration calib.json] [--register] [--repair-defocus] [--scan-dpi N] [--fine-descriptors] [--texel-dpi N] [--debug-dir DIR] [--tile-size T] [--tiles I/N] [--threads N] [--quiet]", &extrapolate}};
}  // namespace

}  // namespace cli
