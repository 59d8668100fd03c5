// custom_search — a user-written SearchPolicy behind pixel_extrapolator.
//
// Shows: the two members a SearchPolicy needs (docs/concepts.md#searchpolicy, include/btfx/extrap/search.hpp)
//   void build(const constraint_matrix& data);                                   // keep the sample's vectors
//   void query(const constraint_matrix& q, const search_params&, match_result&) const;  // i(j) per query row
// here an exact brute-force search under the L1 (Manhattan) metric instead of Eq. 6's Euclidean one, plugged
// in as the second template argument: pixel_extrapolator<Features, l1_brute_force>.
// The program simulates a small leather sample (Sec. 4.1 setting), extrapolates with the L1 search, the
// built-in exact L2 search and the random-assignment baseline, prints the three errors e and fails unless
// L1 beats random assignment. It needs only the core target btfx::btfx (no image files).
#include <btfx/btf/relative_error.hpp>
#include <btfx/core/error.hpp>
#include <btfx/core/parallel.hpp>
#include <btfx/extrap/naive_search.hpp>
#include <btfx/extrap/pixel_extrapolator.hpp>
#include <btfx/extrap/random_search.hpp>
#include <btfx/extrap/search.hpp>
#include <btfx/features/colour.hpp>
#include <btfx/features/features.hpp>
#include <btfx/features/surface_descriptor.hpp>
#include <btfx/sim/ground_truth.hpp>
#include <btfx/sim/leather.hpp>

#include <cmath>
#include <cstdio>
#include <exception>
#include <limits>

/// Exact nearest neighbour under ‖a − b‖₁; ties keep the lowest sample index, as the built-in policies do.
class l1_brute_force {
 public:
  void build(const btfx::constraint_matrix& data) { data_ = &data; }

  void query(const btfx::constraint_matrix& q, const btfx::search_params& p, btfx::match_result& out) const {
    if (data_ == nullptr || q.cols() != data_->cols())
      throw btfx::error(btfx::errc::invalid_argument,
                        "l1_brute_force: build() first, with vectors of the queries' length");
    out.index.assign(size_t(q.rows()), 0);
    out.distance.assign(size_t(q.rows()), 0.0);
    // Queries are independent: split them over threads; each writes only its own entries.
    btfx::parallel_for(q.rows(), p.threads, [&](btfx::index_t j0, btfx::index_t j1) {
      for (btfx::index_t j = j0; j < j1; ++j) {
        double best = std::numeric_limits<double>::max();
        btfx::index_t arg = 0;
        for (btfx::index_t i = 0; i < data_->rows(); ++i) {
          double d = 0;  // accumulate in double, as the library does
          for (btfx::index_t c = 0; c < q.cols(); ++c) d += std::abs(double((*data_)(i, c)) - double(q(j, c)));
          if (d < best) best = d, arg = i;
        }
        out.index[size_t(j)] = arg;
        // match_result::distance is documented as the Euclidean distance of the chosen pair.
        out.distance[size_t(j)] = (data_->row(arg).cast<double>() - q.row(j).cast<double>()).norm();
      }
    });
  }

 private:
  const btfx::constraint_matrix* data_ = nullptr;
};
static_assert(btfx::is_search_policy_v<l1_brute_force>, "l1_brute_force must model SearchPolicy");

int main() try {
  btfx::sim::ground_truth_params gp;
  gp.size = 48;
  gp.sample_size = 16;
  gp.sample_x = gp.sample_y = 16;
  gp.compression.components = 6;
  const auto truth = btfx::sim::simulate_ground_truth(btfx::sim::leather{}, gp);

  using feats = btfx::features<btfx::surface_descriptor, btfx::colour>;
  auto error_with = [&](auto extrapolator) {
    return btfx::relative_error(truth.reference, extrapolator.run(truth.sample, truth.scans).btf).percent;
  };
  const double l1 = error_with(btfx::pixel_extrapolator<feats, l1_brute_force>());
  const double l2 = error_with(btfx::pixel_extrapolator<feats, btfx::naive_search>());
  const double random = error_with(btfx::pixel_extrapolator<feats, btfx::random_search>(btfx::random_search(1)));

  std::printf("relative error e: L1 search %.3f %%, L2 search %.3f %%, random assignment %.3f %%\n", l1, l2, random);
  if (!(l1 < random)) {
    std::fprintf(stderr, "custom_search: the L1 search does not beat random assignment\n");
    return 1;
  }
  return 0;
} catch (const std::exception& e) {
  std::fprintf(stderr, "custom_search: %s\n", e.what());
  return 1;
}
