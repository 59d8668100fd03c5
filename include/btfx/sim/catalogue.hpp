#pragma once
/// \file
/// \brief The built-in material scenes by name (`btfx simulate --list`).

#include <btfx/core/error.hpp>
#include <btfx/sim/leather.hpp>

#include <string>
#include <vector>

BTFX_BEGIN_NAMESPACE
namespace sim {

/// Names of the built-in scenes.
inline std::vector<std::string> scene_names() { return {leather::name()}; }

/// Calls `f(scene)` with the built-in scene called `name`, seeded with `seed`.
template <class F>
decltype(auto) visit_scene(const std::string& name, std::uint64_t seed, F&& f) {
  if (name == leather::name()) {
    leather s;
    s.seed = seed;
    return f(s);
  }
  std::string known;
  for (const auto& n : scene_names()) known += (known.empty() ? "" : ", ") + n;
  detail::fail(errc::invalid_argument, "unknown material '", name, "' (built in: ", known, ")");
}

}  // namespace sim
BTFX_END_NAMESPACE
