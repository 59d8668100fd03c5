#include <btfx/io/fmf.hpp>

#include <btfx/btf.hpp>

#include <catch2/catch.hpp>

#include "../test_support.hpp"
#include "bonn_bytes.hpp"

#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <iterator>
#include <random>
#include <unistd.h>

using btfx::index_t;
using Catch::Matchers::Contains;

namespace {

using namespace btfx_test;

// ---------------------------------------------------------------------------------------------------------
// A tiny FMF12FCER file built byte by byte, independently of the library's writer.

/// Variations of the tiny file for the failure cases.
struct tiny_spec {
  std::string signature = "!FMF12FCER";
  std::size_t lights = tiny::dirs;  // nV = 2; fewer lights make nV ≠ nL
  int header_version = 2;
  std::uint32_t k0 = tiny::k, k1 = tiny::k;
  std::uint8_t scalar_size = 4;
  std::int64_t rows = -1, cols = -1;  // -1: the consistent value
};

bytes build_tiny(const tiny_spec& s = {}) {
  bytes b;
  put_tiny_common(b, s.signature, s.lights);
  if (s.signature == "!FMF12FCER") {
    put_u8(b, std::uint8_t(s.header_version));
    put_u32(b, 0);                           // dynamic range flag
    put_u32(b, 2), put_u32(b, 1);            // height map 2×1
    put_u16(b, 0x3c00), put_u16(b, 0xc000);  // f16 1.0, -2.0
  }
  const auto rows = s.rows >= 0 ? std::uint32_t(s.rows) : std::uint32_t(3 * s.lights * tiny::dirs);
  const auto cols = s.cols >= 0 ? std::uint32_t(s.cols) : std::uint32_t(tiny::cols);
  put_u32(b, s.k0), put_u8(b, s.scalar_size), put_u32(b, s.k1), put_u32(b, rows), put_u32(b, cols);
  for (float x : tiny::sigma) put_f32(b, x);
  for (std::uint32_t r = 0; r < rows; ++r)
    for (int c = 0; c < tiny::k; ++c) put_f32(b, tiny::u(int(r), c));
  for (std::uint32_t t = 0; t < cols; ++t)
    for (int c = 0; c < tiny::k; ++c) put_f32(b, tiny::sxv(int(t), c));
  return b;
}

constexpr std::size_t tiny_u_bytes = tiny::rows * tiny::k * 4, tiny_sxv_bytes = tiny::cols * tiny::k * 4;

/// The tiny file's BTF, made through the public types (not through the reader).
btfx::tsvd_btf<float> tiny_btf() {
  using btf = btfx::tsvd_btf<float>;
  btf::matrix u(tiny::rows, tiny::k), vs(tiny::cols, tiny::k);
  for (int r = 0; r < tiny::rows; ++r)
    for (int c = 0; c < tiny::k; ++c) u(r, c) = tiny::u(r, c);
  for (int t = 0; t < tiny::cols; ++t)
    for (int c = 0; c < tiny::k; ++c) vs(t, c) = tiny::sxv(t, c);
  btf::vector sigma(tiny::k);
  sigma << tiny::sigma[0], tiny::sigma[1];
  btfx::btf_metadata m = tiny_metadata();
  m.height_map_width = 2;
  m.height_map_height = 1;
  m.height_map = {1.0f, -2.0f};
  return btf(u, sigma, vs, tiny_sampling(), tiny::width, tiny::height, 3, m);
}

void expect_fmf_error(const bytes& b, btfx::errc code, std::initializer_list<const char*> parts) {
  expect_layout_error([&] { (void)btfx::decode_fmf<float>(b.data(), b.size(), {}, "sample.btf"); }, code, parts);
}

template <class Real>
btfx::tsvd_btf<Real> random_btf(index_t k, index_t width, index_t height, bool rotations, unsigned seed) {
  using btf = btfx::tsvd_btf<Real>;
  std::srand(seed);
  const auto smp = btfx::angular_sampling::symmetric(
      "three", {btfx::direction::from_degrees(0, 0), btfx::direction::from_degrees(30, 45),
                btfx::direction::from_degrees(60, -120)});
  const index_t rows = 3 * 3 * 3;
  typename btf::matrix u = btf::matrix::Random(rows, k), vs = btf::matrix::Random(width * height, k);
  typename btf::vector sigma(k);
  for (index_t i = 0; i < k; ++i) sigma(i) = Real(10.0 / double(i + 1));
  btfx::btf_metadata m;
  m.measurement_setup = "setup " + std::to_string(seed);
  m.xml = "<measurement seed=\"" + std::to_string(seed) + "\"/>";
  m.channel_names = {"X", "Y", "Z"};
  m.ppmm = 3.25f;
  m.cosine_included = false;
  if (rotations) m.rotations = {{1, 2, 3, 4, 5, 6, 7, 8, 9}, {0, 1, 0, -1, 0, 0, 0, 0, 1}};
  return btf(u, sigma, vs, smp, width, height, 3, m);
}

/// |a − b| within the rounding of a `size`-byte scalar (relative, plus the smallest f16 subnormal step).
template <class MA, class MB>
void check_close(const MA& a, const MB& b, int size) {
  REQUIRE(a.rows() == b.rows());
  REQUIRE(a.cols() == b.cols());
  const double rel = size == 2 ? std::ldexp(1.0, -11) : size == 4 ? std::ldexp(1.0, -24) : 0.0;
  for (index_t r = 0; r < a.rows(); ++r)
    for (index_t c = 0; c < a.cols(); ++c) {
      const double x = double(a(r, c)), y = double(b(r, c));
      CAPTURE(r, c, x, y);
      CHECK(std::fabs(x - y) <= rel * std::fabs(x) + (size == 2 ? std::ldexp(1.0, -25) : 0.0));
    }
}

bool exists(const std::string& path) { return ::access(path.c_str(), F_OK) == 0; }

}  // namespace

// ---------------------------------------------------------------------------------------------------------

TEST_CASE("f16 conversion matches known IEEE binary16 bit patterns", "[io][fmf]") {
  using btfx::detail::float_to_half;
  using btfx::detail::half_from_double;
  using btfx::detail::half_to_float;
  const float inf = std::numeric_limits<float>::infinity();
  // Exact values both ways.
  struct pattern {
    std::uint16_t h;
    float f;
  };
  const std::vector<pattern> exact = {{0x0000, 0.0f},
                                      {0x3c00, 1.0f},
                                      {0xc000, -2.0f},
                                      {0x3555, 0.333251953125f},
                                      {0x7bff, 65504.0f},
                                      {0xfbff, -65504.0f},
                                      {0x0400, std::ldexp(1.0f, -14)},
                                      {0x0001, std::ldexp(1.0f, -24)},
                                      {0x03ff, 1023 * std::ldexp(1.0f, -24)},
                                      {0x8001, -std::ldexp(1.0f, -24)},
                                      {0x7c00, inf},
                                      {0xfc00, -inf}};
  for (const auto& [h, f] : exact) {
    CAPTURE(h, f);
    CHECK(half_to_float(h) == f);
    CHECK(float_to_half(f) == h);
  }
  CHECK(float_to_half(-0.0f) == 0x8000);
  CHECK(std::signbit(half_to_float(0x8000)));
  // Rounding to nearest, ties to even.
  CHECK(float_to_half(1.0f + std::ldexp(1.0f, -11)) == 0x3c00);                          // tie, down to even
  CHECK(float_to_half(1.0f + 3 * std::ldexp(1.0f, -11)) == 0x3c02);                      // tie, up to even
  CHECK(float_to_half(1.0f + std::ldexp(1.0f, -11) + std::ldexp(1.0f, -20)) == 0x3c01);  // just above a tie
  CHECK(float_to_half(65519.0f) == 0x7bff);
  CHECK(float_to_half(65520.0f) == 0x7c00);  // rounds to inf
  CHECK(float_to_half(1e10f) == 0x7c00);
  CHECK(float_to_half(std::ldexp(1.0f, -25)) == 0x0000);  // tie between 0 and the smallest subnormal
  CHECK(float_to_half(std::ldexp(1.1f, -25)) == 0x0001);
  CHECK(float_to_half(3 * std::ldexp(1.0f, -25)) == 0x0002);                      // 1.5 units: tie, up to even
  CHECK(float_to_half(std::ldexp(1.0f, -14) - std::ldexp(1.0f, -25)) == 0x0400);  // into the normals
  CHECK(float_to_half(std::ldexp(1.0f, -40)) == 0x0000);
  CHECK(float_to_half(-std::ldexp(1.0f, -40)) == 0x8000);
  // One rounding from double (via float it would round twice: 1 + 2^-11 + 2^-30 → float 1 + 2^-11 → tie → 1).
  CHECK(half_from_double(1.0 + std::ldexp(1.0, -11) + std::ldexp(1.0, -30)) == 0x3c01);
  {
    btfx_test::fp_traps_off guard;
    const float nan = std::numeric_limits<float>::quiet_NaN();
    const std::uint16_t h = float_to_half(nan);
    CHECK((h & 0x7c00) == 0x7c00);
    CHECK((h & 0x03ff) != 0);
    CHECK(std::isnan(half_to_float(0x7e00)));
    CHECK(std::isnan(half_to_float(0xfc01)));  // signalling pattern still reads as NaN
  }
  // Every non-NaN pattern survives half → float → half.
  int mismatches = 0;
  for (std::uint32_t h = 0; h < 0x10000; ++h) {
    if ((h & 0x7c00) == 0x7c00 && (h & 0x3ff) != 0) continue;
    if (float_to_half(half_to_float(std::uint16_t(h))) != h) ++mismatches;
  }
  CHECK(mismatches == 0);
}

TEST_CASE("a hand-made FMF12FCER file decodes field by field", "[io][fmf]") {
  const bytes b = build_tiny();
  REQUIRE(b.size() == 599);  // 10 + 295 + 60 + 8 + 40 + 17 + 17 + 8 + 96 + 48
  const auto btf = btfx::decode_fmf<float>(b.data(), b.size(), {}, "tiny.btf");
  const auto& m = btf.metadata();
  CHECK(m.measurement_setup == "gonioreflectometer");
  CHECK(m.image_sensor == "camera");
  CHECK(m.light_source == "led");
  CHECK(m.ppmm == 12.5f);
  CHECK(m.rgb_scale == std::array<float, 3>{1.0f, 0.5f, 2.0f});
  CHECK(m.cosine_included);
  CHECK(m.xml == "<x/>");
  CHECK(m.channel_names == std::vector<std::string>{"R", "G", "B"});
  REQUIRE(m.rotations.size() == 1);
  for (int i = 0; i < 9; ++i) CHECK(m.rotations[0][std::size_t(i)] == tiny::rotation[i]);
  CHECK_FALSE(m.dynamic_range_log);
  CHECK(m.height_map_width == 2);
  CHECK(m.height_map_height == 1);
  CHECK(m.height_map == std::vector<float>{1.0f, -2.0f});

  REQUIRE(btf.sampling().view_count() == 2);
  REQUIRE(btf.sampling().light_count() == 2);
  for (int i = 0; i < 2; ++i) {
    CHECK(btf.sampling().views[std::size_t(i)].theta == double(tiny::theta[i]));
    CHECK(btf.sampling().views[std::size_t(i)].phi == double(tiny::phi[i]));
    CHECK(btf.sampling().lights[std::size_t(i)].theta == double(tiny::theta[i]));
    CHECK(btf.sampling().lights[std::size_t(i)].phi == double(tiny::phi[i]));
  }
  CHECK(btf.width() == 3);
  CHECK(btf.height() == 2);
  CHECK(btf.channels() == 3);
  CHECK(btf.components() == 2);
  CHECK(btf.sigma()(0) == 4.0f);
  CHECK(btf.sigma()(1) == 2.0f);
  for (int r = 0; r < tiny::rows; ++r)
    for (int c = 0; c < tiny::k; ++c) CHECK(btf.eigen_abrdfs()(r, c) == tiny::u(r, c));
  for (int t = 0; t < tiny::cols; ++t)
    for (int c = 0; c < tiny::k; ++c) CHECK(btf.eigen_textures()(t, c) == tiny::sxv(t, c));
  // Texel (x, y) is file column x + w·y, y = 0 the first stored image row (no flip);
  // row (c, l, v) is c + nC·(l + nL·v).
  for (int y = 0; y < tiny::height; ++y)
    for (int x = 0; x < tiny::width; ++x)
      for (int v = 0; v < 2; ++v)
        for (int l = 0; l < 2; ++l)
          for (int c = 0; c < 3; ++c) {
            const int row = c + 3 * (l + 2 * v), texel = x + tiny::width * y;
            const double expect =
                double(tiny::u(row, 0)) * tiny::sxv(texel, 0) + double(tiny::u(row, 1)) * tiny::sxv(texel, 1);
            CHECK(btf.value(x, y, c, l, v) == expect);
          }

  const btfx::fmf_info info = btfx::decode_fmf_info(b.data(), b.size());
  CHECK(info.signature == "!FMF12FCER");
  CHECK(info.meta_size == tiny::meta_size);
  CHECK(info.version == 4);
  CHECK(info.header_version == 2);
  CHECK(info.component_fields == std::array<std::uint32_t, 2>{2, 2});
  CHECK(info.scalar_size == 4);
  CHECK(info.components == 2);
  CHECK(info.channels == 3);
  CHECK(info.rows == 12);
  CHECK(info.cols == 6);
  CHECK(info.width == 3);
  CHECK(info.height == 2);
  CHECK(info.data_offset == b.size() - 8 - tiny_u_bytes - tiny_sxv_bytes);
  CHECK(info.file_size == b.size());
}

TEST_CASE("the writer reproduces the hand-made bytes exactly", "[io][fmf]") {
  const bytes expect = build_tiny();
  const bytes got = btfx::encode_fmf(tiny_btf());
  REQUIRE(got.size() == expect.size());
  std::size_t first_diff = got.size();
  for (std::size_t i = 0; i < got.size(); ++i)
    if (got[i] != expect[i]) {
      first_diff = i;
      break;
    }
  CHECK(first_diff == got.size());

  const std::string path = btfx_test::data_path("fmf_tiny.btf");
  btfx::write_fmf(tiny_btf(), path);
  CHECK(slurp(path) == expect);
  const btfx::fmf_info info = btfx::read_fmf_info(path);
  CHECK(info.meta_size == tiny::meta_size);
  CHECK(info.rows == 12);
  const auto back = btfx::read_fmf<double>(path);
  CHECK(back.eigen_textures()(5, 1) == double(tiny::sxv(5, 1)));
  std::remove(path.c_str());
}

TEMPLATE_TEST_CASE("round trips for every signature and scalar size", "[io][fmf]", float, double) {
  using Real = TestType;
  struct variant {
    btfx::fmf_signature signature;
    int scalar_size;
  };
  const std::vector<variant> variants = {{btfx::fmf_signature::fmf12fcer, 2}, {btfx::fmf_signature::fmf12fcer, 4},
                                         {btfx::fmf_signature::fmf12fcer, 8}, {btfx::fmf_signature::fmf06fc, 4},
                                         {btfx::fmf_signature::fmf06fcr, 4},  {btfx::fmf_signature::fmf06fcr, 2},
                                         {btfx::fmf_signature::fmf06fc, 8}};
  unsigned seed = 10;
  for (const variant& var : variants) {
    const bool rotations = var.signature != btfx::fmf_signature::fmf06fc;
    auto btf = random_btf<Real>(3, 4, 5, rotations, ++seed);
    if (var.signature == btfx::fmf_signature::fmf12fcer) {
      btf.metadata().dynamic_range_log = true;
      btf.metadata().height_map_width = 1;
      btf.metadata().height_map_height = 3;
      btf.metadata().height_map = {0.5f, -0.25f, 1024.0f};  // exact in f16
    }
    btfx::fmf_write_options w;
    w.signature = var.signature;
    w.scalar_size = var.scalar_size;
    CAPTURE(btfx::to_string(var.signature), var.scalar_size);
    const bytes b = btfx::encode_fmf(btf, w);
    CHECK(std::string(b.begin(), b.begin() + long(std::strlen(btfx::to_string(var.signature)))) ==
          btfx::to_string(var.signature));
    const auto back = btfx::decode_fmf<Real>(b.data(), b.size());
    CHECK(back.components() == 3);
    CHECK(back.width() == 4);
    CHECK(back.height() == 5);
    CHECK(back.channels() == 3);
    check_close(btf.eigen_abrdfs(), back.eigen_abrdfs(), var.scalar_size);
    check_close(btf.eigen_textures(), back.eigen_textures(), var.scalar_size);
    check_close(btf.sigma(), back.sigma(), var.scalar_size);
    if (var.scalar_size == 8 || (var.scalar_size == 4 && std::is_same_v<Real, float>)) {
      CHECK(back.eigen_abrdfs() == btf.eigen_abrdfs());
      CHECK(back.eigen_textures() == btf.eigen_textures());
    }
    for (std::size_t i = 0; i < 3; ++i) {
      CHECK(back.sampling().views[i].theta == double(float(btf.sampling().views[i].theta)));
      CHECK(back.sampling().lights[i].phi == double(float(btf.sampling().lights[i].phi)));
    }
    const auto& m = back.metadata();
    CHECK(m.measurement_setup == btf.metadata().measurement_setup);
    CHECK(m.xml == btf.metadata().xml);
    CHECK(m.channel_names == std::vector<std::string>{"X", "Y", "Z"});
    CHECK(m.ppmm == 3.25f);
    CHECK_FALSE(m.cosine_included);
    CHECK(m.rotations == btf.metadata().rotations);
    CHECK(m.dynamic_range_log == btf.metadata().dynamic_range_log);
    CHECK(m.height_map == btf.metadata().height_map);
    const btfx::fmf_info info = btfx::decode_fmf_info(b.data(), b.size());
    CHECK(info.scalar_size == var.scalar_size);
    CHECK(info.header_version == (var.signature == btfx::fmf_signature::fmf12fcer ? 2 : -1));
  }
}

TEST_CASE("older meta data versions drop their missing fields and derive the channel count", "[io][fmf]") {
  auto btf = random_btf<float>(2, 3, 3, true, 7);
  for (std::uint32_t version : {1u, 2u, 3u}) {
    btfx::fmf_write_options w;
    w.version = version;
    const bytes b = btfx::encode_fmf(btf, w);
    const auto back = btfx::decode_fmf<float>(b.data(), b.size());
    CHECK(back.channels() == 3);
    CHECK(back.metadata().channel_names == std::vector<std::string>{"R", "G", "B"});
    CHECK(back.metadata().xml == (version >= 3 ? btf.metadata().xml : std::string()));
    CHECK(back.metadata().cosine_included == false);
    CHECK(back.eigen_abrdfs() == btf.eigen_abrdfs());
    CHECK(btfx::decode_fmf_info(b.data(), b.size()).version == version);
  }
  btf.metadata().cosine_included = true;
  btfx::fmf_write_options v1, v2;
  v1.version = 1;
  v2.version = 2;
  const bytes b1 = btfx::encode_fmf(btf, v1), b2 = btfx::encode_fmf(btf, v2);
  CHECK_FALSE(btfx::decode_fmf<float>(b1.data(), b1.size()).metadata().cosine_included);  // no flag: not included
  CHECK(btfx::decode_fmf<float>(b2.data(), b2.size()).metadata().cosine_included);
  CHECK(btfx::decode_fmf_info(b1.data(), b1.size()).meta_size == 264);
  btfx::fmf_write_options bad;
  bad.version = 5;
  CHECK_THROWS_WITH(btfx::encode_fmf(btf, bad), Contains("version"));
}

TEST_CASE("f16 writing: singular values beyond the range become inf and are recovered from SxV", "[io][fmf]") {
  using btf_t = btfx::tsvd_btf<double>;
  // V orthonormal columns (scaled unit vectors), so ‖SxV column i‖ = σ_i.
  btf_t::matrix u = btf_t::matrix::Zero(3, 2), vs = btf_t::matrix::Zero(4, 2);
  u(0, 0) = 1, u(1, 1) = 1;
  vs(0, 0) = 60000, vs(2, 1) = 0.5;
  btf_t::vector sigma(2);
  sigma << 1e5, 0.5;  // 1e5 exceeds f16
  const auto smp = btfx::angular_sampling::symmetric("one", {btfx::direction{}});
  const btf_t btf(u, sigma, vs, smp, 2, 2, 3);
  btfx::fmf_write_options w;
  w.scalar_size = 2;
  const bytes b = btfx::encode_fmf(btf, w);
  const auto back = btfx::decode_fmf<double>(b.data(), b.size());
  CHECK(back.sigma()(0) == 60000.0);  // ‖SxV column 0‖
  CHECK(back.sigma()(1) == 0.5);
  // U or SxV beyond f16 is refused.
  btf_t big = btf;
  big.eigen_textures()(1, 0) = 70000;
  CHECK_THROWS_WITH(btfx::encode_fmf(big, w), Contains("'SxV'") && Contains("65504"));
}

TEST_CASE("strict reading: each layout problem names its field and byte offset", "[io][fmf]") {
  using btfx::errc;
  const bytes good = build_tiny();
  REQUIRE_NOTHROW(btfx::decode_fmf<float>(good.data(), good.size()));

  SECTION("unknown signatures") {
    bytes b = good;
    b[5] = '3';  // !FMF13FCER
    expect_fmf_error(b, errc::format, {"'signature' at byte 0", "!FMF13FCER"});
    bytes d = good;
    std::memcpy(d.data(), "!DFMF08FCR", 10);
    expect_fmf_error(d, errc::format, {"signature", "DFMF"});
    expect_fmf_error(bytes{}, errc::format, {"signature", "too short"});
  }
  SECTION("meta size off by one either way") {
    for (std::uint32_t wrong : {tiny::meta_size + 1, tiny::meta_size - 1}) {
      bytes b = good;
      set_u32(b, tiny::sig_len, wrong);
      expect_fmf_error(b, errc::format, {"'meta size' at byte 10", "295"});
    }
  }
  SECTION("unknown versions") {
    bytes b = good;
    set_u32(b, 14, 5);
    expect_fmf_error(b, errc::format, {"'version' at byte 14"});
    set_u32(b, 14, 0);
    expect_fmf_error(b, errc::format, {"'version'"});
  }
  SECTION("one light list for all views") {
    bytes b = good;
    // View 1's copy of light 0's φ: after nV (4), view 0 (8 + 4 + 16), view 1's θ, φ, nL (12) and light 0's θ (4).
    const std::size_t at = tiny::views_at + 4 + 28 + 12 + 4;
    set_u32(b, at, 0x3f800000u);                                                 // 1.0f instead of 0
    const std::string where = "'light list' at byte " + std::to_string(at - 4);  // the light's first byte
    expect_fmf_error(b, errc::format, {where.c_str(), "light 0 of view 1"});
  }
  SECTION("nV != nL") {
    tiny_spec s;
    s.lights = 1;
    expect_fmf_error(build_tiny(s), errc::format, {"'light count'", "btf.hh"});
  }
  SECTION("FMF12 header version 3") {
    tiny_spec s;
    s.header_version = 3;
    expect_fmf_error(build_tiny(s), errc::format, {"'header version'"});
  }
  SECTION("K == 0") {
    tiny_spec s;
    s.k0 = 0;
    expect_fmf_error(build_tiny(s), errc::format, {"'component count'", "K = 0"});
    s.k0 = 2;
    s.k1 = 0;
    expect_fmf_error(build_tiny(s), errc::format, {"'component count (repeated)'"});
  }
  SECTION("scalar size not 2/4/8") {
    for (int ss : {0, 1, 3, 16}) {
      tiny_spec s;
      s.scalar_size = std::uint8_t(ss);
      expect_fmf_error(build_tiny(s), errc::format, {"'scalar size'"});
    }
  }
  SECTION("rows != nC·nL·nV, cols != w·h") {
    tiny_spec s;
    s.rows = 13;
    expect_fmf_error(build_tiny(s), errc::format, {"'rows'", "channels·lights·views"});
    tiny_spec t;
    t.cols = 5;
    expect_fmf_error(build_tiny(t), errc::format, {"'cols'", "width·height"});
  }
  SECTION("trailing bytes and truncation") {
    bytes b = good;
    b.push_back(0);
    expect_fmf_error(b, errc::format, {"'SxV' at byte 599", "1 trailing bytes"});
    bytes c = good;
    c.pop_back();
    expect_fmf_error(c, errc::format, {"'SxV'", "truncated"});
    bytes d(good.begin(), good.end() - long(tiny_sxv_bytes + 5));
    expect_fmf_error(d, errc::format, {"'U'", "truncated"});
  }
  SECTION("smaller K of the two is the row stride") {
    tiny_spec s;
    s.k1 = 1;  // the data still holds two components per row: the length check catches it
    expect_fmf_error(build_tiny(s), errc::format, {"trailing"});
  }
  SECTION("non-finite values in U or SxV") {
    const std::size_t u_at = good.size() - tiny_sxv_bytes - tiny_u_bytes;
    bytes b = good;
    set_u32(b, u_at + 5 * 4, 0x7fc00000u);  // NaN at U(2, 1)
    const std::string where = "'U' at byte " + std::to_string(u_at + 20);
    expect_fmf_error(b, errc::invalid_input, {where.c_str(), "row 2, component 1", "not finite"});
    bytes c = good;
    set_u32(c, good.size() - 4, 0xff800000u);  // -inf at SxV(5, 1)
    expect_fmf_error(c, errc::invalid_input, {"'SxV'", "row 5, component 1"});
    bytes d = good;
    set_u32(d, tiny::views_at + 4, 0x7f800000u);  // inf view θ
    expect_fmf_error(d, errc::invalid_input, {"'view theta'"});
  }
}

TEST_CASE("strict reading: huge counts in small files never allocate", "[io][fmf]") {
  using btfx::errc;
  const bytes good = build_tiny();
  // Counts patched to 0xffffffff: each must be refused against the remaining bytes before anything is allocated
  // (a vector of 2^32 directions or strings would be tens of GB and throw std::bad_alloc, not btfx::error).
  struct patch {
    std::size_t at;
    const char* field;
  };
  const std::size_t xml_at = tiny::sig_len + 4 + 4 + 240 + 4 + 12 + 4;
  const std::size_t hm_at = tiny::views_at + 60 + 8 + 40 + 1 + 4;
  for (const patch& p :
       {patch{xml_at, "'xml'"}, patch{xml_at + 8, "'channel count'"}, patch{xml_at + 12, "'channel name'"},
        patch{tiny::views_at, "'view count'"}, patch{tiny::views_at + 12, "'light count'"},
        patch{tiny::views_at + 60 + 8, "'rotation count'"}, patch{hm_at, "'height map'"}}) {
    bytes b = good;
    set_u32(b, p.at, 0xffffffffu);
    if (p.at == hm_at) set_u32(b, p.at + 4, 0xffffffffu);
    CAPTURE(p.field);
    expect_fmf_error(b, errc::format, {p.field});
  }
  // A 4-billion-component claim fails the length check, not an allocation.
  bytes k = good;
  const std::size_t k_at = good.size() - tiny_sxv_bytes - tiny_u_bytes - 8 - 17;
  set_u32(k, k_at, 0xffffffffu);
  set_u32(k, k_at + 5, 0xffffffffu);
  expect_fmf_error(k, errc::format, {"'S'", "truncated"});
  // A version-1 file names no channels; rows claiming billions of them are refused by the length check
  // before a name is made for each (found by fuzz_fmf: 2^26 names, a 2 GB allocation).
  {
    btfx::fmf_write_options v1;
    v1.version = 1;
    bytes old = btfx::encode_fmf(random_btf<float>(2, 3, 3, true, 7), v1);
    const auto info = btfx::decode_fmf_info(old.data(), old.size());
    const std::uint64_t directions = std::uint64_t(info.rows) / std::uint64_t(info.channels);
    set_u32(old, info.data_offset - 8, std::uint32_t(0xffffffffu / directions * directions));
    expect_fmf_error(old, errc::format, {"'U'", "truncated"});
  }
  // Width and height of 2^32-1 each do not overflow cols = w·h.
  bytes wh = good;
  set_u32(wh, tiny::views_at + 60, 0xffffffffu);
  set_u32(wh, tiny::views_at + 64, 0xffffffffu);
  expect_fmf_error(wh, errc::format, {"'cols'"});

  // 100-byte files: a valid signature followed by garbage.
  bytes ff(100, 0xff);
  std::memcpy(ff.data(), "!FMF12FCER", 10);
  CHECK_THROWS_AS(btfx::decode_fmf<float>(ff.data(), ff.size()), btfx::error);
  bytes v1(100, 0xff);  // a plausible meta size and version, then 0xff everywhere
  std::memcpy(v1.data(), "!FMF06FC", 8);
  set_u32(v1, 8, 264);
  set_u32(v1, 12, 1);
  CHECK_THROWS_AS(btfx::decode_fmf<float>(v1.data(), v1.size()), btfx::error);
  std::mt19937 rng(42);
  for (int trial = 0; trial < 300; ++trial) {
    bytes g(100);
    for (auto& x : g) x = std::uint8_t(rng() & 0xff);
    const char* sig[] = {"!FMF12FCER", "!FMF06FCR", "!FMF06FC"};
    const char* s = sig[trial % 3];
    std::memcpy(g.data(), s, std::strlen(s));
    CAPTURE(trial);
    CHECK_THROWS_AS(btfx::decode_fmf<double>(g.data(), g.size()), btfx::error);
  }
}

TEST_CASE("strict reading: every truncation of a valid file throws btfx::error", "[io][fmf]") {
  for (const bytes& good : {build_tiny(), [] {
                              btfx::fmf_write_options w;
                              w.signature = btfx::fmf_signature::fmf06fc;
                              w.scalar_size = 2;
                              return btfx::encode_fmf(random_btf<float>(2, 2, 2, false, 3), w);
                            }()}) {
    REQUIRE_NOTHROW(btfx::decode_fmf<float>(good.data(), good.size()));
    for (std::size_t n = 0; n < good.size(); ++n) {
      CAPTURE(n);
      const bytes prefix(good.begin(), good.begin() + long(n));  // own allocation: overreads show under sanitizers
      CHECK_THROWS_AS(btfx::decode_fmf<float>(prefix.data(), prefix.size()), btfx::error);
    }
  }
}

TEST_CASE("max_components loads the first K columns of the full load", "[io][fmf]") {
  const auto btf = random_btf<double>(5, 3, 4, true, 99);
  for (int size : {2, 4, 8}) {
    btfx::fmf_write_options w;
    w.scalar_size = size;
    const bytes b = btfx::encode_fmf(btf, w);
    const auto full = btfx::decode_fmf<double>(b.data(), b.size());
    for (index_t k : {1, 2, 4}) {
      btfx::fmf_read_options r;
      r.max_components = k;
      const auto part = btfx::decode_fmf<double>(b.data(), b.size(), r);
      CHECK(part.components() == k);
      CHECK(part.eigen_abrdfs() == full.eigen_abrdfs().leftCols(k));
      CHECK(part.eigen_textures() == full.eigen_textures().leftCols(k));
      CHECK(part.sigma() == full.sigma().head(k));
    }
    btfx::fmf_read_options more;
    more.max_components = 50;
    CHECK(btfx::decode_fmf<double>(b.data(), b.size(), more).components() == 5);
    btfx::fmf_read_options negative;
    negative.max_components = -1;
    CHECK_THROWS_AS(btfx::decode_fmf<double>(b.data(), b.size(), negative), btfx::error);
    // The file length is still checked in full.
    btfx::fmf_read_options one;
    one.max_components = 1;
    const bytes cut(b.begin(), b.end() - 1);
    CHECK_THROWS_WITH(btfx::decode_fmf<double>(cut.data(), cut.size(), one), Contains("truncated"));
  }
}

TEST_CASE("the writer refuses what the file cannot hold", "[io][fmf]") {
  using btfx::errc;
  auto code_of = [](auto&& f) {
    try {
      f();
    } catch (const btfx::error& e) {
      return e.code();
    }
    FAIL("did not throw");
    return errc::device;
  };
  const auto good = tiny_btf();
  {  // nV != nL
    using btf_t = btfx::tsvd_btf<float>;
    btfx::angular_sampling s;
    s.views = {{0, 0}, {0.5, 1}};
    s.lights = {{0, 0}};
    const btf_t odd(btf_t::matrix::Ones(6, 1), btf_t::vector::Ones(1), btf_t::matrix::Ones(2, 1), s, 2, 1);
    CHECK_THROWS_WITH(btfx::encode_fmf(odd), Contains("'light count'") && Contains("btf.hh"));
    CHECK(code_of([&] { btfx::encode_fmf(odd); }) == errc::invalid_argument);
  }
  {  // strings beyond char[80]
    auto b = good;
    b.metadata().light_source = std::string(80, 'x');
    CHECK_THROWS_WITH(btfx::encode_fmf(b), Contains("'light_source'") && Contains("79"));
    b.metadata().light_source = std::string(79, 'x');
    CHECK_NOTHROW(btfx::encode_fmf(b));
  }
  {  // non-finite values
    auto b = good;
    {
      btfx_test::fp_traps_off guard;
      b.eigen_textures()(1, 0) = std::numeric_limits<float>::quiet_NaN();
    }
    CHECK_THROWS_WITH(btfx::encode_fmf(b), Contains("'SxV'") && Contains("not finite"));
    CHECK(code_of([&] { btfx::encode_fmf(b); }) == errc::invalid_input);
  }
  {  // rotations or FMF12 fields the signature lacks
    btfx::fmf_write_options w;
    w.signature = btfx::fmf_signature::fmf06fc;
    CHECK_THROWS_WITH(btfx::encode_fmf(good, w), Contains("FMF12"));  // the height map
    auto b = good;
    b.metadata().height_map.clear();
    b.metadata().height_map_width = b.metadata().height_map_height = 0;
    CHECK_THROWS_WITH(btfx::encode_fmf(b, w), Contains("rotations"));
    w.signature = btfx::fmf_signature::fmf06fcr;
    CHECK_NOTHROW(btfx::encode_fmf(b, w));
    b.metadata().height_map_width = 3;
    b.metadata().height_map_height = 1;
    CHECK_THROWS_WITH(btfx::encode_fmf(b), Contains("height map"));
  }
  {  // !FMF06FC whose meta size ends in 'R' would read as !FMF06FCR
    auto b = good;
    b.metadata().rotations.clear();
    b.metadata().height_map.clear();
    b.metadata().height_map_width = b.metadata().height_map_height = 0;
    b.metadata().xml = std::string(47, 'x');  // meta size 291 + 47 = 338 = 0x152
    btfx::fmf_write_options w;
    w.signature = btfx::fmf_signature::fmf06fc;
    CHECK_THROWS_WITH(btfx::encode_fmf(b, w), Contains("'meta size'") && Contains("0x52"));
    b.metadata().xml = std::string(48, 'x');
    const bytes ok = btfx::encode_fmf(b, w);
    CHECK(btfx::decode_fmf_info(ok.data(), ok.size()).meta_size == 339);
  }
  {  // bad options
    btfx::fmf_write_options w;
    w.scalar_size = 3;
    CHECK_THROWS_WITH(btfx::encode_fmf(good, w), Contains("scalar_size"));
  }
}

TEST_CASE("writing is atomic: failures leave no file and never touch an existing one", "[io][fmf]") {
  const auto btf = tiny_btf();
  const std::string missing = btfx_test::data_path("no_such_folder/out.btf");
  try {
    btfx::write_fmf(btf, missing);
    FAIL("writing into a missing folder did not throw");
  } catch (const btfx::error& e) {
    CHECK(e.code() == btfx::errc::io);
  }
  CHECK_FALSE(exists(missing));
  CHECK_FALSE(exists(btfx_test::data_path("no_such_folder")));

  const std::string path = btfx_test::data_path("fmf_atomic.btf");
  btfx::write_fmf(btf, path);
  const bytes before = slurp(path);
  REQUIRE(before == build_tiny());

  auto bad = btf;  // fails while the body streams out: after the temporary was created
  {
    btfx_test::fp_traps_off guard;
    bad.eigen_textures()(5, 1) = std::numeric_limits<float>::infinity();
  }
  CHECK_THROWS_AS(btfx::write_fmf(bad, path), btfx::error);
  CHECK(slurp(path) == before);
  CHECK(btfx_test::temporaries("fmf_atomic.btf").empty());
  auto bad_header = btf;  // fails before any file is created
  bad_header.metadata().image_sensor = std::string(100, 's');
  CHECK_THROWS_AS(btfx::write_fmf(bad_header, path), btfx::error);
  CHECK(slurp(path) == before);
  CHECK(btfx_test::temporaries("fmf_atomic.btf").empty());

  btfx::fmf_write_options w;
  w.scalar_size = 8;
  btfx::write_fmf(btf, path, w);
  CHECK(slurp(path) == btfx::encode_fmf(btf, w));
  CHECK(btfx::read_fmf_info(path).scalar_size == 8);
  CHECK(btfx::read_fmf<float>(path).eigen_abrdfs() == btf.eigen_abrdfs());
  std::remove(path.c_str());

  CHECK_THROWS_WITH(btfx::read_fmf<float>(btfx_test::data_path("fmf_missing.btf")), Contains("cannot open"));
  const std::string empty = btfx_test::data_path("fmf_empty.btf");
  { std::ofstream(empty, std::ios::binary); }
  CHECK_THROWS_WITH(btfx::read_fmf_info(empty), Contains("signature"));
  std::remove(empty.c_str());
}
