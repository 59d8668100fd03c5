// custom_scan_device — a user-written ScanDevice plugged into the four-orientation acquisition.
//
// Shows: the two members a ScanDevice needs (docs/concepts.md#scandevice, include/btfx/device/scan_device.hpp)
//   image<float> acquire(const scan_request&);   // one raw RGB image, samples in [0, 1]
//   std::string name() const;                    // for messages
// and btfx::four_orientation_scan(device, request, turn_sample), which turns the sample to 0°, 90°, 180°,
// 270° through the callback and acquires after each turn. The device is a camera stand-in on a copy stand:
// a fixed lamp lights the glass from the top of the image, like a flatbed's lamp, and the picture is
// rendered from a BTF of the material (the simulated reference). The scans are brought into the sample
// frame with btfx::to_sample_frame and the small sample is extrapolated; the program prints e and fails
// unless it beats random assignment.
//
// A deliberately broken variant — the same struct with `name()` left out — fails to compile at the
// BTFX_REQUIRE_SCAN_DEVICE check inside four_orientation_scan with:
//   error: static assertion failed: btfx: not a ScanDevice: it needs the member `std::string name() const`
//   (docs/concepts.md#scandevice)
// and without `acquire`: "btfx: not a ScanDevice: it needs the member `image<float> acquire(const
// scan_request&)` (docs/concepts.md#scandevice)" (tests/compile_fail/scan_device.cpp checks both).
#include <btfx/btf/relative_error.hpp>
#include <btfx/btf/topview.hpp>
#include <btfx/core/scan_frame.hpp>
#include <btfx/device/four_orientation_scan.hpp>
#include <btfx/device/scan_device.hpp>
#include <btfx/extrap/pixel_extrapolator.hpp>
#include <btfx/extrap/random_search.hpp>
#include <btfx/features/colour.hpp>
#include <btfx/features/features.hpp>
#include <btfx/features/surface_descriptor.hpp>
#include <btfx/render/texture_view.hpp>
#include <btfx/sim/ground_truth.hpp>
#include <btfx/sim/leather.hpp>

#include <cstdio>
#include <exception>
#include <string>

/// Photographs the sample from the topmost view under a lamp at glass azimuth 90° (image top).
class copy_stand_camera {
 public:
  copy_stand_camera(const btfx::tsvd_btf<float>& material, const btfx::topview_selection& topview)
      : material_(&material), topview_(topview) {}

  void turn_sample(double orientation_deg) { orientation_ = orientation_deg; }
  std::string name() const { return "copy-stand camera"; }

  btfx::image<float> acquire(const btfx::scan_request&) {
    // The sample at orientation α sees the lamp from its own azimuth α; render that, then turn the picture
    // into the glass frame (to_sample_frame at 180° − α is the inverse of to_sample_frame at α).
    const auto& s = material_->sampling();
    const size_t o = size_t(orientation_ / 90.0);
    const btfx::image<float> in_sample_frame =
        btfx::texture_view(*material_, s.lights[size_t(topview_.lights[o])], s.views[size_t(topview_.view)]);
    return btfx::to_sample_frame(in_sample_frame, 180.0 - orientation_);
  }

 private:
  const btfx::tsvd_btf<float>* material_;
  btfx::topview_selection topview_;
  double orientation_ = 0;
};
static_assert(btfx::is_scan_device_v<copy_stand_camera>, "copy_stand_camera must model ScanDevice");

int main() try {
  btfx::sim::ground_truth_params gp;
  gp.size = 48;
  gp.sample_size = 16;
  gp.sample_x = gp.sample_y = 16;
  gp.compression.components = 6;
  const auto truth = btfx::sim::simulate_ground_truth(btfx::sim::leather{}, gp);

  copy_stand_camera camera(truth.reference, truth.topview);
  btfx::scan_request request;
  request.dpi = 300;
  auto acquired = btfx::four_orientation_scan(camera, request, [&](double phi) {
    std::printf("turn the sample to %.0f deg, then press the button\n", phi);
    camera.turn_sample(phi);
  });
  for (size_t o = 0; o < 4; ++o)
    acquired.images[o] = btfx::to_sample_frame(acquired.images[o], btfx::scan_orientations_deg[o]);

  const auto ours = btfx::pixel_extrapolator<>().run(truth.sample, acquired.images);
  using feats = btfx::features<btfx::surface_descriptor, btfx::colour>;
  const auto random = btfx::pixel_extrapolator<feats, btfx::random_search>().run(truth.sample, acquired.images);
  const double e = btfx::relative_error(truth.reference, ours.btf).percent;
  const double e_random = btfx::relative_error(truth.reference, random.btf).percent;
  std::printf("%s: 4 scans of %lldx%lld; relative error e %.3f %% (random assignment %.3f %%)\n",
              acquired.record.device.c_str(), (long long)acquired.images[0].width(),
              (long long)acquired.images[0].height(), e, e_random);
  if (!(e < e_random)) {
    std::fprintf(stderr, "custom_scan_device: the extrapolation does not beat random assignment\n");
    return 1;
  }
  return 0;
} catch (const std::exception& e) {
  std::fprintf(stderr, "custom_scan_device: %s\n", e.what());
  return 1;
}
