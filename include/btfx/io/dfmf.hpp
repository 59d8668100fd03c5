#pragma once
/// \file
/// \brief Bonn DFMF files (`!DFMF08FCR`, the UBO2014 layout): read and write a `dfmf_btf` (FORMATS.md).
///
/// Layout, all little-endian: the common header of every Bonn file (io/detail/bonn_header.hpp: signature,
/// meta data, angular sampling, width, height, rotations); u32 K_max; i32 colour model; f32[3] colour mean;
/// f32[9] colour matrix (row-major); then per channel: u8 scalar size, u32 K_c, u32 rows = nL·nV,
/// u32 cols = w·h, S[K_c], U[rows × K_c], SxV[cols × K_c] row-major. There is no FMF12 block (no
/// dynamic-range flag, no height map) and K is stated once per channel.
///
/// Conventions, as for FMF (io/fmf.hpp): meta size from its own field through the channel names; texel
/// x + w·y with y = 0 the first row in the file (no flip; `btf.hh` flips); nV == nL. Specific to DFMF:
/// - one scalar size for all channels (`btf.hh` rejects a file that mixes them); K_c ≥ 1 each.
/// - K_max is informational (`btf.hh` overwrites it with each K_c): it is shown, not checked against K_c.
/// - without channel names (meta data version ≤ 3) a file has three channels, as `btf.hh` assumes.
/// - a colour model outside the sheet is rejected; every model of the sheet is read (colour_model.hpp).
///
/// Reading is strict as for FMF: layout problems throw errc::format naming the field, the channel and the
/// byte offset; every count is checked against the bytes that remain before anything is allocated. Files
/// are memory-mapped.

#include <btfx/btf/dfmf_btf.hpp>
#include <btfx/io/detail/bonn_header.hpp>

#include <array>
#include <cstdint>
#include <string>
#include <vector>

BTFX_BEGIN_NAMESPACE

/// \brief How `write_dfmf` / `encode_dfmf` lay out the file.
struct dfmf_write_options {
  int scalar_size = 4;        ///< 2 = IEEE f16, 4 = f32, 8 = f64, for all channels
  std::uint32_t version = 4;  ///< meta data version 1…4; ≤ 3 stores no channel names, so needs 3 channels
};

/// \brief Knobs for `read_dfmf` / `decode_dfmf`.
struct dfmf_read_options {
  index_t max_components = 0;  ///< 0 = all; otherwise at most this many components per channel
  texel_share share;           ///< only the SxV rows of these texels, as a count × 1 BTF (as `fmf_read_options`)
};

/// \brief The header of one channel block.
struct dfmf_channel_info {
  int scalar_size = 0;
  index_t components = 0;           ///< K_c
  index_t rows = 0, cols = 0;       ///< nL·nV and w·h
  std::uint64_t header_offset = 0;  ///< byte offset of the channel's scalar-size field
  std::uint64_t data_offset = 0;    ///< byte offset of its S
};

/// \brief Every header field of a DFMF file, plus the sizes derived from them (what `btfx info` shows).
struct dfmf_info {
  std::string signature;  ///< "!DFMF08FCR"
  std::uint32_t meta_size = 0;
  std::uint32_t version = 0;
  btf_metadata meta;  ///< no FMF12 fields: dynamic_range_log is false, no height map
  angular_sampling sampling;
  index_t width = 0, height = 0;
  std::uint32_t max_components_field = 0;  ///< K_max as stated
  std::int32_t colour_model_field = 0;     ///< as stated
  colour_transform colour;                 ///< model, mean, matrix
  index_t channels = 0;
  int scalar_size = 0;  ///< the one scalar size of all channels
  std::vector<dfmf_channel_info> channel_blocks;
  std::uint64_t file_size = 0;
};

namespace detail {

/// The DFMF header from the signature through the colour matrix, for either direction.
template <class Io>
void walk_dfmf_header(Io& io, dfmf_info& h) {
  walk_common_header(io, h, {"!DFMF08FCR"});
  io.u32("max component count", h.max_components_field);
  const std::uint64_t at_model = io.offset();
  io.i32("colour model", h.colour_model_field);
  if (!is_colour_model(h.colour_model_field))
    io.reject("colour model", at_model, "colour model ", h.colour_model_field,
              " is not one of 0 (RGB), 1 (YUV), 2 (Lab), 3 (PCA), 4 (YCoCg), 9, 10, 11, 12 (FORMATS.md)");
  h.colour.model = colour_model(h.colour_model_field);
  for (float& x : h.colour.mean) io.f32("colour mean", x);
  for (float& x : h.colour.matrix) io.f32("colour matrix", x);
}

/// One channel block's header (scalar size, K_c, rows, cols), for either direction.
template <class Io>
void walk_dfmf_channel(Io& io, dfmf_channel_info& ch, const dfmf_info& h, index_t c) {
  const std::uint64_t at_ss = io.offset();
  io.u8("scalar size", ch.scalar_size);
  const std::uint64_t at_k = io.offset();
  io.u32("component count", ch.components);
  const std::uint64_t at_rows = io.offset();
  io.u32("rows", ch.rows);
  const std::uint64_t at_cols = io.offset();
  io.u32("cols", ch.cols);
  if (ch.scalar_size != 2 && ch.scalar_size != 4 && ch.scalar_size != 8)
    io.reject("scalar size", at_ss, "channel ", c, ": scalar size ", ch.scalar_size,
              " is not 2 (f16), 4 (f32) or 8 (f64)");
  if (c > 0 && ch.scalar_size != h.channel_blocks[0].scalar_size)
    io.reject("scalar size", at_ss, "channel ", c, ": scalar size ", ch.scalar_size, " differs from channel 0's ",
              h.channel_blocks[0].scalar_size, "; one scalar size for all channels (as btf.hh reads it)");
  if (ch.components < 1) io.reject("component count", at_k, "channel ", c, ": K = 0: the channel has no components");
  const std::uint64_t expect_rows = std::uint64_t(h.sampling.light_count()) * std::uint64_t(h.sampling.view_count());
  if (std::uint64_t(ch.rows) != expect_rows)
    io.reject("rows", at_rows, "channel ", c, ": rows = ", ch.rows, " but lights·views = ", h.sampling.light_count(),
              "·", h.sampling.view_count(), " = ", expect_rows);
  const std::uint64_t expect_cols = std::uint64_t(h.width) * std::uint64_t(h.height);
  if (std::uint64_t(ch.cols) != expect_cols)
    io.reject("cols", at_cols, "channel ", c, ": cols = ", ch.cols, " but width·height = ", h.width, "·", h.height,
              " = ", expect_cols);
}

/// Parses and checks the whole layout of a DFMF file held in memory, including its exact length; touches
/// only the header bytes of every channel block.
inline dfmf_info parse_dfmf_header(const std::uint8_t* data, std::size_t size, const std::string& name) {
  if (data == nullptr && size != 0) fail(errc::invalid_argument, name, ": null data with size ", size);
  dfmf_info h;
  h.meta.cosine_included = false;  // what a version-1 file (no flag) means
  h.meta.channel_names.clear();
  bonn_reader io(data, size, name);
  walk_dfmf_header(io, h);
  if (h.version <= 3) h.meta.channel_names = default_channel_names(3);
  h.channels = index_t(h.meta.channel_names.size());
  for (index_t c = 0; c < h.channels; ++c) {
    dfmf_channel_info ch;
    ch.header_offset = io.offset();
    walk_dfmf_channel(io, ch, h, c);
    ch.data_offset = io.offset();
    const auto k = std::uint64_t(ch.components), ss = std::uint64_t(ch.scalar_size);
    const std::uint64_t s_end = sat_add(ch.data_offset, k * ss);
    const std::uint64_t u_end = sat_add(s_end, sat_mul(sat_mul(std::uint64_t(ch.rows), k), ss));
    const std::uint64_t v_end = sat_add(u_end, sat_mul(sat_mul(std::uint64_t(ch.cols), k), ss));
    const auto truncated = [&](const char* field, std::uint64_t at, std::uint64_t end) {
      io.reject(field, at, "channel ", c, ": the file ends after ", size, " bytes, but K = ", k, ", rows = ", ch.rows,
                ", cols = ", ch.cols, " and scalar size ", ss, " put the channel's end at byte ", end,
                ": truncated file?");
    };
    if (size < s_end) truncated("S", ch.data_offset, s_end);
    if (size < u_end) truncated("U", s_end, u_end);
    if (size < v_end) truncated("SxV", u_end, v_end);
    io.take("SxV", v_end - ch.data_offset);  // skip the channel's factors (already checked to fit)
    h.channel_blocks.push_back(ch);
  }
  if (io.remaining() > 0)
    io.reject("SxV", io.offset(), io.remaining(), " trailing bytes after the end of channel ", h.channels - 1,
              "'s SxV");
  h.scalar_size = h.channel_blocks.front().scalar_size;
  h.file_size = size;
  return h;
}

template <class Real, int Size>
tsvd_btf<Real> decode_dfmf_channel(const std::uint8_t* data, const dfmf_info& h, const dfmf_channel_info& ch, index_t k,
                                   const std::string& name, texel_share share) {
  btf_metadata plane_meta;
  plane_meta.channel_names = {"C"};
  const auto [w, ht] = share_size(share, h.width, h.height, name);
  return decode_factor_block<Real, Size>(data, ch.data_offset, ch.components, k, ch.rows, ch.cols, name, share)
      .to_btf(h.sampling, w, ht, 1, plane_meta);
}

template <class Real>
dfmf_btf<Real> decode_dfmf_view(const std::uint8_t* data, std::size_t size, const dfmf_read_options& o,
                                const std::string& name) {
  if (o.max_components < 0)
    fail(errc::invalid_argument, name, ": dfmf_read_options::max_components = ", o.max_components,
         " must be ≥ 0 (0 loads all components)");
  const dfmf_info h = parse_dfmf_header(data, size, name);
  std::vector<tsvd_btf<Real>> planes;
  for (const dfmf_channel_info& ch : h.channel_blocks) {
    const index_t k = (o.max_components == 0 || o.max_components > ch.components) ? ch.components : o.max_components;
    switch (ch.scalar_size) {
      case 2: planes.push_back(decode_dfmf_channel<Real, 2>(data, h, ch, k, name, o.share)); break;
      case 4: planes.push_back(decode_dfmf_channel<Real, 4>(data, h, ch, k, name, o.share)); break;
      default: planes.push_back(decode_dfmf_channel<Real, 8>(data, h, ch, k, name, o.share)); break;  // 2, 4, 8 only
    }
  }
  if (h.colour.model != colour_model::rgb && h.channels != 3)
    fail(errc::format, name, ": colour model ", to_string(h.colour.model), " needs 3 channels, the file has ",
         h.channels);
  return dfmf_btf<Real>(std::move(planes), h.colour, h.meta);
}

/// The header fields for writing `btf` with `o`; refuses what the file cannot hold.
template <class Real>
dfmf_info make_dfmf_info(const dfmf_btf<Real>& btf, const dfmf_write_options& o, const std::string& name) {
  dfmf_info h;
  h.signature = "!DFMF08FCR";
  if (o.scalar_size != 2 && o.scalar_size != 4 && o.scalar_size != 8)
    fail(errc::invalid_argument, name, ": dfmf_write_options::scalar_size = ", o.scalar_size,
         " must be 2 (f16), 4 (f32) or 8 (f64)");
  h.version = o.version;
  h.meta = btf.metadata();
  if (h.meta.channel_names.size() != std::size_t(btf.channels()))
    h.meta.channel_names = default_channel_names(btf.channels());
  if (o.version <= 3 && btf.channels() != 3)
    fail(errc::invalid_argument, name, ": meta data version ", o.version, " stores no channel names, so readers ",
         "assume 3 channels, but the BTF has ", btf.channels(), "; write with version 4");
  if (h.meta.dynamic_range_log || !h.meta.height_map.empty())
    fail(errc::invalid_argument, name, ": DFMF files have no dynamic-range flag or height map; clear them in the ",
         "metadata (the values must be linear or in the colour model's own space)");
  h.sampling = btf.sampling();
  h.width = btf.width();
  h.height = btf.height();
  if (btf.max_components() > index_t(0xffffffff))
    fail(errc::invalid_argument, name, ": ", btf.max_components(), " components do not fit the file's u32 K");
  h.max_components_field = std::uint32_t(btf.max_components());
  h.colour = btf.colour();
  h.colour_model_field = std::int32_t(btf.colour().model);
  h.channels = btf.channels();
  h.scalar_size = o.scalar_size;
  for (index_t c = 0; c < btf.channels(); ++c) {
    dfmf_channel_info ch;
    ch.scalar_size = o.scalar_size;
    ch.components = btf.components(c);
    ch.rows = btf.rows();
    ch.cols = btf.texels();
    h.channel_blocks.push_back(ch);
  }
  return h;
}

/// The header bytes (through the colour matrix) and, per channel, that channel's header bytes.
template <class Real>
std::vector<std::vector<std::uint8_t>> encode_dfmf_headers(const dfmf_btf<Real>& btf, const dfmf_write_options& o,
                                                           const std::string& name) {
  dfmf_info h = make_dfmf_info(btf, o, name);
  std::vector<std::vector<std::uint8_t>> out;
  bonn_writer io(name);
  walk_dfmf_header(io, h);
  out.push_back(std::move(io.bytes()));
  for (index_t c = 0; c < h.channels; ++c) {
    bonn_writer ch(name);
    walk_dfmf_channel(ch, h.channel_blocks[size_t(c)], h, c);
    out.push_back(std::move(ch.bytes()));
  }
  return out;
}

/// Header, then per channel its header and factors, through `sink`.
template <class Real, class Sink>
void write_dfmf_to(Sink& sink, const dfmf_btf<Real>& btf, const std::vector<std::vector<std::uint8_t>>& headers,
                   int scalar_size, const std::string& name) {
  sink.write(headers[0].data(), headers[0].size());
  for (index_t c = 0; c < btf.channels(); ++c) {
    const auto& hc = headers[size_t(c) + 1];
    sink.write(hc.data(), hc.size());
    write_factor_block(sink, btf.channel(c), scalar_size, name);
  }
}

}  // namespace detail

/// \brief Encodes `btf` as a DFMF file in memory (the same bytes `write_dfmf` writes).
/// \throws btfx::error errc::invalid_argument for what the file cannot hold (nV ≠ nL, strings over 79 bytes,
///         a dynamic-range flag, …), errc::invalid_input for non-finite or out-of-range values.
template <class Real = float>
std::vector<std::uint8_t> encode_dfmf(const dfmf_btf<Real>& btf, const dfmf_write_options& o = {}) {
  const std::string name = "<memory>";
  const auto headers = detail::encode_dfmf_headers(btf, o, name);
  std::vector<std::uint8_t> out;
  detail::vector_sink sink{out};
  detail::write_dfmf_to(sink, btf, headers, o.scalar_size, name);
  return out;
}

/// \brief Writes `btf` to `path` as a DFMF file via a temporary renamed on success (never half-written).
/// \throws btfx::error as `encode_dfmf`, and errc::io when the file cannot be written.
template <class Real = float>
void write_dfmf(const dfmf_btf<Real>& btf, const std::string& path, const dfmf_write_options& o = {}) {
  const auto headers = detail::encode_dfmf_headers(btf, o, path);  // validate before creating files
  atomic_file file(path);
  detail::atomic_file_sink sink{file};
  detail::write_dfmf_to(sink, btf, headers, o.scalar_size, path);
  file.commit();
}

/// \brief Decodes a DFMF file held in memory.
/// \param name used in error messages (e.g. the file name)
/// \throws btfx::error errc::format for layout problems (field, channel and byte offset in the message),
///         errc::invalid_input for non-finite factor values.
template <class Real = float>
dfmf_btf<Real> decode_dfmf(const std::uint8_t* data, std::size_t size, const dfmf_read_options& o = {},
                           const std::string& name = "<memory>") {
  return detail::decode_dfmf_view<Real>(data, size, o, name);
}

/// \brief Reads a DFMF file (memory-mapped; only the requested components are decoded). See `decode_dfmf`.
template <class Real = float>
dfmf_btf<Real> read_dfmf(const std::string& path, const dfmf_read_options& o = {}) {
  const mapped_file file(path);
  return detail::decode_dfmf_view<Real>(file.data(), file.size(), o, path);
}

/// \brief The header of a DFMF file held in memory, checked in full (including the file length).
inline dfmf_info decode_dfmf_info(const std::uint8_t* data, std::size_t size, const std::string& name = "<memory>") {
  return detail::parse_dfmf_header(data, size, name);
}

/// \brief The header of a DFMF file (for `btfx info`); reads only the header bytes of the mapped file.
inline dfmf_info read_dfmf_info(const std::string& path) {
  const mapped_file file(path);
  return detail::parse_dfmf_header(file.data(), file.size(), path);
}

/// \brief The kind of Bonn file at `path` by its signature: "fmf", "dfmf", or "" for anything else.
/// \throws btfx::error errc::io when the file cannot be opened.
inline std::string bonn_file_kind(const std::string& path) {
  const mapped_file file(path);
  const std::string s = detail::bonn_signature_of(file.data(), file.size());
  if (s == "!DFMF08FCR") return "dfmf";
  if (s == "!FMF12FCER" || s == "!FMF06FCR" || s == "!FMF06FC") return "fmf";
  return {};
}

BTFX_END_NAMESPACE
