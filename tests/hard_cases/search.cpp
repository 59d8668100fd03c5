// [hard] constraint vectors given to every search policy: NaN/Inf, values near 1e-30 and 1e30, HDR outliers,
// far-away queries, duplicates (ties), bad parameters. Expected behaviour per case: docs/hard_cases.md.
#include "hard_support.hpp"
#include "../test_support.hpp"

#include <limits>

using btfx::errc;
using btfx::index_t;

namespace {
btfx::pca_search exact_pca(index_t components) {
  btfx::pca_params p;
  p.components = components;
  p.exact = true;
  return btfx::pca_search(p);
}
/// Index and distance of the exact policies (kd, brute, default, naive, certified pca) against naive.
void check_exact_policies(const btfx::constraint_matrix& data, const btfx::constraint_matrix& q, bool with_pca = true) {
  btfx::naive_search naive;
  const auto ref = btfx_test::search_with(naive, data, q);
  REQUIRE(hard::all_finite(ref.distance));
  btfx::kd_search kd;
  btfx::brute_force_search brute(7, 13);  // small blocks: several GEMM blocks per query block
  btfx::default_search def;
  const auto a = btfx_test::search_with(kd, data, q), b = btfx_test::search_with(brute, data, q),
             c = btfx_test::search_with(def, data, q);
  CHECK(a.index == ref.index);
  CHECK(a.distance == ref.distance);
  CHECK(b.index == ref.index);
  CHECK(b.distance == ref.distance);
  CHECK(c.index == ref.index);
  CHECK(c.distance == ref.distance);
  if (with_pca) {
    auto pca = exact_pca(3);
    const auto d = btfx_test::search_with(pca, data, q);
    CHECK(d.index == ref.index);
    CHECK(d.distance == ref.distance);
  }
}
btfx::constraint_matrix scaled(const btfx::constraint_matrix& m, float s) { return m * s; }
}  // namespace

TEST_CASE("hard: NaN and Inf constraint vectors are refused by every search policy", "[hard][search]") {
  const auto data = btfx_test::random_points(50, 6, 1);
  const auto queries = btfx_test::random_points(20, 6, 2);
  const float bad_values[] = {std::numeric_limits<float>::quiet_NaN(), std::numeric_limits<float>::infinity(),
                              -std::numeric_limits<float>::infinity()};
  for (float bad : bad_values) {
    btfx::constraint_matrix bad_data = data, bad_queries = queries;
    {
      btfx_test::fp_traps_off guard;
      bad_data(17, 3) = bad;
      bad_queries(11, 5) = bad;
    }
    INFO("value " << bad);
    auto refused_build = [&](auto policy) {
      const auto [code, what] = hard::error_of([&] {
        policy.build(bad_data);
        btfx::match_result r;
        policy.query(queries, {}, r);
      });
      CHECK(code == errc::invalid_input);
      CHECK_THAT(what, Catch::Contains("not finite"));
    };
    auto refused_query = [&](auto policy, const char* name) {
      policy.build(data);
      btfx::match_result r;
      const auto [code, what] = hard::error_of([&] { policy.query(bad_queries, {}, r); });
      CHECK(code == errc::invalid_input);
      CHECK_THAT(what, Catch::Contains(name) && Catch::Contains("not finite"));
    };
    refused_build(btfx::kd_search{});
    refused_build(btfx::brute_force_search{});
    refused_build(btfx::default_search{});
    refused_build(btfx::naive_search{});
    refused_query(btfx::kd_search{}, "kd_search");
    refused_query(btfx::brute_force_search{}, "brute_force_search");
    refused_query(btfx::naive_search{}, "naive_search");
    refused_query(btfx::default_search{}, "search");
    {
      // pca_search screens with Eigen's allFinite(), whose m − m raises FE_INVALID on an Inf (reported
      // in docs/hard_cases.md): the outcome is checked with the traps off.
      btfx_test::fp_traps_off guard;
      refused_build(btfx::pca_search{});
      refused_build(exact_pca(3));
      refused_query(btfx::pca_search{}, "pca_search");
    }
  }
}

TEST_CASE("hard: exact policies match naive at 2^-100 and 2^100 (values near 1e-30 and 1e30)", "[hard][search]") {
  const auto data = btfx_test::random_points(300, 12, 3);
  const auto queries = btfx_test::random_points(100, 12, 4);
  btfx::naive_search naive;
  const auto ref = btfx_test::search_with(naive, data, queries);
  for (float s : {0x1p-100f, 0x1p100f, 0x1p-126f * 0x1p20f /* data near the float normal limit */}) {
    INFO("scale " << s);
    const auto d = scaled(data, s), q = scaled(queries, s);
    check_exact_policies(d, q, /*with_pca=*/false);  // pca_search: the next case
    // Power-of-two scaling is exact: the same matches, distances scaled by s (double, not float, sums).
    btfx::brute_force_search brute;
    const auto got = btfx_test::search_with(brute, d, q);
    CHECK(got.index == ref.index);
    for (size_t j = 0; j < got.distance.size(); ++j)
      CHECK(got.distance[j] == Approx(ref.distance[j] * double(s)).epsilon(1e-12));
  }
}

TEST_CASE("hard: certified pca_search at 2^-100 and 2^100", "[hard][search]") {
  const auto data = btfx_test::random_points(300, 12, 3);
  const auto queries = btfx_test::random_points(100, 12, 4);
  btfx::naive_search naive;
  const auto ref = btfx_test::search_with(naive, data, queries);
  for (float s : {0x1p-100f, 0x1p100f}) {
    auto pca = exact_pca(4);
    const auto got = btfx_test::search_with(pca, scaled(data, s), scaled(queries, s));
    CHECK(got.index == ref.index);
  }
}

TEST_CASE("hard: HDR outliers 1e4 x the median and far-away queries", "[hard][search]") {
  auto data = btfx_test::random_points(400, 12, 5);
  auto queries = btfx_test::random_points(120, 12, 6);
  for (index_t i = 0; i < data.rows(); i += 37) data.row(i) *= 1e4f;  // highlights in the sample
  for (index_t j = 0; j < queries.rows(); j += 11) queries.row(j) *= 1e4f;
  check_exact_policies(data, queries);
  // Queries up to FLT_MAX / 4 against unit data: the float screens would overflow, the policies fall back
  // to double distances (finite: ‖·‖² of 12 values ≤ 3.4e38 is ~1e78 in double).
  auto unit = btfx_test::random_points(200, 12, 7);
  auto far = btfx_test::random_points(30, 12, 8);
  for (index_t j = 0; j < far.rows(); ++j) far.row(j) *= std::ldexp(1.f, int(j) * 4);  // 1 … 2^116
  check_exact_policies(unit, far, /*with_pca=*/false);
}

TEST_CASE("hard: duplicate constraint vectors tie to the lowest index", "[hard][search]") {
  // 40 distinct vectors, each repeated 5 times in a scattered order; every query equals one of them.
  const auto base = btfx_test::random_points(40, 12, 9);
  btfx::constraint_matrix data(200, 12);
  std::vector<index_t> first(40, -1);
  for (index_t i = 0; i < 200; ++i) {
    const index_t b = (i * 17) % 40;
    data.row(i) = base.row(b);
    if (first[size_t(b)] < 0) first[size_t(b)] = i;
  }
  btfx::constraint_matrix q(80, 12);
  for (index_t j = 0; j < 80; ++j) q.row(j) = base.row((j * 7) % 40);
  check_exact_policies(data, q);
  btfx::kd_search kd;
  const auto r = btfx_test::search_with(kd, data, q);
  for (index_t j = 0; j < 80; ++j) {
    CHECK(r.index[size_t(j)] == first[size_t((j * 7) % 40)]);
    CHECK(r.distance[size_t(j)] == 0.0);
  }
  // All vectors identical (a constant image): every query goes to index 0.
  const btfx::constraint_matrix same = btfx::constraint_matrix::Constant(64, 12, 0.25f);
  btfx::brute_force_search brute;
  for (index_t i : btfx_test::search_with(brute, same, q).index) CHECK(i == 0);
  for (index_t i : btfx_test::search_with(kd, same, q).index) CHECK(i == 0);
  // All zero (black images): the scaling guards see a zero peak.
  const btfx::constraint_matrix zero = btfx::constraint_matrix::Zero(64, 12);
  for (index_t i : btfx_test::search_with(brute, zero, q).index) CHECK(i == 0);
  for (index_t i : btfx_test::search_with(kd, zero, q).index) CHECK(i == 0);
}

TEST_CASE("hard: bad search parameters and misuse give a clear error", "[hard][search]") {
  const auto data = btfx_test::random_points(20, 4, 10);
  btfx::search_params p;
  btfx::match_result r;
  auto check_eps = [&](auto policy, double eps) {
    policy.build(data);
    p.eps = eps;
    const auto [code, what] = hard::error_of([&] { policy.query(data, p, r); });
    CHECK(code == errc::invalid_argument);
    CHECK_THAT(what, Catch::Contains("eps"));
  };
  double nan;
  {
    btfx_test::fp_traps_off guard;
    nan = std::numeric_limits<double>::quiet_NaN();
  }
  for (double eps : {-1.0, nan, std::numeric_limits<double>::infinity(), 1e300}) {
    check_eps(btfx::kd_search{}, eps);
    check_eps(btfx::brute_force_search{}, eps);
    check_eps(btfx::naive_search{}, eps);
  }
  // Query before build, zero-dimensional and empty data, mismatched dimensions.
  CHECK(hard::error_of([&] { btfx::kd_search{}.query(data, {}, r); }).first == errc::invalid_argument);
  CHECK(hard::error_of([&] { btfx::brute_force_search{}.query(data, {}, r); }).first == errc::invalid_argument);
  CHECK(hard::error_of([&] { btfx::naive_search{}.query(data, {}, r); }).first == errc::invalid_argument);
  const btfx::constraint_matrix no_dims(10, 0), no_rows(0, 4);
  CHECK_THAT(hard::error_of([&] { btfx::kd_search{}.build(no_dims); }).second, Catch::Contains("no dimensions"));
  CHECK_THAT(hard::error_of([&] { btfx::brute_force_search{}.build(no_dims); }).second,
             Catch::Contains("no dimensions"));
  CHECK_THAT(hard::error_of([&] { btfx::kd_search{}.build(no_rows); }).second, Catch::Contains("no sample"));
  btfx::kd_search kd;
  kd.build(data);
  CHECK_THAT(hard::error_of([&] { kd.query(btfx_test::random_points(3, 5, 1), {}, r); }).second,
             Catch::Contains("dimensions"));
  // No queries is not an error: an empty result.
  kd.query(no_rows, {}, r);
  CHECK(r.index.empty());
}
