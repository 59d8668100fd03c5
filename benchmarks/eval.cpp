// Renderer-facing evaluation at k = 100, one thread: coherent access (a plane rendered row by row under one
// light and view) and random access (random texels and directions). Throughput = samples / median time.
#include <btfx/btf.hpp>

#include <catch2/catch.hpp>

#include <random>
#include <vector>

namespace {
using btfx::index_t;

btfx::tsvd_btf<float> random_btf(index_t size, index_t k) {
  const auto smp = btfx::angular_sampling::dome1();
  std::mt19937 rng(1);
  std::normal_distribution<float> n(0.f, 1.f);
  btfx::tsvd_btf<float>::matrix u(3 * smp.light_count() * smp.view_count(), k), vs(size * size, k);
  for (index_t i = 0; i < u.size(); ++i) u.data()[i] = n(rng);
  for (index_t i = 0; i < vs.size(); ++i) vs.data()[i] = n(rng);
  return btfx::tsvd_btf<float>(u, btfx::tsvd_btf<float>::vector::Ones(k), vs, smp, size, size);
}

/// A plane seen by a perspective camera under a point light: ω_i and ω_o change a little per sample,
/// as in a renderer (coherent: neighbouring samples pick the same measured directions).
template <class Evaluator>
float render_plane(const Evaluator& ev, index_t size) {
  const Eigen::Vector3d light(0.6, 0.35, 0.9), eye(-0.2, -0.1, 1.2);
  float sum = 0;
  for (index_t y = 0; y < size; ++y)
    for (index_t x = 0; x < size; ++x) {
      const double u = (double(x) + 0.3) / double(size), v = (double(y) + 0.6) / double(size);
      const Eigen::Vector3d p(u - 0.5, 0.5 - v, 0);
      sum += ev.eval(u, v, (light - p).normalized(), (eye - p).normalized()).sum();
    }
  return sum;
}
/// The same plane under a distant light and an orthographic camera, one `eval(u, v, ω_i, ω_o)` per sample.
template <class Evaluator>
float render_plane_distant(const Evaluator& ev, index_t size, const Eigen::Vector3d& wi, const Eigen::Vector3d& wo) {
  float sum = 0;
  for (index_t y = 0; y < size; ++y)
    for (index_t x = 0; x < size; ++x)
      sum += ev.eval((double(x) + 0.3) / double(size), (double(y) + 0.6) / double(size), wi, wo).sum();
  return sum;
}
/// As `render_plane_distant`, with the direction lookup hoisted out of the loop (`directions`).
template <class Evaluator>
float render_plane_fixed(const Evaluator& ev, index_t size, const Eigen::Vector3d& wi, const Eigen::Vector3d& wo) {
  const auto d = ev.directions(wi, wo);
  float sum = 0;
  for (index_t y = 0; y < size; ++y)
    for (index_t x = 0; x < size; ++x)
      sum += ev.eval(d, (double(x) + 0.3) / double(size), (double(y) + 0.6) / double(size)).sum();
  return sum;
}
}  // namespace

TEST_CASE("eval throughput, k = 100, Dome I sampling, 256² texels, one thread", "[eval]") {
  const auto btf = random_btf(256, 100);
  const auto btf_half = btf.with_storage<btfx::half>();
  const index_t n = 256 * 256;
  const Eigen::Vector3d wi = btfx::direction::from_degrees(40, 30).vector(),
                        wo = btfx::direction::from_degrees(20, 200).vector();
  const btfx::btf_evaluator<float, btfx::nearest_direction, btfx::nearest_texel> nn(btf);
  const btfx::btf_evaluator<float, btfx::nearest_direction, btfx::bilinear_texels> nb(btf);
  const btfx::btf_evaluator<float, btfx::knn_directions<3>, btfx::bilinear_texels> kb(btf);
  const btfx::btf_evaluator<float, btfx::barycentric_directions, btfx::bilinear_texels> bb(btf);
  const btfx::btf_evaluator<float, btfx::nearest_direction, btfx::nearest_texel, btfx::half> nn_half(btf_half);
  const btfx::btf_evaluator<float, btfx::barycentric_directions, btfx::bilinear_texels, btfx::half> bb_half(btf_half);
  BENCHMARK("distant 65536 samples: nearest direction, nearest texel") {
    return render_plane_distant(nn, 256, wi, wo);
  };
  BENCHMARK("distant 65536 samples: barycentric, bilinear") { return render_plane_distant(bb, 256, wi, wo); };
  BENCHMARK("coherent 65536 samples: nearest direction, nearest texel") { return render_plane(nn, 256); };
  BENCHMARK("coherent 65536 samples: nearest direction, bilinear") { return render_plane(nb, 256); };
  BENCHMARK("coherent 65536 samples: 3-nearest directions (9 pairs), bilinear") { return render_plane(kb, 256); };
  BENCHMARK("coherent 65536 samples: barycentric (9 pairs), bilinear") { return render_plane(bb, 256); };
  BENCHMARK("coherent 65536 samples: nearest, nearest texel, half storage") { return render_plane(nn_half, 256); };
  BENCHMARK("coherent 65536 samples: barycentric, bilinear, half storage") { return render_plane(bb_half, 256); };
  BENCHMARK("fixed directions 65536 samples: nearest direction, nearest texel") {
    return render_plane_fixed(nn, 256, wi, wo);
  };
  BENCHMARK("fixed directions 65536 samples: barycentric, bilinear") { return render_plane_fixed(bb, 256, wi, wo); };
  BENCHMARK("fixed directions 65536 samples: barycentric, bilinear, half storage") {
    return render_plane_fixed(bb_half, 256, wi, wo);
  };

  std::mt19937 rng(2);
  std::uniform_real_distribution<double> u01(0, 1);
  std::vector<btfx::eval_sample> samples(static_cast<size_t>(n));
  for (auto& s : samples) {
    s.u = u01(rng), s.v = u01(rng);
    s.wi = btfx::direction::from_degrees(80 * u01(rng), 360 * u01(rng)).vector();
    s.wo = btfx::direction::from_degrees(80 * u01(rng), 360 * u01(rng)).vector();
  }
  std::vector<Eigen::Array3f> out(samples.size());
  BENCHMARK("random 65536 samples: nearest direction, nearest texel") {
    nn.eval_batch(samples.data(), samples.size(), out.data());
    return out[0](0);
  };
  BENCHMARK("random 65536 samples: 3-nearest directions, bilinear") {
    kb.eval_batch(samples.data(), samples.size(), out.data());
    return out[0](0);
  };
  BENCHMARK("random 65536 samples: barycentric, bilinear") {
    bb.eval_batch(samples.data(), samples.size(), out.data());
    return out[0](0);
  };
  BENCHMARK("random 65536 samples: barycentric, bilinear, half storage") {
    bb_half.eval_batch(samples.data(), samples.size(), out.data());
    return out[0](0);
  };
}

// What a path tracer calls besides eval (issue targets: sample + pdf ≥ 5 M/s, trilinear filtered ≥ 3 M/s): a
// plane rendered row by row under a perspective camera, one sample and its pdf (MIS needs both) or one
// filtered lookup per pixel, whose footprint grows towards the horizon. The samples' (ξ₁, ξ₂) are (u, 1 − v),
// coherent, or independent per pixel as a path tracer's are ("random ξ").
TEST_CASE("sample + pdf and filtered eval throughput, k = 100, Dome I sampling, 256² texels, one thread",
          "[eval][sampling]") {
  const auto btf = random_btf(256, 100);
  const btfx::btf_evaluator<float, btfx::nearest_direction, btfx::nearest_texel> nn(btf);
  const btfx::btf_evaluator<float, btfx::barycentric_directions, btfx::bilinear_texels> bb(btf);
  const btfx::btf_sampler<decltype(nn)> sample_nn(nn);
  const btfx::btf_sampler<decltype(bb)> sample_bb(bb);
  const btfx::mip_pyramid<decltype(nn)> mip_nn(nn);
  const btfx::mip_pyramid<decltype(bb)> mip_bb(bb);
  btfx::filter_params iso;
  iso.max_anisotropy = 1;
  const btfx::mip_pyramid<decltype(bb)> mip_bb_iso(bb, iso);
  const btfx::mip_pyramid<decltype(nn)> mip_nn_iso(nn, iso);
  const Eigen::Vector3d eye(-0.2, -0.1, 1.2), light(0.6, 0.35, 0.9);
  std::vector<double> xi(2 * 256 * 256);  // a path tracer's (ξ₁, ξ₂): independent per pixel
  std::mt19937_64 rng(3);
  for (double& x : xi) x = std::uniform_real_distribution<double>(0, 1)(rng);
  const auto sample_plane = [&](const auto& s, bool random_xi = false) {
    double sum = 0;
    for (index_t y = 0; y < 256; ++y)
      for (index_t x = 0; x < 256; ++x) {
        const double u = (double(x) + 0.3) / 256, v = (double(y) + 0.6) / 256;
        const Eigen::Vector3d wo = (eye - Eigen::Vector3d(u - 0.5, 0.5 - v, 0)).normalized();
        const size_t i = size_t(2 * (y * 256 + x));
        const btfx::bsdf_sample r = random_xi ? s.sample(u, v, wo, xi[i], xi[i + 1]) : s.sample(u, v, wo, u, 1 - v);
        sum += r.weight.sum() + s.pdf(u, v, r.wi, wo);
      }
    return sum;
  };
  const auto filtered_plane = [&](const auto& m) {
    float sum = 0;
    for (index_t y = 0; y < 256; ++y)
      for (index_t x = 0; x < 256; ++x) {
        btfx::footprint f;
        f.u = (double(x) + 0.3) / 256, f.v = (double(y) + 0.6) / 256;
        const double stretch = 1 + 8 * double(y) / 256;  // a plane seen towards its horizon
        f.dudx = 1.0 / 256, f.dvdy = stretch / 256;
        const Eigen::Vector3d p(f.u - 0.5, 0.5 - f.v, 0);
        sum += m.eval(f, (light - p).normalized(), (eye - p).normalized()).sum();
      }
    return sum;
  };
  WARN("mip pyramid: " << double(mip_bb.extra_bytes()) / (double(btf.eigen_textures().size()) * double(sizeof(float)))
                       << " of VΣ on top of it");
  BENCHMARK("65536 sample + pdf: nearest direction") { return sample_plane(sample_nn); };
  BENCHMARK("65536 sample + pdf: barycentric") { return sample_plane(sample_bb); };
  BENCHMARK("65536 sample + pdf, random ξ: nearest direction") { return sample_plane(sample_nn, true); };
  BENCHMARK("65536 filtered: trilinear (isotropic), nearest direction") { return filtered_plane(mip_nn_iso); };
  BENCHMARK("65536 filtered: trilinear (isotropic), barycentric") { return filtered_plane(mip_bb_iso); };
  BENCHMARK("65536 filtered: anisotropic (up to 8 probes), nearest direction") { return filtered_plane(mip_nn); };
  BENCHMARK("65536 filtered: anisotropic (up to 8 probes), barycentric") { return filtered_plane(mip_bb); };
}
