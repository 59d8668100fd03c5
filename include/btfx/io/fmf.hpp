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

#include <btfx/btf/metadata.hpp>
#include <btfx/btf/tsvd_btf.hpp>
#include <btfx/core/angular_sampling.hpp>
#include <btfx/core/atomic_file.hpp>
#include <btfx/core/error.hpp>

#include <algorithm>
#include <array>
#include <cerrno>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <string>
#include <type_traits>
#include <vector>

#include <fcntl.h>
#include <sys/mman.h>
#include <sys/stat.h>
#include <unistd.h>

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
};

/// \brief Every header field of an FMF file, plus the sizes derived from them (what `btfx info` shows).
struct fmf_info {
  std::string signature;              ///< e.g. "!FMF12FCER"
  std::uint32_t meta_size = 0;        ///< bytes from the meta-size field through the channel names
  std::uint32_t version = 0;          ///< meta data version (1…4)
  /// Strings, ppmm, rgb_scale, cosine flag, XML, channel names, rotations, FMF12 dynamic-range flag and
  /// height map. Fields the file's version lacks read as absent (cosine false, empty XML); without stored
  /// channel names (version ≤ 3) the names are generated ("R","G","B" or "C0"…).
  btf_metadata meta;
  angular_sampling sampling;          ///< views and the (one) light list, radians as stored (f32)
  index_t width = 0, height = 0;      ///< texels
  int header_version = -1;            ///< FMF12 block version (0…2); -1 for signatures without the block
  std::array<std::uint32_t, 2> component_fields{0, 0};  ///< K as stated twice in the file
  int scalar_size = 0;                ///< 2, 4 or 8 bytes
  index_t components = 0;             ///< min of component_fields: what the file holds per row
  index_t channels = 0;               ///< rows / (lights · views)
  index_t rows = 0, cols = 0;         ///< U is rows × components, SxV is cols × components
  std::uint64_t data_offset = 0;      ///< byte offset of S, the first factor value
  std::uint64_t file_size = 0;        ///< bytes
};

namespace detail {

// ---------------------------------------------------------------------------------------------------------
// IEEE binary16 by hand (round to nearest, ties to even; subnormals; ±inf; NaN stays NaN, made quiet).

/// f16 bits of a double, rounded once (no double rounding through float).
inline std::uint16_t half_from_double(double x) noexcept {
  std::uint64_t b = 0;
  std::memcpy(&b, &x, sizeof b);
  const auto sign = std::uint16_t((b >> 48) & 0x8000u);
  const int exp = int((b >> 52) & 0x7ffu);
  const std::uint64_t man = b & ((std::uint64_t(1) << 52) - 1);
  if (exp == 0x7ff)  // inf, or NaN keeping the top payload bits
    return std::uint16_t(sign | 0x7c00u | (man != 0 ? 0x200u | unsigned(man >> 42) : 0u));
  const int e = exp - 1023;
  if (e > 15) return std::uint16_t(sign | 0x7c00u);  // ≥ 2^16 always rounds to inf
  if (e >= -14) {                                    // normal range
    std::uint32_t h = (std::uint32_t(e + 15) << 10) | std::uint32_t(man >> 42);
    const std::uint64_t rest = man & ((std::uint64_t(1) << 42) - 1), halfway = std::uint64_t(1) << 41;
    if (rest > halfway || (rest == halfway && (h & 1u) != 0)) ++h;  // a carry into the exponent is right (up to inf)
    return std::uint16_t(sign | h);
  }
  // Subnormal result: count units of 2^-24. The value is full · 2^(e-52), so shift right by 28 - e (≥ 43).
  const int shift = 28 - e;
  if (exp == 0 || shift >= 54) return sign;  // below half a unit: ±0
  const std::uint64_t full = man | (std::uint64_t(1) << 52);
  std::uint64_t q = full >> shift;
  const std::uint64_t rest = full & ((std::uint64_t(1) << shift) - 1), halfway = std::uint64_t(1) << (shift - 1);
  if (rest > halfway || (rest == halfway && (q & 1u) != 0)) ++q;  // q = 0x400 is the smallest normal: still right
  return std::uint16_t(sign | std::uint16_t(q));
}

/// f16 bits of a float (exact widening to double, then one rounding).
inline std::uint16_t float_to_half(float x) noexcept { return half_from_double(double(x)); }

/// The float an f16 bit pattern stands for (exact).
inline float half_to_float(std::uint16_t h) noexcept {
  const std::uint32_t sign = std::uint32_t(h & 0x8000u) << 16, exp = (h >> 10) & 0x1fu, man = h & 0x3ffu;
  std::uint32_t bits = sign;
  if (exp == 0x1f) {
    bits |= 0x7f800000u | (man << 13);
  } else if (exp != 0) {
    bits |= ((exp + 112u) << 23) | (man << 13);  // rebias 15 → 127
  } else if (man != 0) {                         // subnormal man · 2^-24: normalise on the leading bit p
    unsigned p = 9;
    while (((man >> p) & 1u) == 0) --p;
    bits |= ((p + 103u) << 23) | ((man << (23u - p)) & 0x7fffffu);
  }
  float f = 0;
  std::memcpy(&f, &bits, sizeof f);
  return f;
}

// ---------------------------------------------------------------------------------------------------------
// Little-endian bytes, independent of the host's byte order.

inline std::uint32_t load_u32(const std::uint8_t* p) noexcept {
  return std::uint32_t(p[0]) | std::uint32_t(p[1]) << 8 | std::uint32_t(p[2]) << 16 | std::uint32_t(p[3]) << 24;
}
inline std::uint64_t load_u64(const std::uint8_t* p) noexcept {
  return std::uint64_t(load_u32(p)) | std::uint64_t(load_u32(p + 4)) << 32;
}
inline float load_f32(const std::uint8_t* p) noexcept {
  const std::uint32_t b = load_u32(p);
  float f = 0;
  std::memcpy(&f, &b, sizeof f);
  return f;
}
inline double load_f64(const std::uint8_t* p) noexcept {
  const std::uint64_t b = load_u64(p);
  double d = 0;
  std::memcpy(&d, &b, sizeof d);
  return d;
}
inline void store_u16(std::uint8_t* p, std::uint16_t v) noexcept {
  p[0] = std::uint8_t(v & 0xffu);
  p[1] = std::uint8_t(v >> 8);
}
inline void store_u32(std::uint8_t* p, std::uint32_t v) noexcept {
  for (int i = 0; i < 4; ++i) p[i] = std::uint8_t((v >> (8 * i)) & 0xffu);
}
inline void store_u64(std::uint8_t* p, std::uint64_t v) noexcept {
  for (int i = 0; i < 8; ++i) p[i] = std::uint8_t((v >> (8 * i)) & 0xffu);
}
inline std::uint32_t float_bits(float f) noexcept {
  std::uint32_t b = 0;
  std::memcpy(&b, &f, sizeof b);
  return b;
}

/// a·b and a+b that saturate at 2^64-1 instead of wrapping (sizes claimed by a file can be anything).
inline std::uint64_t sat_mul(std::uint64_t a, std::uint64_t b) noexcept {
  return (a != 0 && b > std::numeric_limits<std::uint64_t>::max() / a) ? std::numeric_limits<std::uint64_t>::max()
                                                                       : a * b;
}
inline std::uint64_t sat_add(std::uint64_t a, std::uint64_t b) noexcept {
  return b > std::numeric_limits<std::uint64_t>::max() - a ? std::numeric_limits<std::uint64_t>::max() : a + b;
}

/// "R","G","B" for three channels, otherwise "C0", "C1", …
inline std::vector<std::string> default_channel_names(index_t channels) {
  if (channels == 3) return {"R", "G", "B"};
  std::vector<std::string> n;
  for (index_t c = 0; c < channels; ++c) n.push_back("C" + std::to_string(c));
  return n;
}

// ---------------------------------------------------------------------------------------------------------
// Header I/O. `walk_fmf_header` is the one description of the field order; it runs with an `fmf_reader`
// (fields are read into the info, layout problems are errc::format) or an `fmf_writer` (fields are
// appended from the info, problems are errc::invalid_argument). Both offer the same calls.

/// Reads header fields from a byte view, checking each against the bytes that remain.
class fmf_reader {
 public:
  fmf_reader(const std::uint8_t* data, std::size_t size, const std::string& name)
      : data_(data), size_(size), name_(name) {}

  std::uint64_t offset() const noexcept { return pos_; }
  std::uint64_t remaining() const noexcept { return size_ - pos_; }

  template <class... Parts>
  [[noreturn]] void fail(errc code, const char* field, std::uint64_t at, Parts&&... parts) const {
    detail::fail(code, name_, ": field '", field, "' at byte ", at, ": ", std::forward<Parts>(parts)...);
  }
  /// A layout problem.
  template <class... Parts>
  [[noreturn]] void reject(const char* field, std::uint64_t at, Parts&&... parts) const {
    fail(errc::format, field, at, std::forward<Parts>(parts)...);
  }

  /// The next n bytes; throws if the file ends first.
  const std::uint8_t* take(const char* field, std::uint64_t n) {
    if (n > remaining())
      reject(field, pos_, "needs ", n, " bytes but the file ends after ", size_, " bytes (", remaining(),
             " remain): truncated file?");
    const std::uint8_t* p = data_ + pos_;
    pos_ += n;
    return p;
  }

  /// Identifies the signature; the longest match wins, as in both reference readers.
  void signature(std::string& s) {
    for (const char* known : {"!FMF12FCER", "!FMF06FCR", "!FMF06FC"}) {
      const std::size_t n = std::strlen(known);
      if (size_ >= n && std::memcmp(data_, known, n) == 0) {
        s = known;
        pos_ = n;
        return;
      }
    }
    for (const char* other : {"!DFMF08FCR", "!PVF06FCR", "!PVF06FC", "!BDIF06R2!"}) {
      const std::size_t n = std::strlen(other);
      if (size_ >= n && std::memcmp(data_, other, n) == 0)
        reject("signature", 0, "'", other, "' is a Bonn BTF but not FMF; only !FMF12FCER, !FMF06FCR and !FMF06FC are read here");
    }
    std::string seen;
    for (std::size_t i = 0; i < std::min<std::size_t>(size_, 10); ++i) {
      const unsigned char c = data_[i];
      if (c >= 0x20 && c < 0x7f) {
        seen += char(c);
      } else {
        static const char hex[] = "0123456789abcdef";
        seen += "\\x";
        seen += hex[c >> 4];
        seen += hex[c & 0xf];
      }
    }
    reject("signature", 0, "not a Bonn FMF file: expected !FMF12FCER, !FMF06FCR or !FMF06FC, found \"", seen, "\"",
           size_ < 10 ? " (file too short)" : "");
  }

  template <class Int>
  void u8(const char* field, Int& v) {
    v = Int(*take(field, 1));
  }
  template <class Int>
  void u32(const char* field, Int& v) {
    v = Int(load_u32(take(field, 4)));
  }
  void flag(const char* field, bool& v) { v = load_u32(take(field, 4)) != 0; }
  template <class Float>
  void f32(const char* field, Float& v) {
    const std::uint64_t at = pos_;
    const float x = load_f32(take(field, 4));
    if (!std::isfinite(x)) fail(errc::invalid_input, field, at, "value is not finite (NaN or ±inf)");
    v = Float(x);
  }
  void f16(const char* field, float& v) {
    const std::uint64_t at = pos_;
    const std::uint8_t* p = take(field, 2);
    const float x = half_to_float(std::uint16_t(p[0] | p[1] << 8));
    if (!std::isfinite(x)) fail(errc::invalid_input, field, at, "value is not finite (NaN or ±inf)");
    v = x;
  }
  /// Reads the next 4 bytes and says whether they are bit-identical to `expected`.
  bool same_f32(const char* field, float expected) { return load_u32(take(field, 4)) == float_bits(expected); }
  /// char[n], NUL-padded (a string filling all n bytes is taken whole).
  void fixed_string(const char* field, std::string& s, std::size_t n) {
    const char* p = reinterpret_cast<const char*>(take(field, n));
    const void* nul = std::memchr(p, 0, n);
    s.assign(p, nul ? std::size_t(static_cast<const char*>(nul) - p) : n);
  }
  /// u32 length + bytes.
  void sized_string(const char* field, std::string& s) {
    const std::uint32_t n = load_u32(take(field, 4));
    s.assign(reinterpret_cast<const char*>(take(field, n)), n);  // take() checks n before anything is allocated
  }
  /// A u32 count of items of at least `item_bytes` each, checked against the remaining bytes.
  std::size_t count(const char* field, std::size_t /*written*/, std::uint64_t item_bytes) {
    const std::uint64_t at = pos_;
    const std::uint32_t n = load_u32(take(field, 4));
    fits(field, at, n, item_bytes);
    return n;
  }
  /// Throws unless n items of `item_bytes` each can still follow.
  void fits(const char* field, std::uint64_t at, std::uint64_t n, std::uint64_t item_bytes) const {
    if (sat_mul(n, item_bytes) > remaining())
      reject(field, at, "claims ", n, " entries of ", item_bytes, "+ bytes, but only ", remaining(),
             " bytes follow");
  }
  /// Checks the meta size stated at `begin` against the bytes the meta data block really spans.
  void meta_end(std::uint64_t begin, std::uint32_t& meta_size) const {
    if (pos_ - begin != meta_size)
      reject("meta size", begin, "states ", meta_size, " bytes, but the meta data (meta size through channel names) spans ",
             pos_ - begin, " bytes");
  }

 private:
  const std::uint8_t* data_;
  std::uint64_t size_, pos_ = 0;
  const std::string& name_;
};

/// Appends header fields to a byte vector, refusing what the file cannot represent.
class fmf_writer {
 public:
  explicit fmf_writer(const std::string& name) : name_(name) {}

  std::uint64_t offset() const noexcept { return bytes_.size(); }
  std::vector<std::uint8_t>& bytes() noexcept { return bytes_; }

  template <class... Parts>
  [[noreturn]] void fail(errc code, const char* field, std::uint64_t at, Parts&&... parts) const {
    detail::fail(code, name_, ": cannot write field '", field, "' (byte ", at, "): ", std::forward<Parts>(parts)...);
  }
  template <class... Parts>
  [[noreturn]] void reject(const char* field, std::uint64_t at, Parts&&... parts) const {
    fail(errc::invalid_argument, field, at, std::forward<Parts>(parts)...);
  }

  void signature(const std::string& s) { bytes_.insert(bytes_.end(), s.begin(), s.end()); }

  template <class Int>
  void u8(const char* field, const Int& v) {
    if (!fits_unsigned(v, 0xffu)) reject(field, offset(), "value ", v, " does not fit a u8");
    bytes_.push_back(std::uint8_t(v));
  }
  template <class Int>
  void u32(const char* field, const Int& v) {
    if (!fits_unsigned(v, 0xffffffffu)) reject(field, offset(), "value ", v, " does not fit a u32");
    append_u32(std::uint32_t(v));
  }
  void flag(const char*, const bool& v) { append_u32(v ? 1u : 0u); }
  template <class Float>
  void f32(const char* field, const Float& v) {
    if (!std::isfinite(v)) fail(errc::invalid_input, field, offset(), "value is not finite (NaN or ±inf)");
    if constexpr (!std::is_same_v<Float, float>) {
      if (std::fabs(double(v)) > double(std::numeric_limits<float>::max()))
        fail(errc::invalid_input, field, offset(), "value ", v, " does not fit a 32-bit float");
    }
    append_u32(float_bits(float(v)));
  }
  void f16(const char* field, const float& v) {
    if (!std::isfinite(v)) fail(errc::invalid_input, field, offset(), "value is not finite (NaN or ±inf)");
    const std::uint16_t h = float_to_half(v);
    if ((h & 0x7c00u) == 0x7c00u)
      fail(errc::invalid_input, field, offset(), "value ", v, " exceeds the half-precision range (±65504)");
    bytes_.push_back(std::uint8_t(h & 0xffu));
    bytes_.push_back(std::uint8_t(h >> 8));
  }
  bool same_f32(const char* field, float expected) {
    f32(field, expected);
    return true;
  }
  void fixed_string(const char* field, const std::string& s, std::size_t n) {
    if (s.size() > n - 1)
      reject(field, offset(), "is ", s.size(), " bytes; the field is char[", n, "], so at most ", n - 1,
             " bytes plus a NUL (shorten it)");
    if (s.find('\0') != std::string::npos) reject(field, offset(), "contains a NUL byte, which would end it early");
    bytes_.insert(bytes_.end(), s.begin(), s.end());
    bytes_.insert(bytes_.end(), n - s.size(), std::uint8_t(0));
  }
  void sized_string(const char* field, const std::string& s) {
    u32(field, s.size());
    bytes_.insert(bytes_.end(), s.begin(), s.end());
  }
  std::size_t count(const char* field, std::size_t n, std::uint64_t /*item_bytes*/) {
    u32(field, n);
    return n;
  }
  void fits(const char*, std::uint64_t, std::uint64_t, std::uint64_t) const noexcept {}
  /// Patches the meta size now that the meta data block is complete.
  void meta_end(std::uint64_t begin, std::uint32_t& meta_size) {
    const std::uint64_t n = offset() - begin;
    if (n > 0xffffffffu) reject("meta size", begin, "the meta data (XML, channel names) spans ", n, " bytes, more than a u32 holds");
    meta_size = std::uint32_t(n);
    store_u32(bytes_.data() + begin, meta_size);
  }

 private:
  template <class Int>
  static bool fits_unsigned(const Int& v, std::uint64_t max) noexcept {
    if constexpr (std::is_signed_v<Int>) {
      if (v < 0) return false;
    }
    return std::uint64_t(v) <= max;
  }
  void append_u32(std::uint32_t v) {
    std::uint8_t b[4];
    store_u32(b, v);
    bytes_.insert(bytes_.end(), b, b + 4);
  }

  std::vector<std::uint8_t> bytes_;
  const std::string& name_;
};

/// The field order of an FMF header, from the signature through `cols` (FORMATS.md), for either direction.
/// Also checks the consistency rules both directions share (nV == nL, one light list, rows, cols, K, …).
template <class Io>
void walk_fmf_header(Io& io, fmf_info& h) {
  io.signature(h.signature);
  const bool fmf12 = h.signature == "!FMF12FCER", has_rotations = h.signature.back() == 'R';
  btf_metadata& m = h.meta;

  // Meta data block; meta size covers its own field through the channel names.
  const std::uint64_t meta_begin = io.offset();
  io.u32("meta size", h.meta_size);
  const std::uint64_t at_version = io.offset();
  io.u32("version", h.version);
  if (h.version < 1 || h.version > 4) io.reject("version", at_version, "version ", h.version, " is not one of 1…4");
  io.fixed_string("measurement_setup", m.measurement_setup, 80);
  io.fixed_string("image_sensor", m.image_sensor, 80);
  io.fixed_string("light_source", m.light_source, 80);
  io.f32("ppmm", m.ppmm);
  for (float& s : m.rgb_scale) io.f32("rgb_scale", s);
  if (h.version > 1) io.flag("cosine flag", m.cosine_included);
  if (h.version > 2) io.sized_string("xml", m.xml);
  if (h.version > 3) {
    const std::uint64_t at = io.offset();
    m.channel_names.resize(io.count("channel count", m.channel_names.size(), 4));
    if (m.channel_names.empty()) io.reject("channel count", at, "the file names no channels");
    for (std::string& c : m.channel_names) io.sized_string("channel name", c);
  }
  io.meta_end(meta_begin, h.meta_size);

  // Angular sampling: each view repeats the whole light list; btfx (like btf.hh) keeps one list for all views.
  std::vector<direction>& views = h.sampling.views;
  std::vector<direction>& lights = h.sampling.lights;
  const std::uint64_t at_views = io.offset();
  views.resize(io.count("view count", views.size(), 12));
  if (views.empty()) io.reject("view count", at_views, "no views");
  for (std::size_t v = 0; v < views.size(); ++v) {
    io.f32("view theta", views[v].theta);
    io.f32("view phi", views[v].phi);
    const std::uint64_t at_lights = io.offset();
    const std::size_t nl = io.count("light count", lights.size(), 8);
    if (v == 0) {
      lights.resize(nl);
      for (direction& l : lights) {
        io.f32("light theta", l.theta);
        io.f32("light phi", l.phi);
      }
      continue;
    }
    if (nl != lights.size())
      io.reject("light count", at_lights, "view ", v, " lists ", nl, " lights but view 0 lists ", lights.size(),
                "; only one light list shared by all views is supported");
    for (std::size_t l = 0; l < nl; ++l) {
      const std::uint64_t at = io.offset();
      const bool same_theta = io.same_f32("light list", float(lights[l].theta));
      const bool same_phi = io.same_f32("light list", float(lights[l].phi));
      if (!same_theta || !same_phi)
        io.reject("light list", at, "light ", l, " of view ", v,
                  " differs from view 0's light list; only one light list shared by all views is supported");
    }
  }
  if (lights.size() != views.size())
    io.reject("light count", at_views, views.size(), " views but ", lights.size(),
              " lights: the reference reader btf.hh requires as many lights as views");

  const std::uint64_t at_size = io.offset();
  io.u32("width", h.width);
  io.u32("height", h.height);
  if (h.width < 1 || h.height < 1) io.reject("width", at_size, "image size ", h.width, "×", h.height, " has no texels");
  if (has_rotations) {
    m.rotations.resize(io.count("rotation count", m.rotations.size(), 36));
    for (auto& r : m.rotations)
      for (float& x : r) io.f32("rotation", x);
  }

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
inline fmf_info parse_fmf_header(const std::uint8_t* data, std::size_t size, const std::string& name) {
  if (data == nullptr && size != 0) fail(errc::invalid_argument, name, ": null data with size ", size);
  fmf_info h;
  h.meta.cosine_included = false;  // what a version-1 file (no flag) means, as in btflib
  h.meta.channel_names.clear();
  fmf_reader io(data, size, name);
  walk_fmf_header(io, h);
  h.data_offset = io.offset();
  h.file_size = size;
  if (h.version <= 3) h.meta.channel_names = default_channel_names(h.channels);

  const auto k = std::uint64_t(h.components), ss = std::uint64_t(h.scalar_size);
  const std::uint64_t s_end = sat_add(h.data_offset, k * ss);
  const std::uint64_t u_end = sat_add(s_end, sat_mul(sat_mul(std::uint64_t(h.rows), k), ss));
  const std::uint64_t v_end = sat_add(u_end, sat_mul(sat_mul(std::uint64_t(h.cols), k), ss));
  const auto truncated = [&](const char* field, std::uint64_t at, std::uint64_t end) {
    io.reject(field, at, "the file ends after ", size, " bytes, but K = ", k, ", rows = ", h.rows, ", cols = ",
              h.cols, " and scalar size ", ss, " put its end at byte ", end, ": truncated file?");
  };
  if (size < s_end) truncated("S", h.data_offset, s_end);
  if (size < u_end) truncated("U", s_end, u_end);
  if (size < v_end) truncated("SxV", u_end, v_end);
  if (size > v_end)
    io.reject("SxV", v_end, size - v_end, " trailing bytes after the end of SxV (K = ", k, ", rows = ", h.rows,
              ", cols = ", h.cols, ", scalar size ", ss, ")");
  return h;
}

// ---------------------------------------------------------------------------------------------------------
// Factor values.

/// The scalar type a file scalar size decodes to without loss.
template <int Size>
using stored_scalar = std::conditional_t<Size == 8, double, float>;

template <int Size>
stored_scalar<Size> load_scalar(const std::uint8_t* p) noexcept {
  if constexpr (Size == 2) return half_to_float(std::uint16_t(p[0] | p[1] << 8));
  else if constexpr (Size == 4) return load_f32(p);
  else return load_f64(p);
}

/// Decodes the first `out.cols()` of `stride` values in each of `out.rows()` rows starting at byte `begin`.
template <int Size, class Matrix>
void decode_rows(const std::uint8_t* data, std::uint64_t begin, index_t stride, Matrix& out, const char* field,
                 const std::string& name) {
  using real = typename Matrix::Scalar;
  for (index_t r = 0; r < out.rows(); ++r) {
    const std::uint64_t row_at = begin + std::uint64_t(r) * std::uint64_t(stride) * Size;
    for (index_t c = 0; c < out.cols(); ++c) {
      const auto x = load_scalar<Size>(data + row_at + std::uint64_t(c) * Size);
      if (!std::isfinite(x))
        fail(errc::invalid_input, name, ": field '", field, "' at byte ", row_at + std::uint64_t(c) * Size, ": row ",
             r, ", component ", c, " is not finite (NaN or ±inf)");
      if constexpr (sizeof(real) < sizeof(x)) {
        if (std::fabs(x) > double(std::numeric_limits<real>::max()))
          fail(errc::invalid_input, name, ": field '", field, "' at byte ", row_at + std::uint64_t(c) * Size, ": row ",
               r, ", component ", c, " = ", x, " does not fit a float; read with Real = double");
      }
      out(r, c) = real(x);
    }
  }
}

template <class Real, int Size>
tsvd_btf<Real> decode_fmf_body(const std::uint8_t* data, const fmf_info& h, index_t k, const std::string& name) {
  using matrix = typename tsvd_btf<Real>::matrix;
  using vector = typename tsvd_btf<Real>::vector;
  const std::uint64_t s_at = h.data_offset, u_at = s_at + std::uint64_t(h.components) * Size;
  const std::uint64_t v_at = u_at + std::uint64_t(h.rows) * std::uint64_t(h.components) * Size;
  matrix u(h.rows, k), vs(h.cols, k);
  decode_rows<Size>(data, u_at, h.components, u, "U", name);
  decode_rows<Size>(data, v_at, h.components, vs, "SxV", name);
  // S is informational (readers ignore it, Σ is folded into SxV). When it is not usable — btflib writes
  // f16 overflow as inf — take σ_i = ‖SxV column i‖, which equals σ_i for orthonormal V.
  vector sigma(k);
  bool usable = true;
  for (index_t i = 0; i < k && usable; ++i) {
    const double s = double(load_scalar<Size>(data + s_at + std::uint64_t(i) * Size));
    usable = std::isfinite(s) && std::fabs(s) <= double(std::numeric_limits<Real>::max());
    if (usable) sigma(i) = Real(s);
  }
  if (!usable)
    for (index_t i = 0; i < k; ++i)
      sigma(i) = Real(std::min(vs.col(i).template cast<double>().norm(), double(std::numeric_limits<Real>::max())));
  return tsvd_btf<Real>(std::move(u), std::move(sigma), std::move(vs), h.sampling, h.width, h.height, h.channels,
                        h.meta);
}

template <class Real>
tsvd_btf<Real> decode_fmf_view(const std::uint8_t* data, std::size_t size, const fmf_read_options& o,
                               const std::string& name) {
  if (o.max_components < 0)
    fail(errc::invalid_argument, name, ": fmf_read_options::max_components = ", o.max_components,
         " must be ≥ 0 (0 loads all components)");
  const fmf_info h = parse_fmf_header(data, size, name);
  const index_t k = (o.max_components == 0 || o.max_components > h.components) ? h.components : o.max_components;
  switch (h.scalar_size) {
    case 2: return decode_fmf_body<Real, 2>(data, h, k, name);
    case 4: return decode_fmf_body<Real, 4>(data, h, k, name);
    default: return decode_fmf_body<Real, 8>(data, h, k, name);  // the header check allows only 2, 4, 8
  }
}

/// A read-only private mapping of a whole file, unmapped on destruction.
class mapped_file {
 public:
  explicit mapped_file(const std::string& path) {
    const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
    if (fd < 0) {
      const int e = errno;
      fail(errc::io, "cannot open '", path, "' for reading: ", std::strerror(e));
    }
    struct ::stat st {};
    if (::fstat(fd, &st) != 0 || !S_ISREG(st.st_mode)) {
      ::close(fd);
      fail(errc::io, "'", path, "' is not a regular file");
    }
    size_ = std::size_t(st.st_size);
    if (size_ > 0) {  // mmap of 0 bytes fails; an empty file is an empty view
      void* p = ::mmap(nullptr, size_, PROT_READ, MAP_PRIVATE, fd, 0);
      const int e = errno;
      ::close(fd);  // the mapping keeps the file referenced
      if (p == MAP_FAILED) fail(errc::io, "cannot map '", path, "': ", std::strerror(e));
      data_ = static_cast<const std::uint8_t*>(p);
    } else {
      ::close(fd);
    }
  }
  mapped_file(const mapped_file&) = delete;
  mapped_file& operator=(const mapped_file&) = delete;
  ~mapped_file() {
    if (data_ != nullptr) ::munmap(const_cast<std::uint8_t*>(data_), size_);
  }

  const std::uint8_t* data() const noexcept { return data_; }
  std::size_t size() const noexcept { return size_; }

 private:
  const std::uint8_t* data_ = nullptr;
  std::size_t size_ = 0;
};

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
  if (h.meta.channel_names.size() != std::size_t(btf.channels())) h.meta.channel_names = default_channel_names(btf.channels());
  if (o.signature == fmf_signature::fmf12fcer) {
    h.header_version = 2;
    if (h.meta.height_map_width < 0 || h.meta.height_map_height < 0 ||
        h.meta.height_map.size() != std::size_t(h.meta.height_map_width * h.meta.height_map_height))
      fail(errc::invalid_argument, name, ": the metadata height map has ", h.meta.height_map.size(),
           " values but height_map_width·height_map_height = ", h.meta.height_map_width, "·",
           h.meta.height_map_height);
  } else if (h.meta.dynamic_range_log || !h.meta.height_map.empty() || h.meta.height_map_width != 0 ||
             h.meta.height_map_height != 0) {
    fail(errc::invalid_argument, name, ": only !FMF12FCER stores the dynamic-range flag and the height map; write with ",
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

/// Encodes a finite value as a file scalar; false when it exceeds the scalar type's range.
inline bool store_scalar(double v, int size, std::uint8_t* out) noexcept {
  switch (size) {
    case 2: {
      const std::uint16_t h = half_from_double(v);
      if ((h & 0x7c00u) == 0x7c00u) return false;
      store_u16(out, h);
      return true;
    }
    case 4:
      if (std::fabs(v) > double(std::numeric_limits<float>::max())) return false;
      store_u32(out, float_bits(float(v)));
      return true;
    default: {
      std::uint64_t b = 0;
      std::memcpy(&b, &v, sizeof b);
      store_u64(out, b);
      return true;
    }
  }
}

/// Collects bytes and hands them to `Sink::write(const uint8_t*, size_t)` in chunks of about 1 MiB.
template <class Sink>
class chunked_output {
 public:
  explicit chunked_output(Sink& sink) : sink_(sink) { buf_.reserve(chunk + 8); }
  void put(const std::uint8_t* p, std::size_t n) {
    buf_.insert(buf_.end(), p, p + n);
    if (buf_.size() >= chunk) flush();
  }
  void flush() {
    if (!buf_.empty()) sink_.write(buf_.data(), buf_.size());
    buf_.clear();
  }

 private:
  static constexpr std::size_t chunk = std::size_t(1) << 20;
  Sink& sink_;
  std::vector<std::uint8_t> buf_;
};

template <class Matrix, class Out>
void encode_rows(Out& out, const Matrix& m, int size, const char* field, const std::string& name) {
  std::uint8_t b[8];
  for (index_t r = 0; r < m.rows(); ++r)
    for (index_t c = 0; c < m.cols(); ++c) {
      const double v = double(m(r, c));
      if (!std::isfinite(v))
        fail(errc::invalid_input, name, ": cannot write field '", field, "': row ", r, ", component ", c,
             " is not finite (NaN or ±inf)");
      if (!store_scalar(v, size, b))
        fail(errc::invalid_input, name, ": cannot write field '", field, "': row ", r, ", component ", c, " = ", v,
             " exceeds the range of ", size == 2 ? "f16 (±65504)" : "f32", "; write with a larger scalar_size");
      out.put(b, std::size_t(size));
    }
}

/// S, U and SxV of `btf` as file scalars of `size` bytes.
template <class Real, class Sink>
void write_fmf_body(Sink& sink, const tsvd_btf<Real>& btf, int size, const std::string& name) {
  chunked_output<Sink> out(sink);
  std::uint8_t b[8];
  for (index_t i = 0; i < btf.sigma().size(); ++i) {
    const double s = double(btf.sigma()(i));
    if (!std::isfinite(s))
      fail(errc::invalid_input, name, ": cannot write field 'S': singular value ", i, " is not finite");
    if (!store_scalar(s, size, b)) {  // documented in fmf_write_options: S beyond the type's range becomes +inf
      if (size == 2) store_u16(b, 0x7c00u);
      else store_u32(b, 0x7f800000u);
    }
    out.put(b, std::size_t(size));
  }
  encode_rows(out, btf.eigen_abrdfs(), size, "U", name);
  encode_rows(out, btf.eigen_textures(), size, "SxV", name);
  out.flush();
}

/// The complete header bytes for `btf` (validated; meta size filled in).
template <class Real>
std::vector<std::uint8_t> encode_fmf_header(const tsvd_btf<Real>& btf, const fmf_write_options& o,
                                            const std::string& name) {
  fmf_info h = make_fmf_info(btf, o, name);
  fmf_writer io(name);
  walk_fmf_header(io, h);
  if (o.signature == fmf_signature::fmf06fc && (h.meta_size & 0xffu) == std::uint32_t('R'))
    fail(errc::invalid_argument, name, ": cannot write field 'meta size': its value ", h.meta_size,
         " has low byte 'R' (0x52), so readers would take the signature for !FMF06FCR; write with fmf06fcr, ",
         "or change the XML length by a byte");
  return std::move(io.bytes());
}

struct vector_sink {
  std::vector<std::uint8_t>& out;
  void write(const std::uint8_t* p, std::size_t n) { out.insert(out.end(), p, p + n); }
};
struct atomic_file_sink {
  atomic_file& file;
  void write(const std::uint8_t* p, std::size_t n) { file.write(p, n); }
};

}  // namespace detail

/// \brief Encodes `btf` as an FMF file in memory (the same bytes `write_fmf` writes).
/// \tparam Real scalar of the BTF (float or double)
/// \throws btfx::error errc::invalid_argument for what the file cannot hold (nV ≠ nL, strings over 79 bytes,
///         rotations/FMF12 fields the signature lacks, …), errc::invalid_input for non-finite or out-of-range values.
template <class Real = float>
std::vector<std::uint8_t> encode_fmf(const tsvd_btf<Real>& btf, const fmf_write_options& o = {}) {
  const std::string name = "<memory>";
  std::vector<std::uint8_t> out = detail::encode_fmf_header(btf, o, name);
  const auto body = std::uint64_t(btf.components()) * std::uint64_t(1 + btf.rows() + btf.texels()) *
                    std::uint64_t(o.scalar_size);
  out.reserve(out.size() + std::size_t(body));
  detail::vector_sink sink{out};
  detail::write_fmf_body(sink, btf, o.scalar_size, name);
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
  detail::write_fmf_body(sink, btf, o.scalar_size, path);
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
  const detail::mapped_file file(path);
  return detail::decode_fmf_view<Real>(file.data(), file.size(), o, path);
}

/// \brief The header of an FMF file held in memory, checked as `decode_fmf` checks it (including the file
/// length), without decoding the factors.
inline fmf_info decode_fmf_info(const std::uint8_t* data, std::size_t size, const std::string& name = "<memory>") {
  return detail::parse_fmf_header(data, size, name);
}

/// \brief The header of an FMF file (for `btfx info`); reads only the header bytes of the mapped file.
inline fmf_info read_fmf_info(const std::string& path) {
  const detail::mapped_file file(path);
  return detail::parse_fmf_header(file.data(), file.size(), path);
}

BTFX_END_NAMESPACE
