#pragma once
/// \file
/// \brief Big- and little-endian loads and stores that do not depend on the host's byte order.

#include <btfx/core/config.hpp>

#include <cstdint>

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

}  // namespace detail
BTFX_END_NAMESPACE
