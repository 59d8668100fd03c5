// Must not compile: the search policy lacks query(); the static_assert names the members to write.
#include <btfx/extrap/pixel_extrapolator.hpp>
#include <btfx/features/colour.hpp>
#include <btfx/features/features.hpp>

struct half_a_search {
  void build(const btfx::constraint_matrix&) {}
};

int main() { btfx::pixel_extrapolator<btfx::features<btfx::colour>, half_a_search> ex; }
