#pragma once
/// \file
/// \brief `simulated_scanner<Scene, Effects...>`: a virtual flatbed scanner (the first ScanDevice model) that
/// acquires 16-bit RGB images of a procedural material placed on its glass at an orientation.
///
/// Lighting geometry (docs/simulation.md#scanner): the sensor line lies along the glass x axis (image
/// columns) and moves down the glass (image row 0 is read first). An elongated lamp parallel to the line, at
/// `lamp_theta_deg` from the glass normal on the side of row 0, lights every point from glass azimuth φ = 90°
/// (from the top of the image), spread along the line by the lamp's length. Orientation α places the sample
/// so that the lamp lies at azimuth α of the sample's own frame (docs/conventions.md): the scan, rotated back
/// into the sample frame with `to_sample_frame`, is lit from φ = α, the pairing Eq. 3 expects.

#include <btfx/core/error.hpp>
#include <btfx/core/image.hpp>
#include <btfx/core/random.hpp>
#include <btfx/core/resample.hpp>
#include <btfx/core/scan_frame.hpp>
#include <btfx/device/scan_device.hpp>
#include <btfx/device/scanner_effects.hpp>
#include <btfx/sim/dome_simulator.hpp>
#include <btfx/sim/footprint.hpp>
#include <btfx/sim/surface_map.hpp>

#include <cmath>
#include <cstdint>
#include <string>
#include <type_traits>
#include <vector>

BTFX_BEGIN_NAMESPACE

/// Runtime knobs of `simulated_scanner` (scanner effects have their own `params`).
struct simulated_scanner_params {
  index_t size = 128;               ///< the large sample is size × size texels of the scene
  double texel_dpi = 300;           ///< texel pitch of the scene (the BTF's resolution; the paper: 300 dpi)
  double lamp_theta_deg = 22.0;     ///< lamp direction from the glass normal (the paper pairs scans with θ_i = 22°)
  int lamp_samples = 5;             ///< directions along the lamp that integrate its length
  double lamp_half_angle_deg = 35;  ///< half the angle the lamp subtends along the sensor line
  double sample_x_mm = 0, sample_y_mm = 0;  ///< top-left corner of the sample's square on the glass
  /// 0: a scan pixel is the surface at its centre. Above the scan's dpi: the surface is rendered at about this
  /// dpi (an integer multiple s of the scan's) and each pixel integrates the footprint of `resample` by s, like
  /// a sensor pixel (sim/footprint.hpp). 1200 matches a BTF simulated with supersampling 4 at 300 dpi.
  double render_dpi = 0;
  std::uint64_t seed = 1;  ///< seeds the scene (if it has a seed), noise and misplacement
  unsigned threads = 0;
};

namespace detail {
template <class S, class = void>
struct has_seed : std::false_type {};
template <class S>
struct has_seed<S, std::void_t<decltype(std::declval<S&>().seed = std::uint64_t(1))>> : std::true_type {};

/// The knobs of a listed effect, as a base so an effect without knobs costs nothing (empty-base optimisation).
template <class E>
struct scanner_effect_holder : E::params {};

/// A scene seen in glass pixel coordinates: rotated, shifted and scaled, heights in pixels.
template <class Scene>
struct placed_scene {
  const Scene* scene;
  double cos_r, sin_r;  ///< glass → sample rotation
  double cx_mm, cy_mm;  ///< sample centre on the glass (y down the rows)
  double dx_mm, dy_mm;  ///< misplacement shift, sample frame (y up)
  double x0_mm, y0_mm, pitch_mm, texel_mm, centre_texel, height_scale;
  static std::string name() { return Scene::name(); }
  sim::surface_point at(double px, double py) const noexcept {
    const double gx = x0_mm + (px + 0.5) * pitch_mm - cx_mm, gy = -(y0_mm + (py + 0.5) * pitch_mm - cy_mm);
    const double ux = cos_r * gx + sin_r * gy - dx_mm, uy = -sin_r * gx + cos_r * gy - dy_mm;
    sim::surface_point p = scene->at(ux / texel_mm + centre_texel, -uy / texel_mm + centre_texel);
    p.height *= height_scale;
    return p;
  }
};

/// cos and sin of a multiple of 90° exactly, of other angles as computed.
inline void exact_cos_sin(double deg, double& c, double& s) noexcept {
  const double q = deg / 90.0;
  if (q == std::round(q)) {
    const long long k = ((std::llround(q) % 4) + 4) % 4;
    c = k == 0 ? 1 : k == 2 ? -1 : 0;
    s = k == 1 ? 1 : k == 3 ? -1 : 0;
  } else {
    c = std::cos(deg * pi / 180);
    s = std::sin(deg * pi / 180);
  }
}
}  // namespace detail

/// \brief A virtual flatbed scanner with the scanner effects `Effects...` (from scanner_effects.hpp); the
/// rendering effects are those `Scene` declares (`Scene::effects`). An effect not listed is not compiled in
/// and holds no state (`has_effect`). Models ScanDevice.
template <class Scene, class... Effects>
class simulated_scanner : private detail::scanner_effect_holder<Effects>... {
  static_assert(sim::is_scene_v<Scene>,
                "btfx: simulated_scanner<Scene, ...>: Scene is not a Scene (docs/concepts.md#scene)");

 public:
  using scene_type = Scene;
  using shading_type = sim::scene_effects_t<Scene>;
  /// True when scanner effect `E` is listed.
  template <class E>
  static constexpr bool has_effect = (std::is_same_v<E, Effects> || ...);

  explicit simulated_scanner(Scene scene = {}, simulated_scanner_params p = {}) : scene_(std::move(scene)), p_(p) {
    if (p_.size < 1 || !(p_.texel_dpi > 0) || p_.lamp_samples < 1 ||
        !(p_.lamp_theta_deg >= 0 && p_.lamp_theta_deg < 90))
      btfx::detail::fail(errc::invalid_argument, "simulated_scanner: size ", p_.size, ", texel dpi ", p_.texel_dpi,
                         ", ", p_.lamp_samples, " lamp samples and lamp θ ", p_.lamp_theta_deg,
                         "° must be positive (θ in [0, 90)°)");
    if constexpr (detail::has_seed<Scene>::value) scene_.seed = p_.seed;
  }

  std::string name() const { return "sim:" + Scene::name(); }
  const simulated_scanner_params& params() const noexcept { return p_; }
  /// The knobs of listed scanner effect `E`.
  template <class E>
  typename E::params& effect_params() noexcept {
    static_assert(has_effect<E>, "btfx: simulated_scanner::effect_params<E>: E is not one of this scanner's effects");
    return static_cast<typename E::params&>(static_cast<detail::scanner_effect_holder<E>&>(*this));
  }
  /// The side of the sample's square on the glass, millimetres.
  double sample_mm() const noexcept { return double(p_.size) * 25.4 / p_.texel_dpi; }

  /// Places the sample at orientation α ∈ {0, 90, 180, 270}° (the four-orientation workflow's turn_sample).
  void place(double orientation_deg) {
    if (!(orientation_deg == 0 || orientation_deg == 90 || orientation_deg == 180 || orientation_deg == 270))
      btfx::detail::fail(errc::invalid_argument, name(), ": orientation ", orientation_deg,
                         "° must be 0, 90, 180 or 270");
    orientation_ = orientation_deg;
    placement_ = {};
    if constexpr (has_effect<misplacement>)
      placement_ = misplacement::place(effect_params<misplacement>(), p_.seed, orientation_deg);
  }
  double orientation() const noexcept { return orientation_; }
  const sample_placement& placement() const noexcept { return placement_; }

  /// Scans `r` (0 × 0 area = the sample's square) at `r.dpi`; samples are codes / (2^depth − 1) when
  /// `quantisation` is listed, linear device values otherwise.
  image<float> acquire(const scan_request& r) {
    if (!(r.dpi > 0) || !(r.dpi <= 4 * 4800) || r.depth < 1 || r.depth > 16 || !(r.width_mm >= 0) ||
        !(r.height_mm >= 0))
      btfx::detail::fail(errc::invalid_argument, name(), ": scan request ", r.dpi, " dpi, depth ", r.depth, ", area ",
                         r.width_mm, " x ", r.height_mm, " mm is not possible (dpi in (0, 19200], depth 1 … 16)");
    glass_frame g;
    g.pitch_mm = 25.4 / r.dpi;
    const bool whole = r.width_mm == 0 && r.height_mm == 0;
    g.x0_mm = whole ? p_.sample_x_mm : r.x_mm;
    g.y0_mm = whole ? p_.sample_y_mm : r.y_mm;
    const double w_mm = whole ? sample_mm() : r.width_mm, h_mm = whole ? sample_mm() : r.height_mm;
    const index_t w = index_t(std::llround(w_mm / g.pitch_mm)), h = index_t(std::llround(h_mm / g.pitch_mm));
    if (w < 1 || h < 1 || double(w) * double(h) > 4e8)
      btfx::detail::fail(errc::invalid_argument, name(), ": a ", w_mm, " x ", h_mm, " mm area at ", r.dpi,
                         " dpi gives ", w, " x ", h, " pixels");
    g.scan_seed = hash_combine(p_.seed, hash_combine(std::uint64_t(std::llround(orientation_)), scans_++));

    const index_t s = p_.render_dpi > r.dpi ? index_t(std::llround(p_.render_dpi / r.dpi)) : 1;
    const index_t m = sim::footprint_margin(s);  // rendered around the area so the footprint sees the surface there
    const double fine_mm = g.pitch_mm / double(s), texel_mm = 25.4 / p_.texel_dpi,
                 scale = texel_mm / fine_mm;  // pixels per texel
    detail::placed_scene<Scene> placed{&scene_,
                                       0,
                                       0,
                                       p_.sample_x_mm + 0.5 * sample_mm(),
                                       p_.sample_y_mm + 0.5 * sample_mm(),
                                       placement_.dx_mm,
                                       placement_.dy_mm,
                                       g.x0_mm - double(m) * g.pitch_mm,
                                       g.y0_mm - double(m) * g.pitch_mm,
                                       fine_mm,
                                       texel_mm,
                                       0.5 * double(p_.size - 1),
                                       scale};
    // Glass → sample: the sample's azimuth α points at the lamp (azimuth 90° on the glass), plus the misplacement.
    detail::exact_cos_sin(scanner_lamp_phi_deg - orientation_ + placement_.rotation_deg, placed.cos_r, placed.sin_r);
    const sim::effect_params ep = sim::scaled_effect_params(sim::scene_effect_params(scene_), scale);
    const index_t fw = (w + 2 * m) * s, fh = (h + 2 * m) * s;
    const sim::surface_map map = sim::surface_map::of(placed, 0, 0, fw, fh, p_.threads, shading_type::halo(ep));
    const sim::dome_simulator<shading_type> dome(map, angular_sampling{}, p_.threads, ep);
    image<float> fine(fw, fh, 3);
    const int n = p_.lamp_samples;
    const double t0 = p_.lamp_theta_deg * pi / 180;
    for (int k = 0; k < n; ++k) {
      const double psi = n == 1 ? 0.0 : p_.lamp_half_angle_deg * pi / 180 * (2.0 * k / (n - 1) - 1);
      const Eigen::Vector3d wi(std::sin(psi), std::cos(psi) * std::sin(t0), std::cos(psi) * std::cos(t0));
      fine.planes() += dome.render(direction::from_vector(wi), direction{}).planes() / float(n);
    }
    image<float> img = s > 1 ? image<float>(w, h, 3) : std::move(fine);
    if (s > 1) {
      const image<float> reduced = resample(fine, double(s), 1);
      for (index_t y = 0; y < h; ++y)
        for (index_t x = 0; x < w; ++x)
          for (index_t c = 0; c < 3; ++c) img(x, y, c) = reduced(x + m, y + m, c);
    }
    apply_stage<scanner_stage::optics>(g, img, r.depth);
    apply_stage<scanner_stage::sensor>(g, img, r.depth);
    apply_stage<scanner_stage::encoding>(g, img, r.depth);
    apply_stage<scanner_stage::output>(g, img, r.depth);
    return img;
  }

 private:
  template <scanner_stage S>
  void apply_stage(const glass_frame& g, image<float>& img, int depth) {
    auto one = [&](auto tag) {
      using E = typename decltype(tag)::type;
      if constexpr (E::stage == S) {
        if constexpr (S == scanner_stage::output) E::apply(effect_params<E>(), g, img, depth);
        else if constexpr (S != scanner_stage::placement) E::apply(effect_params<E>(), g, img);
      }
    };
    (one(std::common_type<Effects>{}), ...);
    (void)one;
    (void)depth;
  }

  Scene scene_;
  simulated_scanner_params p_;
  double orientation_ = 0;
  sample_placement placement_;
  std::uint64_t scans_ = 0;
};

/// Every scanner effect: what `btfx scan --device sim:NAME` uses.
template <class Scene>
using realistic_scanner =
    simulated_scanner<Scene, misplacement, illumination_falloff, defocus, sensor_noise, colour_response, quantisation>;

BTFX_END_NAMESPACE
