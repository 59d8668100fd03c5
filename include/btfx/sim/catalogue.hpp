#pragma once
/// \file
/// \brief The built-in material scenes by name (`btfx simulate --list`) and the compiled effect
/// configurations a command line may choose among (`btfx simulate --effects`).

#include <btfx/core/error.hpp>
#include <btfx/sim/cobblestones.hpp>
#include <btfx/sim/embossed_wallpaper.hpp>
#include <btfx/sim/finished_wood.hpp>
#include <btfx/sim/interreflection.hpp>
#include <btfx/sim/leather.hpp>
#include <btfx/sim/masking.hpp>
#include <btfx/sim/self_shadowing.hpp>
#include <btfx/sim/subsurface_blur.hpp>
#include <btfx/sim/woven_cloth.hpp>

#include <string>
#include <utility>
#include <vector>

BTFX_BEGIN_NAMESPACE
namespace sim {

/// Every rendering effect btfx has, in the order they compose.
using all_effects = shading<lambert, ggx_specular, self_shadowing, masking, interreflection, subsurface_blur>;
/// Local reflectance only: the bare renderer.
using local_effects = shading<lambert, ggx_specular>;

/// Names of the built-in scenes.
inline std::vector<std::string> scene_names() {
  return {leather::name(), woven_cloth::name(), embossed_wallpaper::name(), finished_wood::name(),
          cobblestones::name()};
}

/// Calls `f(scene)` with the built-in scene called `name`, seeded with `seed`.
template <class F>
decltype(auto) visit_scene(const std::string& name, std::uint64_t seed, F&& f) {
  auto with = [&](auto s) -> decltype(auto) {
    s.seed = seed;
    return f(std::as_const(s));
  };
  if (name == leather::name()) return with(leather{});
  if (name == woven_cloth::name()) return with(woven_cloth{});
  if (name == embossed_wallpaper::name()) return with(embossed_wallpaper{});
  if (name == finished_wood::name()) return with(finished_wood{});
  if (name == cobblestones::name()) return with(cobblestones{});
  std::string known;
  for (const auto& n : scene_names()) known += (known.empty() ? "" : ", ") + n;
  btfx::detail::fail(errc::invalid_argument, "unknown material '", name, "' (built in: ", known, ")");
}

/// Names of the effect configurations `visit_effects` knows.
inline std::vector<std::string> effect_configuration_names() { return {"scene", "local", "all"}; }

/// A type as a value, to pass a configuration to a generic lambda.
template <class T>
struct type_tag {
  using type = T;
};

/// \brief Calls `f(type_tag<Shading>{})` for the configuration called `name`: "scene" (the effects `Scene`
/// declares), "local" (`local_effects`) or "all" (`all_effects`). Each is compiled in; the choice is at run time.
template <class Scene, class F>
decltype(auto) visit_effects(const std::string& name, F&& f) {
  if (name == "scene") return f(type_tag<scene_effects_t<Scene>>{});
  if (name == "local") return f(type_tag<local_effects>{});
  if (name == "all") return f(type_tag<all_effects>{});
  btfx::detail::fail(errc::invalid_argument, "unknown effect configuration '", name, "' (known: scene, local, all)");
}

}  // namespace sim
BTFX_END_NAMESPACE
