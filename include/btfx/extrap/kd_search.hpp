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
///
/// nanoflann sums squared differences in float, which overflows near 1e19 and loses everything to underflow
/// near 1e-19. Data whose largest magnitude lies outside [2^-40, 2^40] are indexed as a copy scaled by a
/// power of two (exact in float) into [1, 2); a query whose scaled values exceed 2^50 is compared with every
/// sample vector in double instead of through the tree.
///
/// The built tree refers to its point cloud, so both live in one shared, immutable index: copies and moves of
/// a built `kd_search` (and of an extrapolator holding one) share it and stay valid.
class kd_search {
 public:
  kd_search() = default;
  explicit kd_search(std::size_t leaf_size) : leaf_size_(leaf_size) {}

  void build(const constraint_matrix& data) {
    detail::check_data(data, "kd_search");
    data_ = &data;
    const double peak = double(data.cwiseAbs().maxCoeff());
    scale_ = peak > max_plain || (peak > 0 && peak < min_plain) ? detail::power_of_two_scale(peak) : 1.0;
    auto built = std::make_shared<index>();
    if (scale_ != 1.0) {
      built->scaled = (data.cast<double>() * scale_).cast<float>();
      built->cloud.m = &built->scaled;
    } else {
      built->cloud.m = &data;
    }
    built->tree = std::make_unique<detail::kd_tree>(int(data.cols()), built->cloud, detail::kd_tree_params(leaf_size_));
    built->tree->buildIndex();
    index_ = std::move(built);
  }

  void query(const constraint_matrix& q, const search_params& p, match_result& out) const {
    if (!data_) detail::fail(errc::invalid_argument, "kd_search: query() before build()");
    detail::check_queries(*data_, q, "kd_search");
    detail::check_search_params(p, "kd_search");
    out.index.assign(size_t(q.rows()), 0);
    out.distance.assign(size_t(q.rows()), 0.0);
    parallel_for(q.rows(), p.threads, [&](index_t b, index_t e) {
      near_ties rs;
      Eigen::RowVectorXf scaled(q.cols());
      for (index_t j = b; j < e; ++j) {
        auto nearest = detail::make_nearest_candidate(*data_, q.row(j));
        if (double(q.row(j).cwiseAbs().maxCoeff()) * scale_ > far_limit) {
          nearest.consider_all();
        } else {
          rs.clear();
          const float* point = q.row(j).data();
          if (scale_ != 1.0) point = (scaled = (q.row(j).cast<double>() * scale_).cast<float>()).data();
          detail::find_neighbours(*index_->tree, rs, point, float(p.eps));
          for (std::uint32_t i : rs.candidates) nearest.consider(index_t(i));
        }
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

  static constexpr double max_plain = 1099511627776.0, min_plain = 1.0 / max_plain;  // 2^±40
  static constexpr double far_limit = 1125899906842624.0;                            // 2^50
  /// The tree and the points it indexes (held at a fixed address, so the tree's references stay valid).
  struct index {
    constraint_matrix scaled;  ///< the data × scale_, only when scale_ ≠ 1
    detail::constraint_cloud cloud;
    std::unique_ptr<detail::kd_tree> tree;
  };

  std::size_t leaf_size_ = 16;
  const constraint_matrix* data_ = nullptr;
  double scale_ = 1;
  std::shared_ptr<const index> index_;
};

BTFX_END_NAMESPACE
