#pragma once
/// \file
/// \brief Big- and little-endian loads and stores that do not depend on the host's byte order (the one set
/// used by the image files and the Bonn `.btf` files).

#include <btfx/core/config.hpp>

#include <cstdint>
#include <cstring>

BTFX_BEGIN_NAMESPACE
namespace detail {

inline std::uint16_t load_be16(const unsigned char* p) noexcept {
  return static_cast<std::uint16_t>((unsigned(p[0]) << 8) | unsigned(p[1]));
}
inline void store_be16(unsigned char* p, unsigned v) noexcept {
  p[0] = static_cast<unsigned char>((v >> 8) & 0xffu);
  p[1] = static_cast<unsigned char>(v & 0xffu);
}
inline std::uint32_t load_be32(const unsigned char* p) noexcept {
  return (std::uint32_t(p[0]) << 24) | (std::uint32_t(p[1]) << 16) | (std::uint32_t(p[2]) << 8) | std::uint32_t(p[3]);
}
inline std::uint32_t load_le32(const unsigned char* p) noexcept {
  return (std::uint32_t(p[3]) << 24) | (std::uint32_t(p[2]) << 16) | (std::uint32_t(p[1]) << 8) | std::uint32_t(p[0]);
}
inline void store_le32(unsigned char* p, std::uint32_t v) noexcept {
  for (int i = 0; i < 4; ++i) p[i] = static_cast<unsigned char>((v >> (8 * i)) & 0xffu);
}
inline std::uint16_t load_le16(const unsigned char* p) noexcept {
  return static_cast<std::uint16_t>(unsigned(p[0]) | (unsigned(p[1]) << 8));
}
inline void store_le16(unsigned char* p, unsigned v) noexcept {
  p[0] = static_cast<unsigned char>(v & 0xffu);
  p[1] = static_cast<unsigned char>((v >> 8) & 0xffu);
}
inline std::uint64_t load_le64(const unsigned char* p) noexcept {
  return std::uint64_t(load_le32(p)) | (std::uint64_t(load_le32(p + 4)) << 32);
}
inline void store_le64(unsigned char* p, std::uint64_t v) noexcept {
  for (int i = 0; i < 8; ++i) p[i] = static_cast<unsigned char>((v >> (8 * i)) & 0xffu);
}
/// The bits of an IEEE binary32 / binary64 value (the host's float formats are IEEE; only byte order varies).
inline std::uint32_t float_bits(float f) noexcept {
  std::uint32_t b = 0;
  std::memcpy(&b, &f, sizeof b);
  return b;
}
inline std::uint64_t double_bits(double d) noexcept {
  std::uint64_t b = 0;
  std::memcpy(&b, &d, sizeof b);
  return b;
}
inline float load_le_f32(const unsigned char* p) noexcept {
  const std::uint32_t b = load_le32(p);
  float f = 0;
  std::memcpy(&f, &b, sizeof f);
  return f;
}
inline double load_le_f64(const unsigned char* p) noexcept {
  const std::uint64_t b = load_le64(p);
  double d = 0;
  std::memcpy(&d, &b, sizeof d);
  return d;
}

}  // namespace detail
BTFX_END_NAMESPACE
