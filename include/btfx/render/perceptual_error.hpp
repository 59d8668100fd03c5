#pragma once
/// \file
/// \brief `perceptual_error`: SSIM of tone-mapped renderings of two BTFs under a fixed set of lights and views,
/// a measure closer to what people see than e of Sec. 4.1 (which the paper says "poorly reflects the visual
/// impression").
///
/// Each condition renders the BTF as a flat plane, orthographically from the view direction, one image pixel per
/// texel across (at most `max_size`), under one directional light, through `btf_evaluator` or `dfmf_evaluator`
/// (`evaluator_for_t`: a DFMF is not converted). Both
/// renderings are tone-mapped with the exposure that puts the reference's 99th percentile at 0.9 (clamp operator),
/// turned into 8-bit sRGB luma and compared with `ssim` (docs/rendering.md, "Perceptual error").

#include <btfx/btf/dfmf_evaluator.hpp>
#include <btfx/render/renderer.hpp>
#include <btfx/render/ssim.hpp>
#include <btfx/render/tone_mapping.hpp>

#include <algorithm>
#include <cmath>
#include <vector>

BTFX_BEGIN_NAMESPACE

/// \brief One light and one view (world frame = the plane's frame, docs/conventions.md).
struct viewing_condition {
  direction light, view;
};

/// \brief The fixed conditions of `btfx error` and `btfx compare`: seen from above under four lights at θ = 45°
/// (φ = 0°, 90°, 180°, 270°), and from θ = 45°, φ = 180° under the mirror light (45°, 0°: highlights) and a grazing
/// light (75°, 90°: relief).
inline std::vector<viewing_condition> standard_conditions() {
  const auto d = [](double t, double p) { return direction::from_degrees(t, p); };
  return {{d(45, 0), d(0, 0)},   {d(45, 90), d(0, 0)},   {d(45, 180), d(0, 0)},
          {d(45, 270), d(0, 0)}, {d(45, 0), d(45, 180)}, {d(75, 90), d(45, 180)}};
}

/// \brief The plane rendering of condition `c`: the BTF tile seen orthographically from `c.view`, framed to fill the
/// image, `max_size` pixels at most across.
template <class Evaluator>
image<float> render_condition(const Evaluator& material, const viewing_condition& c, index_t max_size = 256,
                              unsigned threads = 0) {
  const auto& btf = material.btf();
  const double w = double(btf.width()), h = double(btf.height());
  const Eigen::Vector3d eye = c.view.vector() * 4 * std::max(w, h);
  const Eigen::Vector3d up = detail::default_up(-eye);
  const detail::camera_basis b = detail::look_at_basis(eye, Eigen::Vector3d::Zero(), up, "render_condition");
  double hw = 0, hh = 0;  // the projected plane's half extents in the camera's axes
  for (const double sx : {-0.5, 0.5})
    for (const double sy : {-0.5, 0.5}) {
      const Eigen::Vector3d corner(sx * w, sy * h, 0);
      hw = std::max(hw, std::abs(corner.dot(b.right))), hh = std::max(hh, std::abs(corner.dot(b.up)));
    }
  const double scale = std::min(1.0, double(max_size) / std::max(w, h));
  render_params p;
  p.width = std::max<index_t>(1, index_t(std::lround(2 * hw * scale)));
  p.height = std::max<index_t>(1, index_t(std::lround(2 * hh * scale)));
  p.tile_width = w;
  p.threads = threads;
  // Pull the frame in by a hair so rounding at the border never shows the background.
  const orthographic_camera cam(eye, Eigen::Vector3d::Zero(), up, hw * (1 - 1e-9), hh * (1 - 1e-9));
  return render(material, cam, plane{w, h}, {directional_light::from(c.light)}, p);
}

/// \brief Knobs of `perceptual_error`.
struct perceptual_params {
  std::vector<viewing_condition> conditions = standard_conditions();
  index_t max_size = 256;  ///< renderings are at most this many pixels across (cost and SSIM scale)
  ssim_params ssim;
  unsigned threads = 0;
};

/// \brief Mean and worst SSIM over the conditions, and each condition's; and how much fine detail the test keeps.
struct perceptual_result {
  double mean_ssim = 1, min_ssim = 1;
  std::vector<double> per_condition;
  /// The test's high-frequency energy over the reference's, mean over the conditions: Σ (Laplacian of the 8-bit
  /// luma)² of the test's rendering over the reference's. 1 keeps the reference's detail; averaging texels
  /// (a blur) lowers it, noise raises it — e rewards blur, this exposes it (docs/fidelity.md#sharpness).
  double detail_ratio = 1;
};

namespace detail {
/// Σ over interior pixels of the 5-point Laplacian squared, in double.
inline double laplacian_energy(const image<float>& luma) {
  double sum = 0;
  for (index_t y = 1; y + 1 < luma.height(); ++y)
    for (index_t x = 1; x + 1 < luma.width(); ++x) {
      const double l =
          4.0 * luma(x, y, 0) - luma(x - 1, y, 0) - luma(x + 1, y, 0) - luma(x, y - 1, 0) - luma(x, y + 1, 0);
      sum += l * l;
    }
  return sum;
}
/// energy(test) / energy(reference); a flat reference (no detail to keep) gives 1 when the test is flat too.
inline double detail_ratio(const image<float>& reference_luma, const image<float>& test_luma) {
  const double er = laplacian_energy(reference_luma), et = laplacian_energy(test_luma);
  const double floor = 1e-9 * double(reference_luma.texels());  // far below one code step per image
  return (et + floor) / (er + floor);
}
}  // namespace detail

/// \brief The renderings `perceptual_error` compares: `render_condition` of each of `p.conditions`, through an
/// evaluator the caller already has.
template <class Evaluator>
std::vector<image<float>> evaluator_condition_renderings(const Evaluator& ev, const perceptual_params& p = {}) {
  std::vector<image<float>> r;
  for (const viewing_condition& c : p.conditions) r.push_back(render_condition(ev, c, p.max_size, p.threads));
  return r;
}
/// \brief The same for a BTF, through its `evaluator_for_t<Btf, Angular>`.
template <class Angular = knn_directions<3>, class Btf>
std::vector<image<float>> condition_renderings(const Btf& btf, const perceptual_params& p = {}) {
  return evaluator_condition_renderings(evaluator_for_t<Btf, Angular>(btf), p);
}

/// \brief SSIM between two sets of renderings, pairwise (`condition_renderings` of a reference and a test), each
/// pair exposed by the reference.
/// \throws btfx::error `errc::invalid_argument` if the sets are empty or differ in count or sizes, or a rendering is
/// smaller than the SSIM window
template <class = void>
perceptual_result perceptual_error(const std::vector<image<float>>& reference, const std::vector<image<float>>& test,
                                   const ssim_params& sp = {}) {
  if (reference.empty() || reference.size() != test.size())
    detail::fail(errc::invalid_argument, "perceptual_error: ", reference.size(), " reference and ", test.size(),
                 " test renderings");
  perceptual_result r;
  double sum = 0, detail = 0;
  for (size_t i = 0; i < reference.size(); ++i) {
    tone_mapping_params tm;
    tm.exposure = auto_exposure(reference[i]);
    const image<float> la = srgb8_luma(tone_map(reference[i], tm)), lb = srgb8_luma(tone_map(test[i], tm));
    const double s = ssim(la, lb, sp).mean;
    r.per_condition.push_back(s);
    sum += s;
    detail += detail::detail_ratio(la, lb);
  }
  r.mean_ssim = sum / double(r.per_condition.size());
  r.detail_ratio = detail / double(r.per_condition.size());
  r.min_ssim = *std::min_element(r.per_condition.begin(), r.per_condition.end());
  return r;
}

/// \brief SSIM between renderings of `reference` and `test` (same texel size; each a `tsvd_btf` or a `dfmf_btf`)
/// under `p.conditions`.
/// \tparam Angular the evaluator's angular policy (`knn_directions<3>` by default: continuous in the directions)
/// \throws btfx::error `errc::invalid_argument` if the sizes differ or a rendering is smaller than the SSIM window
template <class Angular = knn_directions<3>, class RefBtf, class TestBtf>
perceptual_result perceptual_error(const RefBtf& reference, const TestBtf& test, const perceptual_params& p = {}) {
  if (reference.width() != test.width() || reference.height() != test.height())
    detail::fail(errc::invalid_argument, "perceptual_error: sizes differ (", reference.width(), "x", reference.height(),
                 " and ", test.width(), "x", test.height(), ")");
  if (p.conditions.empty()) detail::fail(errc::invalid_argument, "perceptual_error: no viewing conditions");
  return perceptual_error(condition_renderings<Angular>(reference, p), condition_renderings<Angular>(test, p), p.ssim);
}

BTFX_END_NAMESPACE
