// The whole `btfx extrapolate` job through the library (docs/examples.md): read the sample (FMF or DFMF) and
// four scans, prepare the scans, extrapolate tile by tile into the output file, print the report's numbers.
// Usage: example_extrapolate_pipeline SAMPLE.btf SCAN_000 SCAN_090 SCAN_180 SCAN_270 OUT.btf [REPORT.json]
#include <btfx/io/image_file.hpp>
#include <btfx/pipeline/extrapolate_to_file.hpp>

#include <cstdio>
#include <exception>

int main(int argc, char** argv) {
  if (argc < 7) {
    std::fprintf(stderr, "usage: %s SAMPLE.btf SCAN_000 SCAN_090 SCAN_180 SCAN_270 OUT.btf [REPORT.json]\n", argv[0]);
    return 2;
  }
  try {
    btfx::pipeline_params p;  // the CLI's defaults: R = 0, w_c = 1, default search, 256² tiles, all cores
    btfx::extrapolation_output out;
    out.path = argv[6];
    out.report = argc > 7 ? argv[7] : "";
    const btfx::btf_file sample = btfx::btf_file::read(argv[1]);
    btfx::raw_scans scans;
    for (int o = 0; o < 4; ++o) {
      scans.files.push_back(argv[2 + o]);
      scans.images[size_t(o)] = btfx::read_image(argv[2 + o]);
    }
    btfx::prepared_scans prepared = btfx::prepare_scans(std::move(scans), sample, p);
    const btfx::extrapolation_report r = btfx::extrapolate_to_file(sample, std::move(prepared), p, out);
    std::printf("extrapolated %lldx%lld texels (%s) from a %lldx%lld sample: mean match distance %g, %.3f s -> %s\n",
                (long long)r.width, (long long)r.height, btfx::to_string(r.output_format), (long long)r.sample_width,
                (long long)r.sample_height, r.distance_mean, r.total_seconds, out.path.c_str());
    return 0;
  } catch (const std::exception& e) {  // btfx::error says what, where and what to do
    std::fprintf(stderr, "error: %s\n", e.what());
    return 1;
  }
}
