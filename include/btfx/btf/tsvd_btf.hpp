#pragma once
/// \file
/// \brief `tsvd_btf<Real>`: a BTF stored as its truncated SVD S ≈ U Σ Vᵀ (Sec. 3.1).

#include <btfx/btf/metadata.hpp>
#include <btfx/core/angular_sampling.hpp>
#include <btfx/core/error.hpp>
#include <btfx/core/half.hpp>

#include <Eigen/Core>

#include <string>
#include <type_traits>
#include <utility>
#include <vector>

BTFX_BEGIN_NAMESPACE

/// \brief A BTF as truncated SVD: rows are (channel, light, view), columns are texels.
///
/// `eigen_abrdfs()` is U (#rows × k, row c + nC·(l + nL·v)); `sigma()` is Σ (k); `eigen_textures()`
/// is VΣ (#texels × k, texel x + width·y, y = 0 the top image row). A value is the dot product of a
/// row of U and a row of VΣ. Rows are stored contiguously (row-major), as in the Bonn files.
/// \tparam Real float or double: the type values are computed in (and Σ is kept in).
/// \tparam Storage the element type of U and VΣ: `Real`, or `half` to halve the memory (computation
/// stays in `Real`; f16 keeps about 3 significant digits, ±65504). `with_storage<S>()` converts.
template <class Real = float, class Storage = Real>
class tsvd_btf {
  static_assert(std::is_same_v<Real, float> || std::is_same_v<Real, double>,
                "tsvd_btf<Real>: Real must be float or double");
  static_assert(is_storage_scalar_v<Storage>, "tsvd_btf<Real, Storage>: Storage must be float, double or btfx::half");

 public:
  using scalar = Real;
  using storage = Storage;
  using matrix = Eigen::Matrix<Storage, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;  ///< U and VΣ
  using vector = Eigen::Matrix<Real, Eigen::Dynamic, 1>;                                   ///< Σ

  tsvd_btf() = default;
  /// \param u U, #rows × k with #rows = channels · #lights · #views
  /// \param sigma Σ, k singular values (kept for reference; VΣ already includes them)
  /// \param eigen_textures VΣ, (width·height) × k
  tsvd_btf(matrix u, vector sigma, matrix eigen_textures, angular_sampling sampling, index_t width, index_t height,
           index_t channels = 3, btf_metadata meta = {})
      : u_(std::move(u)),
        sigma_(std::move(sigma)),
        vs_(std::move(eigen_textures)),
        sampling_(std::move(sampling)),
        width_(width),
        height_(height),
        channels_(channels),
        meta_(std::move(meta)) {
    validate();
  }

  index_t width() const noexcept { return width_; }
  index_t height() const noexcept { return height_; }
  index_t texels() const noexcept { return width_ * height_; }
  index_t channels() const noexcept { return channels_; }
  index_t components() const noexcept { return u_.cols(); }
  index_t rows() const noexcept { return u_.rows(); }

  const matrix& eigen_abrdfs() const noexcept { return u_; }
  const vector& sigma() const noexcept { return sigma_; }
  const matrix& eigen_textures() const noexcept { return vs_; }
  matrix& eigen_textures() noexcept { return vs_; }
  const angular_sampling& sampling() const noexcept { return sampling_; }
  const btf_metadata& metadata() const noexcept { return meta_; }
  btf_metadata& metadata() noexcept { return meta_; }

  /// Measurement-matrix row of channel c under light l and view v.
  index_t row(index_t c, index_t l, index_t v) const noexcept { return sampling_.row(channels_, c, l, v); }

  /// S'(row, texel) = U(row, :) · VΣ(texel, :), accumulated in double.
  double value(index_t row, index_t texel) const noexcept {
    return u_.row(row).template cast<double>().dot(vs_.row(texel).template cast<double>());
  }
  /// Value at texel (x, y), channel c, measured light l and view v.
  double value(index_t x, index_t y, index_t c, index_t l, index_t v) const noexcept {
    return value(row(c, l, v), x + width_ * y);
  }

  /// Keeps only the first k components (a quality/speed knob); k ≥ components() keeps all.
  void truncate(index_t k) {
    if (k < 1) detail::fail(errc::invalid_argument, "tsvd_btf::truncate: k = ", k, " must be at least 1");
    if (k >= components()) return;
    u_ = matrix(u_.leftCols(k));
    sigma_ = vector(sigma_.head(k));
    vs_ = matrix(vs_.leftCols(k));
  }

  /// A copy with the same U, Σ and sampling but new eigen-texture rows (the extrapolation result, Sec. 3.3).
  tsvd_btf with_eigen_textures(matrix eigen_textures, index_t width, index_t height) const {
    return tsvd_btf(u_, sigma_, std::move(eigen_textures), sampling_, width, height, channels_, meta_);
  }

  /// \brief The texel region [x, x + w) × [y, y + h) as a BTF of its own: same U, Σ and sampling, the VΣ rows
  /// of the region. A height map of the same size as the BTF is cropped with it; one of another size is
  /// dropped (it no longer describes the region). Throws `errc::invalid_argument` when the region is empty or
  /// not inside width() × height().
  tsvd_btf crop(index_t x, index_t y, index_t w, index_t h) const {
    if (w < 1 || h < 1 || x < 0 || y < 0 || x > width_ - w || y > height_ - h)
      detail::fail(errc::invalid_argument, "tsvd_btf::crop: region x = ", x, ", y = ", y, ", ", w, "×", h,
                   " is not a non-empty part of the ", width_, "×", height_, " texels");
    matrix vs(w * h, components());
    for (index_t r = 0; r < h; ++r) vs.middleRows(r * w, w) = vs_.middleRows(x + width_ * (y + r), w);
    btf_metadata meta = meta_;
    if (meta.height_map_width == width_ && meta.height_map_height == height_ &&
        index_t(meta.height_map.size()) == texels()) {
      std::vector<float> hm(static_cast<std::size_t>(w * h));
      for (index_t r = 0; r < h; ++r)
        for (index_t c = 0; c < w; ++c)
          hm[std::size_t(c + w * r)] = meta.height_map[std::size_t(x + c + width_ * (y + r))];
      meta.height_map = std::move(hm);
      meta.height_map_width = w, meta.height_map_height = h;
    } else {
      meta.height_map.clear();
      meta.height_map_width = meta.height_map_height = 0;
    }
    return tsvd_btf(u_, sigma_, std::move(vs), sampling_, w, h, channels_, std::move(meta));
  }

  /// The same BTF with U and VΣ stored as `S` (e.g. `half`: rounded to nearest, through float).
  template <class S>
  tsvd_btf<Real, S> with_storage() const {
    using M = typename tsvd_btf<Real, S>::matrix;
    return tsvd_btf<Real, S>(M(u_.template cast<S>()), sigma_, M(vs_.template cast<S>()), sampling_, width_, height_,
                             channels_, meta_);
  }

 private:
  void validate() const {
    const index_t expect = channels_ * sampling_.light_count() * sampling_.view_count();
    if (channels_ < 1) detail::fail(errc::invalid_argument, "tsvd_btf: channel count ", channels_, " must be ≥ 1");
    if (u_.rows() != expect)
      detail::fail(errc::invalid_argument, "tsvd_btf: U has ", u_.rows(), " rows but channels·lights·views = ", expect);
    if (vs_.rows() != width_ * height_)
      detail::fail(errc::invalid_argument, "tsvd_btf: VΣ has ", vs_.rows(),
                   " rows but width·height = ", width_ * height_);
    if (vs_.cols() != u_.cols() || sigma_.size() != u_.cols())
      detail::fail(errc::invalid_argument, "tsvd_btf: U has ", u_.cols(), " components, Σ ", sigma_.size(), ", VΣ ",
                   vs_.cols());
  }

  matrix u_;
  vector sigma_;
  matrix vs_;
  angular_sampling sampling_;
  index_t width_ = 0, height_ = 0, channels_ = 3;
  btf_metadata meta_;
};

BTFX_END_NAMESPACE
