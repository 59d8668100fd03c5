#pragma once
/// \file
/// \brief `mip_pyramid` of a `dfmf_evaluator`: one pyramid per channel plane (each plane's eigen-textures
/// VΣ_c averaged as in btf/mip_pyramid.hpp), and filtered lookups that value the filtered rows of the three
/// planes together (`dfmf_evaluator::eval_rows`).
///
/// What the averaging means, by colour model:
/// - rgb (model 0): each channel is linear in its VΣ_c row, so a level-L texel evaluates to the mean of the
///   finer texels' evaluations, exactly as for a TSVD.
/// - a non-linear model (e.g. 11, Ylog U/Y V/Y): the planes average the stored values, and the decoding comes
///   after. For model 11 a level-L texel has log Y the mean of the finer texels' log Y (Y their geometric
///   mean, never above the arithmetic one) and U/Y, V/Y the means of their ratios. The filtering is
///   "interpolate, then decode" at every level, also in level 0's bilinear taps, where `dfmf_evaluator`
///   decodes each texel first: the two agree at texel centres and differ in between by the model's
///   curvature.

#include <btfx/btf/dfmf_evaluator.hpp>
#include <btfx/btf/mip_pyramid.hpp>

#include <array>
#include <cstddef>
#include <vector>

BTFX_BEGIN_NAMESPACE

/// \brief Mip levels of a `dfmf_btf`'s channel planes and filtered evaluation through a `dfmf_evaluator`
/// (kept by reference, like the pyramid of a `btf_evaluator`; the same interface).
template <class Real, class Angular, class Spatial, class Addressing>
class mip_pyramid<dfmf_evaluator<Real, Angular, Spatial>, Addressing> {
  using evaluator = dfmf_evaluator<Real, Angular, Spatial>;
  using plane_pyramid = mip_pyramid<btf_evaluator<Real, Angular, Spatial>, Addressing>;

 public:
  using btf_type = typename evaluator::btf_type;
  static constexpr index_t max_components = plane_pyramid::max_components;

  explicit mip_pyramid(const evaluator& ev, filter_params p = {}) : ev_(&ev) {
    planes_.reserve(std::size_t(ev.btf().channels()));
    for (index_t c = 0; c < ev.btf().channels(); ++c) planes_.emplace_back(ev.plane(c), p);
  }
  explicit mip_pyramid(const evaluator&&, filter_params = {}) = delete;

  const btf_type& btf() const noexcept { return ev_->btf(); }
  /// The unfiltered value (the evaluator's).
  Eigen::Array3f eval(double u, double v, const Eigen::Vector3d& wi, const Eigen::Vector3d& wo) const noexcept {
    return ev_->eval(u, v, wi, wo);
  }

  int levels() const noexcept { return planes_[0].levels(); }
  index_t width(int level) const noexcept { return planes_[0].width(level); }
  index_t height(int level) const noexcept { return planes_[0].height(level); }
  /// Bytes of the levels above 0 of all planes.
  std::size_t extra_bytes() const noexcept {
    std::size_t n = 0;
    for (const auto& p : planes_) n += p.extra_bytes();
    return n;
  }

  /// Bilinear lookup at one (fractional) level of every plane, then valued together.
  Eigen::Array3f eval_level(double level, double u, double v, const Eigen::Vector3d& wi,
                            const Eigen::Vector3d& wo) const noexcept {
    return value([&](const plane_pyramid& p, Real* row) { p.level_row(level, u, v, row); }, wi, wo);
  }
  /// The filtered value for a footprint (see the `btf_evaluator` pyramid): each plane filtered, then valued.
  Eigen::Array3f eval(const footprint& f, const Eigen::Vector3d& wi, const Eigen::Vector3d& wo) const noexcept {
    return value([&](const plane_pyramid& p, Real* row) { p.filtered_row(f, row); }, wi, wo);
  }

 private:
  template <class RowOf>
  Eigen::Array3f value(const RowOf& row_of, const Eigen::Vector3d& wi, const Eigen::Vector3d& wo) const noexcept {
    alignas(64) Real rows[3][max_components];
    std::array<const Real*, 3> r{};
    for (std::size_t c = 0; c < planes_.size(); ++c) row_of(planes_[c], rows[c]), r[c] = rows[c];
    return ev_->eval_rows(r, wi, wo);
  }

  const evaluator* ev_;
  std::vector<plane_pyramid> planes_;
};

BTFX_END_NAMESPACE
