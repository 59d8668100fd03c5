#pragma once
/// \file
/// \brief Search policy `kd_search`: nanoflann KD-tree, exact (eps = 0) or approximate (eps > 0).

#include <btfx/core/parallel.hpp>
#include <btfx/extrap/detail/nanoflann_compat.hpp>
#include <btfx/extrap/search.hpp>
#include <btfx/features/principal_components.hpp>

#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>
#include <vector>

BTFX_BEGIN_NAMESPACE

/// \brief KD-tree search over the sample's constraint vectors.
///
/// The tree indexes the vectors on their principal axes: centred on the sample's mean and rotated by all
/// of its principal axes (`principal_components`, double covariance). A rotation keeps every distance, but
/// a tree's cells are axis-aligned: constraint vectors are strongly correlated (at R = 0 the twelve colour
/// values of simulated leather have three large variances and nine below 1 % of them), and cells aligned with
/// the data's own axes hold no empty corners, so fewer are visited (about half the time of stock nanoflann at
/// R = 0: docs/performance.md, "Eq. 6 search").
///
/// nanoflann's float distances and its strict `dist < worst` leaf test would decide ties and near-ties by
/// tree order. So the result set keeps every candidate within a small relative slack of the best float
/// distance, widened by what rounding the rotated coordinates to float can move a distance (2^-23 of the
/// two vectors' lengths); they are re-measured in double against the original vectors and the nearest
/// (lowest index on ties) wins. With eps = 0 the result equals `naive_search` for any thread count.
///
/// nanoflann sums squared differences in float, which overflows near 1e19 and loses everything to underflow
/// near 1e-19. Rotated vectors whose largest magnitude lies outside [2^-40, 2^40] are indexed scaled by a
/// power of two into [1, 2); a query whose scaled values exceed 2^50 is compared with every sample vector in
/// double instead of through the tree.
///
/// The built tree refers to its point cloud, so both live in one shared, immutable index: copies and moves of
/// a built `kd_search` (and of an extrapolator holding one) share it and stay valid.
class kd_search {
 public:
  kd_search() = default;
  explicit kd_search(std::size_t leaf_size) : leaf_size_(leaf_size) {}

  /// The index refers to `data` (see SearchPolicy in search.hpp): a temporary would leave it dangling.
  void build(const constraint_matrix&&) = delete;
  template <class = void>
  void build(const constraint_matrix& data) {
    detail::check_data(data, "kd_search");
    data_ = &data;
    auto built = std::make_shared<index>();
    built->axes = fit_principal_components(data, data.cols());
    Eigen::MatrixXd rotated = built->axes.project(data);
    const double peak = rotated.cwiseAbs().maxCoeff();
    built->scale = peak > max_plain || (peak > 0 && peak < min_plain) ? detail::power_of_two_scale(peak) : 1.0;
    rotated *= built->scale;
    built->points = rotated.cast<float>();
    built->longest = rotated.rowwise().norm().maxCoeff();
    built->cloud.m = &built->points;
    built->tree = std::make_unique<detail::kd_tree>(int(data.cols()), built->cloud, detail::kd_tree_params(leaf_size_));
    built->tree->buildIndex();
    index_ = std::move(built);
  }

  template <class = void>
  void query(const constraint_matrix& q, const search_params& p, match_result& out) const {
    check(q, p, "query");
    out.index.assign(size_t(q.rows()), 0);
    out.distance.assign(size_t(q.rows()), 0.0);
    for_each_query(q, p, near_ties{}, [&](index_t j, const near_ties* rs) {
      auto nearest = detail::make_nearest_candidate(*data_, q.row(j));
      if (rs) {
        for (std::uint32_t i : rs->candidates) nearest.consider(index_t(i));
      } else {
        nearest.consider_all();
      }
      nearest.store(out, j);
    });
  }

  /// The k nearest of each query (KnnSearchPolicy): the tree keeps every candidate within the rounding margin
  /// of the k-th float distance, and they are re-measured in double, so eps = 0 equals `naive_search`.
  template <class = void>
  void query_knn(const constraint_matrix& q, index_t k, const search_params& p, knn_result& out) const {
    check(q, p, "query_knn");
    k = detail::prepare_knn(*data_, q, k, out, "kd_search");
    for_each_query(q, p, near_k(size_t(k)), [&](index_t j, const near_k* rs) {
      auto nearest = detail::make_nearest_k(*data_, q.row(j), k);
      if (rs) {
        for (const auto& c : rs->candidates) nearest.consider(index_t(c.second));
      } else {
        nearest.consider_all();
      }
      nearest.store(out, j);
    });
  }

 private:
  void check(const constraint_matrix& q, const search_params& p, const char* what) const {
    if (!data_) detail::fail(errc::invalid_argument, "kd_search: ", what, "() before build()");
    detail::check_queries(*data_, q, "kd_search");
    detail::check_search_params(p, "kd_search");
  }
  /// Runs the tree for every query on `p.threads` threads, with one `ResultSet` per thread (cleared with the
  /// query's rounding margin); `use(j, set)` gets the candidates, or a null set for a query too far out for the
  /// float tree (it must compare with every sample vector in double).
  template <class ResultSet, class Use>
  void for_each_query(const constraint_matrix& q, const search_params& p, const ResultSet& prototype, Use&& use) const {
    const index& ix = *index_;
    parallel_for(q.rows(), p.threads, [&](index_t b, index_t e) {
      ResultSet rs = prototype;
      Eigen::MatrixXd rotated;
      constraint_matrix point;  // the rotated block in float, each row contiguous for the tree
      for (index_t b0 = b; b0 < e; b0 += rotate_block) {
        const index_t n = std::min<index_t>(rotate_block, e - b0);
        rotated.noalias() = ix.axes.project(q.middleRows(b0, n)) * ix.scale;  // one GEMM per block
        // Clamped first: a far query's coordinates may exceed float's range (it never reaches the tree).
        point = rotated.cwiseMax(-double(std::numeric_limits<float>::max()))
                    .cwiseMin(double(std::numeric_limits<float>::max()))
                    .cast<float>();
        for (index_t r = 0; r < n; ++r) {
          if (rotated.row(r).cwiseAbs().maxCoeff() > far_limit) {
            use(b0 + r, static_cast<const ResultSet*>(nullptr));
            continue;
          }
          rs.clear(float(unit_roundoff * (ix.longest + rotated.row(r).norm())));
          detail::find_neighbours(*ix.tree, rs, point.row(r).data(), float(p.eps));
          use(b0 + r, &rs);
        }
      }
    });
  }

  /// A k-NN result set that keeps all near-ties of the k-th: float squared distances up to the k-th best
  /// distance plus twice the rounding margin, squared, times 1 + slack (pruned whenever it doubles).
  struct near_k {
    static constexpr float slack = 1e-4f;
    explicit near_k(size_t neighbours) : k(neighbours) {}
    size_t k;
    float margin = 0, limit = std::numeric_limits<float>::max();
    std::vector<std::pair<float, std::uint32_t>> candidates;
    void clear(float rounding_margin) {
      limit = std::numeric_limits<float>::max();
      margin = 2 * rounding_margin;
      candidates.clear();
    }
    float worstDist() const noexcept { return limit; }
    bool addPoint(float dist, std::uint32_t index) {
      if (dist > limit) return true;
      candidates.emplace_back(dist, index);
      if (candidates.size() == k || candidates.size() >= 2 * k) {
        std::nth_element(candidates.begin(), candidates.begin() + std::ptrdiff_t(k - 1), candidates.end());
        const float r = std::sqrt(candidates[k - 1].first) + margin;
        limit = r * r * (1 + slack) + 1e-30f;
        candidates.erase(
            std::remove_if(candidates.begin(), candidates.end(), [this](const auto& c) { return c.first > limit; }),
            candidates.end());
      }
      return true;
    }
    bool full() const noexcept { return candidates.size() >= k; }
    std::size_t size() const noexcept { return candidates.size(); }
  };

  /// A 1-NN result set that keeps all near-ties: float squared distances up to `limit`, which is the best
  /// distance plus twice the rounding margin, squared, times 1 + slack.
  struct near_ties {
    static constexpr float slack = 1e-4f;
    float best = std::numeric_limits<float>::max(), margin = 0, limit = std::numeric_limits<float>::max();
    std::vector<std::uint32_t> candidates;
    std::vector<float> dists;
    void clear(float rounding_margin) {
      best = limit = std::numeric_limits<float>::max();
      margin = 2 * rounding_margin;
      candidates.clear();
      dists.clear();
    }
    float worstDist() const noexcept { return limit; }
    bool addPoint(float dist, std::uint32_t index) {
      if (dist < best) {
        best = dist;
        const float r = std::sqrt(best) + margin;
        limit = r * r * (1 + slack) + 1e-30f;
        size_t k = 0;
        for (size_t i = 0; i < candidates.size(); ++i)
          if (dists[i] <= limit) candidates[k] = candidates[i], dists[k] = dists[i], ++k;
        candidates.resize(k);
        dists.resize(k);
      }
      if (dist <= limit) candidates.push_back(index), dists.push_back(dist);
      return true;
    }
    bool full() const noexcept { return !candidates.empty(); }
    std::size_t size() const noexcept { return candidates.size(); }
  };

  static constexpr double max_plain = 1099511627776.0, min_plain = 1.0 / max_plain;  // 2^±40
  static constexpr double far_limit = 1125899906842624.0;                            // 2^50
  /// Rounding a rotated vector to float moves it by at most 2^-24 of its length; 2^-23 also covers the
  /// double rotation's own error.
  static constexpr double unit_roundoff = 1.0 / 8388608.0;
  static constexpr index_t rotate_block = 256;  ///< queries rotated per GEMM
  /// The rotation, the rotated points and the tree over them (at a fixed address, so the tree's references
  /// stay valid).
  struct index {
    principal_components axes;  ///< all of them: a rotation
    double scale = 1;
    double longest = 0;        ///< the largest length of a rotated, scaled sample vector
    constraint_matrix points;  ///< (data − mean) · axes · scale, in float
    detail::constraint_cloud cloud;
    std::unique_ptr<detail::kd_tree> tree;
  };

  std::size_t leaf_size_ = 16;
  const constraint_matrix* data_ = nullptr;
  std::shared_ptr<const index> index_;
};

BTFX_END_NAMESPACE
