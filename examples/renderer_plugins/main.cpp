// renderer_plugins — a BTF as the material plugin of a path tracer: the exact mapping of btfx's calls onto a
// Mitsuba-3-style BSDF (mitsuba_style.hpp) and a pbrt-v4-style BxDF (pbrt_style.hpp), each checked here the way
// a renderer's own test suite checks a plugin: the sample's weight is eval / pdf, the pdf `sample` reports is
// `pdf`'s, eval is btfx's f·cos in the renderer's units (÷ π), nothing comes from below the horizon, and the
// directional albedo estimated by the plugin's importance sampling equals the one by uniform sampling.
//
// Usage: renderer_plugins MATERIAL.btf
#include "mitsuba_style.hpp"
#include "pbrt_style.hpp"

#include <btfx/io/btf_file.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <exception>
#include <functional>
#include <random>
#include <string>

namespace {

/// One plugin's calls in btfx's terms: f·cos and pdf of light ω_i for view ω_o, and a sample for ω_o.
struct plugin_calls {
  std::string name;
  std::function<Eigen::Array3f(Eigen::Vector2f, Eigen::Vector3f, Eigen::Vector3f)> f_cos;  // (uv, light, view)
  std::function<float(Eigen::Vector2f, Eigen::Vector3f, Eigen::Vector3f)> pdf;
  std::function<bool(Eigen::Vector2f, Eigen::Vector3f, Eigen::Vector2f, Eigen::Vector3f&, Eigen::Array3f&, float&)>
      sample;  // (uv, view, ξ) → light, weight = f·cos / pdf, pdf
};

Eigen::Vector3f on_hemisphere(std::mt19937_64& rng) {  // uniform in solid angle
  std::uniform_real_distribution<float> u(0, 1);
  const float z = u(rng), phi = 2 * float(btfx::pi) * u(rng), r = std::sqrt(std::max(0.f, 1 - z * z));
  return {r * std::cos(phi), r * std::sin(phi), z};
}

template <class Evaluator>
int check(const plugin_calls& p, const Evaluator& ev) {
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<float> u01(0, 1);
  int failures = 0;
  const auto expect = [&](bool ok, const char* what, double got, double want) {
    if (!ok) std::printf("  %s FAILED: %s (%g, expected %g)\n", p.name.c_str(), what, got, want), ++failures;
  };
  double worst_weight = 0, worst_eval = 0, worst_gap = 0, albedo_lo = 1e30, albedo_hi = 0;
  for (int shading_point = 0; shading_point < 48; ++shading_point) {
    const float uu = u01(rng), vv = u01(rng);  // in this order: arguments are evaluated in the compiler's
    const Eigen::Vector2f uv(uu, vv);
    Eigen::Vector3f view = on_hemisphere(rng);
    view.z() = std::max(view.z(), 0.05f), view.normalize();
    // eval is btfx's f·cos in the renderer's units, and nothing below the horizon.
    for (int i = 0; i < 16; ++i) {
      const Eigen::Vector3f light = on_hemisphere(rng);
      const Eigen::Array3f want =
          ev.eval_cos(uv.x(), uv.y(), light.cast<double>(), view.cast<double>()) / float(btfx::pi);
      worst_eval = std::max(worst_eval, double((p.f_cos(uv, light, view) - want).abs().maxCoeff() /
                                               std::max(1e-6f, want.abs().maxCoeff())));
    }
    const Eigen::Vector3f below(0.3f, 0.2f, -0.5f);
    expect(p.f_cos(uv, below, view).isZero() && p.pdf(uv, below, view) == 0, "a light below the horizon", 1, 0);
    // Importance sampling against uniform sampling: the same directional albedo ∫ f·cos dω.
    double is_sum = 0, is_sq = 0, un_sum = 0, un_sq = 0;
    constexpr int n = 2048;
    for (int i = 0; i < n; ++i) {
      Eigen::Vector3f light;
      Eigen::Array3f weight;
      float pdf = 0;
      const float x1 = u01(rng), x2 = u01(rng);
      const Eigen::Vector2f xi(x1, x2);
      double e = 0;
      if (p.sample(uv, view, xi, light, weight, pdf)) {
        const double direct = double(p.f_cos(uv, light, view).mean()) / double(p.pdf(uv, light, view));
        // Relative, or against 1 % of a white surface's where both are tiny (a grazing sample).
        worst_weight = std::max(worst_weight, std::abs(double(weight.mean()) - direct) / std::max(0.01, direct));
        expect(std::abs(pdf - p.pdf(uv, light, view)) <= 1e-5f * pdf, "the sample's pdf is pdf()", pdf,
               p.pdf(uv, light, view));
        e = double(weight.mean());
      }
      is_sum += e, is_sq += e * e;
      const double f = double(p.f_cos(uv, on_hemisphere(rng), view).mean()) * 2 * btfx::pi;  // pdf 1 / 2π
      un_sum += f, un_sq += f * f;
    }
    const double is = is_sum / n, un = un_sum / n;
    const double se = std::sqrt(std::max(0.0, is_sq / n - is * is) / n + std::max(0.0, un_sq / n - un * un) / n);
    worst_gap = std::max(worst_gap, std::abs(is - un) / std::max(se, 1e-12));
    albedo_lo = std::min(albedo_lo, is), albedo_hi = std::max(albedo_hi, is);
  }
  expect(worst_eval <= 1e-5, "eval = btfx's eval_cos / pi", worst_eval, 0);
  expect(worst_weight <= 1e-4, "weight = eval / pdf", worst_weight, 0);
  expect(worst_gap <= 4.5, "importance and uniform sampling estimate the same albedo", worst_gap, 0);
  expect(albedo_lo >= 0 && albedo_hi <= 1, "a directional albedo within [0, 1]", albedo_hi, 1);
  std::printf(
      "%s: eval error %.1e, weight error %.1e, albedo %.4f ... %.4f, largest gap between importance and "
      "uniform sampling %.2f sigma: %s\n",
      p.name.c_str(), worst_eval, worst_weight, albedo_lo, albedo_hi, worst_gap, failures ? "FAILED" : "ok");
  return failures;
}

}  // namespace

int main(int argc, char** argv) try {
  if (argc != 2) {
    std::fprintf(stderr, "usage: %s MATERIAL.btf\n", argv[0]);
    return 2;
  }
  const btfx::tsvd_btf<float> btf = btfx::btf_file::read(argv[1]).to_tsvd();
  const btfx::btf_evaluator<float, btfx::barycentric_directions, btfx::bilinear_texels> ev(btf);
  const btfx::btf_sampler<decltype(ev)> sampler(ev);

  const mitsuba_style::BTFBSDF<btfx::btf_sampler<decltype(ev)>> plugin(sampler);
  const mitsuba_style::BSDF& bsdf = plugin;  // the integrator sees the interface only
  const mitsuba_style::BSDFContext ctx;
  const auto si = [](Eigen::Vector2f uv, Eigen::Vector3f view) {
    return mitsuba_style::SurfaceInteraction3f{uv, view};
  };
  const plugin_calls mitsuba{
      "Mitsuba-3-style BSDF", [&](auto uv, auto light, auto view) { return bsdf.eval(ctx, si(uv, view), light); },
      [&](auto uv, auto light, auto view) { return bsdf.pdf(ctx, si(uv, view), light); },
      [&](auto uv, auto view, auto xi, Eigen::Vector3f& light, Eigen::Array3f& weight, float& pdf) {
        const auto [bs, w] = bsdf.sample(ctx, si(uv, view), 0.5f, xi);
        light = bs.wo, weight = w, pdf = bs.pdf;
        return bs.pdf > 0;
      }};

  const pbrt_style::BTFMaterial<btfx::btf_sampler<decltype(ev)>> material{sampler};
  const plugin_calls pbrt{"pbrt-v4-style BxDF",
                          [&](auto uv, auto light, auto view) -> Eigen::Array3f {  // pbrt's integrator: f · |cos θ_i|
                            return material.GetBxDF(uv).f(view, light) * std::abs(light.z());
                          },
                          [&](auto uv, auto light, auto view) { return material.GetBxDF(uv).PDF(view, light); },
                          [&](auto uv, auto view, auto xi, Eigen::Vector3f& light, Eigen::Array3f& weight, float& pdf) {
                            const auto bs = material.GetBxDF(uv).Sample_f(view, 0.5f, xi);
                            if (!bs) return false;
                            light = bs->wi, pdf = bs->pdf,
                            weight = bs->f * std::abs(bs->wi.z()) / bs->pdf;  // pbrt's integrator
                            return true;
                          }};

  const int failures = check(mitsuba, ev) + check(pbrt, ev);
  return failures == 0 ? 0 : 1;
} catch (const std::exception& e) {
  std::fprintf(stderr, "renderer_plugins: %s\n", e.what());
  return 1;
}
