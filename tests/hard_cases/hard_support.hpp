#pragma once
// Helpers of the [hard] suite (docs/hard_cases.md): small synthetic inputs and "which error, if any".
// Random points and the search runner are shared with the search-policy tests.
#include <btfx/btfx.hpp>

#include "../extrap/search_support.hpp"

#include <catch2/catch.hpp>

#include <random>
#include <string>

namespace hard {

using btfx::index_t;

/// The btfx::error code and message `f` throws; fails the test if it returns or throws anything else.
template <class F>
std::pair<btfx::errc, std::string> error_of(F&& f) {
  try {
    f();
  } catch (const btfx::error& e) {
    return {e.code(), e.what()};
  }
  FAIL("no btfx::error was thrown");
  return {};
}

/// A TSVD BTF on the coarse sampling with random factors (every texel distinct).
template <class Real = float>
btfx::tsvd_btf<Real> random_btf(index_t w, index_t h, index_t k, unsigned seed) {
  const auto s = btfx::angular_sampling::coarse();
  using M = typename btfx::tsvd_btf<Real>::matrix;
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  M uu(3 * s.light_count() * s.view_count(), k), vs(w * h, k);
  for (index_t i = 0; i < uu.size(); ++i) uu.data()[i] = Real(u(rng) - (i % k ? 0.5 : 0.0));
  for (index_t i = 0; i < vs.size(); ++i) vs.data()[i] = Real(u(rng) - (i % k ? 0.5 : 0.0));
  typename btfx::tsvd_btf<Real>::vector sigma = btfx::tsvd_btf<Real>::vector::Ones(k);
  return btfx::tsvd_btf<Real>(uu, sigma, vs, s, w, h, 3);
}

/// True when every value is finite (the outputs the suite checks).
template <class Range>
bool all_finite(const Range& r) {
  for (const auto& v : r)
    if (!std::isfinite(v)) return false;
  return true;
}

}  // namespace hard
