#pragma once
/// \file
/// \brief Direct lighting from a distant environment, estimated by Monte Carlo the three ways a path tracer
/// does: sampling the BTF (`btf_sampler`), sampling the light, and both combined by multiple importance
/// sampling (MIS, Veach's balance heuristic). All three are unbiased, so at high sample counts they converge
/// to the same image; that is the test renderer engineers trust (tests/render/environment_lighting.cpp,
/// docs/rendering.md#environment).

#include <btfx/core/direction.hpp>
#include <btfx/core/error.hpp>
#include <btfx/core/finite.hpp>
#include <btfx/core/image.hpp>
#include <btfx/core/parallel.hpp>
#include <btfx/core/random.hpp>
#include <btfx/render/camera.hpp>
#include <btfx/render/shape.hpp>

#include <Eigen/Core>

#include <algorithm>
#include <cmath>
#include <cstdint>

BTFX_BEGIN_NAMESPACE

/// \brief A uniform sky and a sun: radiance `sky` from every direction plus `sun` within `sun_half_angle_deg`
/// of `to_sun`. Light sampling draws the sun's cone (uniform in solid angle) with probability `sun_share`,
/// else the whole sphere uniformly, so its pdf covers every direction the sky lights.
struct sky_and_sun {
  Eigen::Array3d sky{0.25, 0.3, 0.35};
  Eigen::Array3d sun{40, 38, 34};
  Eigen::Vector3d to_sun = Eigen::Vector3d(0.3, 0.5, 0.81).normalized();
  double sun_half_angle_deg = 6;
  double sun_share = 0.5;

  double cos_sun() const noexcept { return std::cos(sun_half_angle_deg * pi / 180); }
  /// L(ω) for a unit world direction.
  Eigen::Array3d radiance(const Eigen::Vector3d& w) const noexcept {
    return w.dot(to_sun) >= cos_sun() ? Eigen::Array3d(sky + sun) : sky;
  }
  /// The solid-angle density `sample` draws ω with.
  double pdf(const Eigen::Vector3d& w) const noexcept {
    const double cone = w.dot(to_sun) >= cos_sun() ? 1 / (2 * pi * (1 - cos_sun())) : 0;
    return sun_share * cone + (1 - sun_share) / (4 * pi);
  }
  /// A unit world direction from uniform (ξ₁, ξ₂): ξ₁ picks the strategy and is reused, rescaled.
  Eigen::Vector3d sample(double xi1, double xi2) const noexcept {
    const double phi = 2 * pi * xi2;
    if (xi1 < sun_share) {
      const double c = 1 - (xi1 / sun_share) * (1 - cos_sun()), s = std::sqrt(std::max(0.0, 1 - c * c));
      const Eigen::Vector3d a = std::abs(to_sun.x()) < 0.9 ? Eigen::Vector3d::UnitX() : Eigen::Vector3d::UnitY();
      const Eigen::Vector3d t = to_sun.cross(a).normalized(), b = to_sun.cross(t);
      return (c * to_sun + s * (std::cos(phi) * t + std::sin(phi) * b)).normalized();
    }
    const double z = 1 - 2 * (xi1 - sun_share) / (1 - sun_share), r = std::sqrt(std::max(0.0, 1 - z * z));
    return {r * std::cos(phi), r * std::sin(phi), z};
  }
};

/// How `render_environment` estimates each pixel's reflected radiance ∫ f·cos · L dω.
enum class lighting_strategy {
  bsdf,   ///< ω_i from `btf_sampler::sample`: weight · L
  light,  ///< ω_i from the environment's `sample`: eval_cos · L / pdf_light
  mis     ///< one of each per sample, weighted by the balance heuristic
};

/// \brief The pixel means of `render_environment` and the variance of each mean (per channel).
struct environment_image {
  image<float> mean, variance;
};

/// \brief Renders `shape` seen by `camera` (one ray per pixel centre) under the distant `env`, with `samples`
/// estimates of ∫ f·cos · L dω per pixel by `strategy`. Unoccluded: the shape's own horizon is the only
/// shadow (convex shapes). Deterministic for a `seed`; misses are 0.
/// \tparam Sampler `btf_sampler<Evaluator>` (its evaluator gives `eval_cos` and `btf()`)
/// \throws btfx::error errc::invalid_argument for an empty image, no samples or a non-positive tile width
template <class Sampler, class Camera, class Shape, class Environment>
environment_image render_environment(const Sampler& sampler, const Camera& camera, const Shape& shape,
                                     const Environment& env, lighting_strategy strategy, int samples, index_t width,
                                     index_t height, double tile_width = 1, std::uint64_t seed = 1,
                                     unsigned threads = 0) {
  if (width < 1 || height < 1 || samples < 1 || !(tile_width > 0) || !std::isfinite(tile_width))
    detail::fail(errc::invalid_argument, "render_environment: ", width, "x", height, " pixels, ", samples,
                 " samples, tile width ", tile_width, " (all must be positive)");
  const auto& ev = sampler.evaluator();
  const double tile_h = tile_width * double(ev.btf().height()) / double(ev.btf().width());
  environment_image out{image<float>(width, height, 3), image<float>(width, height, 3)};
  parallel_for(height, threads, [&](index_t y0, index_t y1) {
    surface_hit h;
    for (index_t py = y0; py < y1; ++py)
      for (index_t px = 0; px < width; ++px) {
        Eigen::Array3d sum = Eigen::Array3d::Zero(), sum2 = Eigen::Array3d::Zero();
        const ray q = camera.generate(double(px) + 0.5, double(py) + 0.5, width, height);
        if (shape.intersect(q, h)) {
          Eigen::Vector3d nz = h.normal, ty = h.bitangent;
          const Eigen::Vector3d wo = -q.dir;
          if (nz.dot(wo) < 0) nz = -nz, ty = -ty;  // seen from behind: mirrored frame
          const auto local = [&](const Eigen::Vector3d& w) {
            return Eigen::Vector3d(h.tangent.dot(w), ty.dot(w), nz.dot(w));
          };
          const Eigen::Vector3d wo_l = local(wo);
          const double u = h.s / tile_width, v = h.r / tile_h;
          const std::uint64_t stream = hash_combine(seed, std::uint64_t(px + width * py));
          for (int i = 0; i < samples; ++i) {
            const auto xi = [&](int d) { return uniform01(stream, std::uint64_t(4 * i + d)); };
            Eigen::Array3d e = Eigen::Array3d::Zero();
            if (strategy != lighting_strategy::light) {  // the BTF's own sample
              const auto s = sampler.sample(u, v, wo_l, xi(0), xi(1));
              if (s.pdf > 0) {
                const Eigen::Vector3d w = s.wi.x() * h.tangent + s.wi.y() * ty + s.wi.z() * nz;
                const double mis = strategy == lighting_strategy::mis ? s.pdf / (s.pdf + env.pdf(w)) : 1;
                e += s.weight.template cast<double>() * env.radiance(w) * mis;
              }
            }
            if (strategy != lighting_strategy::bsdf) {  // the light's sample
              const Eigen::Vector3d w = env.sample(xi(2), xi(3));
              const Eigen::Vector3d wi_l = local(w);
              const double pl = env.pdf(w);
              if (wi_l.z() > 0 && pl > 0) {
                const double pb = strategy == lighting_strategy::mis ? sampler.pdf(u, v, wi_l, wo_l) : 0;
                e += ev.eval_cos(u, v, wi_l, wo_l).template cast<double>() * env.radiance(w) / (pl + pb);
              }
            }
            sum += e, sum2 += e * e;
          }
        }
        const Eigen::Array3d mean = sum / samples;
        const Eigen::Array3d var = ((sum2 / samples - mean * mean).max(0.0)) / samples;
        for (index_t c = 0; c < 3; ++c) {
          out.mean(px, py, c) = float(std::clamp(mean(c), -3e38, 3e38));
          out.variance(px, py, c) = float(std::min(var(c), 3e38));
        }
      }
  });
  return out;
}

BTFX_END_NAMESPACE
