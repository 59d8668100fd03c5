#pragma once
/// \file
/// \brief `image<Real>`: a planar multi-channel image; pixel (x, y) is texel x + width·y, row 0 on top.

#include <btfx/core/finite.hpp>
#include <btfx/core/config.hpp>
#include <btfx/core/error.hpp>

#include <Eigen/Core>

#include <cmath>
#include <string>

BTFX_BEGIN_NAMESPACE

/// \brief Planar image: one column of `planes()` per channel, texel index x + width·y.
/// \tparam Real scalar type (float by default). Image row 0 is texel row 0 (docs/conventions.md).
template <class Real = float>
class image {
 public:
  using scalar = Real;
  using planes_type = Eigen::Matrix<Real, Eigen::Dynamic, Eigen::Dynamic>;  ///< #texels × #channels

  image() = default;
  image(index_t width, index_t height, index_t channels, Real fill = Real(0))
      : width_(width), height_(height), planes_(planes_type::Constant(checked_count(width, height), channels, fill)) {
    if (channels < 1) detail::fail(errc::invalid_argument, "image: channel count ", channels, " must be at least 1");
  }

  index_t width() const noexcept { return width_; }
  index_t height() const noexcept { return height_; }
  index_t channels() const noexcept { return planes_.cols(); }
  index_t texels() const noexcept { return width_ * height_; }
  bool empty() const noexcept { return texels() == 0; }

  Real& operator()(index_t x, index_t y, index_t c) noexcept { return planes_(x + width_ * y, c); }
  Real operator()(index_t x, index_t y, index_t c) const noexcept { return planes_(x + width_ * y, c); }

  /// All pixels, #texels × #channels; column c is channel c's plane.
  planes_type& planes() noexcept { return planes_; }
  const planes_type& planes() const noexcept { return planes_; }
  auto plane(index_t c) noexcept { return planes_.col(c); }
  auto plane(index_t c) const noexcept { return planes_.col(c); }

  /// True when every pixel is finite (screen before any ordered comparison).
  bool all_finite() const noexcept { return detail::all_finite(planes_); }

 private:
  static index_t checked_count(index_t w, index_t h) {
    if (w < 0 || h < 0) detail::fail(errc::invalid_argument, "image: size ", w, "x", h, " is negative");
    return w * h;
  }
  index_t width_ = 0, height_ = 0;
  planes_type planes_;
};

/// Throws a `btfx::error` naming `what` and the first non-finite pixel.
template <class Real>
void require_finite(const image<Real>& img, const std::string& what) {
  for (index_t c = 0; c < img.channels(); ++c)
    for (index_t t = 0; t < img.texels(); ++t)
      if (!std::isfinite(img.planes()(t, c)))
        detail::fail(errc::invalid_input, what, ": pixel (", t % img.width(), ", ", t / img.width(), ") channel ", c,
                     " is not finite; clean or mask the image first");
}

BTFX_END_NAMESPACE
