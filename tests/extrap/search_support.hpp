#pragma once
// Data and helpers for the search-policy tests: random, texture-like and duplicate-heavy constraint vectors,
// a run helper, recall by distance and the comparison against the naive reference for 1, 2, 3 threads.
#include <btfx/extrap.hpp>
#include <btfx/features.hpp>
#include <btfx/sim/dome_simulator.hpp>
#include <btfx/sim/ground_truth.hpp>
#include <btfx/sim/leather.hpp>
#include <btfx/sim/surface_map.hpp>

#include <catch2/catch.hpp>

#include <cmath>
#include <random>

namespace btfx_test {

/// The ground truth of Sec. 4.1 at test size: a size² material, its sample² cut-out, k = 8.
template <class Scene = btfx::sim::leather>
btfx::sim::ground_truth<float> small_ground_truth(btfx::index_t size = 48, btfx::index_t sample = 24,
                                                  const Scene& scene = {}) {
  btfx::sim::ground_truth_params gp;
  gp.size = size;
  gp.sample_size = sample;
  gp.compression.components = 8;
  gp.compression.block_columns = 512;
  return btfx::sim::simulate_ground_truth(scene, gp);
}

/// Uniform points in [0, 1)^d; with `quantum`, rounded to its multiples (duplicate-heavy).
inline btfx::constraint_matrix random_points(btfx::index_t n, btfx::index_t d, unsigned seed, float quantum = 0) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<float> u(0.f, 1.f);
  btfx::constraint_matrix m(n, d);
  for (btfx::index_t i = 0; i < m.size(); ++i) {
    const float v = u(rng);
    m.data()[i] = quantum > 0 ? std::round(v / quantum) * quantum : v;
  }
  return m;
}

/// The four topview images of a simulated leather patch (texture-like: correlated, clustered).
inline btfx::image_set leather_topviews(btfx::index_t size, btfx::index_t x0) {
  const auto map = btfx::sim::surface_map::of(btfx::sim::leather{}, x0, 0, size, size);
  const btfx::sim::dome_simulator<> dome(map, btfx::angular_sampling::coarse());
  btfx::image_set s;
  for (size_t o = 0; o < 4; ++o) s[o] = dome.render(btfx::direction::from_degrees(23.5, 90.0 * double(o)), {});
  return s;
}

/// Extended constraint vectors (w_s = 1, w_c = 10, radius R) of a leather patch.
inline btfx::constraint_matrix leather_vectors(btfx::index_t size, btfx::index_t radius, btfx::index_t x0) {
  btfx::feature_params p;
  p.radius = radius;
  p.w_s = 1;
  p.w_c = 10;
  return btfx::features<btfx::surface_descriptor, btfx::colour>::compute(leather_topviews(size, x0), p);
}

template <class Search>
btfx::match_result search_with(Search& s, const btfx::constraint_matrix& data, const btfx::constraint_matrix& q,
                               unsigned threads = 2) {
  s.build(data);
  btfx::match_result r;
  btfx::search_params p;
  p.threads = threads;
  s.query(q, p, r);
  return r;
}

/// Recall by distance: a match counts when d ≤ (1 + 1e-6) · d_exact.
inline double recall_by_distance(const btfx::match_result& got, const btfx::match_result& exact) {
  size_t ok = 0;
  for (size_t j = 0; j < got.distance.size(); ++j) ok += got.distance[j] <= (1 + 1e-6) * exact.distance[j] ? 1 : 0;
  return double(ok) / double(got.distance.size());
}

/// Index and distance of every match equal `naive_search`'s, for 1, 2 and 3 threads.
template <class Search>
void require_equals_naive(Search s, const btfx::constraint_matrix& data, const btfx::constraint_matrix& q) {
  btfx::naive_search naive;
  const auto ref = search_with(naive, data, q);
  for (unsigned threads : {1u, 2u, 3u}) {
    const auto got = search_with(s, data, q, threads);
    CHECK(got.index == ref.index);
    CHECK(got.distance == ref.distance);
  }
}

}  // namespace btfx_test
