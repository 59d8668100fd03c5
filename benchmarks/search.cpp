// Eq. 6 search policies on the paper's workload shape: a 128² sample, a 512² output, constraint vectors
// of simulated leather for the settings of Table 2. Figures go to docs/performance.md.
#include <btfx/extrap.hpp>
#include <btfx/features.hpp>
#include <btfx/sim/dome_simulator.hpp>
#include <btfx/sim/leather.hpp>
#include <btfx/sim/surface_map.hpp>

#include <catch2/catch.hpp>

#include <nanoflann.hpp>

#include <cstdio>

namespace {
using btfx::index_t;

btfx::image_set topviews(index_t x0, index_t size) {
  const auto map = btfx::sim::surface_map::of(btfx::sim::leather{}, x0, x0, size, size);
  const btfx::sim::dome_simulator<> dome(map, btfx::angular_sampling::coarse());
  btfx::image_set s;
  for (size_t o = 0; o < 4; ++o) s[o] = dome.render(btfx::direction::from_degrees(23.5, 90.0 * double(o)), {});
  return s;
}
struct workload {
  btfx::constraint_matrix sample, output;
};
workload make(index_t radius, double ws, double wc, index_t out_size) {
  static const btfx::image_set sample = topviews(192, 128), scans = topviews(0, 512);
  btfx::feature_params p;
  p.radius = radius;
  p.w_s = ws;
  p.w_c = wc;
  using eq5 = btfx::features<btfx::surface_descriptor, btfx::colour>;
  btfx::image_set cropped = scans;
  if (out_size < 512)
    for (auto& im : cropped) {
      btfx::image<float> c(out_size, out_size, im.channels());
      for (index_t y = 0; y < out_size; ++y)
        for (index_t x = 0; x < out_size; ++x)
          for (index_t ch = 0; ch < im.channels(); ++ch) c(x, y, ch) = im(x, y, ch);
      im = c;
    }
  return {eq5::compute(sample, p), eq5::compute(cropped, p)};
}
template <class Search>
btfx::match_result search(Search& s, const workload& w, double eps = 0) {
  s.build(w.sample);
  btfx::match_result r;
  btfx::search_params p;
  p.eps = eps;
  s.query(w.output, p, r);
  return r;
}
double recall(const btfx::match_result& got, const btfx::match_result& exact) {
  size_t ok = 0;
  for (size_t j = 0; j < got.distance.size(); ++j) ok += got.distance[j] <= (1 + 1e-6) * exact.distance[j] ? 1 : 0;
  return double(ok) / double(got.distance.size());
}
}  // namespace

TEST_CASE("search R = 0, w_s = 0, w_c = 1 (12 dimensions), 128² -> 512²", "[search][r0]") {
  const auto w = make(0, 0, 1, 512);
  btfx::kd_search kd;
  const auto exact = search(kd, w);
  BENCHMARK("kd_search exact (build + query)") { return search(kd, w).index[0]; };
  BENCHMARK("kd_search eps = 0.5") { return search(kd, w, 0.5).index[0]; };
  std::printf("recall kd eps 0.5: %.4f\n", recall(search(kd, w, 0.5), exact));
  btfx::brute_force_search bf;
  BENCHMARK("brute_force_search (blocked GEMM)") { return search(bf, w).index[0]; };
  // Baseline: stock nanoflann over an Eigen matrix, float distances, no tie handling.
  BENCHMARK("baseline: nanoflann KDTreeEigenMatrixAdaptor") {
    using tree_t = nanoflann::KDTreeEigenMatrixAdaptor<btfx::constraint_matrix, -1, nanoflann::metric_L2_Simple, true>;
    tree_t tree(int(w.sample.cols()), std::cref(w.sample), 16);
    std::vector<index_t> idx(size_t(w.output.rows()));
    btfx::parallel_for(w.output.rows(), 0, [&](index_t b, index_t e) {
      for (index_t j = b; j < e; ++j) {
        std::ptrdiff_t i = 0;
        float d = 0;
        nanoflann::KNNResultSet<float, std::ptrdiff_t> rs(1);
        rs.init(&i, &d);
        tree.index->findNeighbors(rs, w.output.row(j).data(), nanoflann::SearchParams());
        idx[size_t(j)] = index_t(i);
      }
    });
    return idx[0];
  };
}

TEST_CASE("search R = 1, w_s = 1, w_c = 10 (126 dimensions), 128² -> 256²", "[search][r1]") {
  const auto w = make(1, 1, 10, 256);
  btfx::brute_force_search bf;
  const auto exact = search(bf, w);
  BENCHMARK("brute_force_search exact") { return search(bf, w).index[0]; };
  btfx::kd_search kd;
  BENCHMARK("kd_search exact") { return search(kd, w).index[0]; };
  for (index_t comps : {8, 16, 32}) {
    btfx::pca_params pp;
    pp.components = comps;
    pp.candidates = 16;
    btfx::pca_search pca(pp);
    BENCHMARK("pca_search " + std::to_string(comps) + " components, 16 candidates") { return search(pca, w).index[0]; };
    std::printf("recall pca %lld/16: %.4f\n", (long long)comps, recall(search(pca, w), exact));
    pp.exact = true;
    btfx::pca_search certified(pp);
    BENCHMARK("pca_search exact (certified), " + std::to_string(comps) + " components") {
      return search(certified, w).index[0];
    };
  }
}

TEST_CASE("search R = 2, w_s = 1, w_c = 10 (350 dimensions), 128² -> 512²", "[search][r2]") {
  const auto w = make(2, 1, 10, 512);
  btfx::default_search chosen;  // certified pca_search with default_search::pca_components
  const auto exact = search(chosen, w);
  BENCHMARK("default_search (certified pca_search, 24 components)") { return search(chosen, w).index[0]; };
  for (index_t comps : {16, 32}) {
    btfx::pca_params pp;
    pp.components = comps;
    pp.exact = true;
    btfx::pca_search certified(pp);
    BENCHMARK("pca_search exact (certified), " + std::to_string(comps) + " components") {
      return search(certified, w).index[0];
    };
  }
  for (auto [comps, cands] :
       {std::pair<index_t, index_t>{8, 16}, {8, 32}, {12, 16}, {16, 8}, {16, 12}, {16, 16}, {24, 16}}) {
    btfx::pca_params pp;
    pp.components = comps;
    pp.candidates = cands;
    btfx::pca_search approx(pp);
    const std::string name = std::to_string(comps) + " components, " + std::to_string(cands) + " candidates";
    BENCHMARK("pca_search approximate, " + name) { return search(approx, w).index[0]; };
    std::printf("recall pca %s: %.5f\n", name.c_str(), recall(search(approx, w), exact));
  }
  btfx::brute_force_search bf;  // baseline: blocked GEMM in the full dimension
  BENCHMARK("baseline: brute_force_search exact") { return search(bf, w).index[0]; };
}

TEST_CASE("search R = 2 on PCA-reduced vectors: pca_reduced<kd_search>, 128² -> 512²", "[search][reduced]") {
  const auto w = make(2, 1, 10, 512);
  btfx::default_search chosen;
  const auto exact = search(chosen, w);
  for (index_t comps : {8, 12, 16}) {
    btfx::pca_reduction_params rp;
    rp.components = comps;
    btfx::pca_reduced<btfx::kd_search> reduced(rp);
    const std::string name = std::to_string(comps) + " components";
    BENCHMARK("pca_reduced<kd_search>, " + name) { return search(reduced, w).index[0]; };
    std::printf("recall pca_reduced %s: %.5f\n", name.c_str(), recall(search(reduced, w), exact));
  }
}
