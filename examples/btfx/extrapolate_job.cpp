// The job of `btfx extrapolate` and `btfx-mpi extrapolate`: options, inputs, scan preparation, summary.
#include "extrapolate_job.hpp"

#include <btfx/features/feature_figures.hpp>
#include <btfx/pipeline/read_scans.hpp>

#include "bonn_files.hpp"
#include "calibration_file.hpp"
#include "pictures.hpp"

#include <cmath>
#include <cstdio>

namespace cli {

namespace {
/// `--tiles I/N`: tile range I (1 … N) of N.
btfx::tile_part parse_tile_range(const std::string& s) {
  const size_t slash = s.find('/');
  if (slash == std::string::npos)
    btfx::fail(btfx::errc::invalid_argument, "--tiles must be I/N (tile range I of N, 1 ≤ I ≤ N), got '", s, "'");
  btfx::tile_part t;
  t.parts = index_t(args::parse_integer(s.substr(slash + 1), "--tiles N", 1, 1 << 20));
  t.part = index_t(args::parse_integer(s.substr(0, slash), "--tiles I", 1, t.parts));
  return t;
}
/// "tile k of n" on stderr, at most twice a second.
void show_progress(index_t done, index_t total) {
  static std::chrono::steady_clock::time_point last{};
  const auto now = std::chrono::steady_clock::now();
  if (done < total && now - last < std::chrono::milliseconds(500)) return;
  last = now;
  std::fprintf(stderr, "\rextrapolate: tile %lld of %lld (%.0f%%)%s", (long long)done, (long long)total,
               100.0 * double(done) / double(std::max<index_t>(1, total)), done == total ? "\n" : "");
  std::fflush(stderr);
}
}  // namespace

const char* const extrapolate_usage =
    "--sample S.btf --scans A B C D [--radius R] [--ws W] [--wc W] [--method pixel|texture-optimisation|knn] "
    "[--neighbours K] [--bandwidth H] [--metric learned|euclidean] [--residual on|off] [--search "
    "default|kd|brute|pca|pca-exact|pca-reduced|naive|random] [--eps E] [--pca-components P] [--pca-candidates C] "
    "--out OUT.btf [--format fmf|dfmf] [--precision f16|f32|f64] [--report R.json] [--calibration calib.json] "
    "[--register] [--max-shift MM] [--same-light auto|always|never] [--repair-defocus] [--scan-dpi N] "
    "[--fine-descriptors] [--texel-dpi N] [--debug-dir "
    "DIR] "
    "[--tile-size T] [--tiles I/N] [--threads N] [--quiet]";

extrapolate_job parse_extrapolate_job(const std::vector<std::string>& argv) {
  extrapolate_job job;
  job.start = std::chrono::steady_clock::now();
  const args a(argv,
               {"sample",      "radius",     "ws",        "wc",        "out",       "report",         "threads",
                "search",      "seed",       "format",    "precision", "eps",       "pca-components", "pca-candidates",
                "calibration", "scan-dpi",   "texel-dpi", "debug-dir", "max-shift", "method",         "tile-size",
                "tiles",       "neighbours", "bandwidth", "metric",    "residual",  "same-light"},
               {"register", "repair-defocus", "fine-descriptors", "quiet"}, {"scans"});
  job.sample_path = a.required("sample");
  btfx::extrapolation_output& out = job.out;
  out.path = a.required("out");
  if (!a.has("scans")) btfx::fail(btfx::errc::invalid_argument, "missing --scans A B C D (0°, 90°, 180°, 270°)");
  btfx::pipeline_params& p = job.p;
  btfx::extrapolation_params& e = p.extrapolation;
  p.method = btfx::parse_extrapolation_method(a.get("method", "pixel"), "--method");
  const bool knn = p.method == btfx::extrapolation_method::knn_regression;
  // K-nearest regression's defaults: R = 1 with the surface descriptor and the residual model, the lowest e
  // on the photograph set (docs/fidelity.md); Eq. 6's are R = 0, colour only.
  e.features.radius = a.integer("radius", knn ? 1 : 0, 0, 64);
  e.features.w_s = a.real("ws", knn ? 1.0 : 0.0);
  e.features.w_c = a.real("wc", 1.0);
  e.search.threads = unsigned(a.integer("threads", 0, 0, 1024));
  job.threads_given = a.has("threads");
  btfx::features<btfx::surface_descriptor, btfx::colour>::check(e.features);
  e.search.eps = a.real("eps", 0.0);
  if (e.search.eps < 0) btfx::fail(btfx::errc::invalid_argument, "--eps must be ≥ 0, got ", e.search.eps);
  e.tile_width = e.tile_height = a.integer("tile-size", 256, 1, 1 << 20);
  if ((a.has("neighbours") || a.has("bandwidth") || a.has("metric") || a.has("residual")) && !knn)
    btfx::fail(btfx::errc::invalid_argument, "--neighbours, --bandwidth, --metric and --residual need --method knn");
  const std::string residual = a.get("residual", "on");
  if (residual != "on" && residual != "off")
    btfx::fail(btfx::errc::invalid_argument, "--residual must be on or off, got '", residual, "'");
  p.knn.residual = residual == "on";
  const std::string metric = a.get("metric", "learned");
  if (metric != "learned" && metric != "euclidean")
    btfx::fail(btfx::errc::invalid_argument, "--metric must be learned or euclidean, got '", metric, "'");
  p.knn_learned_metric = metric == "learned";
  p.knn.neighbours = a.integer("neighbours", p.knn.neighbours, 1, 4096);
  p.knn.bandwidth = a.real("bandwidth", p.knn.bandwidth);
  if (!(p.knn.bandwidth >= 0) || !std::isfinite(p.knn.bandwidth))
    btfx::fail(btfx::errc::invalid_argument, "--bandwidth must be a finite number ≥ 0, got ", p.knn.bandwidth);
  p.search = btfx::parse_search_choice(a.get("search", "default"), "--search");
  p.search_params.pca.components = a.integer("pca-components", 16, 1, 4096);
  p.search_params.pca.candidates = a.integer("pca-candidates", 16, 1, 4096);
  p.search_params.seed = std::uint64_t(a.integer("seed", 1, 0, 1ll << 62));
  btfx::scan_preparation_params& s = p.preparation;
  if (a.has("scan-dpi")) s.scan_dpi = a.real("scan-dpi", 0);
  if (a.has("texel-dpi")) s.texel_dpi = a.real("texel-dpi", 0);
  s.register_scans = a.has("register");
  if (a.has("max-shift")) s.max_shift_mm = a.real("max-shift", 0);
  if (a.has("same-light")) s.same_light = btfx::parse_same_light_use(a.get("same-light", ""), "--same-light");
  s.repair_defocus = a.has("repair-defocus");
  s.fine_descriptors = a.has("fine-descriptors");
  out.report = a.get("report", "");
  out.format = parse_format(a);
  out.scalar_size = parse_precision(a.get("precision", "f32"));
  if (a.has("tiles")) out.tiles = parse_tile_range(a.get("tiles", ""));
  if (!a.has("quiet")) out.progress = show_progress;
  btfx::raw_scans& raw = job.raw;
  raw.files = a.list("scans");
  std::vector<std::string> inputs = raw.files;
  inputs.push_back(job.sample_path);
  if (a.has("calibration")) inputs.push_back(s.calibration_file = a.get("calibration", ""));
  for (const std::string& o : btfx::output_files(out)) btfx::require_not_an_input(o, inputs);  // before any work

  job.debug_dir = a.get("debug-dir", "");
  return job;
}

prepared_job read_and_prepare(extrapolate_job& job, bool pictures) {
  btfx::btf_file sample = btfx::btf_file::read(job.sample_path);
  btfx::scan_preparation_params& s = job.p.preparation;
  if (!s.calibration_file.empty()) s.calibration = read_calibration(s.calibration_file);
  if (job.read_scan)  // a row share (btfx-mpi)
    for (size_t o = 0; o < 4; ++o) job.raw.images[o] = job.read_scan(job.raw.files[o]);
  else job.raw = btfx::read_scans(job.raw.files, sample, job.p);  // large scans binned as they are read
  job.out.read_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - job.start).count();
  btfx::prepared_scans prepared = btfx::prepare_scans(std::move(job.raw), sample, job.p);
  prepared.images.first_row = job.first_row, prepared.images.whole_rows = job.whole_rows;
  if (pictures && prepared.defocus)
    for (size_t o = 0; o < 4; ++o)
      std::printf("defocus repair, scan %zu deg: %lld texels\n", o * 90,
                  static_cast<long long>(prepared.defocus->blurred[o]));
  if (pictures && !job.debug_dir.empty()) {
    const std::string& debug = job.debug_dir;
    make_folder(debug);
    for (size_t o = 0; o < 4; ++o)
      write_preview(prepared.images[o], debug + "/aligned_" + std::to_string(o * 90) + ".png");
    write_feature_figures(debug, btfx::sample_topviews(sample, prepared), prepared.images);
    if (prepared.registration)
      btfx::write_png_srgb8(btfx::registration_figure(prepared.images), debug + "/registration.png");
  }
  return {std::move(sample), std::move(prepared)};
}

void print_extrapolation_summary(const extrapolate_job& job, const btfx::extrapolation_report& r) {
  const btfx::extrapolation_params& e = job.p.extrapolation;
  if (r.registration)
    for (size_t o = 1; o < 4; ++o)
      std::printf("registered scan %zu deg: rotation %.3f deg, shift (%.2f, %.2f) px, feature correlation %.3f\n",
                  o * 90, r.registration->transforms[o].rotation_deg, r.registration->transforms[o].dx,
                  r.registration->transforms[o].dy, r.registration->correlation[o]);
  std::printf(
      "extrapolated %lldx%lld texels from a %lldx%lld sample (R = %lld, w_s = %g, w_c = %g, %lld dimensions) in %.3f s "
      "-> %s\n",
      (long long)r.width, (long long)r.height, (long long)r.sample_width, (long long)r.sample_height,
      (long long)e.features.radius, e.features.w_s, e.features.w_c, (long long)r.dimensions, r.total_seconds,
      job.out.path.c_str());
  if (r.split)
    std::printf("part %lld of %lld: %lld tiles of %lld; join the parts with btfx merge\n", (long long)r.part,
                (long long)r.parts, (long long)r.tile_count, (long long)r.grid_tiles);
}

}  // namespace cli
