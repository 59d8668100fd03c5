// The copy oracle (nearest ABRDF) and the random copy: the bounds every texel-copying extrapolation lies between.
#include "search_support.hpp"

#include <btfx/btfx.hpp>

#include <catch2/catch.hpp>

#include <limits>

using btfx::index_t;

namespace {
btfx::sim::ground_truth<float> oracle_truth() {
  return btfx_test::small_ground_truth(40, 20, btfx::sim::woven_cloth{});
}
/// The decoded ABRDF of texel t (all rows), in double.
Eigen::VectorXd decoded_abrdf(const btfx::tsvd_btf<float>& b, index_t t) {
  return b.eigen_abrdfs().cast<double>() * b.eigen_textures().row(t).transpose().cast<double>();
}
}  // namespace

TEST_CASE("copy oracle: each texel gets the sample texel of nearest decoded ABRDF", "[extrap][oracle]") {
  const auto g = oracle_truth();
  const auto b = btfx::copy_bounds(g.reference, g.sample);
  REQUIRE(b.oracle.index.size() == size_t(g.reference.texels()));
  std::vector<Eigen::VectorXd> sample(static_cast<size_t>(g.sample.texels()));
  for (index_t i = 0; i < g.sample.texels(); ++i) sample[size_t(i)] = decoded_abrdf(g.sample, i);
  for (index_t j = 0; j < g.reference.texels(); j += 7) {
    const Eigen::VectorXd a = decoded_abrdf(g.reference, j);
    double best = std::numeric_limits<double>::max();
    for (const auto& s : sample) best = std::min(best, (a - s).squaredNorm());
    // The oracle's choice is as near as the brute-force best, to float rounding of the mapped rows.
    const double got = (a - sample[size_t(b.oracle.index[size_t(j)])]).squaredNorm();
    CHECK(got <= best * (1 + 1e-4) + 1e-12);
  }
}

TEST_CASE("copy oracle lies below Eq. 6, and Eq. 6 below the random copy", "[extrap][oracle]") {
  const auto g = oracle_truth();
  const auto b = btfx::copy_bounds(g.reference, g.sample);
  btfx::pixel_extrapolator<> ex;
  const double eq6 = btfx::relative_error(g.reference, ex.run(g.sample, g.scans).btf).percent;
  CHECK(b.oracle_percent > 0);
  CHECK(b.oracle_percent < eq6);
  CHECK(eq6 < b.random_percent);
  // The matches alone, and the copies they make, are the bounds' own.
  const btfx::match_result oracle = btfx::copy_oracle_match(g.reference, g.sample);
  CHECK(oracle.index == b.oracle.index);
  const auto copy_error = [&](const btfx::match_result& m) {
    return btfx::relative_error(g.reference, btfx::texel_copy(g.sample, m, g.reference.width(), g.reference.height()))
        .percent;
  };
  CHECK(copy_error(oracle) == b.oracle_percent);
  CHECK(copy_error(btfx::random_copy_match(g.reference, g.sample)) == b.random_percent);
  CHECK(copy_error(btfx::random_copy_match(g.reference, g.sample, {}, 2)) != b.random_percent);
  // The sample against itself: the oracle copies every texel onto itself.
  const auto self = btfx::copy_bounds(g.sample, g.sample);
  CHECK(self.oracle_percent < 1e-3);
}

TEST_CASE("copy oracle rejects BTFs of different layouts and non-finite factors", "[extrap][oracle]") {
  const auto g = oracle_truth();
  auto other = g.sample;
  other.truncate(4);
  CHECK_NOTHROW(btfx::copy_bounds(g.reference, other));  // fewer components is fine
  auto bad = g.sample;
  bad.eigen_textures()(3, 1) = std::numeric_limits<float>::quiet_NaN();
  CHECK_THROWS_AS(btfx::copy_bounds(g.reference, bad), btfx::error);
}
