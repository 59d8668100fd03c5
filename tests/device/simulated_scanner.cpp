// The simulated flatbed scanner: a ScanDevice whose scans, rotated back into the sample frame, are lit from φ = α.
#include <btfx/btfx.hpp>
#include <btfx/device/simulated_scanner.hpp>
#include <btfx/sim.hpp>

#include <catch2/catch.hpp>

#include <cstring>

using btfx::index_t;
namespace sim = btfx::sim;

namespace {
/// A plane of the sample frame rising against (gx, gy): it faces direction (gx, gy) of docs/conventions.md.
struct ramp {
  double gx = 0, gy = 0;
  static std::string name() { return "ramp"; }
  using effects = sim::shading<sim::lambert>;
  sim::surface_point at(double x, double y) const noexcept {
    sim::surface_point p;
    p.height = -0.4 * (gx * x - gy * y);  // y of the frame points to row 0, the argument y down the rows
    p.albedo = Eigen::Array3d::Constant(0.5);
    return p;
  }
};
double mean(const btfx::image<float>& img) { return img.planes().cast<double>().mean(); }

template <class Scanner>
btfx::image<float> scan_at(Scanner& s, double alpha, double dpi = 300) {
  s.place(alpha);
  btfx::scan_request r;
  r.dpi = dpi;
  return btfx::to_sample_frame(s.acquire(r), alpha);
}
}  // namespace

static_assert(btfx::is_scan_device_v<btfx::simulated_scanner<sim::leather>>);
static_assert(btfx::is_scan_device_v<btfx::realistic_scanner<sim::cobblestones>>);
#ifdef __cpp_concepts
static_assert(btfx::scan_device<btfx::simulated_scanner<sim::leather>>);
#endif
// Scanner effects that are not listed hold no state and are not applied.
static_assert(!btfx::simulated_scanner<sim::leather>::has_effect<btfx::sensor_noise>);
static_assert(btfx::realistic_scanner<sim::leather>::has_effect<btfx::sensor_noise>);
static_assert(sizeof(btfx::simulated_scanner<sim::leather, btfx::quantisation>) ==
              sizeof(btfx::simulated_scanner<sim::leather>));
static_assert(sizeof(btfx::simulated_scanner<sim::leather, btfx::sensor_noise>) >
              sizeof(btfx::simulated_scanner<sim::leather>));

TEST_CASE("a scan at orientation alpha, rotated back, is lit from phi = alpha", "[device][simulated_scanner]") {
  btfx::simulated_scanner_params p;
  p.size = 16;
  btfx::simulated_scanner<ramp> faces_x(ramp{1, 0}, p), faces_top(ramp{0, 1}, p);
  const double x0 = mean(scan_at(faces_x, 0)), x90 = mean(scan_at(faces_x, 90)), x180 = mean(scan_at(faces_x, 180)),
               x270 = mean(scan_at(faces_x, 270));
  CHECK(x0 > 1.2 * x180);
  CHECK(x90 == Approx(x270).epsilon(1e-4));
  const double t90 = mean(scan_at(faces_top, 90)), t270 = mean(scan_at(faces_top, 270)),
               t0 = mean(scan_at(faces_top, 0)), t180 = mean(scan_at(faces_top, 180));
  CHECK(t90 > 1.2 * t270);
  CHECK(t0 == Approx(t180).epsilon(1e-4));
}

TEST_CASE("an ideal scanner with a point lamp reproduces the topview image of the dome",
          "[device][simulated_scanner]") {
  btfx::simulated_scanner_params p;
  p.size = 24;
  p.lamp_samples = 1;
  p.lamp_theta_deg = 23.5;
  btfx::simulated_scanner<sim::leather> scanner(sim::leather{}, p);
  const auto map = sim::surface_map::of(sim::leather{}, 0, 0, 24, 24, 0,
                                        sim::leather::effects::halo(sim::leather{}.effect_settings()));
  const sim::dome_simulator<sim::leather::effects> dome(map, btfx::angular_sampling{}, 0,
                                                        sim::leather{}.effect_settings());
  for (double alpha : btfx::scan_orientations_deg) {
    INFO("alpha = " << alpha);
    const auto scan = scan_at(scanner, alpha);
    const auto ref = dome.render(btfx::direction::from_degrees(23.5, alpha), btfx::direction{});
    REQUIRE(scan.width() == 24);
    CHECK((scan.planes() - ref.planes()).cwiseAbs().maxCoeff() < 1e-5f);
  }
}

TEST_CASE("the realistic scanner gives 16-bit codes, differs per scan and is reproducible",
          "[device][simulated_scanner]") {
  btfx::simulated_scanner_params p;
  p.size = 32;
  btfx::realistic_scanner<sim::woven_cloth> a(sim::woven_cloth{}, p), b(sim::woven_cloth{}, p);
  a.place(90);
  b.place(90);
  btfx::scan_request r;
  r.dpi = 600;
  const auto sa = a.acquire(r), sb = b.acquire(r);
  REQUIRE(sa.width() == 64);
  CHECK(sa.planes() == sb.planes());
  CHECK(sa.planes().minCoeff() >= 0.0f);
  CHECK(sa.planes().maxCoeff() <= 1.0f);
  const Eigen::MatrixXf codes = sa.planes() * 65535.0f;
  CHECK((codes.array() - codes.array().round()).abs().maxCoeff() < 1e-2f);
  CHECK(a.acquire(r).planes() != sa.planes());  // a second scan has new noise
  CHECK(a.placement().rotation_deg != 0.0);
  CHECK_THROWS_WITH(a.place(45), Catch::Contains("orientation 45"));
}

TEST_CASE("BTFX_REQUIRE_SCAN_DEVICE names the missing member", "[device][scan_device]") {
  struct good {
    btfx::image<float> acquire(const btfx::scan_request&) { return {}; }
    std::string name() const { return "good"; }
  };
  BTFX_REQUIRE_SCAN_DEVICE(good);
  struct no_name {
    btfx::image<float> acquire(const btfx::scan_request&) { return {}; }
  };
  CHECK(btfx::detail::has_scan_acquire<no_name>::value);
  CHECK_FALSE(btfx::detail::has_scan_name<no_name>::value);
  CHECK(std::strcmp(BTFX_SCAN_DEVICE_NEEDS_ACQUIRE,
                    "btfx: not a ScanDevice: it needs the member "
                    "`image<float> acquire(const scan_request&)` (docs/concepts.md#scandevice)") == 0);
  CHECK(std::strcmp(
            BTFX_SCAN_DEVICE_NEEDS_NAME,
            "btfx: not a ScanDevice: it needs the member `std::string name() const` (docs/concepts.md#scandevice)") ==
        0);
}
