#pragma once
/// \file
/// \brief `dfmf_evaluator`: per-sample evaluation of a DFMF BTF (one truncated SVD per colour channel, any
/// colour model) for renderers, without converting it to a TSVD first: eval(u, v, ω_i, ω_o) → linear RGB.
///
/// The value is that of the decoded BTF under the same angular and spatial policies ("decode, then
/// interpolate"): with the linear colour model (rgb) interpolation commutes with decoding, so each channel
/// plane is evaluated as a one-channel TSVD; with a non-linear model (e.g. 11, Ylog U/Y V/Y) every measured
/// (light, view) pair of every texel tap is decoded first and the linear values are blended, 3 · pairs · taps
/// dot products of K_c (≤ 3 · 9 · 4 for barycentric + bilinear).

#include <btfx/btf/dfmf_btf.hpp>
#include <btfx/btf/evaluator.hpp>

#include <Eigen/Core>

#include <array>
#include <type_traits>
#include <vector>

BTFX_BEGIN_NAMESPACE

/// \brief Renderer-facing evaluation of a `dfmf_btf` (kept by reference: it must outlive the evaluator),
/// with the interface of `btf_evaluator` (`eval`, `eval_cos`, `eval_mean`, `grazing_fade`, tables), so
/// `render` and `btf_sampler` take either.
///
/// The cosine flag is the DFMF's (`dfmf_btf::metadata().cosine_included`). The constructor throws like
/// `btf_evaluator`'s, per channel plane, and `errc::invalid_argument` for more than three channels.
template <class Real = float, class Angular = nearest_direction, class Spatial = bilinear_texels>
class dfmf_evaluator {
  using plane_evaluator = btf_evaluator<Real, Angular, Spatial>;
  using pairs = typename plane_evaluator::direction_pairs;

 public:
  using btf_type = dfmf_btf<Real>;

  explicit dfmf_evaluator(const btf_type& btf) : btf_(&btf), linear_(btf.colour().model == colour_model::rgb) {
    if (btf.channels() > 3)
      detail::fail(errc::invalid_argument, "dfmf_evaluator: at most 3 channels, got ", btf.channels());
    for (index_t c = 0; c < btf.channels(); ++c) planes_.emplace_back(btf.channel(c), btf.metadata().cosine_included);
  }
  explicit dfmf_evaluator(const btf_type&&) = delete;

  /// Linear RGB at (u, v) for light ω_i and view ω_o (the BTF's quantity: with cos θ_i when the flag is set).
  Eigen::Array3f eval(double u, double v, const Eigen::Vector3d& wi, const Eigen::Vector3d& wo) const noexcept {
    return eval(u, v, wi, view_table().weigh(wo));
  }

  /// \brief The value of one VΣ row per channel (K_c values each), as `eval` values a texel's rows: e.g. a
  /// `mip_pyramid`'s filtered rows. With the rgb model each channel is its plane's value of its row (linear,
  /// so filtered rows give filtered values); with a non-linear model every measured pair is decoded from the
  /// rows' stored values first, so filtered rows decode a mean of stored (encoded) values.
  Eigen::Array3f eval_rows(const std::array<const Real*, 3>& rows, const Eigen::Vector3d& wi,
                           const Eigen::Vector3d& wo) const noexcept {
    const auto d = channel_pairs(wi, view_table().weigh(wo), linear_);
    if (!linear_) return (decoded_blend(d, rows) * planes_[0].grazing_fade(wi)).template cast<float>();
    Eigen::Array3f out(0, 0, 0);
    for (size_t c = 0; c < planes_.size(); ++c) out(Eigen::Index(c)) = planes_[c].eval_row(d[c], rows[c])(0);
    return out;
  }

  /// f·cos θ_i (see `btf_evaluator::eval_cos`).
  Eigen::Array3f eval_cos(double u, double v, const Eigen::Vector3d& wi, const Eigen::Vector3d& wo) const noexcept {
    return eval_cos(u, v, wi, wo, view_table().weigh(wo));
  }
  /// `eval_cos` with the view already weighed: `vw` = `view_table().weigh(ω_o)` (what `btf_sampler` has).
  template <class ViewWeights>
  Eigen::Array3f eval_cos(double u, double v, const Eigen::Vector3d& wi, const Eigen::Vector3d& wo,
                          const ViewWeights& vw) const noexcept {
    if (!detail::above_horizon(wi) || !detail::above_horizon(wo)) return {0, 0, 0};
    const Eigen::Array3f f = eval(u, v, wi, vw);
    return cosine_included() ? f : Eigen::Array3f(f * float(detail::upper_unit(wi).z()));
  }

  /// The decoded texture-mean stored values (exactly the texture-mean value for rgb), faded: the sampler's
  /// proposal.
  Eigen::Array3f eval_mean(const Eigen::Vector3d& wi, const Eigen::Vector3d& wo) const noexcept {
    Eigen::Array3f out(0, 0, 0);
    if (linear_) {
      for (size_t c = 0; c < planes_.size(); ++c) out(Eigen::Index(c)) = planes_[c].eval_mean(wi, wo)(0);
      return out;
    }
    const auto d = channel_pairs(wi, view_table().weigh(wo), false);
    std::array<double, 3> stored{};
    for (size_t c = 0; c < 3; ++c) stored[c] = double(planes_[c].eval_row(d[c], mean_row(c))(0));
    const auto rgb = decode_colour(btf_->colour(), stored);
    return (Eigen::Array3d(rgb[0], rgb[1], rgb[2]) * planes_[0].grazing_fade(wi)).template cast<float>();
  }

  double grazing_fade(const Eigen::Vector3d& wi) const noexcept { return planes_[0].grazing_fade(wi); }
  bool cosine_included() const noexcept { return planes_[0].cosine_included(); }
  const btf_type& btf() const noexcept { return *btf_; }
  const typename Angular::table& light_table() const noexcept { return planes_[0].light_table(); }
  const typename Angular::table& view_table() const noexcept { return planes_[0].view_table(); }
  /// The evaluator of channel plane c (stored values, one channel).
  const plane_evaluator& plane(index_t c) const noexcept { return planes_[size_t(c)]; }

 private:
  /// Every channel plane's pairs for ω_i and the view's weights, from one light and one view lookup (the planes
  /// share the DFMF's sampling); with the grazing fade in the weights when `faded` (linear planes), else without
  /// (decoding comes first, the fade after).
  template <class ViewWeights>
  std::array<pairs, 3> channel_pairs(const Eigen::Vector3d& wi, const ViewWeights& vw, bool faded) const noexcept {
    const auto lw = light_table().weigh(wi);
    std::array<pairs, 3> d;
    for (size_t c = 0; c < planes_.size(); ++c)
      d[c] = planes_[c].pairs_of(lw, vw, faded ? Real(planes_[c].grazing_fade(wi)) : Real(1));
    return d;
  }
  template <class ViewWeights>
  Eigen::Array3f eval(double u, double v, const Eigen::Vector3d& wi, const ViewWeights& vw) const noexcept {
    const auto d = channel_pairs(wi, vw, linear_);
    if (linear_) {
      Eigen::Array3f out(0, 0, 0);
      for (size_t c = 0; c < planes_.size(); ++c) out(Eigen::Index(c)) = planes_[c].eval(d[c], u, v)(0);
      return out;
    }
    const auto taps = planes_[0].taps(u, v);  // the same texel grid in every plane
    Eigen::Array3d sum(0, 0, 0);
    constexpr size_t tap_count = std::is_same_v<Spatial, nearest_texel> ? 1 : 4;
    for (size_t t = 0; t < tap_count; ++t) {
      std::array<const Real*, 3> rows{};
      for (size_t c = 0; c < 3; ++c) rows[c] = texel_row(c, taps.texel[t]);
      sum += double(taps.w[t]) * decoded_blend(d, rows);
    }
    return (sum * planes_[0].grazing_fade(wi)).template cast<float>();
  }

  /// Channel c's VΣ_c row of a texel.
  const Real* texel_row(size_t c, index_t texel) const noexcept {
    const auto& pl = btf_->channel(index_t(c));
    return pl.eigen_textures().data() + texel * pl.components();
  }
  /// Σ_p w_p · decode(stored values of pair p): each channel's stored value U_c row · rows[c], unfaded.
  Eigen::Array3d decoded_blend(const std::array<pairs, 3>& d, const std::array<const Real*, 3>& rows) const noexcept {
    Eigen::Array3d sum(0, 0, 0);
    for (int p = 0; p < d[0].count; ++p) {
      std::array<double, 3> stored{};
      for (size_t c = 0; c < 3; ++c) {
        pairs one;
        one.rows[0] = d[c].rows[size_t(p)], one.w[0] = 1, one.count = 1;
        stored[c] = double(planes_[c].eval_row(one, rows[c])(0));
      }
      const auto rgb = decode_colour(btf_->colour(), stored);
      sum += double(d[0].w[size_t(p)]) * Eigen::Array3d(rgb[0], rgb[1], rgb[2]);
    }
    return sum;
  }
  const Real* mean_row(size_t c) const noexcept { return planes_[c].mean_row(); }

  const btf_type* btf_;
  bool linear_;
  std::vector<plane_evaluator> planes_;
};

/// \brief The evaluator of a BTF type, so code that renders either kind names one type: `btf_evaluator` for a
/// `tsvd_btf`, `dfmf_evaluator` for a `dfmf_btf` (no conversion).
template <class Btf, class Angular = nearest_direction, class Spatial = bilinear_texels>
struct evaluator_for;
template <class Real, class Angular, class Spatial>
struct evaluator_for<tsvd_btf<Real>, Angular, Spatial> {
  using type = btf_evaluator<Real, Angular, Spatial>;
};
template <class Real, class Angular, class Spatial>
struct evaluator_for<dfmf_btf<Real>, Angular, Spatial> {
  using type = dfmf_evaluator<Real, Angular, Spatial>;
};
template <class Btf, class Angular = nearest_direction, class Spatial = bilinear_texels>
using evaluator_for_t = typename evaluator_for<Btf, Angular, Spatial>::type;

BTFX_END_NAMESPACE
