#pragma once
/// \file
/// \brief The one place that speaks nanoflann 1.4.3's (pre-1.5) API: every other header speaks to it through here, so a
/// nanoflann upgrade changes one file.

#include <btfx/features/feature_params.hpp>

#include <nanoflann.hpp>

#include <cstdint>
#include <utility>
#include <vector>

BTFX_BEGIN_NAMESPACE
namespace detail {

/// nanoflann dataset adaptor over row-major constraint vectors (each point contiguous).
struct constraint_cloud {
  const constraint_matrix* m = nullptr;
  std::size_t kdtree_get_point_count() const noexcept { return std::size_t(m->rows()); }
  float kdtree_get_pt(std::size_t i, std::size_t d) const noexcept { return (*m)(index_t(i), index_t(d)); }
  template <class BBox>
  bool kdtree_get_bbox(BBox&) const noexcept {
    return false;
  }
};

using kd_tree = nanoflann::KDTreeSingleIndexAdaptor<nanoflann::L2_Simple_Adaptor<float, constraint_cloud, float>,
                                                    constraint_cloud, -1, std::uint32_t>;

inline nanoflann::KDTreeSingleIndexAdaptorParams kd_tree_params(std::size_t leaf_size) {
  return nanoflann::KDTreeSingleIndexAdaptorParams(leaf_size);
}
/// findNeighbors honours eps in 1.4.3 (knnSearch ignores it).
template <class ResultSet>
void find_neighbours(const kd_tree& tree, ResultSet& rs, const float* query, float eps) {
  tree.findNeighbors(rs, query, nanoflann::SearchParams(32, eps, false));
}

/// All points with squared distance < r2 (unsorted), into a reused vector.
inline void radius_search(const kd_tree& tree, const float* query, float r2,
                          std::vector<std::pair<std::uint32_t, float>>& out) {
  out.clear();
  tree.radiusSearch(query, r2, out, nanoflann::SearchParams(32, 0.f, false));
}

}  // namespace detail
BTFX_END_NAMESPACE
