// read_scans (pipeline/read_scans.hpp): scans above the size limit are binned as they are read, after the
// saturation count and the colour correction, and prepare_scans carries on from there at scan dpi / binning.
#include <btfx/device/four_orientation_scan.hpp>
#include <btfx/device/simulated_colour_checker.hpp>
#include <btfx/device/simulated_scanner.hpp>
#include <btfx/io/image_io.hpp>
#include <btfx/pipeline/read_scans.hpp>

#include "../io/image_samples.hpp"
#include "support.hpp"

#include <catch2/catch.hpp>

#include <string>
#include <vector>

using btfx::index_t;

namespace {
/// Four raw 16-bit PNG scans of leather at 1200 dpi, every scanner effect on (192² pixels), named `name`_0.png …
/// (one name per test case: ctest runs them in parallel).
std::vector<std::string> leather_scan_files(const std::string& name) {
  btfx::simulated_scanner_params sp;
  sp.size = 48;
  sp.seed = 5;
  btfx::realistic_scanner<btfx::sim::leather> scanner(btfx::sim::leather{}, sp);
  btfx::scan_request req;
  req.dpi = 1200;
  const btfx::image_set raw = btfx::four_orientation_scan(scanner, req, [&](double phi) { scanner.place(phi); }).images;
  std::vector<std::string> files;
  for (size_t o = 0; o < 4; ++o) {
    files.push_back(btfx_test::data_path(name + "_" + std::to_string(o * 90) + ".png"));
    btfx::write_image(raw[o], files.back());
  }
  return files;
}
}  // namespace

TEST_CASE("read_scans bins large scans as it reads them, after the saturation count and the colour correction",
          "[pipeline]") {
  const std::vector<std::string> files = leather_scan_files("read_scans");
  const btfx::btf_file sample = btfx_test::pipeline_sample();
  btfx::pipeline_params p;
  p.preparation.scan_dpi = 1200, p.preparation.texel_dpi = 300;
  p.preparation.calibration = btfx::calibrate_colour(btfx::sim::colour_checker_scan({})).correction;
  p.preparation.register_scans = true;

  // Below the limit: read whole, nothing done yet.
  const btfx::raw_scans whole = btfx::read_scans(files, sample, p);
  CHECK(whole.binned == 1);
  CHECK(!whole.calibrated);
  for (size_t o = 0; o < 4; ++o) CHECK(whole.images[o].planes() == btfx::read_image(files[o]).planes());

  // Above it: binned to 600 dpi (twice the texel pitch), linearised before the sum, saturation counted raw.
  p.preparation.bin_above_pixels = 1000;
  CHECK(btfx::scan_binning(192, 192, p.preparation, 300) == 2);
  const btfx::raw_scans binned = btfx::read_scans(files, sample, p);
  REQUIRE(binned.binned == 2);
  CHECK(binned.calibrated);
  for (size_t o = 0; o < 4; ++o) {
    btfx::image<float> linear = btfx::read_image(files[o]);
    CHECK(binned.saturated[o] == btfx::detail::saturated_fraction(linear));
    p.preparation.calibration->apply(linear);
    const btfx::image<float> expected = io_test::binned(linear, 2);
    REQUIRE((binned.images[o].width() == 96 && binned.images[o].height() == 96));
    CHECK((binned.images[o].planes() - expected.planes()).cwiseAbs().maxCoeff() <= 1e-6f);
  }

  // prepare_scans registers them at 600 dpi: the same texels as from the whole scans, to a few percent.
  const btfx::prepared_scans a = btfx::prepare_scans(whole, sample, p), b = btfx::prepare_scans(binned, sample, p);
  CHECK(b.binned == 2);
  CHECK(b.registration->factor == 2);
  CHECK(a.registration->factor == 4);
  REQUIRE(a.images[0].width() > 40);
  const index_t w = std::min(a.images[0].width(), b.images[0].width()),
                h = std::min(a.images[0].height(), b.images[0].height());
  CHECK(std::abs(a.images[0].width() - b.images[0].width()) <= 1);
  for (size_t o = 0; o < 4; ++o) {
    double diff = 0, mean = 0;
    for (index_t y = 2; y + 2 < h; ++y)
      for (index_t x = 2; x + 2 < w; ++x)
        for (index_t c = 0; c < 3; ++c) {
          diff += std::abs(double(a.images[o](x, y, c)) - double(b.images[o](x, y, c)));
          mean += std::abs(double(a.images[o](x, y, c)));
        }
    INFO("scan " << o * 90 << "°: mean |binned − whole| / mean = " << diff / mean);
    CHECK(diff / mean < 0.04);  // measured 0.010–0.026
  }
}

TEST_CASE("read_scans counts saturated pixels raw, so prepare_scans still refuses a clipped binned scan",
          "[pipeline][hard]") {
  std::vector<std::string> files = leather_scan_files("read_scans_clipped");
  btfx::image<float> img = btfx::read_image(files[1]);
  for (index_t t = 0; t < img.texels() / 20; ++t) img.planes()(t, 0) = 1.f;  // 5 % clipped in red
  btfx::write_image(img, files[1]);
  btfx::pipeline_params p;
  p.preparation.scan_dpi = 1200, p.preparation.texel_dpi = 300, p.preparation.register_scans = true;
  p.preparation.bin_above_pixels = 1000;
  const btfx::btf_file sample = btfx_test::pipeline_sample();
  btfx::raw_scans raw = btfx::read_scans(files, sample, p);
  REQUIRE(raw.binned == 2);
  CHECK(raw.saturated[1] >= 0.049);
  CHECK_THAT(btfx_test::error_of([&] { btfx::prepare_scans(std::move(raw), sample, p); }),
             Catch::Contains("read_scans_clipped_90.png") && Catch::Contains("% of its pixels are saturated"));
}
