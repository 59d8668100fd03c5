// btfx_table2: regenerates the paper's Table 2 (Sec. 4.1) on the built-in simulated materials — for every
// method the relative error e against the reference and the wall time of the extrapolation — as a Markdown
// table (table2.md) and a PNG of mean error against mean time with the Pareto front (table2.png).
//
//   btfx_table2 [OUT_DIR] [--size 512] [--sample 128] [--k 100] [--scenes leather,woven_cloth,...]
//               [--photos a.pat,b.png,...] [--photo-scale 2] [--threads N]
//
// --photos adds a scene per texture photograph (`sim::photo_material`: albedo and relief from the photo, e.g.
// the patterns of Debian's gimp-data); --scenes "" drops the built-in ones. The last two rows are the bounds
// every texel copy lies between: the copy oracle (the sample texel of nearest ABRDF) and a random copy.
// OUT_DIR defaults to $BTFX_TABLE2_DIR, else ./table2. Ground truths (reference, cut-out, four scans) are
// cached in OUT_DIR/cache as Bonn FMF and PFM files, so a second run only extrapolates.
#include "plot.hpp"

#include <btfx/btf/relative_error.hpp>
#include <btfx/extrap.hpp>
#include <btfx/io/fmf.hpp>
#include <btfx/io/image_io.hpp>
#include <btfx/io/pfm.hpp>
#include <btfx/render/perceptual_error.hpp>
#include <btfx/sim/catalogue.hpp>
#include <btfx/sim/ground_truth.hpp>
#include <btfx/sim/photo_material.hpp>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>
#include <iostream>
#include <sstream>

namespace {
using btfx::index_t;
namespace fs = std::filesystem;

struct options {
  fs::path out = std::getenv("BTFX_TABLE2_DIR") ? std::getenv("BTFX_TABLE2_DIR") : "table2";
  index_t size = 512, sample = 128, k = 100;
  unsigned threads = 0;
  std::vector<std::string> scenes = btfx::sim::scene_names();
  std::vector<std::string> photos;  ///< texture photographs, one scene each (named by the file's stem)
  double photo_scale = 2.0;         ///< texels per photo pixel
};

std::vector<std::string> split(const std::string& list) {
  std::vector<std::string> out;
  std::stringstream ss(list);
  for (std::string s; std::getline(ss, s, ',');)
    if (!s.empty()) out.push_back(s);
  return out;
}

options parse(int argc, char** argv) {
  options o;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    auto value = [&]() -> std::string {
      if (i + 1 >= argc) throw std::runtime_error(a + " needs a value");
      return argv[++i];
    };
    if (a == "--size") o.size = std::stol(value());
    else if (a == "--sample") o.sample = std::stol(value());
    else if (a == "--k") o.k = std::stol(value());
    else if (a == "--threads") o.threads = unsigned(std::stoul(value()));
    else if (a == "--scenes") o.scenes = split(value());
    else if (a == "--photos") o.photos = split(value());
    else if (a == "--photo-scale") o.photo_scale = std::stod(value());
    else if (!a.empty() && a[0] != '-') o.out = a;
    else throw std::runtime_error("unknown option " + a);
  }
  return o;
}

/// The ground truth of Sec. 4.1 for one scene, from the cache or simulated (and then cached).
/// `scene` is a built-in scene's name or the path of a photograph (`--photos`).
btfx::sim::ground_truth<float> ground_truth(const std::string& scene, const options& o) {
  const fs::path dir = o.out / "cache";
  const bool photo = std::find(o.photos.begin(), o.photos.end(), scene) != o.photos.end();
  const std::string stem = (photo ? "photo_" + fs::path(scene).stem().string() : scene) + "_" + std::to_string(o.size) +
                           "_" + std::to_string(o.sample) + "_k" + std::to_string(o.k);
  const fs::path ref = dir / (stem + "_reference.btf"), cut = dir / (stem + "_sample.btf");
  auto scan = [&](size_t i) { return dir / (stem + "_scan" + std::to_string(90 * i) + ".pfm"); };
  btfx::sim::ground_truth<float> g;
  if (fs::exists(ref) && fs::exists(cut) && fs::exists(scan(3))) {
    g.reference = btfx::read_fmf<float>(ref.string());
    g.sample = btfx::read_fmf<float>(cut.string());
    for (size_t i = 0; i < 4; ++i) g.scans[i] = btfx::read_pfm(scan(i).string());
    return g;
  }
  std::fprintf(stderr, "simulating %s (%ld² material, %ld² cut-out, k = %ld) ...\n", scene.c_str(), long(o.size),
               long(o.sample), long(o.k));
  btfx::sim::ground_truth_params p;
  p.size = o.size;
  p.sample_size = o.sample;
  p.sample_x = p.sample_y = (o.size - o.sample) / 2;
  p.compression.components = o.k;
  p.compression.power_iterations = 1;
  p.threads = o.threads;
  if (photo) {
    btfx::sim::photo_params pp;
    pp.texels_per_pixel = o.photo_scale;
    g = btfx::sim::simulate_ground_truth(btfx::sim::photo_material(btfx::read_display_image(scene), pp), p);
  } else {
    g = btfx::sim::visit_scene(scene, 1, [&](const auto& s) { return btfx::sim::simulate_ground_truth(s, p); });
  }
  fs::create_directories(dir);
  btfx::write_fmf(g.reference, ref.string());
  btfx::write_fmf(g.sample, cut.string());
  for (size_t i = 0; i < 4; ++i) btfx::write_pfm(g.scans[i], scan(i).string());
  return g;
}

struct method {
  std::string name;
  std::function<btfx::tsvd_btf<float>(const btfx::sim::ground_truth<float>&)> run;
  bool bound = false;  ///< the oracle or the random copy: a reference point, not a method a user can run
};

btfx::extrapolation_params setting(index_t radius, double ws, double wc, unsigned threads, double eps = 0) {
  btfx::extrapolation_params p;
  p.features.radius = radius;
  p.features.w_s = ws;
  p.features.w_c = wc;
  p.search.threads = threads;
  p.search.eps = eps;
  return p;
}

// Policies hold their index and are not copyable: make one per run.
template <class Search>
Search make_search([[maybe_unused]] const btfx::pca_params& pca) {
  if constexpr (std::is_same_v<Search, btfx::pca_search>) return Search(pca);
  else return Search();
}

template <class Search>
method pixelwise(std::string name, btfx::extrapolation_params p, btfx::pca_params pca = {}) {
  return {std::move(name), [p, pca](const btfx::sim::ground_truth<float>& g) {
            btfx::pixel_extrapolator<btfx::features<btfx::surface_descriptor, btfx::colour>, Search> ex(
                make_search<Search>(pca));
            return ex.run(g.sample, g.scans, p).btf;
          }};
}

/// K-nearest regression of eigen-texture rows on Eq. 6's constraints (R = 0, colour).
method knn(std::string name, index_t k, double bandwidth, unsigned threads) {
  return {std::move(name), [=](const btfx::sim::ground_truth<float>& g) {
            btfx::knn_regression_params kp;
            kp.neighbours = k;
            kp.bandwidth = bandwidth;
            return btfx::knn_regression_extrapolator<>(kp).run(g.sample, g.scans, setting(0, 0, 1, threads)).btf;
          }};
}

/// Eq. 6 (k = 1) or K-nearest regression in the ridge metric learned on the sample, optionally with the residual
/// model.
method learned(std::string name, index_t radius, double ws, double wc, index_t k, unsigned threads,
               bool residual = false) {
  return {std::move(name), [=](const btfx::sim::ground_truth<float>& g) {
            using features = btfx::features<btfx::surface_descriptor, btfx::colour>;
            btfx::learned_metric<> metric(g.sample.eigen_textures());
            if (k == 1)
              return btfx::pixel_extrapolator<features, btfx::learned_metric<>>(metric)
                  .run(g.sample, g.scans, setting(radius, ws, wc, threads))
                  .btf;
            btfx::knn_regression_params kp;
            kp.neighbours = k;
            kp.residual = residual;
            return btfx::knn_regression_extrapolator<features, btfx::learned_metric<>>(kp, metric)
                .run(g.sample, g.scans, setting(radius, ws, wc, threads))
                .btf;
          }};
}

/// A bound of Sec. 4.1's e for texel copies, as a row: the oracle needs the reference, which only a benchmark has.
method bound(std::string name, bool oracle, unsigned threads) {
  return {std::move(name),
          [oracle, threads](const btfx::sim::ground_truth<float>& g) {
            btfx::search_params sp;
            sp.threads = threads;
            const btfx::match_result m = oracle ? btfx::copy_oracle_match(g.reference, g.sample, sp)
                                                : btfx::random_copy_match(g.reference, g.sample, sp);
            return btfx::texel_copy(g.sample, m, g.reference.width(), g.reference.height());
          },
          true};
}

btfx::pca_params pca(index_t components, index_t candidates) {
  btfx::pca_params p;
  p.components = components;
  p.candidates = candidates;
  return p;
}

/// A scene's name in the table: a photograph by its file's stem.
std::string label(const std::string& scene) {
  return scene.find('/') != std::string::npos || scene.find('.') != std::string::npos ? fs::path(scene).stem().string()
                                                                                      : scene;
}

std::vector<method> methods(unsigned t) {
  return {
      pixelwise<btfx::default_search>("R = 0, w_s = 0, w_c = 1 (kd, exact)", setting(0, 0, 1, t)),
      pixelwise<btfx::default_search>("R = 0, w_s = 1, w_c = 0 (kd, exact)", setting(0, 1, 0, t)),
      pixelwise<btfx::default_search>("R = 1, w_s = 1, w_c = 10 (certified PCA, exact)", setting(1, 1, 10, t)),
      pixelwise<btfx::default_search>("R = 2, w_s = 1, w_c = 10 (certified PCA, exact)", setting(2, 1, 10, t)),
      {"Texture optimisation (4, 2, 1; R = 8)",
       [t](const btfx::sim::ground_truth<float>& g) {
         btfx::texture_optimisation_extrapolator<> to;
         return to.run(g.sample, g.scans, setting(0, 0, 1, t)).btf;
       }},
      pixelwise<btfx::kd_search>("R = 0, w_c = 1, kd eps = 0.5", setting(0, 0, 1, t, 0.5)),
      pixelwise<btfx::kd_search>("R = 0, w_c = 1, kd eps = 2", setting(0, 0, 1, t, 2)),
      pixelwise<btfx::pca_search>("R = 1, w_s = 1, w_c = 10, PCA 16 / 16 candidates", setting(1, 1, 10, t),
                                  pca(16, 16)),
      pixelwise<btfx::pca_search>("R = 2, w_s = 1, w_c = 10, PCA 16 / 12 candidates", setting(2, 1, 10, t),
                                  pca(16, 12)),
      pixelwise<btfx::pca_search>("R = 2, w_s = 1, w_c = 10, PCA 8 / 4 candidates", setting(2, 1, 10, t), pca(8, 4)),
      knn("K-nearest regression, K = 4, R = 0 colour (kd)", 4, 1.0, t),
      knn("K-nearest regression, K = 8, R = 0 colour (kd)", 8, 1.0, t),
      knn("K-nearest regression, K = 16, R = 0 colour (kd)", 16, 1.0, t),
      knn("K-nearest regression, K = 16, bandwidth 0.5 (kd)", 16, 0.5, t),
      learned("Learned metric, R = 0 colour", 0, 0, 1, 1, t),
      learned("Learned metric, R = 1, w_s = 1, w_c = 10", 1, 1, 10, 1, t),
      learned("Learned metric + K-nearest K = 4, R = 0", 0, 0, 1, 4, t),
      learned("Learned metric + K-nearest K = 8, R = 0", 0, 0, 1, 8, t),
      learned("Learned metric + K-nearest K = 4, R = 1, w_s = 1, w_c = 10", 1, 1, 10, 4, t),
      learned("Learned metric + K-nearest K = 4 + residual model, R = 1, w_s = 1 (--method knn)", 1, 1, 1, 4, t, true),
      learned("Learned metric + K-nearest K = 4 + residual model, R = 0", 0, 0, 1, 4, t, true),
      bound("Copy oracle (nearest ABRDF; the bound of every copy)", true, t),
      bound("Random copy (the baseline)", false, t),
  };
}
}  // namespace

int main(int argc, char** argv) try {
  const options o = parse(argc, argv);
  fs::create_directories(o.out);
  const auto ms = methods(o.threads);
  const size_t oracle_row = ms.size() - 2;
  std::vector<std::vector<std::pair<double, double>>> cells(ms.size());  // [method][scene] = (e %, s)
  // [method]: sums over scenes of the perceptual SSIM and the detail ratio (fidelity.md#sharpness)
  std::vector<double> ssim_sum(ms.size(), 0.0), detail_sum(ms.size(), 0.0);
  std::vector<std::string> scenes = o.scenes;
  scenes.insert(scenes.end(), o.photos.begin(), o.photos.end());
  for (const auto& scene : scenes) {
    const auto g = ground_truth(scene, o);
    for (size_t m = 0; m < ms.size(); ++m) {
      const auto t0 = std::chrono::steady_clock::now();
      const auto btf = ms[m].run(g);
      const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      const double e = btfx::relative_error(g.reference, btf).percent;
      cells[m].emplace_back(e, s);
      btfx::perceptual_params pp;
      pp.threads = o.threads;
      const auto look = btfx::perceptual_error(g.reference, btf, pp);
      ssim_sum[m] += look.mean_ssim, detail_sum[m] += look.detail_ratio;
      std::fprintf(stderr, "%-14s %-52s e = %7.3f %%  %8.3f s  SSIM %.4f  detail %.3f\n", label(scene).c_str(),
                   ms[m].name.c_str(), e, s, look.mean_ssim, look.detail_ratio);
    }
  }
  std::ofstream md(o.out / "table2.md");
  md << "Relative error e (%, Sec. 4.1, compressed domain) and wall time (s) of the extrapolation (topview images,\n"
     << "features, search, copy; not the simulation), " << o.sample << "² sample → " << o.size
     << "² output, k = " << o.k << ", threads = " << btfx::resolve_threads(o.threads) << ".\n\n| # | method |";
  for (const auto& s : scenes) md << " " << label(s) << " e | s |";
  md << " mean e | mean s | gap closed | SSIM | detail |\n|---|---|";
  for (size_t i = 0; i <= scenes.size(); ++i) md << "---|---|";
  md << "---|---|---|";
  md << "\n";
  std::vector<btfx_bench::plot_point> pts;
  char buf[64];
  for (size_t m = 0; m < ms.size(); ++m) {
    md << "| " << m + 1 << " | " << ms[m].name << " |";
    double se = 0, ss = 0;
    for (const auto& [e, s] : cells[m]) {
      std::snprintf(buf, sizeof buf, " %.2f | %.2f |", e, s);
      md << buf;
      se += e, ss += s;
    }
    const double n = double(std::max<size_t>(1, cells[m].size()));
    // (e of Eq. 6 − e) / (e of Eq. 6 − e of the oracle), averaged over scenes: 0 is Eq. 6, 1 is the oracle.
    double closed = 0;
    for (size_t c = 0; c < cells[m].size(); ++c) {
      const double eq6 = cells[0][c].first, best = cells[oracle_row][c].first;
      closed += eq6 - best > 1e-9 ? (eq6 - cells[m][c].first) / (eq6 - best) : 0.0;
    }
    std::snprintf(buf, sizeof buf, " %.2f | %.2f | %.2f | %.4f | %.3f |\n", se / n, ss / n, closed / n, ssim_sum[m] / n,
                  detail_sum[m] / n);
    md << buf;
    if (!ms[m].bound) pts.push_back({ss / n, se / n, int(m + 1), ms[m].name});
  }
  // The paper's finding: texture optimisation has the lowest e except on wood. Count it here.
  int beats = 0;
  for (size_t s = 0; s < scenes.size(); ++s) beats += cells[4][s].first < cells[0][s].first ? 1 : 0;
  md << "\nTexture optimisation (row 5) beats pixel-wise R = 0 (row 1) on e on " << beats << " of " << scenes.size()
     << " scenes.\n\n\"Gap closed\": the mean over scenes of (e of row 1 − e) / (e of row 1 − e of the copy oracle).\n"
     << "SSIM and detail: the means over scenes of perceptual_error's mean SSIM and detail ratio against the "
        "reference\n"
     << "(1 keeps the reference's high-frequency energy; below 1 is blur).\n\n"
     << "Pareto-optimal over the means of the methods (the bounds left out; no other row is both faster and more\n"
     << "accurate):";
  for (size_t i : btfx_bench::pareto_front(pts)) md << " " << pts[i].label;
  md << ". Plot: table2.svg, table2.png (x: mean time in s, log axis; y: mean e in %; each row a numbered point named "
        "in\n"
     << "the legend; the line: the Pareto front).\n";
  btfx_bench::write_pareto_plot(pts, (o.out / "table2.png").string());
  std::fprintf(stderr, "wrote %s, %s and table2.svg\n", (o.out / "table2.md").c_str(), (o.out / "table2.png").c_str());
  return 0;
} catch (const std::exception& e) {
  std::fprintf(stderr, "btfx_table2: %s\n", e.what());
  return 1;
}
