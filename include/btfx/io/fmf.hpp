#pragma once
/// \file
/// \brief Bonn FMF files (`!FMF12FCER`, `!FMF06FCR`, `!FMF06FC`): read and write a `tsvd_btf` (FORMATS.md).
///
/// Layout, all little-endian: signature; meta data block (meta size, version, 3 × char[80], ppmm, rgb_scale,
/// cosine flag, XML, channel names); angular sampling (per view θ_v, φ_v and the whole light list again);
/// width, height; rotations (signatures ending in R); `!FMF12FCER` only: header version, dynamic-range flag,
/// f16 height map; then K, scalar size, K again, rows, cols, S[K], U[rows × K], SxV[cols × K], row-major.
///
/// Conventions fixed here:
/// - **meta size** counts the bytes from the meta-size field through the channel names, itself included.
///   Both reference readers check exactly that span (`btf.hh` right after the channel names,
///   btflib's `read_meta_data.m` at the end of the meta data); the angular sampling, size and rotations are
///   not part of it.
/// - **y**: texel x + width·y with y = 0 the top image row, in file order (no flip), as btflib reads it.
///   The C++ reader `btf.hh` flips y on load (its row y is file row height−1−y).
/// - K: the file states K twice; the smaller one is both the count and the row stride of U and SxV (as
///   `btf.hh` reads it); the exact file-length check rejects a file where that does not fit.
/// - The reference readers take the longest matching signature, so `!FMF06FC` followed by a meta size
///   whose low byte is 'R' (0x52) reads as `!FMF06FCR`; the writer refuses to produce such a file.
///
/// Reading is strict: every layout problem throws `btfx::error` (errc::format) naming the field and its
/// byte offset; non-finite values throw errc::invalid_input. Counts are checked against the bytes that
/// remain before anything is allocated. Files are memory-mapped (POSIX), never read whole into memory.

#include <btfx/btf/tsvd_btf.hpp>
#include <btfx/io/detail/bonn_header.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <limits>
#include <string>
#include <vector>

BTFX_BEGIN_NAMESPACE

/// \brief The FMF signatures btfx reads and writes.
enum class fmf_signature {
  fmf12fcer,  ///< `!FMF12FCER`: rotations + FMF12 block (dynamic-range flag, height map)
  fmf06fc,    ///< `!FMF06FC`: no rotations
  fmf06fcr    ///< `!FMF06FCR`: rotations
};

/// \brief The ASCII signature of `s` as it appears at the start of the file (no terminator).
inline const char* to_string(fmf_signature s) {
  switch (s) {
    case fmf_signature::fmf12fcer: return "!FMF12FCER";
    case fmf_signature::fmf06fc: return "!FMF06FC";
    case fmf_signature::fmf06fcr: return "!FMF06FCR";
  }
  detail::fail(errc::invalid_argument, "fmf_signature value ", int(s), " is not one of fmf12fcer, fmf06fc, fmf06fcr");
}

/// \brief How `write_fmf` / `encode_fmf` lay out the file.
struct fmf_write_options {
  fmf_signature signature = fmf_signature::fmf12fcer;
  /// 2 = IEEE f16, 4 = f32, 8 = f64. U and SxV must fit the type (else errc::invalid_input); a singular
  /// value beyond the f16 range is stored as +inf, as btflib does (readers ignore S, see `read_fmf`).
  int scalar_size = 4;
  /// Meta data version 1…4; fields a lower version lacks (cosine flag < 2, XML < 3, channel names < 4) are not written.
  std::uint32_t version = 4;
};

/// \brief Knobs for `read_fmf` / `decode_fmf`.
struct fmf_read_options {
  index_t max_components = 0;  ///< 0 = all; otherwise load only the first K components (a quality knob)
  /// Only the SxV rows of these texels (raster order), as a count × 1 BTF: the share one rank of a
  /// distributed job reads (btfx/mpi). U is decoded whole; the other rows are never touched.
  texel_share share;
};

/// \brief Every header field of an FMF file, plus the sizes derived from them (what `btfx info` shows).
struct fmf_info {
  std::string signature;        ///< e.g. "!FMF12FCER"
  std::uint32_t meta_size = 0;  ///< bytes from the meta-size field through the channel names
  std::uint32_t version = 0;    ///< meta data version (1…4)
  /// Strings, ppmm, rgb_scale, cosine flag, XML, channel names, rotations, FMF12 dynamic-range flag and
  /// height map. Fields the file's version lacks read as absent (cosine false, empty XML); without stored
  /// channel names (version ≤ 3) the names are generated ("R","G","B" or "C0"…).
  btf_metadata meta;
  angular_sampling sampling;      ///< views and the (one) light list, radians as stored (f32)
  index_t width = 0, height = 0;  ///< texels
  int header_version = -1;        ///< FMF12 block version (0…2); -1 for signatures without the block
  std::array<std::uint32_t, 2> component_fields{0, 0};  ///< K as stated twice in the file
  int scalar_size = 0;                                  ///< 2, 4 or 8 bytes
  index_t components = 0;                               ///< min of component_fields: what the file holds per row
  index_t channels = 0;                                 ///< rows / (lights · views)
  index_t rows = 0, cols = 0;                           ///< U is rows × components, SxV is cols × components
  std::uint64_t data_offset = 0;                        ///< byte offset of S, the first factor value
  std::uint64_t file_size = 0;                          ///< bytes
};

namespace detail {

// ---------------------------------------------------------------------------------------------------------
// Header I/O (the readers, writers and the common part of the walk are in io/detail/bonn_header.hpp).

/// The field order of an FMF header, from the signature through `cols` (FORMATS.md), for either direction.
/// Also checks the consistency rules both directions share (nV == nL, one light list, rows, cols, K, …).
template <class Io>
void walk_fmf_header(Io& io, fmf_info& h) {
  walk_common_header(io, h, {"!FMF12FCER", "!FMF06FCR", "!FMF06FC"});
  const bool fmf12 = h.signature == "!FMF12FCER";
  btf_metadata& m = h.meta;
  const std::vector<direction>& views = h.sampling.views;
  const std::vector<direction>& lights = h.sampling.lights;

  if (fmf12) {
    const std::uint64_t at_hv = io.offset();
    io.u8("header version", h.header_version);
    if (h.header_version > 2)
      io.reject("header version", at_hv, "FMF12 header version ", h.header_version, " is unknown (0…2 are defined)");
    if (h.header_version >= 1) io.flag("dynamic range flag", m.dynamic_range_log);
    if (h.header_version >= 2) {
      io.u32("height map width", m.height_map_width);
      io.u32("height map height", m.height_map_height);
      const std::uint64_t at = io.offset();
      const std::uint64_t n = std::uint64_t(m.height_map_width) * std::uint64_t(m.height_map_height);  // < 2^64
      io.fits("height map", at, n, 2);
      m.height_map.resize(std::size_t(n));  // the writer has checked the size already (make_fmf_info)
      for (float& x : m.height_map) io.f16("height map", x);
    }
  }

  const std::uint64_t at_k0 = io.offset();
  io.u32("component count", h.component_fields[0]);
  const std::uint64_t at_ss = io.offset();
  io.u8("scalar size", h.scalar_size);
  const std::uint64_t at_k1 = io.offset();
  io.u32("component count (repeated)", h.component_fields[1]);
  const std::uint64_t at_rows = io.offset();
  io.u32("rows", h.rows);
  const std::uint64_t at_cols = io.offset();
  io.u32("cols", h.cols);

  if (h.component_fields[0] == 0) io.reject("component count", at_k0, "K = 0: the file has no components");
  if (h.scalar_size != 2 && h.scalar_size != 4 && h.scalar_size != 8)
    io.reject("scalar size", at_ss, "scalar size ", h.scalar_size, " is not 2 (f16), 4 (f32) or 8 (f64)");
  if (h.component_fields[1] == 0) io.reject("component count (repeated)", at_k1, "K = 0: the file has no components");
  h.components = index_t(std::min(h.component_fields[0], h.component_fields[1]));

  const std::uint64_t directions = std::uint64_t(lights.size()) * std::uint64_t(views.size());  // each < 2^32
  const auto rows = std::uint64_t(h.rows);
  if (h.version > 3) {
    const std::uint64_t expect = sat_mul(m.channel_names.size(), directions);
    if (rows != expect)
      io.reject("rows", at_rows, "rows = ", rows, " but channels·lights·views = ", m.channel_names.size(), "·",
                lights.size(), "·", views.size(), " = ", expect);
    h.channels = index_t(m.channel_names.size());
  } else {
    if (rows == 0 || rows % directions != 0)
      io.reject("rows", at_rows, "rows = ", rows, " is not a positive multiple of lights·views = ", directions);
    h.channels = index_t(rows / directions);
  }
  if (std::uint64_t(h.cols) != std::uint64_t(h.width) * std::uint64_t(h.height))
    io.reject("cols", at_cols, "cols = ", h.cols, " but width·height = ", h.width, "·", h.height, " = ",
              std::uint64_t(h.width) * std::uint64_t(h.height));
}

/// Parses and checks the header of an FMF file held in memory, including that the file length is exactly
/// what the header implies. Touches only the header bytes.
template <class = void>
fmf_info parse_fmf_header(const std::uint8_t* data, std::size_t size, const std::string& name) {
  if (data == nullptr && size != 0) fail(errc::invalid_argument, name, ": null data with size ", size);
  fmf_info h;
  h.meta.cosine_included = false;  // what a version-1 file (no flag) means, as in btflib
  h.meta.channel_names.clear();
  bonn_reader io(data, size, name);
  walk_fmf_header(io, h);
  h.data_offset = io.offset();
  h.file_size = size;

  const auto k = std::uint64_t(h.components), ss = std::uint64_t(h.scalar_size);
  const std::uint64_t s_end = sat_add(h.data_offset, k * ss);
  const std::uint64_t u_end = sat_add(s_end, sat_mul(sat_mul(std::uint64_t(h.rows), k), ss));
  const std::uint64_t v_end = sat_add(u_end, sat_mul(sat_mul(std::uint64_t(h.cols), k), ss));
  const auto truncated = [&](const char* field, std::uint64_t at, std::uint64_t end) {
    io.reject(field, at, "the file ends after ", size, " bytes, but K = ", k, ", rows = ", h.rows, ", cols = ", h.cols,
              " and scalar size ", ss, " put its end at byte ", end, ": truncated file?");
  };
  if (size < s_end) truncated("S", h.data_offset, s_end);
  if (size < u_end) truncated("U", s_end, u_end);
  if (size < v_end) truncated("SxV", u_end, v_end);
  if (size > v_end)
    io.reject("SxV", v_end, size - v_end, " trailing bytes after the end of SxV (K = ", k, ", rows = ", h.rows,
              ", cols = ", h.cols, ", scalar size ", ss, ")");
  // Only now, when the file has proved to hold its rows: a version ≤ 3 header names no channels, and its
  // claimed rows / directions could otherwise make billions of names (found by fuzz_fmf).
  if (h.version <= 3) h.meta.channel_names = default_channel_names(h.channels);
  return h;
}

template <class Real>
tsvd_btf<Real> decode_fmf_view(const std::uint8_t* data, std::size_t size, const fmf_read_options& o,
                               const std::string& name) {
  if (o.max_components < 0)
    fail(errc::invalid_argument, name, ": fmf_read_options::max_components = ", o.max_components,
         " must be ≥ 0 (0 loads all components)");
  const fmf_info h = parse_fmf_header(data, size, name);
  const index_t k = (o.max_components == 0 || o.max_components > h.components) ? h.components : o.max_components;
  const auto [w, ht] = share_size(o.share, h.width, h.height, name);
  switch (h.scalar_size) {
    case 2:
      return decode_factor_block<Real, 2>(data, h.data_offset, h.components, k, h.rows, h.cols, name, o.share)
          .to_btf(h.sampling, w, ht, h.channels, h.meta);
    case 4:
      return decode_factor_block<Real, 4>(data, h.data_offset, h.components, k, h.rows, h.cols, name, o.share)
          .to_btf(h.sampling, w, ht, h.channels, h.meta);
    default:  // the header check allows only 2, 4, 8
      return decode_factor_block<Real, 8>(data, h.data_offset, h.components, k, h.rows, h.cols, name, o.share)
          .to_btf(h.sampling, w, ht, h.channels, h.meta);
  }
}

// ---------------------------------------------------------------------------------------------------------
// Writing: a header built in memory (small), then S, U and SxV streamed through a sink in chunks.

/// The header fields for writing `btf` with `o`; refuses what the chosen signature cannot hold.
template <class Real>
fmf_info make_fmf_info(const tsvd_btf<Real>& btf, const fmf_write_options& o, const std::string& name) {
  fmf_info h;
  h.signature = to_string(o.signature);
  if (o.scalar_size != 2 && o.scalar_size != 4 && o.scalar_size != 8)
    fail(errc::invalid_argument, name, ": fmf_write_options::scalar_size = ", o.scalar_size,
         " must be 2 (f16), 4 (f32) or 8 (f64)");
  h.version = o.version;
  h.meta = btf.metadata();
  if (h.meta.channel_names.size() != std::size_t(btf.channels()))
    h.meta.channel_names = default_channel_names(btf.channels());
  if (o.signature == fmf_signature::fmf12fcer) {
    h.header_version = 2;
    if (h.meta.height_map_width < 0 || h.meta.height_map_height < 0 ||
        h.meta.height_map.size() != std::size_t(h.meta.height_map_width * h.meta.height_map_height))
      fail(errc::invalid_argument, name, ": the metadata height map has ", h.meta.height_map.size(),
           " values but height_map_width·height_map_height = ", h.meta.height_map_width, "·", h.meta.height_map_height);
  } else if (h.meta.dynamic_range_log || !h.meta.height_map.empty() || h.meta.height_map_width != 0 ||
             h.meta.height_map_height != 0) {
    fail(errc::invalid_argument, name,
         ": only !FMF12FCER stores the dynamic-range flag and the height map; write with ",
         "fmf_signature::fmf12fcer or clear them in the metadata");
  }
  if (o.signature == fmf_signature::fmf06fc && !h.meta.rotations.empty())
    fail(errc::invalid_argument, name, ": !FMF06FC has no rotations block but the metadata holds ",
         h.meta.rotations.size(), " rotations; write with fmf06fcr or fmf12fcer, or clear them");
  h.sampling = btf.sampling();
  h.width = btf.width();
  h.height = btf.height();
  h.scalar_size = o.scalar_size;
  h.components = btf.components();
  if (btf.components() > index_t(0xffffffff))
    fail(errc::invalid_argument, name, ": ", btf.components(), " components do not fit the file's u32 K");
  h.component_fields = {std::uint32_t(btf.components()), std::uint32_t(btf.components())};
  h.rows = btf.rows();
  h.cols = btf.texels();
  h.channels = btf.channels();
  return h;
}

/// The complete header bytes for the fields `h` (validated; meta size filled in). The progressive writer
/// (io/progressive_btf.hpp) passes the fields of a BTF whose eigen-texture rows are not in memory.
template <class = void>
std::vector<std::uint8_t> encode_fmf_header(fmf_info h, const fmf_write_options& o, const std::string& name) {
  bonn_writer io(name);
  walk_fmf_header(io, h);
  if (o.signature == fmf_signature::fmf06fc && (h.meta_size & 0xffu) == std::uint32_t('R'))
    fail(errc::invalid_argument, name, ": cannot write field 'meta size': its value ", h.meta_size,
         " has low byte 'R' (0x52), so readers would take the signature for !FMF06FCR; write with fmf06fcr, ",
         "or change the XML length by a byte");
  return std::move(io.bytes());
}

/// The complete header bytes for `btf`.
template <class Real>
std::vector<std::uint8_t> encode_fmf_header(const tsvd_btf<Real>& btf, const fmf_write_options& o,
                                            const std::string& name) {
  return encode_fmf_header(make_fmf_info(btf, o, name), o, name);
}

}  // namespace detail

/// \brief Encodes `btf` as an FMF file in memory (the same bytes `write_fmf` writes).
/// \tparam Real scalar of the BTF (float or double)
/// \throws btfx::error errc::invalid_argument for what the file cannot hold (nV ≠ nL, strings over 79 bytes,
///         rotations/FMF12 fields the signature lacks, …), errc::invalid_input for non-finite or out-of-range values.
template <class Real = float>
std::vector<std::uint8_t> encode_fmf(const tsvd_btf<Real>& btf, const fmf_write_options& o = {}) {
  const std::string name = "<memory>";
  std::vector<std::uint8_t> out = detail::encode_fmf_header(btf, o, name);
  const auto body =
      std::uint64_t(btf.components()) * std::uint64_t(1 + btf.rows() + btf.texels()) * std::uint64_t(o.scalar_size);
  out.reserve(out.size() + std::size_t(body));
  detail::vector_sink sink{out};
  detail::write_factor_block(sink, btf, o.scalar_size, name);
  return out;
}

/// \brief Writes `btf` to `path` as an FMF file, via a temporary renamed on success: a failure never leaves a
/// half-written file and never touches an existing one.
/// \throws btfx::error as `encode_fmf`, and errc::io when the file cannot be written.
template <class Real = float>
void write_fmf(const tsvd_btf<Real>& btf, const std::string& path, const fmf_write_options& o = {}) {
  const std::vector<std::uint8_t> header = detail::encode_fmf_header(btf, o, path);  // validate before creating files
  atomic_file file(path);
  file.write(header.data(), header.size());
  detail::atomic_file_sink sink{file};
  detail::write_factor_block(sink, btf, o.scalar_size, path);
  file.commit();
}

/// \brief Decodes an FMF file held in memory.
/// \param name used in error messages (e.g. the file name)
/// \throws btfx::error errc::format for layout problems (field and byte offset in the message),
///         errc::invalid_input for non-finite factor values (or f64 values beyond float for Real = float).
/// With `max_components` = k only the first k columns of U and SxV are decoded (the file length is still
/// checked in full); the remaining columns are not inspected. S is informational: when it is not finite
/// (btflib stores f16 overflow as inf), Σ is taken as the column norms of SxV.
template <class Real = float>
tsvd_btf<Real> decode_fmf(const std::uint8_t* data, std::size_t size, const fmf_read_options& o = {},
                          const std::string& name = "<memory>") {
  return detail::decode_fmf_view<Real>(data, size, o, name);
}

/// \brief Reads an FMF file (memory-mapped; only the requested components are decoded). See `decode_fmf`.
template <class Real = float>
tsvd_btf<Real> read_fmf(const std::string& path, const fmf_read_options& o = {}) {
  const mapped_file file(path);
  return detail::decode_fmf_view<Real>(file.data(), file.size(), o, path);
}

/// \brief The header of an FMF file held in memory, checked as `decode_fmf` checks it (including the file
/// length), without decoding the factors.
template <class = void>
fmf_info decode_fmf_info(const std::uint8_t* data, std::size_t size, const std::string& name = "<memory>") {
  return detail::parse_fmf_header(data, size, name);
}

/// \brief The header of an FMF file (for `btfx info`); reads only the header bytes of the mapped file.
template <class = void>
fmf_info read_fmf_info(const std::string& path) {
  const mapped_file file(path);
  return detail::parse_fmf_header(file.data(), file.size(), path);
}

BTFX_END_NAMESPACE
