// Writes the fuzz seed corpus with btfx's own writers: small valid files of every format and variant.
// Usage: make_corpus <fuzz/corpus>   (the output is committed; re-run only when the formats change)
#include <btfx/btf/dfmf_btf.hpp>
#include <btfx/core/json_writer.hpp>
#include <btfx/io/dfmf.hpp>
#include <btfx/io/fmf.hpp>
#include <btfx/io/image_file.hpp>

#include <stb/stb_image_write.h>

#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

namespace fs = std::filesystem;
using btfx::index_t;

namespace {
void put(const fs::path& p, const std::vector<std::uint8_t>& bytes) {
  std::ofstream(p, std::ios::binary).write(reinterpret_cast<const char*>(bytes.data()), std::streamsize(bytes.size()));
}
void put(const fs::path& p, const std::string& text) { std::ofstream(p, std::ios::binary) << text; }

/// A 3 × 2 texel BTF on a 5-direction sampling (θ 0°, 4 × 30°), k = 2: 75 rows, every value distinct.
btfx::tsvd_btf<float> tiny_btf(index_t channels) {
  const auto s = btfx::angular_sampling::symmetric("tiny", btfx::angular_sampling::from_rings({{0, 1, 0}, {30, 4, 0}}));
  const index_t rows = channels * 25, k = 2, texels = 6;
  btfx::tsvd_btf<float>::matrix u(rows, k), vs(texels, k);
  for (index_t i = 0; i < u.size(); ++i) u.data()[i] = 0.01f * float(i % 37) + 0.1f;
  for (index_t i = 0; i < vs.size(); ++i)
    vs.data()[i] = 0.9f - 0.05f * float(i);  // positive: the Ylog model takes a logarithm
  return btfx::tsvd_btf<float>(u, Eigen::VectorXf::Constant(k, 1.f), vs, s, 3, 2, channels);
}
btfx::image<float> ramp(index_t w, index_t h, index_t c) {
  btfx::image<float> img(w, h, c);
  for (index_t i = 0; i < img.planes().size(); ++i) img.planes().data()[i] = float(i % 11) / 10.f;
  return img;
}
void jpeg_sink(void* context, void* data, int size) {
  auto* out = static_cast<std::vector<std::uint8_t>*>(context);
  out->insert(out->end(), static_cast<std::uint8_t*>(data), static_cast<std::uint8_t*>(data) + size);
}
}  // namespace

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: make_corpus <corpus folder>\n");
    return 2;
  }
  const fs::path root = argv[1];
  for (const char* t : {"fmf", "dfmf", "image", "jpeg", "json"}) fs::create_directories(root / t);

  // FMF: every signature, every scalar size, meta versions 1 and 4, 1 and 3 channels.
  for (auto sig : {btfx::fmf_signature::fmf12fcer, btfx::fmf_signature::fmf06fc, btfx::fmf_signature::fmf06fcr})
    for (int scalar : {2, 4, 8}) {
      btfx::fmf_write_options o;
      o.signature = sig;
      o.scalar_size = scalar;
      const std::string name = std::string(btfx::to_string(sig)).substr(1) + "_f" + std::to_string(8 * scalar);
      put(root / "fmf" / (name + ".btf"), btfx::encode_fmf(tiny_btf(3), o));
    }
  {
    btfx::fmf_write_options o;
    o.version = 1;
    put(root / "fmf" / "FMF12FCER_v1.btf", btfx::encode_fmf(tiny_btf(3), o));
    put(root / "fmf" / "FMF12FCER_gray.btf", btfx::encode_fmf(tiny_btf(1)));
  }
  // DFMF: rgb and Ylog U/Y V/Y colour models, f16 / f32.
  for (bool ylog : {false, true})
    for (int scalar : {2, 4}) {
      btfx::dfmf_conversion_params p;
      if (ylog) p.colour.model = btfx::colour_model::ylog_u_over_y;
      btfx::dfmf_write_options o;
      o.scalar_size = scalar;
      const auto d = btfx::to_dfmf(tiny_btf(3), p);
      put(root / "dfmf" / (std::string(ylog ? "ylog" : "rgb") + "_f" + std::to_string(8 * scalar) + ".btf"),
          btfx::encode_dfmf(d, o));
    }
  // Images: PNG 8/16-bit with 1–4 channels, PGM/PPM 8/16-bit, PFM gray/colour.
  for (index_t c : {1, 2, 3, 4})
    for (int depth : {8, 16}) {
      const fs::path p = root / "image" / ("png_c" + std::to_string(c) + "_" + std::to_string(depth) + ".png");
      btfx::write_png(ramp(5, 3, c), p.string(), depth);
    }
  for (int depth : {8, 16}) {
    btfx::write_pnm(ramp(4, 3, 1), (root / "image" / ("gray_" + std::to_string(depth) + ".pgm")).string(), depth);
    btfx::write_pnm(ramp(4, 3, 3), (root / "image" / ("rgb_" + std::to_string(depth) + ".ppm")).string(), depth);
  }
  btfx::write_pfm(ramp(3, 4, 1), (root / "image" / "gray.pfm").string());
  btfx::write_pfm(ramp(3, 4, 3), (root / "image" / "rgb.pfm").string());
  // GIMP patterns (no writer in btfx: header words by hand), grey and RGB, 3 × 2 pixels.
  for (std::uint32_t c : {1u, 3u}) {
    std::vector<std::uint8_t> pat;
    auto be32 = [&](std::uint32_t v) {
      for (int s = 24; s >= 0; s -= 8) pat.push_back(static_cast<std::uint8_t>(v >> s));
    };
    for (std::uint32_t v : {29u, 1u, 3u, 2u, c}) be32(v);
    for (char ch : std::string("GPATseed")) pat.push_back(static_cast<std::uint8_t>(ch));
    pat.push_back(0);
    for (std::uint32_t i = 0; i < 6 * c; ++i) pat.push_back(static_cast<std::uint8_t>(i * 41 % 256));
    put(root / "image" / (c == 1 ? "gray.pat" : "rgb.pat"), pat);
  }
  // JPEG (stb's writer: baseline), gray and colour.
  for (int c : {1, 3}) {
    std::vector<unsigned char> px(std::size_t(8 * 6 * c));
    for (std::size_t i = 0; i < px.size(); ++i) px[i] = static_cast<unsigned char>(i * 37 % 256);
    std::vector<std::uint8_t> out;
    stbi_write_jpg_to_func(jpeg_sink, &out, 8, 6, c, px.data(), 90);
    put(root / "jpeg" / (c == 1 ? "gray.jpg" : "rgb.jpg"), out);
  }
  // JSON: a report as json_writer writes it, and hand-written documents with every construct.
  btfx::json_writer w;
  w.begin_object().value("command", "extrapolate").value("seconds", 0.0421).value("ok", true);
  w.values("alignment", std::vector<double>{1.02, 0.98, 1.1});
  w.begin_object("stats").value("min", 0.0).value("max", 1e-3).value("nan", std::nan("")).end().end();
  put(root / "json" / "report.json", w.str());
  put(root / "json" / "calibration.json",
      "{\"offset\": [0.01, 0.01, 0.0], \"multiplier\": [1.18, 1.14, 1.10], \"gamma\": [1.71, 1.83, 1.89],\n"
      " \"device\": \"sim:flatbed\", \"dpi\": 300}\n");
  put(root / "json" / "escapes.json", "[\"\\\"\\\\\\/\\b\\f\\n\\r\\t\", \"\\u00e9\\uD83D\\uDE00\", \"\xC3\xA9\"]");
  put(root / "json" / "numbers.json", "[0, -0, 1.5e300, -2.25E-300, 123456789012, 0.1, 1e-400]");
  put(root / "json" / "literals.json", "{\"a\": null, \"b\": true, \"c\": false, \"d\": {}, \"e\": []}");
  put(root / "json" / "nested.json", "[[[[{\"k\": [[[1]]]}]]]]");
  return 0;
}
