#include <btfx/io/image_folder.hpp>
#include <btfx/io/image_io.hpp>

#include <catch2/catch.hpp>

#include "../test_support.hpp"

#include <stb/stb_image_write.h>

#include <cstdio>
#include <filesystem>
#include <fstream>

using btfx::index_t;
using Catch::Matchers::Contains;

namespace {

/// 8-bit code of channel c at texel t of image i (all 256 codes appear across the set).
unsigned code(index_t i, index_t t, index_t c) { return unsigned((37 * i + 11 * t + 101 * c) % 256); }

/// Writes a 3-direction folder of 8×8 8-bit PNGs, one per (light, view), named `name(l, v)`.
template <class Name>
void write_folder(const std::string& dir, index_t n, Name name) {
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  for (index_t v = 0; v < n; ++v)
    for (index_t l = 0; l < n; ++l) {
      btfx::image<float> img(8, 8, 3);
      for (index_t t = 0; t < 64; ++t)
        for (index_t c = 0; c < 3; ++c) img.planes()(t, c) = float(double(code(l + n * v, t, c)) / 255.0);
      btfx::write_png(img, dir + "/" + name(l, v), 8);
    }
}

const double thetas[3] = {0, 30, 60}, phis[3] = {0, 90, 240};

}  // namespace

TEST_CASE("UBO2003 names parse with the separators and decimals the sets use", "[io][image_folder]") {
  double a = 0, b = 0, c = 0, d = 0;
  REQUIRE(btfx::parse_ubo2003_name("WoolPKNT256_00084_tl015_pl000_tv015_pv120.jpg", a, b, c, d));
  CHECK((a == 15 && b == 0 && c == 15 && d == 120));
  REQUIRE(btfx::parse_ubo2003_name("tl075 pl345 tv060 pv022.5.png", a, b, c, d));
  CHECK((a == 75 && b == 345 && c == 60 && d == 22.5));
  CHECK_FALSE(btfx::parse_ubo2003_name("scan_000.png", a, b, c, d));
}

TEST_CASE("an image folder imports to a BTF whose values are the sRGB-decoded pixels", "[io][image_folder]") {
  const std::string dir = btfx_test::data_path("folder_list");
  write_folder(dir, 3,
               [](index_t l, index_t v) { return "img_" + std::to_string(l) + "_" + std::to_string(v) + ".png"; });
  {
    std::ofstream list(dir + "/sampling.txt");
    list << "# theta_l phi_l theta_v phi_v file\n";
    for (index_t v = 0; v < 3; ++v)
      for (index_t l = 0; l < 3; ++l)
        list << thetas[l] << " " << phis[l] << " " << thetas[v] << " " << phis[v] << " img_" << l << "_" << v
             << ".png\n";
  }
  const btfx::image_folder f = btfx::read_sampling_list(dir + "/sampling.txt");
  REQUIRE(f.sampling.light_count() == 3);
  REQUIRE(f.sampling.view_count() == 3);
  CHECK(btfx::rad_to_deg(f.sampling.lights[2].theta) == Approx(60));
  btfx::compression_params p;
  p.components = 27;  // full rank (27 rows): the import must reproduce every value
  p.block_columns = 5;
  const auto btf = btfx::import_image_folder<double>(f, p, {}, btfx_test::data_path(""));
  REQUIRE(btf.width() == 8);
  REQUIRE(btf.height() == 8);
  double worst = 0;
  for (index_t v = 0; v < 3; ++v)
    for (index_t l = 0; l < 3; ++l)
      for (index_t t = 0; t < 64; ++t)
        for (index_t c = 0; c < 3; ++c) {
          const double expect = btfx::srgb_decode(double(code(l + 3 * v, t, c)) / 255.0);
          worst = std::max(worst, std::abs(btf.value(t % 8, t / 8, c, l, v) - expect));
        }
  CHECK(worst < 1e-9);

  // The same images under UBO2003 names, matched against a sampling given by the caller.
  const std::string ubo = btfx_test::data_path("folder_ubo");
  auto ubo_name = [](index_t l, index_t v) {
    char b[64];
    std::snprintf(b, sizeof b, "mat_%05d_tl%03d_pl%03d_tv%03d_pv%03d.png", int(l + 3 * v), int(thetas[l]), int(phis[l]),
                  int(thetas[v]), int(phis[v]));
    return std::string(b);
  };
  write_folder(ubo, 3, ubo_name);
  const auto g = btfx::find_ubo2003_images(ubo, f.sampling);
  for (index_t i = 0; i < 9; ++i) CHECK(std::filesystem::path(g.paths[size_t(i)]).filename() == ubo_name(i % 3, i / 3));
  std::filesystem::remove(ubo + "/" + ubo_name(1, 2));
  CHECK_THROWS_WITH(btfx::find_ubo2003_images(ubo, f.sampling), Contains("no image for light 1") && Contains("view 2"));
  CHECK_THROWS_WITH(btfx::find_ubo2003_images(ubo, btfx::angular_sampling::ubo2003()),
                    Contains("not in the 'ubo2003' sampling"));
  std::filesystem::remove_all(ubo);
  std::filesystem::remove_all(dir);
}

TEST_CASE("image folders: JPEG pixels, sizes and malformed lists", "[io][image_folder]") {
  const std::string dir = btfx_test::data_path("folder_bad");
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  // A flat 16×16 JPEG decodes to its colour (±1 code: the DCT of a constant block is exact up to rounding).
  std::vector<unsigned char> px(16 * 16 * 3);
  for (size_t i = 0; i < px.size(); ++i) px[i] = (i % 3 == 0) ? 200 : (i % 3 == 1) ? 90 : 30;
  REQUIRE(stbi_write_jpg((dir + "/flat.jpg").c_str(), 16, 16, 3, px.data(), 95));
  const auto img = btfx::read_display_image(dir + "/flat.jpg");
  REQUIRE(img.channels() == 3);
  for (index_t t = 0; t < img.texels(); ++t) {
    CHECK(std::abs(double(img.planes()(t, 0)) * 255 - 200) <= 1.01);
    CHECK(std::abs(double(img.planes()(t, 2)) * 255 - 30) <= 1.01);
  }
  {
    std::ofstream list(dir + "/bad.txt");
    list << "0 0 0 0 flat.jpg\n30 0 zero 0 x.png\n";
  }
  CHECK_THROWS_WITH(btfx::read_sampling_list(dir + "/bad.txt"), Contains("line 2"));
  {
    std::ofstream list(dir + "/twice.txt");
    list << "0 0 0 0 flat.jpg\n0 0 0 0 flat.jpg\n";
  }
  CHECK_THROWS_WITH(btfx::read_sampling_list(dir + "/twice.txt"), Contains("listed twice"));
  {
    std::ofstream list(dir + "/missing.txt");
    list << "0 0 0 0 flat.jpg\n30 0 0 0 flat.jpg\n";  // 2 lights, 1 view: fine; 2 views need 4 images
    list << "0 0 30 0 flat.jpg\n";
  }
  CHECK_THROWS_WITH(btfx::read_sampling_list(dir + "/missing.txt"), Contains("not listed"));
  // Two sizes in one set.
  btfx::write_png(btfx::image<float>(8, 8, 3, 0.5f), dir + "/small.png", 8);
  {
    std::ofstream list(dir + "/sizes.txt");
    list << "0 0 0 0 flat.jpg\n30 0 0 0 small.png\n";
  }
  const auto f = btfx::read_sampling_list(dir + "/sizes.txt");
  CHECK_THROWS_WITH(btfx::image_folder_source(f, btfx_test::data_path("")), Contains("one size"));
  // A header that claims 30000×30000 (2^29.7 pixels) is refused before stb allocates 2.7 GB for it.
  {
    std::vector<unsigned char> bytes;
    auto sink = [](void* ctx, void* data, int n) {
      auto* out = static_cast<std::vector<unsigned char>*>(ctx);
      out->insert(out->end(), static_cast<unsigned char*>(data), static_cast<unsigned char*>(data) + n);
    };
    REQUIRE(stbi_write_jpg_to_func(sink, &bytes, 16, 16, 3, px.data(), 95));
    std::size_t sof = 2;
    while (sof + 9 < bytes.size() && !(bytes[sof] == 0xff && bytes[sof + 1] == 0xc0)) ++sof;
    REQUIRE(sof + 9 < bytes.size());
    for (std::size_t at : {sof + 5, sof + 7}) {  // height, then width, big-endian
      bytes[at] = 30000 >> 8;
      bytes[at + 1] = 30000 & 0xff;
    }
    CHECK_THROWS_WITH(btfx::detail::decode_jpeg(bytes, "huge.jpg"),
                      Contains("huge.jpg") && Contains("30000x30000") && Contains("2^28 pixels"));
  }
  std::filesystem::remove_all(dir);
}
