// Must not compile: the scene lacks name(); the static_assert names the members to write.
#include <btfx/sim/surface_map.hpp>

struct nameless {
  btfx::sim::surface_point at(double, double) const { return {}; }
};

int main() { (void)btfx::sim::surface_map::of(nameless{}, 0, 0, 1, 1); }
