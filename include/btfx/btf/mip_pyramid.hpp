#pragma once
/// \file
/// \brief `mip_pyramid`: a mip pyramid of the eigen-textures VΣ and filtered BTF lookups from a ray footprint
/// (u, v, ∂u/∂x, ∂v/∂x, ∂u/∂y, ∂v/∂y): trilinear, or anisotropic (several trilinear probes along the major axis).
///
/// Averaging VΣ rows is exact averaging of ABRDFs: a value is U·(VΣ row)ᵀ, linear in the row, so the row of
/// a level-L texel (the mean of the 2 × 2 level-(L−1) rows it covers) evaluates to the mean of the finer
/// texels' values, for every light and view at once. This holds for a TSVD with linear values; for an FMF12
/// log-encoded file or a non-linear DFMF colour model the pyramid averages the stored (encoded) values,
/// i.e. a geometric-like mean. The pyramid of a `dfmf_evaluator` is in btf/dfmf_mip_pyramid.hpp.

#include <btfx/btf/evaluator.hpp>
#include <btfx/core/error.hpp>

#include <Eigen/Core>

#include <algorithm>
#include <array>
#include <cmath>
#include <type_traits>
#include <vector>

BTFX_BEGIN_NAMESPACE

/// Addressing policy: texture coordinates repeat (u and u + 1 are the same point).
struct wrap_addressing {
  static index_t at(index_t i, index_t n) noexcept { return ((i % n) + n) % n; }
  static double coordinate(double u) noexcept { return u - std::floor(u); }
};
/// Addressing policy: outside [0, 1] the border texels extend.
struct clamp_addressing {
  static index_t at(index_t i, index_t n) noexcept { return std::clamp<index_t>(i, 0, n - 1); }
  static double coordinate(double u) noexcept { return std::clamp(u, 0.0, 1.0); }
};

/// A ray footprint in texture space: the point and the coordinates' derivatives along the screen axes.
struct footprint {
  double u = 0, v = 0;
  double dudx = 0, dvdx = 0, dudy = 0, dvdy = 0;
};

template <class Real, class Angular, class Spatial>
class dfmf_evaluator;  // its pyramid: btf/dfmf_mip_pyramid.hpp
namespace detail {
template <class Evaluator>
struct is_dfmf_evaluator : std::false_type {};
template <class Real, class Angular, class Spatial>
struct is_dfmf_evaluator<dfmf_evaluator<Real, Angular, Spatial>> : std::true_type {};
}  // namespace detail

/// How `mip_pyramid` turns a footprint into probes.
struct filter_params {
  int max_anisotropy = 8;  ///< probes along the major axis (1 = isotropic trilinear)
};

/// \brief Mip levels of a `tsvd_btf`'s eigen-textures and filtered evaluation through a `btf_evaluator`
/// (both kept by reference). Level 0 is the BTF's own VΣ (not copied); level L + 1 has ⌈w/2⌉ × ⌈h/2⌉ texels,
/// each the mean of the up to 2 × 2 level-L rows it covers (edge texels of odd sizes average fewer), down to
/// 1 × 1, the texture mean. Extra memory for a square power-of-two texture: 1/3 of VΣ (the pyramid with level
/// 0 is 1.33×). `eval` is `noexcept`, allocation-free and thread-safe.
/// \tparam Evaluator a `btf_evaluator<Real, Angular, Spatial, Real>` (float or double storage)
/// \tparam Addressing `wrap_addressing` or `clamp_addressing`
/// \throws btfx::error `errc::invalid_argument` for more than 1024 components or max_anisotropy outside 1 … 64
template <class Evaluator, class Addressing = wrap_addressing>
class mip_pyramid {
  static_assert(!detail::is_dfmf_evaluator<Evaluator>::value,
                "mip_pyramid of a dfmf_evaluator: include <btfx/btf/dfmf_mip_pyramid.hpp>");
  using btf_type = typename Evaluator::btf_type;
  using Real = typename btf_type::scalar;
  static_assert(std::is_same_v<typename btf_type::storage, Real>,
                "mip_pyramid: the BTF's storage must be its Real type");

 public:
  static constexpr index_t max_components = 1024;  ///< the longest row `level_row` and `filtered_row` write

  explicit mip_pyramid(const Evaluator& ev, filter_params p = {}) : ev_(&ev), p_(p) {
    const btf_type& b = ev.btf();
    if (b.components() > max_components)
      detail::fail(errc::invalid_argument, "mip_pyramid: at most ", max_components, " components, got ",
                   b.components());
    if (p.max_anisotropy < 1 || p.max_anisotropy > 64)
      detail::fail(errc::invalid_argument, "mip_pyramid: max_anisotropy ", p.max_anisotropy, " must be 1 … 64");
    const index_t k = b.components();
    w_.push_back(b.width()), h_.push_back(b.height());
    while (w_.back() > 1 || h_.back() > 1) {
      const index_t pw = w_.back(), ph = h_.back(), nw = (pw + 1) / 2, nh = (ph + 1) / 2;
      const Real* src = level_data(levels() - 1);
      std::vector<Real> dst(static_cast<size_t>(nw * nh * k));
      Eigen::Matrix<double, Eigen::Dynamic, 1> sum(k);
      for (index_t y = 0; y < nh; ++y)
        for (index_t x = 0; x < nw; ++x) {
          sum.setZero();
          int n = 0;
          for (index_t yy = 2 * y; yy < std::min(2 * y + 2, ph); ++yy)
            for (index_t xx = 2 * x; xx < std::min(2 * x + 2, pw); ++xx, ++n)
              sum += Eigen::Map<const Eigen::Matrix<Real, Eigen::Dynamic, 1>>(src + (xx + pw * yy) * k, k)
                         .template cast<double>();
          Eigen::Map<Eigen::Matrix<Real, Eigen::Dynamic, 1>>(dst.data() + (x + nw * y) * k, k) =
              (sum / double(n)).template cast<Real>();
        }
      coarse_.push_back(std::move(dst));
      w_.push_back(nw), h_.push_back(nh);
    }
  }
  explicit mip_pyramid(const Evaluator&&, filter_params = {}) = delete;

  /// The BTF, and its unfiltered value (the evaluator's): `render` takes the pyramid as a material and passes it
  /// each sample's ray footprint (docs/rendering.md#filtering).
  const btf_type& btf() const noexcept { return ev_->btf(); }
  Eigen::Array3f eval(double u, double v, const Eigen::Vector3d& wi, const Eigen::Vector3d& wo) const noexcept {
    return ev_->eval(u, v, wi, wo);
  }

  int levels() const noexcept { return int(w_.size()); }
  index_t width(int level) const noexcept { return w_[size_t(level)]; }
  index_t height(int level) const noexcept { return h_[size_t(level)]; }
  /// Bytes of the levels above 0 (level 0 is the BTF's VΣ).
  std::size_t extra_bytes() const noexcept {
    std::size_t n = 0;
    for (const auto& l : coarse_) n += l.size() * sizeof(Real);
    return n;
  }

  /// Bilinear lookup at one (fractional) level, clamped to [0, levels − 1]: linear interpolation between
  /// the two nearest levels of their bilinear values.
  Eigen::Array3f eval_level(double level, double u, double v, const Eigen::Vector3d& wi,
                            const Eigen::Vector3d& wo) const noexcept {
    alignas(64) Real row[max_components];
    level_row(level, u, v, row);
    return ev_->eval_row(ev_->directions(wi, wo), row);
  }

  /// \brief The filtered value for a footprint: the level λ = log₂(major / N) of the texel-space footprint
  /// (major and minor axis lengths, N = min(⌈major / minor⌉, max_anisotropy) probes spaced along the major
  /// axis), each probe trilinear. A zero or non-finite derivative counts as 0 (level 0, bilinear); an
  /// infinite footprint gives the coarsest level (the texture mean). Non-finite (u, v) read as (0, 0).
  Eigen::Array3f eval(const footprint& f, const Eigen::Vector3d& wi, const Eigen::Vector3d& wo) const noexcept {
    alignas(64) Real row[max_components];
    filtered_row(f, row);
    return ev_->eval_row(ev_->directions(wi, wo), row);
  }

  /// The eigen-texture row (k values into `row`) that `eval_level` evaluates.
  void level_row(double level, double u, double v, Real* row) const noexcept {
    blend_level(level, u, v, row, Real(1), true);
  }
  /// The eigen-texture row (k values into `row`) that `eval(footprint, …)` evaluates: the filtering itself,
  /// independent of the directions.
  void filtered_row(const footprint& f, Real* row) const noexcept {
    auto finite_or_0 = [](double d) { return std::isfinite(d) ? d : (std::isnan(d) ? 0.0 : 1e30); };
    const double tw = double(w_[0]), th = double(h_[0]);
    const Eigen::Vector2d ax(finite_or_0(f.dudx) * tw, finite_or_0(f.dvdx) * th),
        ay(finite_or_0(f.dudy) * tw, finite_or_0(f.dvdy) * th);
    const double lx = ax.norm(), ly = ay.norm();
    const Eigen::Vector2d major_axis = lx >= ly ? ax : ay;
    const double major = std::max(lx, ly), minor = std::min(lx, ly);
    int n = 1;
    if (p_.max_anisotropy > 1 && major > 1 && minor < major)
      n = int(std::min<double>(p_.max_anisotropy, std::ceil(major / std::max(minor, 1e-30))));
    const double level = major > 0 ? std::log2(major / n) : 0.0;
    double u = std::isfinite(f.u) ? f.u : 0.0, v = std::isfinite(f.v) ? f.v : 0.0;
    for (int i = 0; i < n; ++i) {
      const double t = n > 1 ? (i + 0.5) / n - 0.5 : 0.0;  // along the major axis, in texels of level 0
      blend_level(level, u + t * major_axis.x() / tw, v + t * major_axis.y() / th, row, Real(1) / Real(n), i == 0);
    }
  }

 private:
  const Real* level_data(int level) const noexcept {
    return level == 0 ? ev_->btf().eigen_textures().data() : coarse_[size_t(level - 1)].data();
  }
  /// row (+)= scale · the trilinear row at (level, u, v).
  void blend_level(double level, double u, double v, Real* row, Real scale, bool first) const noexcept {
    const index_t k = ev_->btf().components();
    if (first) std::fill(row, row + k, Real(0));
    if (!std::isfinite(level) || level < 0) level = 0;
    level = std::min(level, double(levels() - 1));
    const int l0 = int(std::floor(level)), l1 = std::min(l0 + 1, levels() - 1);
    const Real a = Real(level - l0);
    add_bilinear(l0, u, v, row, scale * (1 - a));
    if (a > 0) add_bilinear(l1, u, v, row, scale * a);
  }
  /// row += scale · the bilinear row of level `level` at (u, v) (texel centres at (i + ½)/w).
  void add_bilinear(int level, double u, double v, Real* row, Real scale) const noexcept {
    const index_t w = w_[size_t(level)], h = h_[size_t(level)], k = ev_->btf().components();
    if (!std::isfinite(u) || !std::isfinite(v)) u = v = 0;
    const double x = Addressing::coordinate(u) * double(w) - 0.5, y = Addressing::coordinate(v) * double(h) - 0.5;
    const double x0 = std::floor(x), y0 = std::floor(y);
    const Real ax = Real(x - x0), ay = Real(y - y0);
    const index_t xi = index_t(x0), yi = index_t(y0);
    const Real* base = level_data(level);
    const std::array<index_t, 4> t{Addressing::at(xi, w) + w * Addressing::at(yi, h),
                                   Addressing::at(xi + 1, w) + w * Addressing::at(yi, h),
                                   Addressing::at(xi, w) + w * Addressing::at(yi + 1, h),
                                   Addressing::at(xi + 1, w) + w * Addressing::at(yi + 1, h)};
    const std::array<Real, 4> tw{(1 - ax) * (1 - ay), ax * (1 - ay), (1 - ax) * ay, ax * ay};
    Eigen::Map<Eigen::Matrix<Real, Eigen::Dynamic, 1>> out(row, k);
    for (size_t i = 0; i < 4; ++i)
      if (tw[i] != 0)
        out += (scale * tw[i]) * Eigen::Map<const Eigen::Matrix<Real, Eigen::Dynamic, 1>>(base + t[i] * k, k);
  }

  const Evaluator* ev_;
  filter_params p_;
  std::vector<index_t> w_, h_;
  std::vector<std::vector<Real>> coarse_;  ///< levels 1 …, row-major texels × k
};

BTFX_END_NAMESPACE
