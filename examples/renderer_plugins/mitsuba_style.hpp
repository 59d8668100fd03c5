// A BTF as a Mitsuba-3-style BSDF plugin: the interface below has the shape of Mitsuba 3's `BSDF` (scalar RGB
// variant, one lobe), reduced to what a BSDF implements, so the mapping compiles without Mitsuba.
//
// The mapping (docs/rendering.md#plugins):
// - Mitsuba's `si.wi` points from the surface towards the previous vertex (the camera): btfx's view ω_o.
//   Its `wo` (the direction `sample` draws, towards the light): btfx's light ω_i. Both are in the local shading
//   frame; btfx's frame is x = increasing texture column, y = towards texture row 0, z = the normal
//   (docs/conventions.md), so the renderer's frame must be built that way (or its uv flipped).
// - `eval` returns f_r · cos θ_o. btfx's values are π · f_r · cos θ_i (docs/conventions.md#values: a white
//   Lambertian sample measures cos θ_i), so `eval` = `eval_cos` / π, and `sample`'s weight = btfx's weight / π.
// - `pdf` is btfx's pdf of ω_i unchanged (solid angle).
#pragma once

#include <btfx/btf/evaluator.hpp>
#include <btfx/btf/sampling.hpp>

#include <Eigen/Core>

#include <utility>

namespace mitsuba_style {

using Float = float;
using Vector3f = Eigen::Vector3f;
using Point2f = Eigen::Vector2f;
using Spectrum = Eigen::Array3f;  // linear RGB
using Mask = bool;

struct BSDFContext {};         // transport mode and component selection: unused
struct SurfaceInteraction3f {  // what a BSDF reads of the shading point
  Point2f uv{0, 0};            // texture coordinates
  Vector3f wi{0, 0, 1};        // towards the camera, local frame, unit
};
struct BSDFSample3f {
  Vector3f wo{0, 0, 1};
  Float pdf = 0;
  Float eta = 1;
};

/// The calls a Mitsuba 3 integrator makes of a BSDF.
class BSDF {
 public:
  virtual ~BSDF() = default;
  virtual std::pair<BSDFSample3f, Spectrum> sample(const BSDFContext& ctx, const SurfaceInteraction3f& si,
                                                   Float sample1, const Point2f& sample2, Mask active = true) const = 0;
  virtual Spectrum eval(const BSDFContext& ctx, const SurfaceInteraction3f& si, const Vector3f& wo,
                        Mask active = true) const = 0;
  virtual Float pdf(const BSDFContext& ctx, const SurfaceInteraction3f& si, const Vector3f& wo,
                    Mask active = true) const = 0;
};

/// The BTF behind `btf_sampler` (and its evaluator) as that BSDF.
template <class Sampler>
class BTFBSDF final : public BSDF {
 public:
  explicit BTFBSDF(const Sampler& s) : s_(s) {}
  /// `sample1` (Mitsuba's lobe choice) is not needed: btfx's proposal uses `sample2` alone (its first
  /// coordinate picks the strategy and the table row, the second the column).
  std::pair<BSDFSample3f, Spectrum> sample(const BSDFContext&, const SurfaceInteraction3f& si, Float /*sample1*/,
                                           const Point2f& sample2, Mask active) const override {
    BSDFSample3f bs;
    if (!active) return {bs, Spectrum::Zero()};
    const btfx::bsdf_sample r = s_.sample(si.uv.x(), si.uv.y(), si.wi.cast<double>(), sample2.x(), sample2.y());
    bs.wo = r.wi.cast<float>(), bs.pdf = Float(r.pdf);
    return {bs, r.pdf > 0 ? Spectrum(r.weight / Float(btfx::pi)) : Spectrum::Zero()};
  }
  Spectrum eval(const BSDFContext&, const SurfaceInteraction3f& si, const Vector3f& wo, Mask active) const override {
    if (!active) return Spectrum::Zero();
    return s_.evaluator().eval_cos(si.uv.x(), si.uv.y(), wo.cast<double>(), si.wi.cast<double>()) / Float(btfx::pi);
  }
  Float pdf(const BSDFContext&, const SurfaceInteraction3f& si, const Vector3f& wo, Mask active) const override {
    return active ? Float(s_.pdf(si.uv.x(), si.uv.y(), wo.cast<double>(), si.wi.cast<double>())) : 0;
  }

 private:
  const Sampler& s_;
};

}  // namespace mitsuba_style
