#include <btfx/io/dfmf.hpp>
#include <btfx/io/fmf.hpp>

#include <catch2/catch.hpp>

#include "../test_support.hpp"
#include "bonn_bytes.hpp"

#include <cmath>
#include <cstdio>

using btfx::index_t;
using Catch::Matchers::Contains;
using namespace btfx_test;

namespace {

// A tiny !DFMF08FCR file built byte by byte: the common header of the FMF tests, colour model 11 with a mean
// and matrix, then three channels with K = 2, 1, 3 (f32).
struct dtiny {
  static constexpr int channels = 3, rows = tiny::dirs * tiny::dirs, cols = tiny::cols;
  static constexpr int k[channels] = {2, 1, 3};
  static constexpr float mean[3] = {0.125f, 0.25f, -0.5f};
  static constexpr float matrix[9] = {1, 2, 3, 4, 5, 6, 7, 8, 9};
  // Dyadic values: exact in f16, f32, f64.
  static float u(int c, int r, int i) { return 0.25f * float(r + 1) - 0.125f * float(i) + 0.0625f * float(c); }
  static float sxv(int c, int t, int i) { return 0.5f * float(t) - float(i) + 0.25f * float(c) - 1.0f; }
  static float sigma(int c, int i) { return 4.0f - float(i) + float(c); }
  static constexpr std::size_t common_end = tiny::views_at + 4 + tiny::dirs * (12 + tiny::dirs * 8) + 8 + 4 + 36;
  static constexpr std::size_t model_at = common_end + 4;
  static constexpr std::size_t channel0_at = common_end + 4 + 4 + 12 + 36;
  static std::size_t channel_bytes(int c) { return 13 + std::size_t(k[c]) * (1 + rows + cols) * 4; }
};

struct dtiny_spec {
  std::string signature = "!DFMF08FCR";
  std::int32_t model = 11;
  std::uint8_t scalar_size[3] = {4, 4, 4};
  std::uint32_t k0 = 2;               // channel 0's K field
  std::int64_t rows = -1, cols = -1;  // channel 1's fields; -1: consistent
};

bytes build_dtiny(const dtiny_spec& s = {}) {
  bytes b;
  put_tiny_common(b, s.signature);
  put_u32(b, 3);  // K_max
  put_u32(b, std::uint32_t(s.model));
  for (float x : dtiny::mean) put_f32(b, x);
  for (float x : dtiny::matrix) put_f32(b, x);
  for (int c = 0; c < dtiny::channels; ++c) {
    put_u8(b, s.scalar_size[c]);
    put_u32(b, c == 0 ? s.k0 : std::uint32_t(dtiny::k[c]));
    put_u32(b, c == 1 && s.rows >= 0 ? std::uint32_t(s.rows) : std::uint32_t(dtiny::rows));
    put_u32(b, c == 1 && s.cols >= 0 ? std::uint32_t(s.cols) : std::uint32_t(dtiny::cols));
    for (int i = 0; i < dtiny::k[c]; ++i) put_f32(b, dtiny::sigma(c, i));
    for (int r = 0; r < dtiny::rows; ++r)
      for (int i = 0; i < dtiny::k[c]; ++i) put_f32(b, dtiny::u(c, r, i));
    for (int t = 0; t < dtiny::cols; ++t)
      for (int i = 0; i < dtiny::k[c]; ++i) put_f32(b, dtiny::sxv(c, t, i));
  }
  return b;
}

/// The tiny file's BTF through the public types.
btfx::dfmf_btf<float> dtiny_btf() {
  using plane = btfx::tsvd_btf<float>;
  std::vector<plane> planes;
  for (int c = 0; c < dtiny::channels; ++c) {
    plane::matrix u(dtiny::rows, dtiny::k[c]), vs(dtiny::cols, dtiny::k[c]);
    plane::vector sigma(dtiny::k[c]);
    for (int i = 0; i < dtiny::k[c]; ++i) {
      sigma(i) = dtiny::sigma(c, i);
      for (int r = 0; r < dtiny::rows; ++r) u(r, i) = dtiny::u(c, r, i);
      for (int t = 0; t < dtiny::cols; ++t) vs(t, i) = dtiny::sxv(c, t, i);
    }
    planes.emplace_back(u, sigma, vs, tiny_sampling(), tiny::width, tiny::height, 1);
  }
  btfx::colour_transform ct;
  ct.model = btfx::colour_model::ylog_u_over_y;
  std::copy(std::begin(dtiny::mean), std::end(dtiny::mean), ct.mean.begin());
  std::copy(std::begin(dtiny::matrix), std::end(dtiny::matrix), ct.matrix.begin());
  return btfx::dfmf_btf<float>(std::move(planes), ct, tiny_metadata());
}

void expect_dfmf_error(const bytes& b, btfx::errc code, std::initializer_list<const char*> parts) {
  expect_layout_error([&] { (void)btfx::decode_dfmf<float>(b.data(), b.size(), {}, "sample.btf"); }, code, parts);
}

/// btf.hh's decoding of model 11 written out independently (without its [0, 1] clamp).
std::array<double, 3> btf_hh_model11(double c0, double c1, double c2) {
  const double y = std::exp(c0) - 1e-5, u = c1 * y + 1e-5, v = c2 * y + 1e-5;
  return {y + 1.13983 * v, y - 0.39465 * u - 0.5806 * v, y + 2.03211 * u};
}

}  // namespace

TEST_CASE("a hand-made DFMF08FCR file decodes field by field", "[io][dfmf]") {
  const bytes b = build_dtiny();
  REQUIRE(b.size() == dtiny::channel0_at + dtiny::channel_bytes(0) + dtiny::channel_bytes(1) + dtiny::channel_bytes(2));
  const btfx::dfmf_info h = btfx::decode_dfmf_info(b.data(), b.size());
  CHECK(h.signature == "!DFMF08FCR");
  CHECK(h.meta_size == tiny::meta_size);
  CHECK(h.version == 4);
  CHECK(h.meta.measurement_setup == "gonioreflectometer");
  CHECK(h.meta.image_sensor == "camera");
  CHECK(h.meta.light_source == "led");
  CHECK(h.meta.ppmm == 12.5f);
  CHECK(h.meta.rgb_scale == std::array<float, 3>{1.0f, 0.5f, 2.0f});
  CHECK(h.meta.cosine_included);
  CHECK(h.meta.xml == "<x/>");
  CHECK(h.meta.channel_names == std::vector<std::string>{"R", "G", "B"});
  REQUIRE(h.sampling.view_count() == 2);
  REQUIRE(h.sampling.light_count() == 2);
  for (int i = 0; i < 2; ++i) {
    CHECK(h.sampling.views[size_t(i)].theta == double(tiny::theta[i]));
    CHECK(h.sampling.views[size_t(i)].phi == double(tiny::phi[i]));
    CHECK(h.sampling.lights[size_t(i)].theta == double(tiny::theta[i]));
    CHECK(h.sampling.lights[size_t(i)].phi == double(tiny::phi[i]));
  }
  CHECK(h.width == tiny::width);
  CHECK(h.height == tiny::height);
  REQUIRE(h.meta.rotations.size() == 1);
  for (int i = 0; i < 9; ++i) CHECK(h.meta.rotations[0][size_t(i)] == tiny::rotation[i]);
  CHECK_FALSE(h.meta.dynamic_range_log);
  CHECK(h.max_components_field == 3);
  CHECK(h.colour_model_field == 11);
  CHECK(h.colour.model == btfx::colour_model::ylog_u_over_y);
  for (int i = 0; i < 3; ++i) CHECK(h.colour.mean[size_t(i)] == dtiny::mean[i]);
  for (int i = 0; i < 9; ++i) CHECK(h.colour.matrix[size_t(i)] == dtiny::matrix[i]);
  CHECK(h.channels == 3);
  CHECK(h.scalar_size == 4);
  REQUIRE(h.channel_blocks.size() == 3);
  std::size_t at = dtiny::channel0_at;
  for (int c = 0; c < 3; ++c) {
    const auto& ch = h.channel_blocks[size_t(c)];
    CHECK(ch.scalar_size == 4);
    CHECK(ch.components == dtiny::k[c]);
    CHECK(ch.rows == dtiny::rows);
    CHECK(ch.cols == dtiny::cols);
    CHECK(ch.header_offset == at);
    CHECK(ch.data_offset == at + 13);
    at += dtiny::channel_bytes(c);
  }
  CHECK(h.file_size == b.size());

  const auto d = btfx::decode_dfmf<double>(b.data(), b.size());
  REQUIRE(d.channels() == 3);
  CHECK(d.max_components() == 3);
  for (int c = 0; c < 3; ++c) {
    const auto& p = d.channel(c);
    REQUIRE(p.components() == dtiny::k[c]);
    for (int i = 0; i < dtiny::k[c]; ++i) {
      CHECK(p.sigma()(i) == double(dtiny::sigma(c, i)));
      for (int r = 0; r < dtiny::rows; ++r) CHECK(p.eigen_abrdfs()(r, i) == double(dtiny::u(c, r, i)));
      for (int t = 0; t < dtiny::cols; ++t) CHECK(p.eigen_textures()(t, i) == double(dtiny::sxv(c, t, i)));
    }
  }
  // Values: the dot product of U row l + nL·v and SxV row x + w·y (no y flip), then btf.hh's model 11.
  for (int t = 0; t < dtiny::cols; ++t)
    for (int l = 0; l < 2; ++l)
      for (int v = 0; v < 2; ++v) {
        double c[3];
        for (int ch = 0; ch < 3; ++ch) {
          c[ch] = 0;
          for (int i = 0; i < dtiny::k[ch]; ++i)
            c[ch] += double(dtiny::u(ch, l + 2 * v, i)) * double(dtiny::sxv(ch, t, i));
          CHECK(d.stored_value(ch, t, l, v) == Approx(c[ch]).epsilon(1e-14));
        }
        double rgb[3];
        d.decode(t, l, v, rgb);
        const auto expect = btf_hh_model11(c[0], c[1], c[2]);
        for (int ch = 0; ch < 3; ++ch) CHECK(rgb[ch] == Approx(expect[size_t(ch)]).epsilon(1e-12).margin(1e-12));
      }
}

TEST_CASE("the DFMF writer reproduces the hand-made bytes exactly", "[io][dfmf]") {
  CHECK(btfx::encode_dfmf(dtiny_btf()) == build_dtiny());
  const std::string path = data_path("dfmf_tiny.btf");
  btfx::write_dfmf(dtiny_btf(), path);
  CHECK(slurp(path) == build_dtiny());
  CHECK(btfx::bonn_file_kind(path) == "dfmf");
  std::remove(path.c_str());
}

TEMPLATE_TEST_CASE("DFMF round trips for every scalar size, version and colour model", "[io][dfmf]", float, double) {
  const auto src = dtiny_btf();
  for (int size : {2, 4, 8})
    for (std::uint32_t version : {1u, 2u, 3u, 4u})
      for (auto model : {btfx::colour_model::rgb, btfx::colour_model::ylog_u_over_y, btfx::colour_model::pca}) {
        CAPTURE(size, version, int(model));
        std::vector<btfx::tsvd_btf<float>> planes = src.planes();
        btfx::colour_transform ct = src.colour();
        ct.model = model;
        btfx::btf_metadata m = src.metadata();
        if (version < 2) m.cosine_included = false;
        if (version < 3) m.xml.clear();
        const btfx::dfmf_btf<float> in(planes, ct, m);
        btfx::dfmf_write_options o;
        o.scalar_size = size;
        o.version = version;
        const bytes b = btfx::encode_dfmf(in, o);
        const auto out = btfx::decode_dfmf<TestType>(b.data(), b.size());
        CHECK(out.colour().model == model);
        CHECK(out.colour().matrix == ct.matrix);
        CHECK(out.metadata().xml == m.xml);
        CHECK(out.metadata().cosine_included == m.cosine_included);
        for (int c = 0; c < 3; ++c) {
          // The tiny values are dyadic: exact in every scalar size.
          CHECK(out.channel(c).eigen_abrdfs().template cast<double>() ==
                in.channel(c).eigen_abrdfs().template cast<double>());
          CHECK(out.channel(c).eigen_textures().template cast<double>() ==
                in.channel(c).eigen_textures().template cast<double>());
        }
        CHECK(btfx::encode_dfmf(out, o) == b);  // and back to the same bytes
      }
}

TEST_CASE("DFMF max_components loads at most K components per channel", "[io][dfmf]") {
  const bytes b = build_dtiny();
  btfx::dfmf_read_options o;
  o.max_components = 2;
  const auto d = btfx::decode_dfmf<float>(b.data(), b.size(), o);
  CHECK(d.components(0) == 2);
  CHECK(d.components(1) == 1);
  CHECK(d.components(2) == 2);
  const auto full = btfx::decode_dfmf<float>(b.data(), b.size());
  CHECK(d.channel(2).eigen_textures() == full.channel(2).eigen_textures().leftCols(2));
}

TEST_CASE("DFMF strict reading: each layout problem names its field and byte offset", "[io][dfmf]") {
  using btfx::errc;
  const bytes good = build_dtiny();
  REQUIRE_NOTHROW(btfx::decode_dfmf<float>(good.data(), good.size()));
  SECTION("signatures: FMF and DFMF readers refuse each other's files") {
    dtiny_spec s;
    s.signature = "!FMF12FCER";
    expect_dfmf_error(build_dtiny(s), errc::format, {"'signature' at byte 0", "!FMF12FCER", "!DFMF08FCR"});
    CHECK_THROWS_WITH(btfx::decode_fmf<float>(good.data(), good.size()), Contains("'!DFMF08FCR'"));
    bytes b = good;
    b[5] = '9';
    expect_dfmf_error(b, errc::format, {"'signature' at byte 0", "!DFMF98FCR"});
  }
  SECTION("meta size") {
    bytes b = good;
    set_u32(b, tiny::sig_len, tiny::meta_size + 4);
    expect_dfmf_error(b, errc::format, {"'meta size' at byte 10", "295"});
  }
  SECTION("colour models outside the sheet") {
    for (std::int32_t m : {5, 8, 13, -1}) {
      dtiny_spec s;
      s.model = m;
      const std::string where = "'colour model' at byte " + std::to_string(dtiny::model_at);
      expect_dfmf_error(build_dtiny(s), errc::format, {where.c_str(), std::to_string(m).c_str()});
    }
  }
  SECTION("scalar sizes") {
    dtiny_spec s;
    s.scalar_size[0] = 3;
    const std::string at0 = "'scalar size' at byte " + std::to_string(dtiny::channel0_at);
    expect_dfmf_error(build_dtiny(s), errc::format, {at0.c_str(), "channel 0"});
    dtiny_spec t;
    t.scalar_size[1] = 8;  // its data still is f32: the mixed size is caught first
    const std::string at1 = "'scalar size' at byte " + std::to_string(dtiny::channel0_at + dtiny::channel_bytes(0));
    expect_dfmf_error(build_dtiny(t), errc::format, {at1.c_str(), "channel 1", "one scalar size"});
  }
  SECTION("K = 0, rows, cols") {
    dtiny_spec s;
    s.k0 = 0;
    expect_dfmf_error(build_dtiny(s), errc::format, {"'component count'", "channel 0", "K = 0"});
    dtiny_spec r;
    r.rows = 5;
    expect_dfmf_error(build_dtiny(r), errc::format, {"'rows'", "channel 1", "lights·views"});
    dtiny_spec c;
    c.cols = 7;
    expect_dfmf_error(build_dtiny(c), errc::format, {"'cols'", "channel 1", "width·height"});
  }
  SECTION("trailing bytes, and a K that claims more than the file holds") {
    bytes b = good;
    b.push_back(0);
    const std::string where = "'SxV' at byte " + std::to_string(good.size());
    expect_dfmf_error(b, errc::format, {where.c_str(), "1 trailing bytes", "channel 2"});
    dtiny_spec s;
    s.k0 = 0xffffffffu;  // 4 G components in a 1 kB file: rejected before any allocation
    expect_dfmf_error(build_dtiny(s), errc::format, {"'S'", "channel 0", "truncated"});
  }
  SECTION("non-finite factor values") {
    bytes b = good;
    set_u32(b, dtiny::channel0_at + 13 + 2 * 4, 0x7fc00000u);  // NaN at channel 0's U(0, 0)
    expect_dfmf_error(b, errc::invalid_input, {"'U'", "not finite"});
  }
}

TEST_CASE("DFMF strict reading: every truncation of a valid file throws btfx::error", "[io][dfmf]") {
  const bytes good = build_dtiny();
  for (std::size_t n = 0; n < good.size(); ++n) {
    CAPTURE(n);
    CHECK_THROWS_AS(btfx::decode_dfmf<float>(good.data(), n), btfx::error);
  }
}

TEST_CASE("the DFMF writer refuses what the file cannot hold", "[io][dfmf]") {
  auto d = dtiny_btf();
  btfx::dfmf_write_options o;
  o.scalar_size = 3;
  CHECK_THROWS_WITH(btfx::encode_dfmf(d, o), Contains("scalar_size"));
  d.metadata().dynamic_range_log = true;
  CHECK_THROWS_WITH(btfx::encode_dfmf(d), Contains("dynamic-range"));
  // Two channels cannot be written without channel names (readers would assume three).
  const auto two = btfx::dfmf_btf<float>({d.channel(0), d.channel(1)}, btfx::colour_transform{}, tiny_metadata());
  o.scalar_size = 4;
  o.version = 3;
  CHECK_THROWS_WITH(btfx::encode_dfmf(two, o), Contains("version 4"));
  o.version = 4;
  const bytes b = btfx::encode_dfmf(two, o);
  CHECK(btfx::decode_dfmf<float>(b.data(), b.size()).channels() == 2);
  // f16 cannot hold 1e5.
  auto big = dtiny_btf();
  auto planes = big.planes();
  auto vs = planes[0].eigen_textures();
  vs(0, 0) = 1e5f;
  planes[0] = planes[0].with_eigen_textures(vs, tiny::width, tiny::height);
  o.scalar_size = 2;
  CHECK_THROWS_WITH(btfx::encode_dfmf(btfx::dfmf_btf<float>(planes, big.colour()), o), Contains("f16"));
}
