#pragma once
/// \file
/// \brief `search_choice`: the search policies of Eq. 6 chosen by name at run time (`btfx extrapolate --search`),
/// and `with_search_policy`, which instantiates each one behind that choice.

#include <btfx/core/error.hpp>
#include <btfx/extrap/brute_force_search.hpp>
#include <btfx/extrap/default_search.hpp>
#include <btfx/extrap/kd_search.hpp>
#include <btfx/extrap/naive_search.hpp>
#include <btfx/extrap/pca_reduced.hpp>
#include <btfx/extrap/pca_search.hpp>
#include <btfx/extrap/random_search.hpp>

#include <array>
#include <cstdint>
#include <string>
#include <utility>

BTFX_BEGIN_NAMESPACE

/// The search policies a run can choose by name; a policy is a compile-time type, this picks one of them.
enum class search_choice {
  default_policy,  ///< "default": `default_search`, exact, by dimension
  kd,              ///< "kd": `kd_search`
  brute,           ///< "brute": `brute_force_search`
  pca,             ///< "pca": `pca_search`
  pca_exact,       ///< "pca-exact": `pca_search`, certified exact
  pca_reduced,     ///< "pca-reduced": `pca_reduced<kd_search>` (approximate)
  naive,           ///< "naive": `naive_search`
  random           ///< "random": `random_search`, the baseline of Sec. 4.1
};

/// Every choice with its name, in the order the message lists them.
inline constexpr std::array<std::pair<search_choice, const char*>, 8> search_choices{
    {{search_choice::default_policy, "default"},
     {search_choice::kd, "kd"},
     {search_choice::brute, "brute"},
     {search_choice::pca, "pca"},
     {search_choice::pca_exact, "pca-exact"},
     {search_choice::pca_reduced, "pca-reduced"},
     {search_choice::naive, "naive"},
     {search_choice::random, "random"}}};

inline const char* to_string(search_choice c) noexcept {
  for (const auto& [choice, name] : search_choices)
    if (choice == c) return name;
  return "default";
}

/// The choice called `name`; `what` names the setting in the message (e.g. "--search").
inline search_choice parse_search_choice(const std::string& name, const std::string& what = "search policy") {
  for (const auto& [choice, name_of] : search_choices)
    if (name == name_of) return choice;
  detail::fail(errc::invalid_argument, what,
               " must be default, kd, brute, pca, pca-exact, pca-reduced, naive or random, got '", name, "'");
}

/// The knobs of the policies that have any.
struct search_choice_params {
  pca_params pca{16, 16};  ///< "pca", "pca-exact" (`exact` is set by the choice); "pca-reduced" keeps `pca.components`
  std::uint64_t seed = 1;  ///< "random"
};

/// \brief Calls `f(policy)` with the policy object of choice `c`, configured from `p`; returns what `f` returns.
template <class F>
decltype(auto) with_search_policy(search_choice c, const search_choice_params& p, F&& f) {
  switch (c) {
    case search_choice::kd: return f(kd_search());
    case search_choice::brute: return f(brute_force_search());
    case search_choice::pca:
    case search_choice::pca_exact: {
      pca_params q = p.pca;
      q.exact = c == search_choice::pca_exact;
      return f(pca_search(q));
    }
    case search_choice::pca_reduced: {
      pca_reduction_params q;
      q.components = p.pca.components;
      return f(pca_reduced<kd_search>(q));
    }
    case search_choice::naive: return f(naive_search());
    case search_choice::random: return f(random_search(p.seed));
    case search_choice::default_policy: break;
  }
  return f(default_search());
}

BTFX_END_NAMESPACE
