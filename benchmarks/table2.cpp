// btfx_table2: regenerates the paper's Table 2 (Sec. 4.1) on the built-in simulated materials — for every
// method the relative error e against the reference and the wall time of the extrapolation — as a Markdown
// table (table2.md) and a PNG of mean error against mean time with the Pareto front (table2.png).
//
//   btfx_table2 [OUT_DIR] [--size 512] [--sample 128] [--k 100] [--scenes leather,woven_cloth,...] [--threads N]
//
// OUT_DIR defaults to $BTFX_TABLE2_DIR, else ./table2. Ground truths (reference, cut-out, four scans) are
// cached in OUT_DIR/cache as Bonn FMF and PFM files, so a second run only extrapolates.
#include "plot.hpp"

#include <btfx/btf/relative_error.hpp>
#include <btfx/extrap.hpp>
#include <btfx/io/fmf.hpp>
#include <btfx/io/pfm.hpp>
#include <btfx/sim/catalogue.hpp>
#include <btfx/sim/ground_truth.hpp>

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
};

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
    else if (a == "--scenes") {
      o.scenes.clear();
      std::stringstream ss(value());
      for (std::string s; std::getline(ss, s, ',');) o.scenes.push_back(s);
    } else if (!a.empty() && a[0] != '-') o.out = a;
    else throw std::runtime_error("unknown option " + a);
  }
  return o;
}

/// The ground truth of Sec. 4.1 for one scene, from the cache or simulated (and then cached).
btfx::sim::ground_truth<float> ground_truth(const std::string& scene, const options& o) {
  const fs::path dir = o.out / "cache";
  const std::string stem = scene + "_" + std::to_string(o.size) + "_" + std::to_string(o.sample) + "_k" + std::to_string(o.k);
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
  g = btfx::sim::visit_scene(scene, 1, [&](const auto& s) { return btfx::sim::simulate_ground_truth(s, p); });
  fs::create_directories(dir);
  btfx::write_fmf(g.reference, ref.string());
  btfx::write_fmf(g.sample, cut.string());
  for (size_t i = 0; i < 4; ++i) btfx::write_pfm(g.scans[i], scan(i).string());
  return g;
}

struct method {
  std::string name;
  std::function<btfx::tsvd_btf<float>(const btfx::sim::ground_truth<float>&)> run;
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

template <class Search>
method pixelwise(std::string name, btfx::extrapolation_params p, btfx::pca_params pca = {}) {
  return {std::move(name), [p, pca](const btfx::sim::ground_truth<float>& g) {
            // policies hold their index and are not copyable: make one per run
            auto make = [&] {
              if constexpr (std::is_same_v<Search, btfx::pca_search>) return Search(pca);
              else return Search();
            };
            btfx::pixel_extrapolator<btfx::features<btfx::surface_descriptor, btfx::colour>, Search> ex(make());
            return ex.run(g.sample, g.scans, p).btf;
          }};
}

btfx::pca_params pca(index_t components, index_t candidates) {
  btfx::pca_params p;
  p.components = components;
  p.candidates = candidates;
  return p;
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
      pixelwise<btfx::pca_search>("R = 1, w_s = 1, w_c = 10, PCA 16 / 16 candidates", setting(1, 1, 10, t), pca(16, 16)),
      pixelwise<btfx::pca_search>("R = 2, w_s = 1, w_c = 10, PCA 16 / 12 candidates", setting(2, 1, 10, t), pca(16, 12)),
      pixelwise<btfx::pca_search>("R = 2, w_s = 1, w_c = 10, PCA 8 / 4 candidates", setting(2, 1, 10, t), pca(8, 4)),
  };
}
}  // namespace

int main(int argc, char** argv) try {
  const options o = parse(argc, argv);
  fs::create_directories(o.out);
  const auto ms = methods(o.threads);
  std::vector<std::vector<std::pair<double, double>>> cells(ms.size());  // [method][scene] = (e %, s)
  for (const auto& scene : o.scenes) {
    const auto g = ground_truth(scene, o);
    for (size_t m = 0; m < ms.size(); ++m) {
      const auto t0 = std::chrono::steady_clock::now();
      const auto btf = ms[m].run(g);
      const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      const double e = btfx::relative_error(g.reference, btf).percent;
      cells[m].emplace_back(e, s);
      std::fprintf(stderr, "%-14s %-52s e = %7.3f %%  %8.3f s\n", scene.c_str(), ms[m].name.c_str(), e, s);
    }
  }
  std::ofstream md(o.out / "table2.md");
  md << "Relative error e (%, Sec. 4.1, compressed domain) and wall time (s) of the extrapolation (topview images,\n"
     << "features, search, copy; not the simulation), " << o.sample << "² sample → " << o.size << "² output, k = " << o.k
     << ", threads = " << btfx::resolve_threads(o.threads) << ".\n\n| # | method |";
  for (const auto& s : o.scenes) md << " " << s << " e | s |";
  md << " mean e | mean s |\n|---|---|";
  for (size_t i = 0; i <= o.scenes.size(); ++i) md << "---|---|";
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
    std::snprintf(buf, sizeof buf, " %.2f | %.2f |\n", se / n, ss / n);
    md << buf;
    pts.push_back({ss / n, se / n, int(m + 1), ms[m].name});
  }
  // The paper's finding: texture optimisation has the lowest e except on wood. Count it here.
  int beats = 0;
  for (size_t s = 0; s < o.scenes.size(); ++s) beats += cells[4][s].first < cells[0][s].first ? 1 : 0;
  md << "\nTexture optimisation (row 5) beats pixel-wise R = 0 (row 1) on e on " << beats << " of " << o.scenes.size()
     << " scenes.\n\nPareto-optimal over the means (no other row is both faster and more accurate):";
  for (size_t i : btfx_bench::pareto_front(pts)) md << " " << pts[i].label;
  md << ". Plot: table2.svg, table2.png (x: mean time in s, log axis; y: mean e in %; each row a numbered point named in\n"
     << "the legend; the line: the Pareto front).\n";
  btfx_bench::write_pareto_plot(pts, (o.out / "table2.png").string());
  std::fprintf(stderr, "wrote %s, %s and table2.svg\n", (o.out / "table2.md").c_str(), (o.out / "table2.png").c_str());
  return 0;
} catch (const std::exception& e) {
  std::fprintf(stderr, "btfx_table2: %s\n", e.what());
  return 1;
}
