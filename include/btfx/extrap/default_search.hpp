#pragma once
/// \file
/// \brief Search policy `default_search`: exact, choosing the KD-tree or the blocked brute force by dimension.

#include <btfx/extrap/brute_force_search.hpp>
#include <btfx/extrap/kd_search.hpp>

BTFX_BEGIN_NAMESPACE

/// \brief Exact Eq. 6 by `kd_search` up to `kd_max_dimensions` dimensions (R = 0: 12 or 14) and by
/// `brute_force_search` above, where a KD-tree visits most leaves anyway (R = 1: 126, R = 2: 350).
class default_search {
 public:
  static constexpr index_t kd_max_dimensions = 24;

  void build(const constraint_matrix& data) {
    use_kd_ = data.cols() <= kd_max_dimensions;
    if (use_kd_)
      kd_.build(data);
    else
      brute_.build(data);
  }
  void query(const constraint_matrix& q, const search_params& p, match_result& out) const {
    if (use_kd_)
      kd_.query(q, p, out);
    else
      brute_.query(q, p, out);
  }
  /// "kd_search" or "brute_force_search": what the last build chose.
  const char* chosen() const noexcept { return use_kd_ ? "kd_search" : "brute_force_search"; }

 private:
  bool use_kd_ = true;
  kd_search kd_;
  brute_force_search brute_;
};

BTFX_END_NAMESPACE
