// Must not compile: the feature extractor lacks dimensions(); the static_assert names the members to write.
#include <btfx/features/colour.hpp>
#include <btfx/features/features.hpp>

struct no_dimensions {
  static const char* name() { return "broken"; }
  static double weight(const btfx::feature_params&) { return 1; }
  static void compute(const btfx::image_set&, Eigen::Ref<btfx::constraint_matrix>) {}
};

int main() { return int(btfx::features<btfx::colour, no_dimensions>::base_dimensions({}, {})); }
