// btfx render: a picture of a .btf on a plane, sphere or draped cylinder, through the render module.
#include "pictures.hpp"

#include <btfx/btf/dfmf_evaluator.hpp>
#include <btfx/btf/dfmf_mip_pyramid.hpp>
#include <btfx/btf/mip_pyramid.hpp>
#include <btfx/render/camera.hpp>
#include <btfx/render/light.hpp>
#include <btfx/render/renderer.hpp>
#include <btfx/render/shape.hpp>
#include <btfx/render/tone_mapping.hpp>

#include <cmath>
#include <cstdio>
#include <optional>
#include <type_traits>
#include <utility>

namespace cli {

namespace {
std::vector<std::string> split(const std::string& s, char sep) {
  std::vector<std::string> parts;
  std::string cur;
  for (const char c : s) {
    if (c == sep) parts.push_back(cur), cur.clear();
    else cur += c;
  }
  parts.push_back(cur);
  return parts;
}
/// "A,B[,C[,D]]" → numbers; `what` names the option in errors.
std::vector<double> numbers(const std::string& s, const std::string& what, size_t least, size_t most) {
  std::vector<double> v;
  for (const auto& p : split(s, ',')) v.push_back(args::parse_real(p, what));
  if (v.size() < least || v.size() > most)
    btfx::fail(btfx::errc::invalid_argument, what, " needs ", least, " to ", most, " comma-separated numbers, got '", s,
               "'");
  return v;
}
/// --light THETA,PHI[,I][+...] and --point-light X,Y,Z[,I][+...] ('+' joins lights: ';' would need quoting in shells
/// and CMake).
std::vector<btfx::scene_light> parse_lights(const args& a) {
  std::vector<btfx::scene_light> lights;
  if (a.has("light") || !a.has("point-light"))
    for (const auto& item : split(a.get("light", "23.5,0"), '+')) {
      const auto v = numbers(item, "--light", 2, 3);
      if (v[0] < 0 || v[0] > 90) btfx::fail(btfx::errc::invalid_argument, "--light θ must be in [0, 90]°, got ", v[0]);
      if (v.size() > 2 && v[2] < 0)
        btfx::fail(btfx::errc::invalid_argument, "--light intensity must be ≥ 0, got ", v[2]);
      lights.push_back(
          btfx::directional_light::from(btfx::direction::from_degrees(v[0], v[1]), v.size() > 2 ? v[2] : 1.0));
    }
  if (a.has("point-light"))
    for (const auto& item : split(a.get("point-light", ""), '+')) {
      const auto v = numbers(item, "--point-light", 3, 4);
      if (v.size() > 3 && v[3] < 0)
        btfx::fail(btfx::errc::invalid_argument, "--point-light intensity must be ≥ 0, got ", v[3]);
      lights.push_back(btfx::point_light{{v[0], v[1], v[2]}, Eigen::Array3d::Constant(v.size() > 3 ? v[3] : 1.0)});
    }
  return lights;
}

/// "X,Y,Z" of --eye and --target.
Eigen::Vector3d point(const args& a, const std::string& name) {
  const auto v = numbers(a.get(name, ""), "--" + name, 3, 3);
  return {v[0], v[1], v[2]};
}

struct scene_setup {
  std::string shape, camera;
  btfx::direction view;
  double fov = 30, radius = 1;  ///< field of view; bounding radius of the shape (framing)
  std::vector<btfx::scene_light> lights;
  btfx::render_params params;
  std::optional<std::pair<Eigen::Vector3d, Eigen::Vector3d>> eye_target;  ///< --eye/--target: a placed camera
  bool filter = false;  ///< --filter mip: each sample looks up the eigen-textures' mip pyramid for its footprint
};

template <class Evaluator, class Shape>
btfx::image<float> render_shape(const Evaluator& ev, const Shape& shape, const scene_setup& s) {
  if (s.eye_target) {
    const auto& [eye, target] = *s.eye_target;
    // Up is the plane's normal +z (a camera above the plane), or +y when looking (nearly) along z.
    const double along_z = std::abs((target - eye).normalized().z());
    const btfx::perspective_camera camera(eye, target,
                                          along_z < 0.999 ? Eigen::Vector3d(0, 0, 1) : Eigen::Vector3d(0, 1, 0), s.fov);
    return btfx::render(ev, camera, shape, s.lights, s.params);
  }
  if (s.camera == "perspective") {
    const double distance = 1.08 * s.radius / std::sin(btfx::deg_to_rad(s.fov) / 2);
    return btfx::render(ev, btfx::perspective_camera::toward_origin(s.view, distance, s.fov), shape, s.lights,
                        s.params);
  }
  if (s.camera != "ortho")
    btfx::fail(btfx::errc::invalid_argument, "--camera must be ortho or perspective, got '", s.camera, "'");
  const double aspect = double(s.params.width) / double(s.params.height), r = 1.04 * s.radius;
  return btfx::render(ev,
                      btfx::orthographic_camera::toward_origin(s.view, aspect >= 1 ? r * aspect : r,
                                                               aspect >= 1 ? r : r / aspect, 4 * s.radius + 1),
                      shape, s.lights, s.params);
}

/// The scene of `s` with `material` (an evaluator, or a mip pyramid of one) on the chosen shape.
template <class Material>
btfx::image<float> render_scene(const Material& ev, scene_setup s, double repeat, index_t tex_w, index_t tex_h) {
  const double w = double(tex_w), h = double(tex_h);
  if (s.shape == "plane") {  // the tile itself, w × h world units (one per texel), repeated `repeat` times across
    s.params.tile_width = w / repeat;
    s.radius = 0.5 * std::hypot(w, h) / 1.04;
    if (s.camera == "ortho" && s.view.theta == 0) s.radius = 0.5 * std::max(w, h) / 1.04;  // fill the frame from above
    return render_shape(ev, btfx::plane{w, h}, s);
  }
  if (s.shape == "sphere") {
    s.params.tile_width = 2 * btfx::pi / repeat;
    return render_shape(ev, btfx::sphere{}, s);
  }
  if (s.shape == "cylinder") {
    s.params.tile_width = 2 * btfx::pi / repeat;
    s.radius = std::hypot(1.0, 1.1);
    return render_shape(ev, btfx::cylinder{{0, 0, 0}, 1, 2.2}, s);
  }
  btfx::fail(btfx::errc::invalid_argument, "--shape must be plane, sphere or cylinder, got '", s.shape, "'");
}

/// A TSVD through `btf_evaluator`, a DFMF through `dfmf_evaluator` (no re-compression); with --filter mip,
/// through the `mip_pyramid` of that evaluator.
template <class Angular, class Btf>
btfx::image<float> render_with(const Btf& btf, scene_setup s, double repeat) {
  const btfx::evaluator_for_t<Btf, Angular> ev(btf);
  if (s.filter) {  // the same scene with the pyramid as the material
    const btfx::mip_pyramid<btfx::evaluator_for_t<Btf, Angular>> pyramid(ev);
    return render_scene(pyramid, s, repeat, btf.width(), btf.height());
  }
  return render_scene(ev, s, repeat, btf.width(), btf.height());
}
}  // namespace

int render(const std::vector<std::string>& argv) {
  const args a(argv,
               {"light", "point-light", "view", "out", "exposure", "threads", "shape", "camera", "fov", "size",
                "supersampling", "repeat", "angular", "tone", "white", "eye", "target", "filter"},
               {"progress"});
  if (a.positional().size() != 1)
    btfx::fail(btfx::errc::invalid_argument,
               "usage: btfx render IN.btf --out IMG.png [--shape plane|sphere|cylinder] ...");
  scene_setup s;
  s.lights = parse_lights(a);
  s.view = args::parse_direction(a.get("view", "0,0"), "--view");
  const std::string out = a.required("out");
  s.shape = a.get("shape", "plane");
  s.camera = a.get("camera", "ortho");
  s.fov = a.real("fov", 30);
  const double repeat = a.real("repeat", s.shape == "plane" ? 1 : 3);
  if (!(repeat > 0) || repeat > 1e6)
    btfx::fail(btfx::errc::invalid_argument, "--repeat must be in (0, 1e6], got ", repeat);
  btfx::tone_mapping_params tone;
  const std::string exposure = a.get("exposure", "1");
  if (exposure != "auto") tone.exposure = args::parse_real(exposure, "--exposure");
  const std::string op = a.get("tone", "clamp");
  if (op == "reinhard") tone.op = btfx::tone_operator::reinhard;
  else if (op != "clamp") btfx::fail(btfx::errc::invalid_argument, "--tone must be clamp or reinhard, got '", op, "'");
  tone.white = a.real("white", 4);
  if (a.has("eye") != a.has("target"))
    btfx::fail(btfx::errc::invalid_argument,
               "--eye and --target go together (a perspective camera placed in the scene)");
  if (a.has("eye")) s.eye_target = std::pair(point(a, "eye"), point(a, "target"));
  const std::string filter = a.get("filter", "none");
  if (filter != "none" && filter != "mip")
    btfx::fail(btfx::errc::invalid_argument, "--filter must be none or mip, got '", filter, "'");
  s.filter = filter == "mip";
  const std::string angular = a.get("angular", "knn");
  if (angular != "knn" && angular != "nearest" && angular != "barycentric")
    btfx::fail(btfx::errc::invalid_argument, "--angular must be nearest, knn or barycentric, got '", angular, "'");

  btfx::require_not_an_input(out, {a.positional()[0]});
  const btfx::btf_file in = btfx::btf_file::read(a.positional()[0]);
  const bool dfmf = in.kind() == btfx::btf_kind::dfmf;
  const index_t tex_w = in.width(), tex_h = in.height();
  // Size: a plane seen from above gets one pixel per texel by default, the curved shapes 384².
  const std::string size =
      a.get("size", s.shape == "plane" ? std::to_string(tex_w) + "x" + std::to_string(tex_h) : "384");
  const auto wh = split(size, 'x');
  if (wh.size() > 2) btfx::fail(btfx::errc::invalid_argument, "--size must be N or WxH, got '", size, "'");
  s.params.width = index_t(args::parse_integer(wh[0], "--size", 1, 16384));
  s.params.height = wh.size() > 1 ? index_t(args::parse_integer(wh[1], "--size", 1, 16384)) : s.params.width;
  s.params.supersampling = int(a.integer("supersampling", s.shape == "plane" ? 1 : 2, 1, 16));
  s.params.threads = unsigned(a.integer("threads", 0, 0, 1024));
  if (a.has("progress"))
    s.params.progress = [](index_t done, index_t rows) {
      std::printf("render: %lld of %lld rows\n", (long long)done, (long long)rows);
      std::fflush(stdout);
    };
  const auto render_as = [&](const auto& btf) {
    if (angular == "nearest") return render_with<btfx::nearest_direction>(btf, s, repeat);
    if (angular == "barycentric") return render_with<btfx::barycentric_directions>(btf, s, repeat);
    return render_with<btfx::knn_directions<3>>(btf, s, repeat);
  };
  const btfx::image<float> img = dfmf ? render_as(in.dfmf()) : render_as(in.fmf());
  if (exposure == "auto") tone.exposure = btfx::auto_exposure(img);
  write_rendering(img, out, tone);
  std::printf("rendered %s as a %s (%s camera, %zu light(s), %s directions%s, exposure %g) %lldx%lld -> %s\n",
              a.positional()[0].c_str(), s.shape.c_str(), s.eye_target ? "placed perspective" : s.camera.c_str(),
              s.lights.size(), angular.c_str(), s.filter ? ", mip-filtered" : "", tone.exposure, (long long)img.width(),
              (long long)img.height(), out.c_str());
  return 0;
}

namespace {
const command_registrar render_registrar{
    {"render",
     "IN.btf --out IMG.png [--shape plane|sphere|cylinder] [--camera ortho|perspective] [--view THETA,PHI] [--fov DEG] "
     "[--light THETA,PHI[,I][+...]] [--point-light X,Y,Z[,I][+...]] [--size N|WxH] [--supersampling N] [--repeat N] "
     "[--eye X,Y,Z --target X,Y,Z] [--filter none|mip] [--angular nearest|knn|barycentric] [--exposure E|auto] "
     "[--tone clamp|reinhard] [--white W] [--threads T] [--progress]",
     &render}};
}  // namespace

}  // namespace cli
