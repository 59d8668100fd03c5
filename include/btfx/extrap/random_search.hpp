#pragma once
/// \file
/// \brief Search policy `random_search`: the baseline that ignores the constraints and assigns each output
/// texel a uniformly random sample texel (what an extrapolation must beat).

#include <btfx/core/random.hpp>
#include <btfx/extrap/search.hpp>

#include <cmath>

BTFX_BEGIN_NAMESPACE

/// Random assignment, seeded and position-addressed (query j always gets the same texel for a seed).
class random_search {
 public:
  random_search() = default;
  explicit random_search(std::uint64_t seed) : seed_(seed) {}
  /// The index refers to `data` (see SearchPolicy in search.hpp): a temporary would leave it dangling.
  void build(const constraint_matrix&&) = delete;
  void build(const constraint_matrix& data) { data_ = &data; }
  template <class = void>
  void query(const constraint_matrix& q, const search_params& p, match_result& out) const {
    detail::check_queries(*data_, q, "random_search");
    const auto n = double(data_->rows());
    out.index.resize(size_t(q.rows()));
    out.distance.resize(size_t(q.rows()));
    if (p.texels && index_t(p.texels->size()) != q.rows())
      detail::fail(errc::invalid_argument, "random_search: ", p.texels->size(), " texel positions for ", q.rows(),
                   " queries");
    for (index_t j = 0; j < q.rows(); ++j) {
      const index_t at = p.texels ? (*p.texels)[size_t(j)] : j;
      const auto i = std::min<index_t>(data_->rows() - 1, index_t(uniform01(seed_, std::uint64_t(at)) * n));
      out.index[size_t(j)] = i;
      out.distance[size_t(j)] = std::sqrt(detail::squared_distance(data_->row(i), q.row(j)));
    }
  }

 private:
  std::uint64_t seed_ = 1;
  const constraint_matrix* data_ = nullptr;
};

BTFX_END_NAMESPACE
