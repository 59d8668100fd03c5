#pragma once
/// \file
/// \brief Search policy `kd_search`: nanoflann KD-tree, exact (eps = 0) or approximate (eps > 0).

#include <btfx/core/parallel.hpp>
#include <btfx/extrap/detail/nanoflann_compat.hpp>
#include <btfx/extrap/search.hpp>

#include <cmath>
#include <limits>
#include <memory>
#include <vector>

BTFX_BEGIN_NAMESPACE

/// \brief KD-tree search over the sample's constraint vectors.
///
/// nanoflann's float distances and its strict `dist < worst` leaf test would decide ties and near-ties by
/// tree order. So the result set keeps every candidate within a small relative slack of the best float
/// distance; they are re-measured in double and the nearest (lowest index on ties) wins. With eps = 0 the
/// result equals `naive_search` for any thread count.
class kd_search {
 public:
  kd_search() = default;
  explicit kd_search(std::size_t leaf_size) : leaf_size_(leaf_size) {}

  void build(const constraint_matrix& data) {
    if (data.rows() < 1) detail::fail(errc::invalid_argument, "kd_search: no sample constraint vectors to index");
    if (!data.allFinite()) detail::fail(errc::invalid_input, "kd_search: a sample constraint vector is not finite");
    cloud_.m = &data;
    tree_ = std::make_unique<detail::kd_tree>(int(data.cols()), cloud_, detail::kd_tree_params(leaf_size_));
    tree_->buildIndex();
  }

  void query(const constraint_matrix& q, const search_params& p, match_result& out) const {
    detail::check_queries(*cloud_.m, q, "kd_search");
    out.index.assign(size_t(q.rows()), 0);
    out.distance.assign(size_t(q.rows()), 0.0);
    parallel_for(q.rows(), p.threads, [&](index_t b, index_t e) {
      near_ties rs;
      for (index_t j = b; j < e; ++j) {
        rs.clear();
        detail::find_neighbours(*tree_, rs, q.row(j).data(), float(p.eps));
        auto nearest = detail::make_nearest_candidate(*cloud_.m, q.row(j));
        for (std::uint32_t i : rs.candidates) nearest.consider(index_t(i));
        nearest.store(out, j);
      }
    });
  }

 private:
  /// A 1-NN result set that keeps all near-ties (float distances within `slack` of the best).
  struct near_ties {
    static constexpr float slack = 1e-4f;
    float best = std::numeric_limits<float>::max();
    std::vector<std::uint32_t> candidates;
    std::vector<float> dists;
    void clear() {
      best = std::numeric_limits<float>::max();
      candidates.clear();
      dists.clear();
    }
    float bound() const noexcept { return best == std::numeric_limits<float>::max() ? best : best * (1 + slack) + 1e-30f; }
    float worstDist() const noexcept { return bound(); }
    bool addPoint(float dist, std::uint32_t index) {
      if (dist < best) {
        best = dist;
        const float b = bound();
        size_t k = 0;
        for (size_t i = 0; i < candidates.size(); ++i)
          if (dists[i] <= b) candidates[k] = candidates[i], dists[k] = dists[i], ++k;
        candidates.resize(k);
        dists.resize(k);
      }
      if (dist <= bound()) candidates.push_back(index), dists.push_back(dist);
      return true;
    }
    bool full() const noexcept { return !candidates.empty(); }
    std::size_t size() const noexcept { return candidates.size(); }
  };

  std::size_t leaf_size_ = 16;
  detail::constraint_cloud cloud_;
  std::unique_ptr<detail::kd_tree> tree_;
};

BTFX_END_NAMESPACE
