#pragma once
// Byte-by-byte builders for hand-made Bonn .btf files (tests/io/fmf.cpp, tests/io/dfmf.cpp): independent of
// the library's writer, so the tests check the layout, not a round trip.
#include <btfx/btf/metadata.hpp>
#include <btfx/core/error.hpp>
#include <btfx/core/angular_sampling.hpp>

#include <algorithm>
#include <array>
#include <cstdint>
#include <cstring>
#include <fstream>
#include <initializer_list>
#include <iterator>
#include <string>
#include <vector>

#include <catch2/catch.hpp>

namespace btfx_test {

using bytes = std::vector<std::uint8_t>;

inline void put_u8(bytes& b, std::uint8_t v) { b.push_back(v); }
inline void put_u16(bytes& b, std::uint16_t v) {
  b.push_back(std::uint8_t(v & 0xff));
  b.push_back(std::uint8_t(v >> 8));
}
inline void put_u32(bytes& b, std::uint32_t v) {
  for (int i = 0; i < 4; ++i) b.push_back(std::uint8_t((v >> (8 * i)) & 0xff));
}
inline void put_f32(bytes& b, float f) {
  std::uint32_t u;
  std::memcpy(&u, &f, 4);
  put_u32(b, u);
}
inline void put_text(bytes& b, const std::string& s) { b.insert(b.end(), s.begin(), s.end()); }
inline void put_char80(bytes& b, const std::string& s) {
  put_text(b, s);
  b.insert(b.end(), 80 - s.size(), 0);
}
inline void put_sized(bytes& b, const std::string& s) {
  put_u32(b, std::uint32_t(s.size()));
  put_text(b, s);
}
inline void set_u32(bytes& b, std::size_t at, std::uint32_t v) {
  for (int i = 0; i < 4; ++i) b[at + std::size_t(i)] = std::uint8_t((v >> (8 * i)) & 0xff);
}

inline bytes slurp(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return bytes(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}

/// Known values of the tiny file: 3 channels, 2 symmetric directions, 3×2 texels, K = 2.
struct tiny {
  static constexpr int channels = 3, width = 3, height = 2, k = 2;
  static constexpr int dirs = 2, rows = channels * dirs * dirs, cols = width * height;
  // (θ, φ) radians; exactly representable, so double(float) round-trips.
  static constexpr float theta[dirs] = {0.0f, 0.5f}, phi[dirs] = {0.0f, -1.25f};
  static float u(int r, int c) { return c == 0 ? 0.25f * float(r + 1) : -0.125f * float(r); }
  static float sxv(int t, int c) { return c == 0 ? float(t + 1) : 0.5f * float(t) - 1.0f; }
  static constexpr float sigma[k] = {4.0f, 2.0f};
  static constexpr float rotation[9] = {1, 0, 0, 0, 0, -1, 0, 1, 0};
  // Meta size: size 4 + version 4 + 3·80 + ppmm 4 + rgb 12 + cosine 4 + (4 + 4 "<x/>") + count 4 + 3·(4 + 1).
  static constexpr std::uint32_t meta_size = 4 + 4 + 240 + 4 + 12 + 4 + 8 + 4 + 15;  // 295
  static constexpr std::size_t sig_len = 10;
  static constexpr std::size_t views_at = sig_len + meta_size;  // the view count field
};

/// The common header of the tiny file (signature through rotations), as FORMATS.md lays it out.
inline void put_tiny_common(bytes& b, const std::string& signature, std::size_t lights = tiny::dirs) {
  put_text(b, signature);
  put_u32(b, tiny::meta_size);
  put_u32(b, 4);  // version
  put_char80(b, "gonioreflectometer");
  put_char80(b, "camera");
  put_char80(b, "led");
  put_f32(b, 12.5f);                                     // ppmm
  put_f32(b, 1.0f), put_f32(b, 0.5f), put_f32(b, 2.0f);  // rgb_scale
  put_u32(b, 1);                                         // cosine flag
  put_sized(b, "<x/>");
  put_u32(b, 3);
  put_sized(b, "R"), put_sized(b, "G"), put_sized(b, "B");
  put_u32(b, tiny::dirs);  // views
  for (int v = 0; v < tiny::dirs; ++v) {
    put_f32(b, tiny::theta[v]), put_f32(b, tiny::phi[v]);
    put_u32(b, std::uint32_t(lights));
    for (std::size_t l = 0; l < lights; ++l) put_f32(b, tiny::theta[l]), put_f32(b, tiny::phi[l]);
  }
  put_u32(b, tiny::width), put_u32(b, tiny::height);
  if (signature.back() == 'R') {
    put_u32(b, 1);
    for (float x : tiny::rotation) put_f32(b, x);
  }
}

/// The tiny file's metadata and sampling through the public types (no FMF12 fields).
inline btfx::btf_metadata tiny_metadata() {
  btfx::btf_metadata m;
  m.measurement_setup = "gonioreflectometer";
  m.image_sensor = "camera";
  m.light_source = "led";
  m.ppmm = 12.5f;
  m.rgb_scale = {1.0f, 0.5f, 2.0f};
  m.cosine_included = true;
  m.xml = "<x/>";
  m.channel_names = {"R", "G", "B"};
  std::array<float, 9> rot;
  std::copy(std::begin(tiny::rotation), std::end(tiny::rotation), rot.begin());
  m.rotations = {rot};
  return m;
}
inline btfx::angular_sampling tiny_sampling() {
  std::vector<btfx::direction> dirs;
  for (int i = 0; i < tiny::dirs; ++i) dirs.push_back({double(tiny::theta[i]), double(tiny::phi[i])});
  return btfx::angular_sampling::symmetric("tiny", dirs);
}

/// Runs `decode` on a file named sample.btf and expects a btfx::error of `code` naming a field and a byte
/// offset, whose message contains every one of `parts`.
template <class Decode>
void expect_layout_error(Decode decode, btfx::errc code, std::initializer_list<const char*> parts) {
  using Catch::Matchers::Contains;
  try {
    decode();
    FAIL("decoding did not throw");
  } catch (const btfx::error& e) {
    CAPTURE(e.what());
    CHECK(e.code() == code);
    CHECK_THAT(e.what(), Contains("sample.btf: field '"));
    CHECK_THAT(e.what(), Contains(" at byte "));
    for (const char* p : parts) CHECK_THAT(e.what(), Contains(p));
  }
}

}  // namespace btfx_test
