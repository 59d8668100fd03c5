#pragma once
/// \file
/// \brief `btf_file`: a Bonn .btf file of either layout, FMF (`tsvd_btf`) or DFMF (`dfmf_btf`), read by its
/// signature, written in either layout (converting when needed), and the per-channel eigen-texture rows that
/// the extrapolation copies (Sec. 3.3), so a program handles both layouts without asking which it holds.

#include <btfx/btf/dfmf_btf.hpp>
#include <btfx/btf/topview.hpp>
#include <btfx/io/dfmf.hpp>
#include <btfx/io/fmf.hpp>
#include <btfx/io/progressive_btf.hpp>

#include <array>
#include <optional>
#include <string>
#include <utility>
#include <vector>

BTFX_BEGIN_NAMESPACE

/// The two Bonn layouts (docs/formats.md).
enum class btf_kind {
  fmf,  ///< one TSVD of all channels (`tsvd_btf`)
  dfmf  ///< one TSVD per channel of a colour model (`dfmf_btf`)
};

inline const char* to_string(btf_kind k) noexcept { return k == btf_kind::fmf ? "fmf" : "dfmf"; }

/// "fmf" or "dfmf"; `what` names the setting in the message (e.g. "--format").
inline btf_kind parse_btf_kind(const std::string& name, const std::string& what = "format") {
  for (btf_kind k : {btf_kind::fmf, btf_kind::dfmf})
    if (name == to_string(k)) return k;
  detail::fail(errc::invalid_argument, what, " must be fmf or dfmf, got '", name, "'");
}

/// How `btf_file::write` writes. Unset fields keep the file's own layout and colour model.
struct btf_write_options {
  std::optional<btf_kind> format;      ///< the layout to write
  int scalar_size = 4;                 ///< 2, 4 or 8 bytes (f16, f32, f64)
  std::optional<colour_model> colour;  ///< DFMF output: the colour model (a change re-compresses)
  index_t components = 0;              ///< keep at most this many components per channel; 0 = all
};

/// \brief A .btf file as read or as extrapolated: an FMF or a DFMF BTF, and the path it was read from.
class btf_file {
 public:
  using matrix = tsvd_btf<float>::matrix;

  btf_file() = default;
  explicit btf_file(tsvd_btf<float> b, std::string path = {})
      : kind_(btf_kind::fmf), fmf_(std::move(b)), path_(std::move(path)) {}
  explicit btf_file(dfmf_btf<float> b, std::string path = {})
      : kind_(btf_kind::dfmf), dfmf_(std::move(b)), path_(std::move(path)) {}

  /// The layout of the file at `path` by its signature, or none for anything else.
  /// \throws btfx::error errc::io when it cannot be opened
  template <class = void>
  static std::optional<btf_kind> kind_of(const std::string& path) {
    const std::string s = bonn_file_kind(path);
    if (s.empty()) return std::nullopt;
    return parse_btf_kind(s);
  }
  /// Reads FMF or DFMF by the file's signature, at most `max_components` per channel (0 = all); anything else
  /// fails with the FMF reader's message naming what it found. With a `share`, only the eigen-texture rows of
  /// those texels, as a count × 1 BTF (one rank's share of a distributed job, btfx/mpi).
  template <class = void>
  static btf_file read(const std::string& path, index_t max_components = 0, texel_share share = {}) {
    if (kind_of(path) == btf_kind::dfmf) {
      dfmf_read_options o;
      o.max_components = max_components, o.share = share;
      return btf_file(read_dfmf<float>(path, o), path);
    }
    fmf_read_options o;
    o.max_components = max_components, o.share = share;
    return btf_file(read_fmf<float>(path, o), path);
  }

  btf_kind kind() const noexcept { return kind_; }
  /// The path it was read from; empty when made in memory.
  const std::string& path() const noexcept { return path_; }
  /// The FMF BTF. \throws btfx::error errc::invalid_argument when it holds a DFMF
  const tsvd_btf<float>& fmf() const {
    if (kind_ != btf_kind::fmf) detail::fail(errc::invalid_argument, name(), " is a DFMF file, not an FMF (TSVD) file");
    return fmf_;
  }
  /// The DFMF BTF. \throws btfx::error errc::invalid_argument when it holds an FMF
  const dfmf_btf<float>& dfmf() const {
    if (kind_ != btf_kind::dfmf) detail::fail(errc::invalid_argument, name(), " is an FMF file, not a DFMF file");
    return dfmf_;
  }

  index_t width() const noexcept { return kind_ == btf_kind::fmf ? fmf_.width() : dfmf_.width(); }
  index_t height() const noexcept { return kind_ == btf_kind::fmf ? fmf_.height() : dfmf_.height(); }
  /// (channel, light, view) rows of the measurement matrix the file stands for (`tsvd_btf::rows()`).
  index_t rows() const noexcept { return kind_ == btf_kind::fmf ? fmf_.rows() : dfmf_.channels() * dfmf_.rows(); }
  const btf_metadata& metadata() const noexcept { return kind_ == btf_kind::fmf ? fmf_.metadata() : dfmf_.metadata(); }
  const angular_sampling& sampling() const noexcept {
    return kind_ == btf_kind::fmf ? fmf_.sampling() : dfmf_.sampling();
  }
  /// RGB for FMF; the DFMF's colour model.
  colour_model colour() const noexcept { return kind_ == btf_kind::fmf ? colour_model::rgb : dfmf_.colour().model; }

  /// Eigen-texture blocks: 1 for FMF, one per channel for DFMF (the blocks of `btf_file_layout`).
  index_t blocks() const noexcept { return kind_ == btf_kind::fmf ? 1 : dfmf_.channels(); }
  /// VΣ of block `b`: one row per texel.
  const matrix& eigen_textures(index_t b) const noexcept {
    return kind_ == btf_kind::fmf ? fmf_.eigen_textures() : dfmf_.channel(b).eigen_textures();
  }
  /// The same U, Σ, sampling and metadata with `rows` (one matrix per block) as VΣ of a `width` × `height` BTF.
  template <class = void>
  btf_file with_eigen_textures(std::vector<matrix> rows, index_t width, index_t height) const {
    if (index_t(rows.size()) != blocks())
      detail::fail(errc::invalid_argument, name(), ": ", rows.size(), " eigen-texture blocks for ", blocks());
    if (kind_ == btf_kind::fmf) return btf_file(fmf_.with_eigen_textures(std::move(rows[0]), width, height));
    return btf_file(dfmf_.with_eigen_textures(std::move(rows), width, height));
  }

  /// The four topview images for `sel` (Sec. 3.2.2), decoded from either layout.
  template <class = void>
  std::array<image<float>, 4> topview_images(const topview_selection& sel) const {
    return kind_ == btf_kind::fmf ? btfx::topview_images(fmf_, sel) : btfx::topview_images(dfmf_, sel);
  }
  /// The TSVD form: the FMF itself, or the DFMF converted (exact for RGB, a re-compression otherwise).
  template <class = void>
  tsvd_btf<float> to_tsvd() const {
    return kind_ == btf_kind::fmf ? fmf_ : btfx::to_tsvd(dfmf_);
  }

  /// Where the parts of this file's layout with a `width` × `height` VΣ lie (`progressive_btf_writer`).
  template <class = void>
  btf_file_layout layout(index_t width, index_t height, int scalar_size, const std::string& output) const {
    if (kind_ == btf_kind::fmf) {
      fmf_write_options o;
      o.scalar_size = scalar_size;
      return fmf_layout(fmf_, width, height, o, output);
    }
    dfmf_write_options o;
    o.scalar_size = scalar_size;
    return dfmf_layout(dfmf_, width, height, o, output);
  }

  /// Whether `write` with `o` writes this BTF as it is (same layout and colour model, all components).
  bool written_as_is(const btf_write_options& o) const noexcept {
    return o.format.value_or(kind_) == kind_ && o.components <= 0 &&
           (kind_ == btf_kind::fmf || o.colour.value_or(colour()) == colour());
  }

  /// \brief This BTF in the layout, colour model and components of `o` (its scalar size is the writer's):
  /// truncated where only components go, converted otherwise (`to_dfmf` / `to_tsvd`: exact for RGB, a
  /// re-compression otherwise; docs/formats.md). `split` (a SplitPolicy of `randomized_svd`) says which texels
  /// this BTF holds of the whole: with `mpi::column_split` each rank converts its share, with the same U and Σ.
  template <class Split = whole_matrix>
  btf_file converted(const btf_write_options& o, const Split& split = {}) const {
    const index_t k = o.components;
    if (o.format.value_or(kind_) == btf_kind::fmf) {
      if (kind_ == btf_kind::fmf) {
        tsvd_btf<float> t = fmf_;
        if (k > 0) t.truncate(k);
        return btf_file(std::move(t));
      }
      dfmf_conversion_params p;
      p.components = k;
      return btf_file(btfx::to_tsvd(dfmf_, p, split));
    }
    const colour_model colour = o.colour.value_or(this->colour());
    if (kind_ == btf_kind::dfmf && colour == dfmf_.colour().model) {
      dfmf_btf<float> d = dfmf_;
      if (k > 0) d.truncate(k);
      return btf_file(std::move(d));
    }
    dfmf_conversion_params p;
    p.colour.model = colour;
    p.components = k;
    if (kind_ == btf_kind::fmf) return btf_file(btfx::to_dfmf(fmf_, p, split));
    return btf_file(btfx::to_dfmf(btfx::to_tsvd(dfmf_, {}, split), p, split));
  }

  /// \brief Writes the file at `path` (atomically) in `o.format`, converting when it is held in the other layout
  /// or another colour model, or truncating to `o.components` (`converted`).
  template <class = void>
  void write(const std::string& path, const btf_write_options& o = {}) const {
    if (!written_as_is(o)) {
      btf_write_options as_is;
      as_is.scalar_size = o.scalar_size;
      return converted(o).write(path, as_is);
    }
    if (kind_ == btf_kind::fmf) {
      fmf_write_options w;
      w.scalar_size = o.scalar_size;
      return write_fmf(fmf_, path, w);
    }
    dfmf_write_options w;
    w.scalar_size = o.scalar_size;
    write_dfmf(dfmf_, path, w);
  }

 private:
  std::string name() const { return path_.empty() ? std::string("the BTF") : "'" + path_ + "'"; }

  btf_kind kind_ = btf_kind::fmf;
  tsvd_btf<float> fmf_;
  dfmf_btf<float> dfmf_;
  std::string path_;
};

BTFX_END_NAMESPACE
