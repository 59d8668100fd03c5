// custom_feature — a user-written FeatureExtractor composed with the built-in ones at compile time.
//
// Shows: the four static members a FeatureExtractor needs (docs/concepts.md#featureextractor,
// include/btfx/features/feature_params.hpp) — name(), weight(const feature_params&), dimensions(const
// image_set&), compute(const image_set&, Eigen::Ref<constraint_matrix>) — here the gradient magnitude of
// CIE L* in each of the four images, and how it joins Eq. 5's vector by listing it in the type:
//   btfx::features<btfx::surface_descriptor, btfx::colour, gradient_magnitude>
// weight() may pick one of feature_params' weights; feature_params cannot be extended, so a user feature
// returns a fixed weight (0 would drop it from the search). Nothing of an unlisted feature is compiled in.
// The program simulates a small leather sample, extrapolates with and without the new channel, checks the
// constraint vectors grew by 4 dimensions, and fails unless the extrapolation beats random assignment.
#include <btfx/btf/relative_error.hpp>
#include <btfx/extrap/pixel_extrapolator.hpp>
#include <btfx/extrap/random_search.hpp>
#include <btfx/features/colour.hpp>
#include <btfx/features/features.hpp>
#include <btfx/features/surface_descriptor.hpp>
#include <btfx/sim/ground_truth.hpp>
#include <btfx/sim/leather.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <exception>

/// |∇L*| / 100 per texel and image (central differences, edges clamped): 4 dimensions.
struct gradient_magnitude {
  static const char* name() noexcept { return "gradient_magnitude"; }
  static double weight(const btfx::feature_params&) noexcept { return 0.5; }
  static btfx::index_t dimensions(const btfx::image_set&) noexcept { return 4; }
  static void compute(const btfx::image_set& s, Eigen::Ref<btfx::constraint_matrix> out) {
    const btfx::index_t w = s[0].width(), h = s[0].height();
    Eigen::ArrayXd lightness(w * h);
    for (size_t o = 0; o < 4; ++o) {
      const btfx::image<float>& im = s[o];
      for (btfx::index_t t = 0; t < w * h; ++t) {
        const btfx::index_t x = t % w, y = t / w, last = im.channels() - 1;  // gray images: R = G = B
        lightness(t) = btfx::cielab_lightness(im(x, y, 0), im(x, y, std::min<btfx::index_t>(1, last)),
                                              im(x, y, std::min<btfx::index_t>(2, last))) /
                       100.0;
      }
      for (btfx::index_t y = 0; y < h; ++y)
        for (btfx::index_t x = 0; x < w; ++x) {
          auto at = [&](btfx::index_t xx, btfx::index_t yy) {
            return lightness(std::clamp<btfx::index_t>(xx, 0, w - 1) + w * std::clamp<btfx::index_t>(yy, 0, h - 1));
          };
          const double gx = 0.5 * (at(x + 1, y) - at(x - 1, y)), gy = 0.5 * (at(x, y + 1) - at(x, y - 1));
          out(x + w * y, btfx::index_t(o)) = float(std::sqrt(gx * gx + gy * gy));
        }
    }
  }
};
static_assert(btfx::is_feature_extractor_v<gradient_magnitude>, "gradient_magnitude must model FeatureExtractor");

int main() try {
  btfx::sim::ground_truth_params gp;
  gp.size = 48;
  gp.sample_size = 16;
  gp.sample_x = gp.sample_y = 16;
  gp.compression.components = 6;
  const auto truth = btfx::sim::simulate_ground_truth(btfx::sim::leather{}, gp);

  using built_in = btfx::features<btfx::surface_descriptor, btfx::colour>;
  using with_gradient = btfx::features<btfx::surface_descriptor, btfx::colour, gradient_magnitude>;
  btfx::extrapolation_params p;  // w_s = 0 drops the surface descriptor, w_c = 1 keeps colour
  const auto plain = btfx::pixel_extrapolator<built_in>().run(truth.sample, truth.scans, p);
  const auto graded = btfx::pixel_extrapolator<with_gradient>().run(truth.sample, truth.scans, p);
  const auto random = btfx::pixel_extrapolator<built_in, btfx::random_search>().run(truth.sample, truth.scans, p);

  const double e_plain = btfx::relative_error(truth.reference, plain.btf).percent;
  const double e_graded = btfx::relative_error(truth.reference, graded.btf).percent;
  const double e_random = btfx::relative_error(truth.reference, random.btf).percent;
  std::printf("dimensions: built-in %lld, with gradient_magnitude %lld\n", (long long)plain.dimensions,
              (long long)graded.dimensions);
  std::printf("relative error e: colour %.3f %%, colour + gradient %.3f %%, random assignment %.3f %%\n", e_plain,
              e_graded, e_random);
  if (graded.dimensions != plain.dimensions + 4 || !(e_graded < e_random)) {
    std::fprintf(stderr, "custom_feature: the gradient channel is missing or the result is no better than random\n");
    return 1;
  }
  return 0;
} catch (const std::exception& e) {
  std::fprintf(stderr, "custom_feature: %s\n", e.what());
  return 1;
}
