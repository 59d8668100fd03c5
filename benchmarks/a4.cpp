// The paper's scale (docs/performance.md#a4): four raw 16-bit scans of the whole A4 glass at 1200 dpi
// (10 205 × 14 031 pixels, 859 MB each as 16-bit PPM, the format scanimage writes), of leather larger than the
// glass turned 0/90/180/270° with every scanner effect, read, calibrated, registered and resampled to 300 dpi.
//
// The scans are made once by the hidden test "[.a4_fixture]" (about 10 min on 2 cores) into $BTFX_A4_DIR
// (default /tmp/btfx-a4), rendered in strips so the generator itself stays small; then
//   build/benchmarks/btfx_a4 "[.a4]" --benchmark-samples 3
// times read_scans + prepare_scans and checks the registration against the scanner's true placements.

#include <btfx/device/simulated_colour_checker.hpp>
#include <btfx/device/simulated_scanner.hpp>
#include <btfx/features/colour_calibration.hpp>
#include <btfx/io/btf_file.hpp>
#include <btfx/pipeline/read_scans.hpp>
#include <btfx/sim/ground_truth.hpp>
#include <btfx/sim/leather.hpp>

#include <catch2/catch.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

using btfx::index_t;

namespace {
constexpr double glass_width_mm = 216, glass_height_mm = 297, scan_dpi = 1200, texel_dpi = 300;
constexpr std::uint64_t seed = 7;

std::string fixture_dir() {
  const char* d = std::getenv("BTFX_A4_DIR");
  return d && *d ? d : "/tmp/btfx-a4";
}
std::vector<std::string> scan_files() {
  std::vector<std::string> f;
  for (int o = 0; o < 4; ++o) f.push_back(fixture_dir() + "/scan_" + std::to_string(o * 90) + ".ppm");
  return f;
}

/// Leather covering the glass in every orientation: a square of the glass's diagonal, centred on it.
btfx::realistic_scanner<btfx::sim::leather> a4_scanner() {
  btfx::simulated_scanner_params sp;
  const double side_mm = std::hypot(glass_width_mm, glass_height_mm) + 2;
  sp.size = index_t(std::ceil(side_mm / 25.4 * texel_dpi));
  sp.texel_dpi = texel_dpi;
  sp.sample_x_mm = 0.5 * glass_width_mm - 0.5 * double(sp.size) * 25.4 / texel_dpi;
  sp.sample_y_mm = 0.5 * glass_height_mm - 0.5 * double(sp.size) * 25.4 / texel_dpi;
  sp.seed = seed;
  return btfx::realistic_scanner<btfx::sim::leather>(btfx::sim::leather{}, sp);
}

/// Pixels of the whole glass at the scan dpi, as the scanner rounds the area.
index_t glass_pixels(double mm) { return index_t(std::llround(mm / (25.4 / scan_dpi))); }
}  // namespace

TEST_CASE("A4 fixture: four raw 16-bit scans of the whole glass at 1200 dpi", "[.a4_fixture]") {
  std::filesystem::create_directories(fixture_dir());
  auto scanner = a4_scanner();
  const double pitch = 25.4 / scan_dpi;
  const index_t w = glass_pixels(glass_width_mm), h = glass_pixels(glass_height_mm);
  constexpr index_t strip = 384, pad = 24;  // pad: the defocus blur's reach, so strips join without seams
  for (int o = 0; o < 4; ++o) {
    scanner.place(double(o) * 90);
    const std::string path = scan_files()[size_t(o)], part = path + ".part";
    std::ofstream out(part, std::ios::binary);
    out << "P6\n" << w << " " << h << "\n65535\n";
    std::vector<unsigned char> row(size_t(w) * 6);
    for (index_t y0 = 0; y0 < h; y0 += strip) {
      const index_t n = std::min(strip, h - y0);
      btfx::scan_request req;
      req.dpi = scan_dpi;
      req.x_mm = 0, req.width_mm = double(w) * pitch;
      req.y_mm = double(y0 - pad) * pitch, req.height_mm = double(n + 2 * pad) * pitch;
      const btfx::image<float> img = scanner.acquire(req);
      REQUIRE((img.width() == w && img.height() == n + 2 * pad));
      for (index_t y = pad; y < pad + n; ++y) {
        for (index_t x = 0; x < w; ++x)
          for (index_t c = 0; c < 3; ++c) {
            const long code = std::lround(std::clamp(double(img(x, y, c)), 0.0, 1.0) * 65535);
            row[size_t(6 * x + 2 * c)] = static_cast<unsigned char>(code >> 8);
            row[size_t(6 * x + 2 * c + 1)] = static_cast<unsigned char>(code & 0xff);
          }
        out.write(reinterpret_cast<const char*>(row.data()), std::streamsize(row.size()));
      }
      std::printf("scan %d°: rows %lld of %lld\r", o * 90, (long long)(y0 + n), (long long)h);
      std::fflush(stdout);
    }
    out.close();
    REQUIRE(out.good());
    std::filesystem::rename(part, path);
    std::printf("\nwrote %s\n", path.c_str());
  }
}

TEST_CASE("A4 at 1200 dpi: read, calibrate, register and resample to 300 dpi", "[.a4]") {
  const std::vector<std::string> files = scan_files();
  for (const auto& f : files)
    if (!std::filesystem::exists(f)) FAIL("no " << f << ": make the scans first with btfx_a4 \"[.a4_fixture]\"");
  // The sample only gives the directions paired with the scans; its size does not enter this job.
  btfx::sim::ground_truth_params gp;
  gp.size = 16, gp.sample_size = 8, gp.compression.components = 4;
  const btfx::btf_file sample(btfx::sim::simulate_ground_truth(btfx::sim::leather{}, gp).sample);
  btfx::pipeline_params p;
  p.preparation.scan_dpi = scan_dpi, p.preparation.texel_dpi = texel_dpi, p.preparation.register_scans = true;
  p.preparation.calibration = btfx::calibrate_colour(btfx::sim::colour_checker_scan({})).correction;

  btfx::prepared_scans prepared;
  BENCHMARK("read_scans + prepare_scans: four A4 scans, 1200 dpi -> registered at 300 dpi") {
    prepared = btfx::prepare_scans(btfx::read_scans(files, sample, p), sample, p);
    return prepared.images[0].width();
  };
  const btfx::registration_result& r = *prepared.registration;
  std::printf("binned %lld, cut %lldx%lld px, estimated halved %d times, output %lldx%lld texels; stages:",
              (long long)prepared.binned, (long long)r.cut_width, (long long)r.cut_height, r.halvings,
              (long long)r.width, (long long)r.height);
  for (const auto& [name, s] : prepared.stage_seconds) std::printf(" %s %.2f s", name.c_str(), s);
  std::printf("\n");

  // Against the true placements, in binned pixels (each scan's sample frame about its centre, as in the tests).
  auto scanner = a4_scanner();
  std::array<btfx::sample_placement, 4> placed;
  for (int o = 0; o < 4; ++o) {
    scanner.place(double(o) * 90);
    placed[size_t(o)] = scanner.placement();
  }
  const index_t b = prepared.binned, W = glass_pixels(glass_width_mm), H = glass_pixels(glass_height_mm);
  const index_t gw = W / b, gh = H / b;
  const double pitch = 25.4 / scan_dpi * double(b);
  // The glass centre (the placements' origin) in the binned glass pixels, then in scan o's sample frame: the
  // quarter turns of `to_sample_frame`.
  const Eigen::Vector2d g(double(W - b) / double(2 * b), double(H - b) / double(2 * b));
  auto centre_in = [&](size_t o) -> Eigen::Vector2d {
    switch ((int(o) + 3) % 4) {  // counter-clockwise quarter turns of orientation o
      case 1: return {g.y(), double(gw - 1) - g.x()};
      case 2: return {double(gw - 1) - g.x(), double(gh - 1) - g.y()};
      case 3: return {double(gh - 1) - g.y(), g.x()};
      default: return g;
    }
  };
  auto rotate = [](double a_deg, const Eigen::Vector2d& v) {
    const double a = a_deg * 3.14159265358979323846 / 180;
    return Eigen::Vector2d(std::cos(a) * v.x() - std::sin(a) * v.y(), std::sin(a) * v.x() + std::cos(a) * v.y());
  };
  const Eigen::Vector2d c0 = centre_in(0), cc(0.5 * double(r.cut_width - 1), 0.5 * double(r.cut_height - 1));
  double worst_texels = 0;
  for (size_t o = 1; o < 4; ++o)
    for (double fx : {0.1, 0.9})
      for (double fy : {0.1, 0.9}) {
        const Eigen::Vector2d q(fx * double(r.cut_width), fy * double(r.cut_height));
        const Eigen::Vector2d full0 = q + Eigen::Vector2d(double(r.cut_x[0]), double(r.cut_y[0]));
        const Eigen::Vector2d mm((full0.x() - c0.x()) * pitch, -(full0.y() - c0.y()) * pitch);  // y up
        const Eigen::Vector2d pk =
            rotate(placed[o].rotation_deg, rotate(-placed[0].rotation_deg, mm) -
                                               Eigen::Vector2d(placed[0].dx_mm, placed[0].dy_mm) +
                                               Eigen::Vector2d(placed[o].dx_mm, placed[o].dy_mm));
        const Eigen::Vector2d truth = centre_in(o) + Eigen::Vector2d(pk.x(), -pk.y()) / pitch;
        const Eigen::Vector2d found =
            Eigen::Vector2d(double(r.cut_x[o]), double(r.cut_y[o])) + r.transforms[o].apply(q, cc);
        worst_texels = std::max(worst_texels, (found - truth).norm() / r.factor);
      }
  std::printf("registration error against the true placements: %.3f texel (largest corner distance)\n", worst_texels);
  CHECK(worst_texels <= 0.15);
}
