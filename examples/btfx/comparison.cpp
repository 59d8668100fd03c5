// The comparison page of btfx compare and btfx demo (write_comparison).
#include "pictures.hpp"

#include <btfx/btf/decoded_error.hpp>
#include <btfx/btf/dfmf_evaluator.hpp>
#include <btfx/core/image_montage.hpp>
#include <btfx/render/camera.hpp>
#include <btfx/render/heat_map.hpp>
#include <btfx/render/light.hpp>
#include <btfx/render/perceptual_error.hpp>
#include <btfx/render/renderer.hpp>
#include <btfx/render/shape.hpp>
#include <btfx/render/texel_error.hpp>
#include <btfx/render/tone_mapping.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <sstream>
#include <type_traits>
#include <variant>

namespace cli {

namespace {
std::string html_escape(const std::string& s) {
  std::string r;
  for (const char c : s)
    r += c == '<' ? "&lt;" : c == '>' ? "&gt;" : c == '&' ? "&amp;" : c == '"' ? "&quot;" : std::string(1, c);
  return r;
}
std::string degrees(const btfx::direction& d) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "(%.0f°, %.0f°)", btfx::rad_to_deg(d.theta), btfx::rad_to_deg(d.phi));
  return buf;
}
/// reference | test, both exposed like the reference and enlarged by whole pixels to at least 256 across.
void write_pair(const btfx::image<float>& a, const btfx::image<float>& b, const std::string& path) {
  btfx::tone_mapping_params tone;
  tone.exposure = btfx::auto_exposure(a);
  const btfx::index_t f = std::max<btfx::index_t>(1, 256 / std::max<btfx::index_t>(1, a.width()));
  btfx::write_png_srgb8(
      btfx::side_by_side({btfx::enlarge(btfx::tone_map(a, tone), f), btfx::enlarge(btfx::tone_map(b, tone), f)}, 6),
      path);
}
/// What the page shows of one BTF: the renderings SSIM is computed on (the standard conditions) and a sphere and a
/// draped roll under a key and a fill light (curved shapes show every direction at once).
struct side_renderings {
  std::vector<btfx::image<float>> conditions;
  btfx::image<float> sphere, cylinder;
};
template <class Btf>
side_renderings render_side(const Btf& btf, const btfx::perceptual_params& pp) {
  side_renderings r;
  const btfx::evaluator_for_t<Btf, btfx::knn_directions<3>> ev(btf);
  r.conditions = btfx::evaluator_condition_renderings(ev, pp);
  //! [render a sphere]
  const std::vector<btfx::scene_light> lights{
      btfx::directional_light{Eigen::Vector3d(-0.5, 0.6, 0.8).normalized(), Eigen::Array3d::Constant(1.0)},
      btfx::directional_light{Eigen::Vector3d(0.8, -0.3, 0.5).normalized(), Eigen::Array3d::Constant(0.35)}};
  btfx::render_params rp;
  rp.width = rp.height = 256;
  rp.supersampling = 2;
  rp.threads = pp.threads;
  rp.tile_width = 2 * btfx::pi / 3;  // the tile repeats 3 times around
  const auto front = btfx::orthographic_camera::toward_origin(btfx::direction{}, 1.05, 1.05);
  r.sphere = btfx::render(ev, front, btfx::sphere{}, lights, rp);
  //! [render a sphere]
  const auto above = btfx::perspective_camera::toward_origin(btfx::direction::from_degrees(25, 90), 5.2, 35);
  r.cylinder = btfx::render(ev, above, btfx::cylinder{{0, 0, 0}, 0.9, 2.2}, lights, rp);
  return r;
}
double quantile(const btfx::image<float>& v, double q) {
  std::vector<float> x(v.planes().data(), v.planes().data() + v.texels());
  const size_t at = std::min(x.size() - 1, size_t(q * double(x.size())));
  std::nth_element(x.begin(), x.begin() + std::ptrdiff_t(at), x.end());
  return double(x[at]);
}
}  // namespace

comparison_summary write_comparison(const std::string& dir, const comparison_input& in) {
  make_folder(dir);
  comparison_summary s;
  s.relative_error_percent = std::visit(
      [](auto* ref, auto* test) { return btfx::relative_error_any(*ref, *test).percent; }, in.reference, in.test);
  btfx::perceptual_params pp;
  pp.threads = in.threads;
  const auto render = [&](auto* btf) { return render_side(*btf, pp); };
  const side_renderings ref = std::visit(render, in.reference), test = std::visit(render, in.test);
  s.perceptual = btfx::perceptual_error(ref.conditions, test.conditions, pp.ssim);

  std::ostringstream html;
  html
      << "<!DOCTYPE html>\n<html><head><meta charset=\"utf-8\"><title>btfx compare</title>\n<style>"
         "body{font-family:sans-serif;margin:2em;background:#fafafa}figure{display:inline-block;margin:0 1.5em 1.5em 0;"
         "vertical-align:top}img{image-rendering:pixelated;border:1px solid #ccc}td,th{padding:2px "
         "12px;text-align:left}"
         "</style></head><body>\n<h1>"
      << html_escape(in.reference_name) << " (left) vs " << html_escape(in.test_name) << " (right)</h1>\n<table>\n";
  auto row = [&](const std::string& k, const std::string& v) {
    html << "<tr><th>" << k << "</th><td>" << html_escape(v) << "</td></tr>\n";
  };
  char buf[160];
  std::snprintf(buf, sizeof buf, "%.3f %%", s.relative_error_percent);
  row("relative error e (Sec. 4.1)", buf);
  std::snprintf(buf, sizeof buf, "%.4f (worst view %.4f)", s.perceptual.mean_ssim, s.perceptual.min_ssim);
  row("SSIM of renderings", buf);
  for (const auto& [k, v] : in.extra_numbers) row(html_escape(k), v);

  // Renderings under the standard conditions (the ones SSIM is computed on), the sphere and the roll.
  const auto conditions = btfx::standard_conditions();
  std::vector<std::pair<std::string, std::string>> figures = in.extra_images;
  for (size_t i = 0; i < conditions.size(); ++i) {
    const std::string name = "view_" + std::to_string(i) + ".png";
    write_pair(ref.conditions[i], test.conditions[i], dir + "/" + name);
    std::snprintf(buf, sizeof buf, "plane, light %s, view %s, SSIM %.4f", degrees(conditions[i].light).c_str(),
                  degrees(conditions[i].view).c_str(), s.perceptual.per_condition[i]);
    figures.emplace_back(name, buf);
  }
  write_pair(ref.sphere, test.sphere, dir + "/sphere.png");
  figures.emplace_back("sphere.png", "sphere (orthographic), key light upper left, fill light lower right");
  write_pair(ref.cylinder, test.cylinder, dir + "/cylinder.png");
  figures.emplace_back("cylinder.png", "cloth draped over a roll (perspective, seen from 25° above)");

  // Where the error is: per texel, from the factors where the encodings are linear.
  //! [error map]
  const auto texel = std::visit([&](auto* a, auto* b) { return btfx::texel_relative_error(*a, *b, in.threads); },
                                in.reference, in.test);
  s.texel_error_median_percent = 100 * quantile(texel, 0.5);
  s.texel_error_p99_percent = 100 * quantile(texel, 0.99);
  btfx::heat_map_params hp;
  hp.label_scale = 100;
  hp.unit = "%";
  btfx::write_png_srgb8(btfx::heat_map(texel, hp), dir + "/error_map.png");
  //! [error map]
  std::snprintf(buf, sizeof buf,
                "per-texel relative ABRDF error ‖ref − test‖ / ‖ref‖ (median %.2f %%, 99th percentile %.2f %%)",
                s.texel_error_median_percent, s.texel_error_p99_percent);
  figures.emplace_back("error_map.png", buf);
  if (in.match_distance) {
    btfx::heat_map_params mp;
    btfx::write_png_srgb8(btfx::heat_map(*in.match_distance, mp), dir + "/match_distance.png");
    figures.emplace_back("match_distance.png", "distance of each texel's constraint vector to its match (Eq. 6)");
  } else if (!in.match_note.empty()) {
    row("match distances", in.match_note);
  }
  // The WebGL viewer decodes U · VΣ, so it shows a DFMF as its TSVD conversion (exact for RGB); the numbers and
  // pictures above are the DFMF's own.
  std::optional<btfx::tsvd_btf<float>> converted[2];
  const auto as_tsvd = [](auto* btf, std::optional<btfx::tsvd_btf<float>>& keep) -> const btfx::tsvd_btf<float>* {
    if constexpr (std::is_same_v<std::decay_t<decltype(*btf)>, btfx::tsvd_btf<float>>) return btf;
    else return &keep.emplace(btfx::to_tsvd(*btf));
  };
  viewer_input vin;
  vin.a = std::visit([&](auto* b) { return as_tsvd(b, converted[0]); }, in.reference);
  vin.b = std::visit([&](auto* b) { return as_tsvd(b, converted[1]); }, in.test);
  vin.a_name = in.reference_name, vin.b_name = in.test_name, vin.error = &texel;
  write_viewer(dir + "/viewer", vin);
  if (converted[0] || converted[1])
    row("interactive viewer", "shows a DFMF as its TSVD conversion (to_tsvd; exact for the RGB colour model)");
  html << "</table>\n";
  html << "<p><a href=\"viewer/index.html\"><b>Open the interactive viewer</b></a>: drag the light over reference | "
          "test, orbit the view, split or toggle them, overlay the per-texel error (WebGL2, works offline).</p>\n";
  for (const auto& [file, caption] : figures)
    html << "<figure><img src=\"" << html_escape(file) << "\" alt=\"" << html_escape(caption) << "\"><figcaption>"
         << html_escape(caption) << "</figcaption></figure>\n";
  html << "<p>Renderings: btf_evaluator (FMF) or dfmf_evaluator (DFMF) with 3-nearest directions and bilinear texels, "
          "tone-mapped with the exposure "
          "that "
          "puts the reference's 99th percentile at 0.9 (same exposure for both sides). See docs/rendering.md.</p>\n"
          "</body></html>\n";
  write_text(dir + "/index.html", html.str());
  return s;
}

}  // namespace cli
