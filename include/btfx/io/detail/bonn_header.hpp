#pragma once
/// \file
/// \brief The parts every Bonn `.btf` layout shares (FORMATS.md): the common header walker, f16, file scalars,
/// a memory-mapped view of the file and the chunked writer. Used by `io/fmf.hpp` and `io/dfmf.hpp`.
///
/// The common header runs from the signature through the rotations block: meta data (meta size, version,
/// 3 × char[80], ppmm, rgb_scale, cosine flag, XML, channel names), the angular sampling (every view
/// repeats the whole light list), width, height, rotations (signatures ending in R). The meta size counts
/// the bytes from its own field through the channel names, as both reference readers check.

#include <btfx/btf/column_source.hpp>
#include <btfx/btf/metadata.hpp>
#include <btfx/btf/tsvd_btf.hpp>
#include <btfx/core/angular_sampling.hpp>
#include <btfx/core/atomic_file.hpp>
#include <btfx/core/error.hpp>
#include <btfx/core/mapped_file.hpp>
#include <btfx/io/detail/byte_order.hpp>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <initializer_list>
#include <limits>
#include <string>
#include <type_traits>
#include <utility>
#include <vector>

BTFX_BEGIN_NAMESPACE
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

/// a·b and a+b that saturate at 2^64-1 instead of wrapping (sizes claimed by a file can be anything).
inline std::uint64_t sat_mul(std::uint64_t a, std::uint64_t b) noexcept {
  return (a != 0 && b > std::numeric_limits<std::uint64_t>::max() / a) ? std::numeric_limits<std::uint64_t>::max()
                                                                       : a * b;
}
inline std::uint64_t sat_add(std::uint64_t a, std::uint64_t b) noexcept {
  return b > std::numeric_limits<std::uint64_t>::max() - a ? std::numeric_limits<std::uint64_t>::max() : a + b;
}

/// "R","G","B" for three channels, otherwise "C0", "C1", …
template <class = void>
std::vector<std::string> default_channel_names(index_t channels) {
  if (channels == 3) return {"R", "G", "B"};
  std::vector<std::string> n;
  for (index_t c = 0; c < channels; ++c) n.push_back("C" + std::to_string(c));
  return n;
}

// ---------------------------------------------------------------------------------------------------------
// Header I/O. The walkers (`walk_common_header` here, `walk_fmf_header`, `walk_dfmf_header`) are the one
// description of the field order; they run with a `bonn_reader` (fields are read into the info, layout
// problems are errc::format) or a `bonn_writer` (fields are appended from the info, problems are
// errc::invalid_argument). Both offer the same calls.

/// Every Bonn signature, longest first: the reference readers take the longest match, so `!FMF06FC` followed
/// by a meta size whose low byte is 'R' reads as `!FMF06FCR`.
inline constexpr const char* bonn_signatures[] = {"!DFMF08FCR", "!FMF12FCER", "!BDIF06R2!", "!FMF06FCR",
                                                  "!PVF06FCR",  "!FMF06FC",   "!PVF06FC"};

/// The Bonn signature at the start of `data` ("" when none matches).
template <class = void>
std::string bonn_signature_of(const std::uint8_t* data, std::size_t size) {
  for (const char* s : bonn_signatures) {
    const std::size_t n = std::strlen(s);
    if (size >= n && std::memcmp(data, s, n) == 0) return s;
  }
  return {};
}

/// Reads header fields from a byte view, checking each against the bytes that remain.
class bonn_reader {
 public:
  bonn_reader(const std::uint8_t* data, std::size_t size, const std::string& name)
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

  /// Identifies the signature (the longest Bonn match wins, as in both reference readers) and rejects
  /// one that is not in `accepted`.
  template <class = void>
  void signature(std::string& s, std::initializer_list<const char*> accepted) {
    std::string list;
    for (const char* a : accepted) list += (list.empty() ? "" : ", ") + std::string(a);
    s = bonn_signature_of(data_, size_);
    if (!s.empty()) {
      for (const char* a : accepted)
        if (s == a) {
          pos_ = s.size();
          return;
        }
      reject("signature", 0, "'", s, "' is a Bonn BTF of another kind; only ", list, " are read here");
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
    reject("signature", 0, "not a Bonn BTF file of the kinds read here: expected ", list, ", found \"", seen, "\"",
           size_ < 10 ? " (file too short)" : "");
  }

  template <class Int>
  void u8(const char* field, Int& v) {
    v = Int(*take(field, 1));
  }
  template <class Int>
  void u32(const char* field, Int& v) {
    v = Int(load_le32(take(field, 4)));
  }
  void i32(const char* field, std::int32_t& v) {
    const std::uint32_t b = load_le32(take(field, 4));
    std::memcpy(&v, &b, sizeof v);  // two's complement bits, whatever the host does with a narrowing cast
  }
  void flag(const char* field, bool& v) { v = load_le32(take(field, 4)) != 0; }
  template <class Float>
  void f32(const char* field, Float& v) {
    const std::uint64_t at = pos_;
    const float x = load_le_f32(take(field, 4));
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
  bool same_f32(const char* field, float expected) { return load_le32(take(field, 4)) == float_bits(expected); }
  /// char[n], NUL-padded (a string filling all n bytes is taken whole).
  template <class = void>
  void fixed_string(const char* field, std::string& s, std::size_t n) {
    const char* p = reinterpret_cast<const char*>(take(field, n));
    const void* nul = std::memchr(p, 0, n);
    s.assign(p, nul ? std::size_t(static_cast<const char*>(nul) - p) : n);
  }
  /// u32 length + bytes.
  template <class = void>
  void sized_string(const char* field, std::string& s) {
    const std::uint32_t n = load_le32(take(field, 4));
    s.assign(reinterpret_cast<const char*>(take(field, n)), n);  // take() checks n before anything is allocated
  }
  /// A u32 count of items of at least `item_bytes` each, checked against the remaining bytes.
  template <class = void>
  std::size_t count(const char* field, std::size_t /*written*/, std::uint64_t item_bytes) {
    const std::uint64_t at = pos_;
    const std::uint32_t n = load_le32(take(field, 4));
    fits(field, at, n, item_bytes);
    return n;
  }
  /// Throws unless n items of `item_bytes` each can still follow.
  template <class = void>
  void fits(const char* field, std::uint64_t at, std::uint64_t n, std::uint64_t item_bytes) const {
    if (sat_mul(n, item_bytes) > remaining())
      reject(field, at, "claims ", n, " entries of ", item_bytes, "+ bytes, but only ", remaining(), " bytes follow");
  }
  /// Checks the meta size stated at `begin` against the bytes the meta data block really spans.
  template <class = void>
  void meta_end(std::uint64_t begin, std::uint32_t& meta_size) const {
    if (pos_ - begin != meta_size)
      reject("meta size", begin, "states ", meta_size,
             " bytes, but the meta data (meta size through channel names) spans ", pos_ - begin, " bytes");
  }

 private:
  const std::uint8_t* data_;
  std::uint64_t size_, pos_ = 0;
  const std::string& name_;
};

/// Appends header fields to a byte vector, refusing what the file cannot represent.
class bonn_writer {
 public:
  explicit bonn_writer(const std::string& name) : name_(name) {}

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

  void signature(const std::string& s, std::initializer_list<const char*>) {
    bytes_.insert(bytes_.end(), s.begin(), s.end());
  }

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
  void i32(const char*, const std::int32_t& v) {
    std::uint32_t b = 0;
    std::memcpy(&b, &v, sizeof b);
    append_u32(b);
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
  template <class = void>
  void fixed_string(const char* field, const std::string& s, std::size_t n) {
    if (s.size() > n - 1)
      reject(field, offset(), "is ", s.size(), " bytes; the field is char[", n, "], so at most ", n - 1,
             " bytes plus a NUL (shorten it)");
    if (s.find('\0') != std::string::npos) reject(field, offset(), "contains a NUL byte, which would end it early");
    bytes_.insert(bytes_.end(), s.begin(), s.end());
    bytes_.insert(bytes_.end(), n - s.size(), std::uint8_t(0));
  }
  template <class = void>
  void sized_string(const char* field, const std::string& s) {
    u32(field, s.size());
    bytes_.insert(bytes_.end(), s.begin(), s.end());
  }
  template <class = void>
  std::size_t count(const char* field, std::size_t n, std::uint64_t /*item_bytes*/) {
    u32(field, n);
    return n;
  }
  void fits(const char*, std::uint64_t, std::uint64_t, std::uint64_t) const noexcept {}
  /// Patches the meta size now that the meta data block is complete.
  template <class = void>
  void meta_end(std::uint64_t begin, std::uint32_t& meta_size) {
    const std::uint64_t n = offset() - begin;
    if (n > 0xffffffffu)
      reject("meta size", begin, "the meta data (XML, channel names) spans ", n, " bytes, more than a u32 holds");
    meta_size = std::uint32_t(n);
    store_le32(bytes_.data() + begin, meta_size);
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
    store_le32(b, v);
    bytes_.insert(bytes_.end(), b, b + 4);
  }

  std::vector<std::uint8_t> bytes_;
  const std::string& name_;
};

/// The field order of an FMF header, from the signature through `cols` (FORMATS.md), for either direction.

/// The common header fields, from the signature through the rotations block (FORMATS.md), for either
/// direction (`bonn_reader` / `bonn_writer`). `Info` has the members signature, meta_size, version, meta,
/// sampling, width, height (`fmf_info`, `dfmf_info`). `accepted` are the signatures the caller reads.
/// Also checks what both directions share: one light list for all views, nV == nL, a non-empty image.
template <class Io, class Info>
void walk_common_header(Io& io, Info& h, std::initializer_list<const char*> accepted) {
  io.signature(h.signature, accepted);
  const bool has_rotations = h.signature.back() == 'R';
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
}

// ---------------------------------------------------------------------------------------------------------
// Factor values.

/// The scalar type a file scalar size decodes to without loss.
template <int Size>
using stored_scalar = std::conditional_t<Size == 8, double, float>;

template <int Size>
stored_scalar<Size> load_scalar(const std::uint8_t* p) noexcept {
  if constexpr (Size == 2) return half_to_float(std::uint16_t(p[0] | p[1] << 8));
  else if constexpr (Size == 4) return load_le_f32(p);
  else return load_le_f64(p);
}

/// Decodes the first `out.cols()` of `stride` values in each of `out.rows()` rows starting at byte `begin`.
/// `row0` is the first row's number in the field, for messages.
template <int Size, class Matrix>
void decode_rows(const std::uint8_t* data, std::uint64_t begin, index_t stride, Matrix& out, const char* field,
                 const std::string& name, index_t row0 = 0) {
  using real = typename Matrix::Scalar;
  for (index_t r = 0; r < out.rows(); ++r) {
    const std::uint64_t row_at = begin + std::uint64_t(r) * std::uint64_t(stride) * Size;
    for (index_t c = 0; c < out.cols(); ++c) {
      const auto x = load_scalar<Size>(data + row_at + std::uint64_t(c) * Size);
      if (!std::isfinite(x))
        fail(errc::invalid_input, name, ": field '", field, "' at byte ", row_at + std::uint64_t(c) * Size, ": row ",
             row0 + r, ", component ", c, " is not finite (NaN or ±inf)");
      if constexpr (sizeof(real) < sizeof(x)) {
        if (std::fabs(x) > double(std::numeric_limits<real>::max()))
          fail(errc::invalid_input, name, ": field '", field, "' at byte ", row_at + std::uint64_t(c) * Size, ": row ",
               row0 + r, ", component ", c, " = ", x, " does not fit a float; read with Real = double");
      }
      out(r, c) = real(x);
    }
  }
}

/// U, Σ and VΣ of one factor block (FMF: the whole BTF; DFMF: one channel), as decoded.
template <class Real>
struct factor_block {
  typename tsvd_btf<Real>::matrix u, vs;
  typename tsvd_btf<Real>::vector sigma;
  tsvd_btf<Real> to_btf(const angular_sampling& s, index_t width, index_t height, index_t channels,
                        const btf_metadata& meta) {
    return tsvd_btf<Real>(std::move(u), std::move(sigma), std::move(vs), s, width, height, channels, meta);
  }
};

/// The size of the BTF a read of `share` returns: the whole `width` × `height`, or the share's texels as count × 1.
inline std::pair<index_t, index_t> share_size(texel_share share, index_t width, index_t height,
                                              const std::string& name) {
  share.check(name.c_str());
  if (share.whole()) return {width, height};
  const index_t n = share.count(width * height);
  if (n < 1)
    fail(errc::invalid_argument, name, ": texel share ", share.part, " of ", share.parts, " of ", width * height,
         " texels is empty (more parts than texels)");
  return {n, 1};
}

/// Whether the k values of S at `s_at` are finite and fit `Real` (btflib writes f16 overflow as inf).
template <class Real, int Size>
bool stored_sigma_usable(const std::uint8_t* data, std::uint64_t s_at, index_t k) noexcept {
  for (index_t i = 0; i < k; ++i) {
    const double s = double(load_scalar<Size>(data + s_at + std::uint64_t(i) * Size));
    if (!std::isfinite(s) || std::fabs(s) > double(std::numeric_limits<Real>::max())) return false;
  }
  return true;
}

/// `stored_sigma_usable` for a file's scalar size (2, 4 or 8).
template <class Real>
bool sigma_block_usable(const std::uint8_t* data, std::uint64_t s_at, index_t k, int size) noexcept {
  if (size == 2) return stored_sigma_usable<Real, 2>(data, s_at, k);
  if (size == 4) return stored_sigma_usable<Real, 4>(data, s_at, k);
  return stored_sigma_usable<Real, 8>(data, s_at, k);
}

/// Decodes the first k of `stride` components of S[stride], U[rows × stride], SxV[cols × stride] from `s_at`;
/// of SxV only the rows of `share`.
template <class Real, int Size>
factor_block<Real> decode_factor_block(const std::uint8_t* data, std::uint64_t s_at, index_t stride, index_t k,
                                       index_t rows, index_t cols, const std::string& name, texel_share share = {}) {
  const std::uint64_t u_at = s_at + std::uint64_t(stride) * Size;
  const std::uint64_t v_at = u_at + std::uint64_t(rows) * std::uint64_t(stride) * Size;
  const index_t first = share.first(cols);
  factor_block<Real> f;
  f.u.resize(rows, k);
  f.vs.resize(share.count(cols), k);
  decode_rows<Size>(data, u_at, stride, f.u, "U", name);
  decode_rows<Size>(data, v_at + std::uint64_t(first) * std::uint64_t(stride) * Size, stride, f.vs, "SxV", name, first);
  // S is informational (readers ignore it, Σ is folded into SxV). When it is not usable — btflib writes
  // f16 overflow as inf — take σ_i = ‖SxV column i‖, which equals σ_i for orthonormal V (of a share: the
  // share's part, which a distributed reader sums).
  f.sigma.resize(k);
  if (stored_sigma_usable<Real, Size>(data, s_at, k)) {
    for (index_t i = 0; i < k; ++i) f.sigma(i) = Real(load_scalar<Size>(data + s_at + std::uint64_t(i) * Size));
  } else {
    for (index_t i = 0; i < k; ++i)
      f.sigma(i) = Real(std::min(f.vs.col(i).template cast<double>().norm(), double(std::numeric_limits<Real>::max())));
  }
  return f;
}

/// Encodes a finite value as a file scalar; false when it exceeds the scalar type's range.
inline bool store_scalar(double v, int size, std::uint8_t* out) noexcept {
  switch (size) {
    case 2: {
      const std::uint16_t h = half_from_double(v);
      if ((h & 0x7c00u) == 0x7c00u) return false;
      store_le16(out, h);
      return true;
    }
    case 4:
      if (std::fabs(v) > double(std::numeric_limits<float>::max())) return false;
      store_le32(out, float_bits(float(v)));
      return true;
    default: {
      std::uint64_t b = 0;
      std::memcpy(&b, &v, sizeof b);
      store_le64(out, b);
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
void encode_rows(Out& out, const Matrix& m, int size, const char* field, const std::string& name, index_t row0 = 0) {
  std::uint8_t b[8];
  for (index_t r = 0; r < m.rows(); ++r)
    for (index_t c = 0; c < m.cols(); ++c) {
      const double v = double(m(r, c));
      if (!std::isfinite(v))
        fail(errc::invalid_input, name, ": cannot write field '", field, "': row ", row0 + r, ", component ", c,
             " is not finite (NaN or ±inf)");
      if (!store_scalar(v, size, b))
        fail(errc::invalid_input, name, ": cannot write field '", field, "': row ", row0 + r, ", component ", c, " = ",
             v, " exceeds the range of ", size == 2 ? "f16 (±65504)" : "f32", "; write with a larger scalar_size");
      out.put(b, std::size_t(size));
    }
}

/// S, U and SxV of `btf` (an FMF body or one DFMF channel) as file scalars of `size` bytes.
template <class Real, class Sink>
void write_factor_block(Sink& sink, const tsvd_btf<Real>& btf, int size, const std::string& name) {
  chunked_output<Sink> out(sink);
  std::uint8_t b[8];
  for (index_t i = 0; i < btf.sigma().size(); ++i) {
    const double s = double(btf.sigma()(i));
    if (!std::isfinite(s))
      fail(errc::invalid_input, name, ": cannot write field 'S': singular value ", i, " is not finite");
    if (!store_scalar(s, size, b)) {  // documented in fmf_write_options: S beyond the type's range becomes +inf
      if (size == 2) store_le16(b, 0x7c00u);
      else store_le32(b, 0x7f800000u);
    }
    out.put(b, std::size_t(size));
  }
  encode_rows(out, btf.eigen_abrdfs(), size, "U", name);
  encode_rows(out, btf.eigen_textures(), size, "SxV", name);
  out.flush();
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
BTFX_END_NAMESPACE
