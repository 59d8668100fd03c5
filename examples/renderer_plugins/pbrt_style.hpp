// A BTF as a pbrt-v4-style material: the interface below has the shape of pbrt-v4's `BxDF` (RGB instead of
// sampled wavelengths), so the mapping compiles without pbrt. pbrt builds a BxDF per intersection from the
// material and the texture coordinates; so does `BTFMaterial::GetBxDF`.
//
// The mapping (docs/rendering.md#plugins):
// - pbrt's `wo` points towards the camera (btfx's view ω_o), `wi` towards the light (btfx's ω_i); both in the
//   local shading frame, which must be btfx's (x = increasing texture column, y = towards texture row 0, z =
//   the normal; docs/conventions.md).
// - `f` is f_r without the cosine: btfx's values are π · f_r · cos θ_i, so f = `eval_cos` / (π cos θ_i), and
//   0 at or below the horizon (where pbrt's integrator multiplies by |cos θ_i| = 0 anyway).
// - `Sample_f` returns f and the pdf; pbrt's integrator forms f · |cos θ_i| / pdf, which is btfx's weight / π.
#pragma once

#include <btfx/btf/evaluator.hpp>
#include <btfx/btf/sampling.hpp>

#include <Eigen/Core>

#include <optional>

namespace pbrt_style {

using Float = float;
using Vector3f = Eigen::Vector3f;
using Point2f = Eigen::Vector2f;
using SampledSpectrum = Eigen::Array3f;  // linear RGB
enum class TransportMode { Radiance, Importance };
enum class BxDFFlags { Unset = 0, Reflection = 1, GlossyReflection = 1 | 8 };

struct BSDFSample {
  SampledSpectrum f = SampledSpectrum::Zero();
  Vector3f wi{0, 0, 1};
  Float pdf = 0;
  BxDFFlags flags = BxDFFlags::Unset;
};

/// The BTF at one texture coordinate, with pbrt-v4's BxDF calls.
template <class Sampler>
class BTFBxDF {
 public:
  BTFBxDF(const Sampler& s, Point2f uv) : s_(s), uv_(uv) {}
  BxDFFlags Flags() const { return BxDFFlags::GlossyReflection; }
  SampledSpectrum f(Vector3f wo, Vector3f wi, TransportMode = TransportMode::Radiance) const {
    if (!(wi.z() > 0) || !(wo.z() > 0)) return SampledSpectrum::Zero();
    const Eigen::Vector3d i = wi.cast<double>().normalized(), o = wo.cast<double>().normalized();
    return s_.evaluator().eval_cos(uv_.x(), uv_.y(), i, o) / Float(btfx::pi * i.z());
  }
  /// `uc` (pbrt's lobe choice) is not needed: btfx's proposal uses `u` alone.
  std::optional<BSDFSample> Sample_f(Vector3f wo, Float /*uc*/, Point2f u,
                                     TransportMode mode = TransportMode::Radiance) const {
    const btfx::bsdf_sample r = s_.sample(uv_.x(), uv_.y(), wo.cast<double>(), u.x(), u.y());
    if (!(r.pdf > 0)) return std::nullopt;
    BSDFSample bs;
    bs.wi = r.wi.cast<float>(), bs.pdf = Float(r.pdf), bs.flags = Flags();
    bs.f = f(wo, bs.wi, mode);
    return bs;
  }
  Float PDF(Vector3f wo, Vector3f wi, TransportMode = TransportMode::Radiance) const {
    return Float(s_.pdf(uv_.x(), uv_.y(), wi.cast<double>(), wo.cast<double>()));
  }

 private:
  const Sampler& s_;
  Point2f uv_;
};

/// The material: a BxDF per shading point.
template <class Sampler>
struct BTFMaterial {
  const Sampler& sampler;
  BTFBxDF<Sampler> GetBxDF(Point2f uv) const { return {sampler, uv}; }
};

}  // namespace pbrt_style
