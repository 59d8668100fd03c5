#pragma once
/// \file
/// \brief Writing an extrapolated BTF tile by tile: `progressive_btf_writer` (the complete FMF or DFMF file,
/// bounded memory), `btf_part_writer` (the tiles of one process of a split job) and `merge_btf_parts`.
///
/// In both Bonn layouts (io/fmf.hpp, io/dfmf.hpp) the eigen-texture rows VΣ come last in their block, texel by
/// texel in raster order: FMF is header | S | U | SxV, DFMF is header | per channel (channel header | S_c | U_c |
/// SxV_c). The extrapolation copies the sample's U and Σ, so everything but the SxV blocks (the *frame*) is
/// known before the first tile; a tile's rows go to texel offsets in each SxV block. The bytes are exactly
/// what `write_fmf` / `write_dfmf` write for the same BTF.
///
/// A part file (`!BTFXPART1`) holds the frame, a job description, "part I of N" and the tiles of one
/// process, compact (no holes); `merge_btf_parts` checks that the parts belong together and cover every
/// texel once, and writes the complete file.

#include <btfx/btf/dfmf_btf.hpp>
#include <btfx/core/atomic_file.hpp>
#include <btfx/core/finite.hpp>
#include <btfx/io/dfmf.hpp>
#include <btfx/io/fmf.hpp>

#include <algorithm>
#include <cstdint>
#include <cstring>
#include <memory>
#include <string>
#include <type_traits>
#include <vector>

BTFX_BEGIN_NAMESPACE

/// \brief Where the parts of a Bonn file of a given output size lie: the frame (every byte but the
/// eigen-texture rows) and, per SxV block (FMF: 1, DFMF: one per channel), its offset and row size.
struct btf_file_layout {
  struct segment {
    std::uint64_t offset = 0;
    std::vector<std::uint8_t> bytes;
  };
  struct block {
    std::uint64_t offset = 0;     ///< byte of texel 0's row
    std::uint64_t row_bytes = 0;  ///< K_c · scalar size
  };
  index_t width = 0, height = 0;  ///< the output in texels
  int scalar_size = 4;
  std::uint64_t file_size = 0;
  std::vector<segment> frame;
  std::vector<block> blocks;
};

namespace detail {
inline void add_block(btf_file_layout& l, std::vector<std::uint8_t> frame, index_t k) {
  const std::uint64_t at = l.file_size;
  l.file_size += frame.size();
  l.frame.push_back({at, std::move(frame)});
  l.blocks.push_back({l.file_size, std::uint64_t(k) * std::uint64_t(l.scalar_size)});
  l.file_size += std::uint64_t(l.width) * std::uint64_t(l.height) * l.blocks.back().row_bytes;
}
/// S and U of `plane` as file scalars (its VΣ left out).
template <class Real>
std::vector<std::uint8_t> encode_s_and_u(const tsvd_btf<Real>& plane, int size, const std::string& name) {
  std::vector<std::uint8_t> out;
  vector_sink sink{out};
  const tsvd_btf<Real> frame_only =
      plane.with_eigen_textures(typename tsvd_btf<Real>::matrix(0, plane.components()), 0, 0);
  write_factor_block(sink, frame_only, size, name);
  return out;
}
/// A layout with no blocks yet, for a `w` × `h` output.
inline btf_file_layout empty_layout(index_t w, index_t h, int scalar_size, const std::string& name) {
  if (w < 1 || h < 1) fail(errc::invalid_argument, name, ": the output size ", w, "x", h, " is empty");
  btf_file_layout l;
  l.width = w, l.height = h, l.scalar_size = scalar_size;
  return l;
}
}  // namespace detail

/// \brief The FMF layout of `sample`'s U, Σ, sampling and metadata with a `width` × `height` VΣ (what
/// `write_fmf(sample.with_eigen_textures(VΣ, width, height), path, o)` writes).
template <class Real>
btf_file_layout fmf_layout(const tsvd_btf<Real>& sample, index_t width, index_t height, const fmf_write_options& o,
                           const std::string& name) {
  btf_file_layout l = detail::empty_layout(width, height, o.scalar_size, name);
  fmf_info h = detail::make_fmf_info(sample, o, name);
  h.width = width, h.height = height, h.cols = width * height;
  std::vector<std::uint8_t> frame = detail::encode_fmf_header(h, o, name);
  const std::vector<std::uint8_t> su = detail::encode_s_and_u(sample, o.scalar_size, name);
  frame.insert(frame.end(), su.begin(), su.end());
  detail::add_block(l, std::move(frame), sample.components());
  return l;
}

/// \brief The DFMF layout of `sample`'s channels (U_c, Σ_c, colour model, sampling, metadata) with a
/// `width` × `height` VΣ_c per channel.
template <class Real>
btf_file_layout dfmf_layout(const dfmf_btf<Real>& sample, index_t width, index_t height, const dfmf_write_options& o,
                            const std::string& name) {
  btf_file_layout l = detail::empty_layout(width, height, o.scalar_size, name);
  dfmf_info h = detail::make_dfmf_info(sample, o, name);
  h.width = width, h.height = height;
  for (auto& ch : h.channel_blocks) ch.cols = width * height;
  detail::bonn_writer head(name);
  detail::walk_dfmf_header(head, h);
  std::vector<std::uint8_t> frame = std::move(head.bytes());
  for (index_t c = 0; c < h.channels; ++c) {
    detail::bonn_writer ch(name);
    detail::walk_dfmf_channel(ch, h.channel_blocks[size_t(c)], h, c);
    frame.insert(frame.end(), ch.bytes().begin(), ch.bytes().end());
    const std::vector<std::uint8_t> su = detail::encode_s_and_u(sample.channel(c), o.scalar_size, name);
    frame.insert(frame.end(), su.begin(), su.end());
    detail::add_block(l, std::move(frame), sample.components(c));
    frame.clear();
  }
  return l;
}

namespace detail {
/// Checks that tile (x, y, w, h) of `block` lies in the output; the block's row size.
inline std::uint64_t tile_row_bytes(const btf_file_layout& l, index_t block, index_t x, index_t y, index_t w, index_t h,
                                    const std::string& name) {
  if (block < 0 || block >= index_t(l.blocks.size()))
    fail(errc::invalid_argument, name, ": eigen-texture block ", block, " of ", l.blocks.size());
  if (w < 1 || h < 1 || x < 0 || y < 0 || x > l.width - w || y > l.height - h)
    fail(errc::invalid_argument, name, ": tile at (", x, ", ", y, ") of ", w, "x", h, " is not a part of the ", l.width,
         "x", l.height, " output");
  return l.blocks[size_t(block)].row_bytes;
}
inline void require_row_shape(const btf_file_layout& l, std::uint64_t row_bytes, index_t w, index_t h, index_t rows,
                              index_t cols, const std::string& name) {
  if (rows != w * h || std::uint64_t(cols) * std::uint64_t(l.scalar_size) != row_bytes)
    fail(errc::invalid_argument, name, ": a ", w, "x", h, " tile needs ", w * h, " rows of ",
         row_bytes / std::uint64_t(l.scalar_size), " components, got ", rows, "x", cols);
}
/// True when `M`'s rows are the file's scalars byte for byte: contiguous rows of float (f32) or double
/// (f64) on a little-endian host, the Bonn files' byte order.
template <class M>
constexpr bool rows_are_file_bytes(int scalar_size) {
#if defined(__BYTE_ORDER__) && __BYTE_ORDER__ == __ORDER_LITTLE_ENDIAN__
  using S = typename M::Scalar;
  return bool(M::IsRowMajor) && (M::Flags & Eigen::DirectAccessBit) &&
         ((std::is_same_v<S, float> && scalar_size == 4) || (std::is_same_v<S, double> && scalar_size == 8));
#else
  (void)scalar_size;
  return false;
#endif
}
/// Writes encoded scalars one after another from `p` (into memory sized beforehand).
struct byte_cursor {
  std::uint8_t* p;
  void put(const std::uint8_t* b, std::size_t n) { p = std::copy(b, b + n, p); }
};
/// Rows of a tile as file scalars into `out` (reused: no fresh pages per tile), checked finite and in
/// range as the whole-file writers check them.
template <class Derived>
void encode_tile_rows(const btf_file_layout& l, index_t block, index_t x, index_t y, index_t w, index_t h,
                      const Eigen::MatrixBase<Derived>& rows, const std::string& name, std::vector<std::uint8_t>& out) {
  const std::uint64_t row_bytes = tile_row_bytes(l, block, x, y, w, h, name);
  require_row_shape(l, row_bytes, w, h, rows.rows(), rows.cols(), name);
  out.resize(std::size_t(rows.rows()) * std::size_t(row_bytes));
  byte_cursor cursor{out.data()};
  if constexpr (rows_are_file_bytes<Derived>(4) || rows_are_file_bytes<Derived>(8)) {
    if (rows_are_file_bytes<Derived>(l.scalar_size) && rows.derived().outerStride() == rows.cols() &&
        all_finite(rows)) {
      std::memcpy(out.data(), rows.derived().data(), out.size());
      return;
    }
  }
  encode_rows(cursor, rows.derived(), l.scalar_size, "SxV", name);  // also names a value it cannot write
}

/// \brief The rows of a gather's source as file bytes, each checked (finite, in the scalar's range) and encoded
/// once per block and source matrix: the source's own memory where its rows are the file's scalars (f32 from
/// float, f64 from double), otherwise a copy encoded row by row on first use (f16, or another scalar), so a
/// row copied to a million texels is encoded once. A source is known by its data pointer and size: it must
/// not change while the writer that holds this is in use.
class source_row_bytes {
 public:
  explicit source_row_bytes(std::size_t blocks) : blocks_(blocks) {}
  /// Where row j of `source` lies as file bytes (at `result + j · row_bytes`), for every j of `index`.
  /// \throws btfx::error errc::invalid_input naming the source row that is not finite or does not fit.
  template <class Derived>
  const std::uint8_t* rows(index_t block, const Eigen::MatrixBase<Derived>& source, const std::vector<index_t>& index,
                           int scalar_size, std::uint64_t row_bytes, const std::string& name) {
    static_assert(bool(Derived::Flags & Eigen::DirectAccessBit), "source_row_bytes: a source held in memory");
    bool direct = false;
    if constexpr (rows_are_file_bytes<Derived>(4) || rows_are_file_bytes<Derived>(8))
      direct = rows_are_file_bytes<Derived>(scalar_size) && source.derived().outerStride() == source.cols();
    entry& e = blocks_.at(size_t(block));
    const void* id = source.derived().data();
    if (e.source != id || e.rows != source.rows() || e.cols != source.cols() || e.scalar_size != scalar_size) {
      e = entry{id, source.rows(), source.cols(), scalar_size, std::vector<bool>(size_t(source.rows())), {}};
      if (!direct) e.bytes.resize(std::size_t(source.rows()) * std::size_t(row_bytes));
    }
    for (index_t j : index) {
      if (e.done[size_t(j)]) continue;
      if (direct && !all_finite(source.row(j)))
        fail(errc::invalid_input, name, ": cannot write field 'SxV': source row ", j, " is not finite (NaN or ±inf)");
      if (!direct) {
        byte_cursor cursor{e.bytes.data() + std::size_t(j) * std::size_t(row_bytes)};
        encode_rows(cursor, source.row(j), scalar_size, "SxV", name, j);
      }
      e.done[size_t(j)] = true;
    }
    return direct ? static_cast<const std::uint8_t*>(id) : e.bytes.data();
  }

 private:
  struct entry {
    const void* source = nullptr;
    index_t rows = 0, cols = 0;
    int scalar_size = 0;
    std::vector<bool> done;
    std::vector<std::uint8_t> bytes;  ///< the encoded rows, when the source's are not the file's
  };
  std::vector<entry> blocks_;
};

/// Rows `index[0 …]` of `source` one after another as file scalars into `out` (reused), checked finite.
template <class Derived>
void encode_gathered_rows(const Eigen::MatrixBase<Derived>& source, const std::vector<index_t>& index, int scalar_size,
                          std::uint64_t row_bytes, const std::string& name, std::vector<std::uint8_t>& out) {
  out.resize(index.size() * std::size_t(row_bytes));
  byte_cursor cursor{out.data()};
  for (index_t j : index) encode_rows(cursor, source.row(j), scalar_size, "SxV", name);
}

/// One bit per texel and block: refuses a texel written twice, and says which is missing.
class coverage {
 public:
  coverage(index_t w, index_t h, size_t blocks) : w_(w), h_(h), done_(blocks, std::vector<bool>(size_t(w * h))) {}
  void mark(index_t block, index_t x, index_t y, index_t w, index_t h, const std::string& name) {
    auto& d = done_[size_t(block)];
    for (index_t r = y; r < y + h; ++r)
      for (index_t c = x; c < x + w; ++c) {
        if (d[size_t(c + w_ * r)])
          fail(errc::invalid_argument, name, ": texel (", c, ", ", r, ") of eigen-texture block ", block,
               " is written twice (overlapping tiles)");
        d[size_t(c + w_ * r)] = true;
      }
  }
  void require_complete(const std::string& name, const char* hint) const {
    for (size_t b = 0; b < done_.size(); ++b)
      for (index_t t = 0; t < w_ * h_; ++t)
        if (!done_[b][size_t(t)])
          fail(errc::invalid_input, name, ": texel (", t % w_, ", ", t / w_, ") of eigen-texture block ", b,
               " was never written", hint);
  }

 private:
  index_t w_, h_;
  std::vector<std::vector<bool>> done_;
};

/// The rows of a tile from its encoded bytes to their places in block `b`, one image row at a time.
inline void place_rows(atomic_file& f, const btf_file_layout& l, const btf_file_layout::block& b, index_t x, index_t y,
                       index_t w, index_t h, const std::uint8_t* bytes) {
  const std::size_t line = std::size_t(w) * std::size_t(b.row_bytes);
  for (index_t r = 0; r < h; ++r)
    f.write_at(b.offset + (std::uint64_t(x) + std::uint64_t(l.width) * std::uint64_t(y + r)) * b.row_bytes,
               bytes + std::size_t(r) * line, line);
}
inline void write_frame(atomic_file& f, const btf_file_layout& l) {
  for (const auto& s : l.frame) f.write_at(s.offset, s.bytes.data(), s.bytes.size());
}
}  // namespace detail

/// \brief Writes a complete FMF/DFMF file tile by tile through `atomic_file`: the frame at construction, each
/// tile's eigen-texture rows as they come (any order), the file under its name only at `commit()`, which
/// refuses a file with a texel never written. Memory: the frame plus one tile, and a bit per texel.
class progressive_btf_writer {
 public:
  progressive_btf_writer(btf_file_layout layout, const std::string& path)
      : layout_(std::move(layout)), file_(path), done_(layout_.width, layout_.height, layout_.blocks.size()) {
    detail::write_frame(file_, layout_);
  }
  const btf_file_layout& layout() const noexcept { return layout_; }

  /// \brief The rows of tile (x, y, w, h) of eigen-texture block `block` (0 for FMF, the channel for DFMF):
  /// w·h × K_c, raster order in the tile.
  template <class Derived>
  void write_tile(index_t block, index_t x, index_t y, index_t w, index_t h, const Eigen::MatrixBase<Derived>& rows) {
    detail::encode_tile_rows(layout_, block, x, y, w, h, rows, file_.path(), bytes_);
    done_.mark(block, x, y, w, h, file_.path());
    detail::place_rows(file_, layout_, layout_.blocks[size_t(block)], x, y, w, h, bytes_.data());
  }
  /// \brief Tile (x, y, w, h) of block `block` whose texel j (raster order in the tile) is row `index[j]` of
  /// `source` — the extrapolation's copy of eigen-texture rows (Eq. 6), written without a copy of the tile:
  /// the kernel gathers each image row of the tile from the source rows' file bytes (`source_row_bytes`: the
  /// source itself for f32 from float or f64 from double, else each source row encoded once), so f16 output
  /// costs what f32 does. A source expression without memory of its own is encoded through one reused buffer.
  /// The bytes are those of `write_tile` with the gathered rows. `source` must not change between calls.
  template <class Derived>
  void write_tile_rows(index_t block, index_t x, index_t y, index_t w, index_t h,
                       const Eigen::MatrixBase<Derived>& source, const std::vector<index_t>& index) {
    const std::uint64_t row_bytes = detail::tile_row_bytes(layout_, block, x, y, w, h, file_.path());
    detail::require_row_shape(layout_, row_bytes, w, h, index_t(index.size()), source.cols(), file_.path());
    for (index_t j : index)
      if (j < 0 || j >= source.rows())
        detail::fail(errc::invalid_argument, file_.path(), ": source row ", j, " of ", source.rows());
    if constexpr (bool(Derived::Flags & Eigen::DirectAccessBit)) {
      const std::uint8_t* base = rows_.rows(block, source, index, layout_.scalar_size, row_bytes, file_.path());
      done_.mark(block, x, y, w, h, file_.path());
      gather_.resize(std::size_t(w));
      const auto& b = layout_.blocks[size_t(block)];
      for (index_t r = 0; r < h; ++r) {
        for (index_t c = 0; c < w; ++c)
          gather_[size_t(c)] = {const_cast<std::uint8_t*>(base + std::size_t(index[size_t(c + w * r)]) * row_bytes),
                                std::size_t(row_bytes)};
        file_.write_gather_at(
            b.offset + (std::uint64_t(x) + std::uint64_t(layout_.width) * std::uint64_t(y + r)) * row_bytes,
            gather_.data(), gather_.size());
      }
      return;
    }
    detail::encode_gathered_rows(source, index, layout_.scalar_size, row_bytes, file_.path(), bytes_);
    done_.mark(block, x, y, w, h, file_.path());
    detail::place_rows(file_, layout_, layout_.blocks[size_t(block)], x, y, w, h, bytes_.data());
  }
  /// Renames the finished file onto its name. \throws btfx::error errc::invalid_input when a texel is missing.
  void commit() {
    done_.require_complete(file_.path(), "; nothing was written under that name");
    file_.commit();
  }

 private:
  btf_file_layout layout_;
  atomic_file file_;
  detail::coverage done_;
  std::vector<std::uint8_t> bytes_;  ///< one tile's encoded rows, reused
  std::vector<::iovec> gather_;      ///< one image row of a tile, as pieces of the source
  detail::source_row_bytes rows_{layout_.blocks.size()};
};

namespace detail {
inline constexpr char part_signature[] = "!BTFXPART1";
inline constexpr char part_end[] = "!BTFXPEND";
inline void put_u64(std::vector<std::uint8_t>& v, std::uint64_t x) {
  for (int i = 0; i < 8; ++i) v.push_back(std::uint8_t(x >> (8 * i)));
}
inline void put_bytes(std::vector<std::uint8_t>& v, const void* p, std::size_t n) {
  const auto* b = static_cast<const std::uint8_t*>(p);
  v.insert(v.end(), b, b + n);
}
}  // namespace detail

/// \brief The tiles of one part (`part` of `parts`, 1-based) of a split job, in a compact part file:
/// `!BTFXPART1`, part, parts, the job description, the layout and frame, then one record per tile and block
/// (block, x, y, w, h, rows), then `!BTFXPEND` and the record count. `job` names everything that decides the
/// output (parameters, inputs): `merge_btf_parts` refuses parts whose jobs differ.
class btf_part_writer {
 public:
  btf_part_writer(btf_file_layout layout, const std::string& path, index_t part, index_t parts, const std::string& job)
      : layout_(std::move(layout)), file_(path) {
    if (parts < 1 || part < 1 || part > parts)
      detail::fail(errc::invalid_argument, path, ": part ", part, " of ", parts, ": need 1 ≤ I ≤ N");
    std::vector<std::uint8_t> h;
    detail::put_bytes(h, detail::part_signature, sizeof detail::part_signature - 1);
    detail::put_u64(h, std::uint64_t(part));
    detail::put_u64(h, std::uint64_t(parts));
    detail::put_u64(h, job.size());
    detail::put_bytes(h, job.data(), job.size());
    detail::put_u64(h, std::uint64_t(layout_.width));
    detail::put_u64(h, std::uint64_t(layout_.height));
    detail::put_u64(h, std::uint64_t(layout_.scalar_size));
    detail::put_u64(h, layout_.file_size);
    detail::put_u64(h, layout_.blocks.size());
    for (const auto& b : layout_.blocks) detail::put_u64(h, b.offset), detail::put_u64(h, b.row_bytes);
    detail::put_u64(h, layout_.frame.size());
    for (const auto& s : layout_.frame) {
      detail::put_u64(h, s.offset);
      detail::put_u64(h, s.bytes.size());
      detail::put_bytes(h, s.bytes.data(), s.bytes.size());
    }
    file_.write(h.data(), h.size());
  }
  /// As `progressive_btf_writer::write_tile`.
  template <class Derived>
  void write_tile(index_t block, index_t x, index_t y, index_t w, index_t h, const Eigen::MatrixBase<Derived>& rows) {
    detail::encode_tile_rows(layout_, block, x, y, w, h, rows, file_.path(), bytes_);
    std::vector<std::uint8_t> r;
    for (index_t v : {block, x, y, w, h}) detail::put_u64(r, std::uint64_t(v));
    file_.write(r.data(), r.size());
    file_.write(bytes_.data(), bytes_.size());
    ++records_;
  }
  void commit() {
    std::vector<std::uint8_t> e;
    detail::put_bytes(e, detail::part_end, sizeof detail::part_end - 1);
    detail::put_u64(e, records_);
    file_.write(e.data(), e.size());
    file_.commit();
  }

 private:
  btf_file_layout layout_;
  atomic_file file_;
  std::uint64_t records_ = 0;
  std::vector<std::uint8_t> bytes_;  ///< one tile's encoded rows, reused
};

namespace detail {
/// A part file, mapped and parsed (records point into the mapping).
struct part_file {
  struct record {
    index_t block, x, y, w, h;
    const std::uint8_t* rows;
  };
  explicit part_file(const std::string& file) : path(file), map(std::make_unique<mapped_file>(file)) {
    const std::uint8_t* d = map->data();
    const std::uint64_t n = map->size();
    std::uint64_t at = 0;
    auto bad = [&](const char* what) {
      fail(errc::format, path, ": not a complete btfx part file (", what, " at byte ", at,
           "): write it with btfx extrapolate --tiles I/N, and check it was not truncated");
    };
    auto take = [&](std::uint64_t k) {
      if (n - at < k) bad("truncated");
      const std::uint8_t* p = d + at;
      at += k;
      return p;
    };
    auto u64 = [&] {
      const std::uint8_t* p = take(8);
      std::uint64_t x = 0;
      for (int i = 7; i >= 0; --i) x = (x << 8) | p[i];
      return x;
    };
    const std::size_t sig = sizeof part_signature - 1, end = sizeof part_end - 1;
    if (n < sig || std::memcmp(take(sig), part_signature, sig) != 0) bad("signature !BTFXPART1 missing");
    part = u64(), parts = u64();
    const std::uint64_t job_size = u64();
    const std::uint8_t* j = take(job_size);
    job.assign(reinterpret_cast<const char*>(j), std::size_t(job_size));
    layout.width = index_t(u64()), layout.height = index_t(u64());
    layout.scalar_size = int(u64());
    layout.file_size = u64();
    const std::uint64_t blocks = u64();
    if (blocks > 4096 || layout.width < 1 || layout.height < 1 || layout.width > (index_t(1) << 31) ||
        layout.height > (index_t(1) << 31))
      bad("layout out of range");
    for (std::uint64_t b = 0; b < blocks; ++b) {
      btf_file_layout::block k;
      k.offset = u64(), k.row_bytes = u64();
      layout.blocks.push_back(k);
    }
    const std::uint64_t segments = u64();
    if (segments > 4096) bad("layout out of range");
    for (std::uint64_t s = 0; s < segments; ++s) {
      btf_file_layout::segment seg;
      seg.offset = u64();
      const std::uint64_t len = u64();
      const std::uint8_t* p = take(len);
      seg.bytes.assign(p, p + len);
      layout.frame.push_back(std::move(seg));
    }
    while (n - at != end + 8) {
      record r{};
      r.block = index_t(u64()), r.x = index_t(u64()), r.y = index_t(u64()), r.w = index_t(u64()), r.h = index_t(u64());
      if (r.block < 0 || r.block >= index_t(layout.blocks.size()) || r.w < 1 || r.h < 1 || r.x < 0 || r.y < 0 ||
          r.x > layout.width - r.w || r.y > layout.height - r.h)
        bad("tile record out of range");
      r.rows = take(std::uint64_t(r.w) * std::uint64_t(r.h) * layout.blocks[size_t(r.block)].row_bytes);
      records.push_back(r);
    }
    if (std::memcmp(take(end), part_end, end) != 0 || u64() != records.size()) bad("end marker");
  }
  std::string path;
  std::unique_ptr<mapped_file> map;
  std::uint64_t part = 0, parts = 0;
  std::string job;
  btf_file_layout layout;
  std::vector<record> records;
};
inline bool same_layout(const btf_file_layout& a, const btf_file_layout& b) {
  if (a.width != b.width || a.height != b.height || a.scalar_size != b.scalar_size || a.file_size != b.file_size ||
      a.blocks.size() != b.blocks.size() || a.frame.size() != b.frame.size())
    return false;
  for (size_t i = 0; i < a.blocks.size(); ++i)
    if (a.blocks[i].offset != b.blocks[i].offset || a.blocks[i].row_bytes != b.blocks[i].row_bytes) return false;
  for (size_t i = 0; i < a.frame.size(); ++i)
    if (a.frame[i].offset != b.frame[i].offset || a.frame[i].bytes != b.frame[i].bytes) return false;
  return true;
}
}  // namespace detail

/// \brief Joins the part files of a split job into the complete BTF file at `out` (via `atomic_file`).
/// \throws btfx::error errc::invalid_argument when the parts are not 1…N of one job (a part missing or
/// given twice, different job descriptions, N or layouts), errc::invalid_input when a texel is covered twice or
/// not at all, errc::format for a file that is not a complete part file, errc::invalid_argument when `out` is one
/// of the parts (`require_not_an_input`). Nothing is written then.
inline void merge_btf_parts(const std::vector<std::string>& paths, const std::string& out) {
  if (paths.empty()) detail::fail(errc::invalid_argument, "merge: no part files given");
  require_not_an_input(out, paths);
  std::vector<detail::part_file> parts;
  for (const auto& p : paths) parts.emplace_back(p);
  const detail::part_file& first = parts.front();
  std::vector<std::string> seen(size_t(first.parts));
  for (const auto& p : parts) {
    if (p.parts != first.parts)
      detail::fail(errc::invalid_argument, "merge: '", p.path, "' is a part of ", p.parts, ", '", first.path, "' of ",
                   first.parts, ": they come from different splits");
    if (p.job != first.job)
      detail::fail(errc::invalid_argument, "merge: '", p.path, "' and '", first.path, "' come from different jobs: '",
                   p.job, "' vs '", first.job, "'");
    if (!detail::same_layout(p.layout, first.layout))
      detail::fail(errc::invalid_argument, "merge: '", p.path, "' and '", first.path, "' describe different files");
    if (p.part < 1 || p.part > p.parts)
      detail::fail(errc::format, "merge: '", p.path, "' says it is part ", p.part, " of ", p.parts);
    std::string& s = seen[size_t(p.part - 1)];
    if (!s.empty())
      detail::fail(errc::invalid_argument, "merge: part ", p.part, " of ", p.parts, " given twice: '", s, "' and '",
                   p.path, "'");
    s = p.path;
  }
  for (size_t i = 0; i < seen.size(); ++i)
    if (seen[i].empty())
      detail::fail(errc::invalid_argument, "merge: part ", i + 1, " of ", first.parts,
                   " is missing (btfx extrapolate --tiles ", i + 1, "/", first.parts, ")");
  const btf_file_layout& l = first.layout;
  detail::coverage done(l.width, l.height, l.blocks.size());
  for (const auto& p : parts)
    for (const auto& r : p.records) done.mark(r.block, r.x, r.y, r.w, r.h, "merge: '" + p.path + "'");
  done.require_complete("merge", " by any part");
  atomic_file file(out);
  detail::write_frame(file, l);
  for (const auto& p : parts)
    for (const auto& r : p.records) detail::place_rows(file, l, l.blocks[size_t(r.block)], r.x, r.y, r.w, r.h, r.rows);
  file.commit();
}

BTFX_END_NAMESPACE
