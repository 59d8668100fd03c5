#pragma once
/// \file
/// \brief A piecewise-constant density on an n × n grid over [0, 1]², sampled by inverting its marginal and
/// conditional CDFs (internal).

#include <btfx/core/error.hpp>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <vector>

BTFX_BEGIN_NAMESPACE
namespace detail {

/// \brief n × n non-negative cell values as a density on [0, 1]²: density = value / mean value, so it integrates
/// to 1; all-zero or non-finite input becomes the uniform density. The density of a cell is computed from the
/// same CDF differences that `sample` inverts, so the two agree to float rounding.
class piecewise_constant_2d {
 public:
  piecewise_constant_2d() = default;
  /// \param values n·n cell values, row-major (row = t, column = s)
  piecewise_constant_2d(const std::vector<double>& values, int n) : n_(n) {
    std::vector<double> v(values);
    double total = 0;
    for (double& x : v) {
      if (!std::isfinite(x) || !(x > 0)) x = 0;  // negative, NaN or Inf: no mass
      total += x;
    }
    if (!(total > 0)) std::fill(v.begin(), v.end(), 1.0), total = double(v.size());
    marginal_.assign(size_t(n + 1), 0.f);
    conditional_.assign(size_t(n * (n + 1)), 0.f);
    density_.assign(size_t(n * n), 0.f);
    double run = 0;
    for (int t = 0; t < n; ++t) {
      double row = 0;
      for (int s = 0; s < n; ++s) row += v[size_t(t * n + s)];
      double c = 0;
      for (int s = 0; s < n; ++s) {
        c += v[size_t(t * n + s)];
        conditional_[size_t(t * (n + 1) + s + 1)] = row > 0 ? float(c / row) : float(s + 1) / float(n);
      }
      conditional_[size_t(t * (n + 1) + n)] = 1.f;
      run += row;
      marginal_[size_t(t + 1)] = float(run / total);
    }
    marginal_[size_t(n)] = 1.f;
    guide_.resize(size_t(n * (n + 1)));
    build_guide(marginal_.data(), guide_.data());
    for (int t = 0; t < n; ++t)
      build_guide(conditional_.data() + size_t(t * (n + 1)), guide_.data() + size_t((t + 1) * n));
    for (int t = 0; t < n; ++t)
      for (int s = 0; s < n; ++s)
        density_[size_t(t * n + s)] =
            float(n) * float(n) * (marginal_[size_t(t + 1)] - marginal_[size_t(t)]) *
            (conditional_[size_t(t * (n + 1) + s + 1)] - conditional_[size_t(t * (n + 1) + s)]);
  }

  int resolution() const noexcept { return n_; }
  /// The density at (s, t) ∈ [0, 1]².
  float density(double s, double t) const noexcept { return density_[size_t(cell(t) * n_ + cell(s))]; }
  /// The point of [0, 1]² for uniform (ξ₁, ξ₂) ∈ [0, 1)²: ξ₁ picks the row, ξ₂ the column, each remapped
  /// linearly within its cell.
  void sample(double xi1, double xi2, double& s, double& t) const noexcept {
    const int row = invert(marginal_.data(), guide_.data(), xi1, t);
    invert(conditional_.data() + size_t(row * (n_ + 1)), guide_.data() + size_t((row + 1) * n_), xi2, s);
  }

 private:
  int cell(double x) const noexcept { return std::clamp(int(x * n_), 0, n_ - 1); }
  /// The cell i with cdf[i] ≤ ξ < cdf[i + 1] (a cell of positive width, as cdf[n] = 1 > ξ) and the position
  /// x ∈ [0, 1] of ξ along the grid. The search starts at the guide's cell for ⌊ξ·n⌋ and walks to the last i
  /// with cdf[i] ≤ ξ: a step or two on smooth tables, where a bisection of random ξ mispredicts about half its
  /// branches. The guide is only a start; the walk decides the cell, so the result is the bisection's.
  int invert(const float* cdf, const std::uint16_t* guide, double xi, double& x) const noexcept {
    xi = std::clamp(xi, 0.0, 0x1.fffffep-1);
    const float f = float(xi);
    int i = guide[std::min(int(xi * n_), n_ - 1)];
    while (i > 0 && cdf[i] > f) --i;            // cdf[0] = 0 ≤ f
    while (i < n_ - 1 && cdf[i + 1] <= f) ++i;  // cdf[n] = 1 > f
    const double w = double(cdf[i + 1]) - double(cdf[i]);
    x = (double(i) + (w > 0 ? std::clamp((xi - double(cdf[i])) / w, 0.0, 1.0) : 0.5)) / double(n_);
    return i;
  }

  /// guide[g] = the last i < n with cdf[i] ≤ g / n, for g < n.
  void build_guide(const float* cdf, std::uint16_t* guide) const {
    for (int g = 0, i = 0; g < n_; ++g) {
      while (i < n_ - 1 && cdf[i + 1] <= float(g) / float(n_)) ++i;
      guide[g] = std::uint16_t(i);
    }
  }

  int n_ = 0;
  std::vector<float> marginal_, conditional_, density_;
  std::vector<std::uint16_t> guide_;  ///< n per CDF: the marginal's, then each row's (n ≤ 65 536)
};

}  // namespace detail
BTFX_END_NAMESPACE
