// extrapolate_minimal — the shortest useful btfx program.
//
// Shows: read the measured small sample (an FMF .btf) and the four flatbed scans of the large sample (lit
// from 0°, 90°, 180°, 270°, Sec. 3.2), extrapolate the large sample's BTF with the default features and
// search (Eq. 6), and write it. Everything else (features, search, weights) keeps the paper's defaults.
//
// Usage: extrapolate_minimal SAMPLE.btf SCAN_000 SCAN_090 SCAN_180 SCAN_270 OUT.btf
// Try it on `btfx simulate --out DIR` output: DIR/sample.btf, DIR/scan_{000,090,180,270}.png.
#include <btfx/core/image_set.hpp>
#include <btfx/extrap/pixel_extrapolator.hpp>
#include <btfx/io/fmf.hpp>
#include <btfx/io/image_file.hpp>

#include <cstdio>
#include <exception>

int main(int argc, char** argv) try {
  if (argc != 7) {
    std::fprintf(stderr, "usage: %s SAMPLE.btf SCAN_000 SCAN_090 SCAN_180 SCAN_270 OUT.btf\n", argv[0]);
    return 2;
  }
  const btfx::tsvd_btf<float> sample = btfx::read_fmf(argv[1]);
  btfx::image_set scans;
  for (size_t o = 0; o < 4; ++o) scans[o] = btfx::read_image(argv[2 + o]);

  btfx::pixel_extrapolator<> extrapolator;  // features<surface_descriptor, colour>, default_search
  const auto result = extrapolator.run(sample, std::move(scans));
  btfx::write_fmf(result.btf, argv[6]);

  std::printf("extrapolated %lldx%lld texels from a %lldx%lld sample -> %s\n", (long long)result.btf.width(),
              (long long)result.btf.height(), (long long)sample.width(), (long long)sample.height(), argv[6]);
  return 0;
} catch (const std::exception& e) {
  std::fprintf(stderr, "extrapolate_minimal: %s\n", e.what());
  return 1;
}
