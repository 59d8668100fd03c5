#pragma once
/// \file
/// \brief `dfmf_btf<Real>`: a BTF stored as one truncated SVD per colour channel (the Bonn DFMF layout),
/// with its colour model; value decoding, topview images, a decoded ColumnSource, and conversion to and
/// from `tsvd_btf`.

#include <btfx/btf/colour_model.hpp>
#include <btfx/btf/column_source.hpp>
#include <btfx/btf/randomized_svd.hpp>
#include <btfx/btf/svd_factors.hpp>
#include <btfx/btf/topview.hpp>
#include <btfx/btf/tsvd_btf.hpp>
#include <btfx/core/image.hpp>

#include <Eigen/QR>
#include <Eigen/SVD>

#include <algorithm>
#include <array>
#include <cmath>
#include <optional>
#include <utility>
#include <vector>

BTFX_BEGIN_NAMESPACE

/// \brief A BTF as per-channel truncated SVDs: channel c holds S_c ≈ U_c Σ_c V_cᵀ over rows l + nL·v and
/// texel columns x + width·y (y = 0 the top image row), with its own K_c. The stored values are in the
/// colour model's space; `decode` gives linear RGB.
/// \tparam Real float or double.
template <class Real = float>
class dfmf_btf {
 public:
  using scalar = Real;
  using plane = tsvd_btf<Real>;  ///< one channel: channels() == 1, rows l + nL·v
  using matrix = typename plane::matrix;

  dfmf_btf() = default;
  /// \param planes one single-channel `tsvd_btf` per colour channel, all with the same sampling and size
  /// \param colour the colour model (models other than rgb need exactly three channels)
  dfmf_btf(std::vector<plane> planes, colour_transform colour, btf_metadata meta = {})
      : planes_(std::move(planes)), colour_(colour), meta_(std::move(meta)) {
    validate();
  }

  index_t channels() const noexcept { return index_t(planes_.size()); }
  index_t width() const noexcept { return planes_.front().width(); }
  index_t height() const noexcept { return planes_.front().height(); }
  index_t texels() const noexcept { return planes_.front().texels(); }
  /// Rows of each channel's U: #lights · #views.
  index_t rows() const noexcept { return planes_.front().rows(); }
  const angular_sampling& sampling() const noexcept { return planes_.front().sampling(); }
  /// K_c of channel c.
  index_t components(index_t c) const noexcept { return planes_[size_t(c)].components(); }
  /// max_c K_c (the file's K_max field).
  index_t max_components() const noexcept {
    index_t k = 0;
    for (const plane& p : planes_) k = std::max(k, p.components());
    return k;
  }
  const std::vector<plane>& planes() const noexcept { return planes_; }
  const plane& channel(index_t c) const noexcept { return planes_[size_t(c)]; }
  const colour_transform& colour() const noexcept { return colour_; }
  const btf_metadata& metadata() const noexcept { return meta_; }
  btf_metadata& metadata() noexcept { return meta_; }

  /// The stored (colour-model) value of channel c at texel t, light l, view v, accumulated in double.
  double stored_value(index_t c, index_t texel, index_t l, index_t v) const noexcept {
    return planes_[size_t(c)].value(l + sampling().light_count() * v, texel);
  }
  /// \brief Linear values of all channels at texel t, light l, view v into `out` (channels() values).
  void decode(index_t texel, index_t l, index_t v, double* out) const noexcept {
    if (colour_.model == colour_model::rgb) {
      for (index_t c = 0; c < channels(); ++c) out[c] = stored_value(c, texel, l, v);
      return;
    }
    const auto rgb = decode_colour(
        colour_, {stored_value(0, texel, l, v), stored_value(1, texel, l, v), stored_value(2, texel, l, v)});
    std::copy(rgb.begin(), rgb.end(), out);
  }

  /// Keeps at most k components in every channel (a quality/speed knob).
  void truncate(index_t k) {
    for (plane& p : planes_) p.truncate(k);
  }

  /// A copy with the same U_c, Σ_c, colour model and sampling but new eigen-texture rows per channel
  /// (the extrapolation output, Sec. 3.3: every channel copies the same texel's rows).
  dfmf_btf with_eigen_textures(std::vector<matrix> eigen_textures, index_t width, index_t height) const {
    if (eigen_textures.size() != planes_.size())
      detail::fail(errc::invalid_argument, "dfmf_btf::with_eigen_textures: ", eigen_textures.size(),
                   " eigen-texture matrices for ", planes_.size(), " channels");
    std::vector<plane> out;
    for (size_t c = 0; c < planes_.size(); ++c)
      out.push_back(planes_[c].with_eigen_textures(std::move(eigen_textures[c]), width, height));
    return dfmf_btf(std::move(out), colour_, meta_);
  }

 private:
  void validate() const {
    if (planes_.empty()) detail::fail(errc::invalid_argument, "dfmf_btf: no channels");
    for (size_t c = 0; c < planes_.size(); ++c) {
      const plane& p = planes_[c];
      if (p.channels() != 1)
        detail::fail(errc::invalid_argument, "dfmf_btf: channel ", c, " is a ", p.channels(),
                     "-channel tsvd_btf; each channel plane must have one channel");
      if (p.width() != width() || p.height() != height() || p.rows() != rows() ||
          p.sampling().light_count() != sampling().light_count() ||
          p.sampling().view_count() != sampling().view_count())
        detail::fail(errc::invalid_argument, "dfmf_btf: channel ", c, " is ", p.width(), "x", p.height(), " with ",
                     p.rows(), " rows; channel 0 is ", width(), "x", height(), " with ", rows());
    }
    if (!is_colour_model(std::int32_t(colour_.model)))
      detail::fail(errc::invalid_argument, "dfmf_btf: colour model ", int(colour_.model), " is not one of the sheet");
    if (colour_.model != colour_model::rgb && planes_.size() != 3)
      detail::fail(errc::invalid_argument, "dfmf_btf: colour model ", to_string(colour_.model),
                   " needs 3 channels, the BTF has ", planes_.size());
  }

  std::vector<plane> planes_;
  colour_transform colour_;
  btf_metadata meta_;
};

/// \brief The four topview images I^B of a DFMF BTF (Sec. 3.2.2) in linear RGB: the selected directions
/// are decompressed per channel and decoded through the colour model, so `pixel_extrapolator::match()`
/// can compare them with the scans.
template <class Real>
std::array<image<float>, 4> topview_images(const dfmf_btf<Real>& btf, const topview_selection& sel) {
  const index_t nc = btf.channels(), nl = btf.sampling().light_count();
  std::vector<Eigen::MatrixXd> stored(static_cast<std::size_t>(nc));  // per channel: texels × 4
  for (index_t c = 0; c < nc; ++c) {
    const auto& p = btf.channel(c);
    Eigen::MatrixXd u_sel(p.components(), 4);
    for (index_t o = 0; o < 4; ++o)
      u_sel.col(o) = p.eigen_abrdfs().row(sel.lights[size_t(o)] + nl * sel.view).transpose().template cast<double>();
    stored[size_t(c)] = p.eigen_textures().template cast<double>() * u_sel;
  }
  std::array<image<float>, 4> out;
  for (index_t o = 0; o < 4; ++o) {
    image<float> img(btf.width(), btf.height(), nc);
    for (index_t t = 0; t < btf.texels(); ++t) {
      if (btf.colour().model == colour_model::rgb) {
        for (index_t c = 0; c < nc; ++c) img.planes()(t, c) = float(stored[size_t(c)](t, o));
      } else {
        const auto rgb = decode_colour(btf.colour(), {stored[0](t, o), stored[1](t, o), stored[2](t, o)});
        for (index_t c = 0; c < 3; ++c) img.planes()(t, c) = float(rgb[size_t(c)]);
      }
    }
    out[size_t(o)] = std::move(img);
  }
  return out;
}

/// \brief A ColumnSource of a DFMF BTF decoded to linear values, in the `tsvd_btf` row layout
/// c + nC·(l + nL·v): the measurement matrix it stands for, texel block by texel block, never whole.
template <class Real>
class dfmf_column_source {
 public:
  explicit dfmf_column_source(const dfmf_btf<Real>& btf) : btf_(btf) {}
  index_t rows() const noexcept { return btf_.channels() * btf_.rows(); }
  index_t cols() const noexcept { return btf_.texels(); }
  void read_columns(index_t first, index_t count, Eigen::Ref<Eigen::MatrixXd> out) const {
    const index_t nc = btf_.channels(), nr = btf_.rows();
    std::vector<Eigen::MatrixXd> stored(static_cast<std::size_t>(nc));  // per channel: rows × count
    for (index_t c = 0; c < nc; ++c) {
      const auto& p = btf_.channel(c);
      stored[size_t(c)] = p.eigen_abrdfs().template cast<double>() *
                          p.eigen_textures().middleRows(first, count).template cast<double>().transpose();
    }
    for (index_t t = 0; t < count; ++t)
      for (index_t r = 0; r < nr; ++r) {
        if (btf_.colour().model == colour_model::rgb) {
          for (index_t c = 0; c < nc; ++c) out(c + nc * r, t) = stored[size_t(c)](r, t);
        } else {
          const auto rgb = decode_colour(btf_.colour(), {stored[0](r, t), stored[1](r, t), stored[2](r, t)});
          for (index_t c = 0; c < 3; ++c) out(c + 3 * r, t) = rgb[size_t(c)];
        }
      }
  }

 private:
  const dfmf_btf<Real>& btf_;
};

/// \brief A ColumnSource of a `tsvd_btf`'s linear values, texel block by texel block: U · (VΣ rows)ᵀ, decoded
/// as exp(v) − 1e-5 when the FMF12 dynamic-range flag is set.
template <class Real>
class tsvd_linear_source {
 public:
  explicit tsvd_linear_source(const tsvd_btf<Real>& btf) : btf_(btf) {}
  index_t rows() const noexcept { return btf_.rows(); }
  index_t cols() const noexcept { return btf_.texels(); }
  void read_columns(index_t first, index_t count, Eigen::Ref<Eigen::MatrixXd> out) const {
    out.noalias() = btf_.eigen_abrdfs().template cast<double>() *
                    btf_.eigen_textures().middleRows(first, count).template cast<double>().transpose();
    if (btf_.metadata().dynamic_range_log) out = out.unaryExpr([](double v) { return detail::exp_minus_eps(v); });
  }

 private:
  const tsvd_btf<Real>& btf_;
};

/// How `to_dfmf` and `to_tsvd` convert.
struct dfmf_conversion_params {
  colour_transform colour;         ///< target colour model of `to_dfmf` (rgb or ylog_u_over_y)
  index_t components = 0;          ///< K of the result per channel; 0 = keep the input's K
  compression_params compression;  ///< the re-compression's knobs (its `components` is ignored)
};

namespace detail {

/// The SVD of the rank-K product A Bᵀ (A: m × K, B: n × K) from thin QRs of A and B and the SVD of the
/// K × K core, truncated to k and to numerically non-zero σ (σ_i > 1e-12 σ_0, at least one kept): exact up
/// to rounding, no m × n matrix formed. B's rows may be split across processes (`split`, a SplitPolicy of
/// `randomized_svd`: its QR is then a TSQR), and V has this process's rows.
template <class Split = whole_matrix>
svd_factors svd_of_product(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b, index_t k, const Split& split = {}) {
  const index_t ka = std::min(a.rows(), a.cols());
  Eigen::HouseholderQR<Eigen::MatrixXd> qa(a);
  const Eigen::MatrixXd ra = qa.matrixQR().topRows(ka).template triangularView<Eigen::Upper>();
  Eigen::MatrixXd qb, rb;  // qb: B's rows of Q (n × kb), or empty for the Householder form below
  std::optional<Eigen::HouseholderQR<Eigen::MatrixXd>> whole;
  if constexpr (std::is_same_v<Split, whole_matrix>) {
    whole.emplace(b);  // kept in Householder form: exactly the one-process arithmetic
    rb = whole->matrixQR().topRows(std::min(b.rows(), b.cols())).template triangularView<Eigen::Upper>();
  } else {
    split.tall_qr(b, qb, &rb);
  }
  const index_t kb = rb.rows();
  Eigen::JacobiSVD<Eigen::MatrixXd> core(ra * rb.transpose(), Eigen::ComputeFullU | Eigen::ComputeFullV);
  index_t keep = std::min({k, ka, kb});
  const auto& s = core.singularValues();
  while (keep > 1 && !(s(keep - 1) > 1e-12 * s(0))) --keep;
  svd_factors f;
  f.u = qa.householderQ() * (Eigen::MatrixXd::Identity(a.rows(), ka) * core.matrixU().leftCols(keep));
  if (whole) f.v = whole->householderQ() * (Eigen::MatrixXd::Identity(b.rows(), kb) * core.matrixV().leftCols(keep));
  else f.v = qb * core.matrixV().leftCols(keep);
  f.sigma = s.head(keep);
  normalise_signs(f);
  return f;
}

/// Channel c of the model-space values of a linear ColumnSource with nC = 3 (rows c + 3·r).
template <class Source>
class encoded_channel_source {
 public:
  encoded_channel_source(const Source& src, colour_transform t, index_t c) : src_(src), t_(t), c_(c) {}
  index_t rows() const noexcept { return src_.rows() / 3; }
  index_t cols() const noexcept { return src_.cols(); }
  void read_columns(index_t first, index_t count, Eigen::Ref<Eigen::MatrixXd> out) const {
    Eigen::MatrixXd lin(src_.rows(), count);
    src_.read_columns(first, count, lin);
    for (index_t t = 0; t < count; ++t)
      for (index_t r = 0; r < rows(); ++r)
        out(r, t) = encode_colour(t_, {lin(3 * r, t), lin(3 * r + 1, t), lin(3 * r + 2, t)})[size_t(c_)];
  }

 private:
  const Source& src_;
  colour_transform t_;
  index_t c_;
};

}  // namespace detail

/// \brief A `tsvd_btf` as DFMF.
///
/// - colour rgb, no FMF12 dynamic-range flag: **exact** (up to rounding). Each channel's rows of U with VΣ
///   form a rank-K product, refactored by `svd_of_product` into an orthonormal per-channel SVD; with
///   `components` = k < K the result is the best rank-k approximation of that product (Eckart–Young).
/// - otherwise (ylog_u_over_y, or a log-encoded input): a **re-compression**: the linear values are
///   streamed, encoded and compressed per channel with `randomized_svd` to K components (the input's K
///   unless `components` says otherwise), 2 + 2q passes per channel.
/// \throws btfx::error errc::invalid_argument for a colour model btfx does not write or nC ≠ 3 with a
///         non-RGB model.
///
/// `split` (a SplitPolicy of `randomized_svd`) says which texels `btf` holds of the whole BTF: with
/// `mpi::column_split` each rank converts its share of the texels, U and Σ the same on every rank.
template <class Real, class Split = whole_matrix>
dfmf_btf<Real> to_dfmf(const tsvd_btf<Real>& btf, const dfmf_conversion_params& p = {}, const Split& split = {}) {
  if (!is_writable(p.colour.model))
    detail::fail(errc::invalid_argument, "to_dfmf: colour model ", to_string(p.colour.model),
                 " is not written by btfx (rgb or ylog_u_over_y)");
  if (p.colour.model != colour_model::rgb && btf.channels() != 3)
    detail::fail(errc::invalid_argument, "to_dfmf: colour model ", to_string(p.colour.model),
                 " needs 3 channels, the BTF has ", btf.channels());
  const index_t nc = btf.channels(), k = p.components > 0 ? p.components : btf.components();
  const index_t nr = btf.sampling().light_count() * btf.sampling().view_count();
  btf_metadata plane_meta;
  plane_meta.channel_names = {"C"};
  std::vector<tsvd_btf<Real>> planes;
  if (p.colour.model == colour_model::rgb && !btf.metadata().dynamic_range_log) {
    const Eigen::MatrixXd w = btf.eigen_textures().template cast<double>();
    for (index_t c = 0; c < nc; ++c) {
      Eigen::MatrixXd uc(nr, btf.components());
      for (index_t r = 0; r < nr; ++r) uc.row(r) = btf.eigen_abrdfs().row(c + nc * r).template cast<double>();
      planes.push_back(make_tsvd_btf<Real>(detail::svd_of_product(uc, w, k, split), btf.sampling(), btf.width(),
                                           btf.height(), 1, plane_meta));
    }
  } else {
    const tsvd_linear_source<Real> lin(btf);
    compression_params cp = p.compression;
    cp.components = k;
    for (index_t c = 0; c < nc; ++c) {
      const detail::encoded_channel_source<tsvd_linear_source<Real>> src(lin, p.colour, c);
      planes.push_back(make_tsvd_btf<Real>(randomized_svd::compress(src, cp, split), btf.sampling(), btf.width(),
                                           btf.height(), 1, plane_meta));
    }
  }
  btf_metadata meta = btf.metadata();
  meta.dynamic_range_log = false;  // the values are linear now (DFMF has no dynamic-range flag)
  meta.height_map.clear();
  meta.height_map_width = meta.height_map_height = 0;
  return dfmf_btf<Real>(std::move(planes), p.colour, std::move(meta));
}

/// \brief A DFMF BTF as `tsvd_btf` (linear values, row c + nC·(l + nL·v)).
///
/// - colour rgb with `components` = 0: **exact**: the channels' factors side by side, K = Σ_c K_c, U block
///   diagonal over channels (orthonormal columns), VΣ the channels' SxV next to each other. Components are
///   ordered by channel, not by σ, so `truncate` on the result is not a best approximation.
/// - otherwise: a **re-compression**: the decoded linear values are streamed and compressed with
///   `randomized_svd` to `components` (default max_c K_c).
/// `split` as for `to_dfmf`.
template <class Real, class Split = whole_matrix>
tsvd_btf<Real> to_tsvd(const dfmf_btf<Real>& btf, const dfmf_conversion_params& p = {}, const Split& split = {}) {
  const index_t nc = btf.channels(), nr = btf.rows();
  btf_metadata meta = btf.metadata();
  if (meta.channel_names.size() != size_t(nc)) meta.channel_names = {};
  if (btf.colour().model == colour_model::rgb && p.components == 0) {
    index_t k = 0;
    for (index_t c = 0; c < nc; ++c) k += btf.components(c);
    typename tsvd_btf<Real>::matrix u = tsvd_btf<Real>::matrix::Zero(nc * nr, k), vs(btf.texels(), k);
    typename tsvd_btf<Real>::vector sigma(k);
    index_t at = 0;
    for (index_t c = 0; c < nc; ++c) {
      const auto& pl = btf.channel(c);
      const index_t kc = pl.components();
      for (index_t r = 0; r < nr; ++r) u.row(c + nc * r).segment(at, kc) = pl.eigen_abrdfs().row(r);
      vs.middleCols(at, kc) = pl.eigen_textures();
      sigma.segment(at, kc) = pl.sigma();
      at += kc;
    }
    return tsvd_btf<Real>(std::move(u), std::move(sigma), std::move(vs), btf.sampling(), btf.width(), btf.height(), nc,
                          std::move(meta));
  }
  compression_params cp = p.compression;
  cp.components = p.components > 0 ? p.components : btf.max_components();
  const dfmf_column_source<Real> src(btf);
  return make_tsvd_btf<Real>(randomized_svd::compress(src, cp, split), btf.sampling(), btf.width(), btf.height(), nc,
                             std::move(meta));
}

BTFX_END_NAMESPACE
