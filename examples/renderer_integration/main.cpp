// renderer_integration — how a renderer uses a .btf: load it, evaluate it per shading sample.
//
// Shows: a renderer needs only the container header <btfx/btf/evaluator.hpp> and the reader <btfx/io/fmf.hpp>
// (here also <btfx/io/png.hpp> to write the picture). A tiny ray-caster — orthographic camera looking
// down −z, one directional light — shades a sphere: at each hit it builds the tangent frame of
// docs/conventions.md (x = ∂p/∂u, the direction of increasing texture column; y = n × x, towards texture
// row 0; z = n), moves the light and view directions into it and calls btf_evaluator::eval(u, v, ω_i, ω_o)
// from the shading loop. The BTF value already holds the cosine, so radiance = eval · light intensity.
// The program checks that lit pixels are finite and bright and the background is black, then writes a PNG.
//
// Usage: renderer_integration MATERIAL.btf OUT.png [SIZE]
#include <btfx/btf/evaluator.hpp>
#include <btfx/io/fmf.hpp>
#include <btfx/io/png.hpp>

#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <stdexcept>

int main(int argc, char** argv) try {
  if (argc < 3) {
    std::fprintf(stderr, "usage: %s MATERIAL.btf OUT.png [SIZE]\n", argv[0]);
    return 2;
  }
  const btfx::tsvd_btf<float> btf = btfx::read_fmf(argv[1]);
  // Interpolate between the 3 nearest measured lights and views; bilinear between texels (the default).
  const btfx::btf_evaluator<float, btfx::knn_directions<3>> material(btf);
  const long size = argc > 3 ? std::atol(argv[3]) : 160;
  if (size < 8 || size > 4096) throw std::runtime_error("SIZE must be 8 … 4096");

  const double pi = 3.14159265358979323846, tiles = 3;  // the texture repeats 3× around the sphere
  const Eigen::Vector3d to_light = Eigen::Vector3d(-0.5, 0.6, 0.8).normalized(), to_eye(0, 0, 1);
  const double light_intensity = 1.0;
  btfx::image<float> picture(static_cast<btfx::index_t>(size), static_cast<btfx::index_t>(size), 3);
  long lit = 0;
  double lit_sum = 0;
  for (long py = 0; py < size; ++py)
    for (long px = 0; px < size; ++px) {
      // Orthographic ray through the pixel centre onto the unit sphere (world y up, x right).
      const double x = (double(px) + 0.5) / double(size) * 2.2 - 1.1, y = 1.1 - (double(py) + 0.5) / double(size) * 2.2;
      if (x * x + y * y >= 1) continue;                             // background stays black
      const Eigen::Vector3d n(x, y, std::sqrt(1 - x * x - y * y));  // hit point = normal

      // Texture coordinates about the y axis: u = longitude, v = colatitude (v grows down, like image rows).
      const double theta = std::acos(std::clamp(n.y(), -1.0, 1.0)), phi = std::atan2(n.x(), n.z());
      const double u = tiles * (phi / (2 * pi) + 0.5), v = tiles * 0.5 * theta / pi;
      // Tangent frame: x along ∂p/∂φ (increasing u), y = n × x points up the texture, z = n.
      const Eigen::Vector3d t = Eigen::Vector3d(std::cos(phi), 0, -std::sin(phi)), b = n.cross(t);
      const Eigen::Vector3d wi(to_light.dot(t), to_light.dot(b), to_light.dot(n));
      const Eigen::Vector3d wo(to_eye.dot(t), to_eye.dot(b), to_eye.dot(n));
      if (!(wi.z() > 0)) continue;  // the light is behind this point: the BTF is 0 there

      const Eigen::Array3f rgb = material.eval(u, v, wi, wo) * float(light_intensity);
      for (btfx::index_t c = 0; c < 3; ++c) picture(btfx::index_t(px), btfx::index_t(py), c) = rgb(c);
      if (!rgb.isFinite().all()) throw std::runtime_error("a shaded value is not finite");
      ++lit;
      lit_sum += double(rgb.sum()) / 3;
    }

  const bool background_black =
      picture(0, 0, 0) == 0 && picture(btfx::index_t(size - 1), btfx::index_t(size - 1), 1) == 0;
  const double mean = lit > 0 ? lit_sum / double(lit) : 0;
  std::printf("shaded %ld of %ld pixels, mean lit value %.4f -> %s\n", lit, size * size, mean, argv[2]);
  if (lit < size * size / 4 || !(mean > 1e-3) || !background_black) {
    std::fprintf(stderr, "renderer_integration: the sphere is missing, black or has leaked into the background\n");
    return 1;
  }
  btfx::write_png_srgb8(picture, argv[2]);
  return 0;
} catch (const std::exception& e) {
  std::fprintf(stderr, "renderer_integration: %s\n", e.what());
  return 1;
}
