// Fuzz target: JPEG through btfx's decode_jpeg (its marker and size checks; the pixels are decoded by
// Debian's libstb, which is not instrumented, so only its crashes and btfx's own code are seen).
#include <btfx/io/jpeg.hpp>

#include "fuzz_support.hpp"

#include <climits>
#include <cmath>
#include <cstdint>
#include <vector>

// decode_jpeg accepts headers up to 2^28 pixels (a 1200 dpi A4 scan is 1.4 · 2^27), which is 3 GiB of floats:
// legitimate for a user, but a few fuzzed header bytes would claim it and exhaust the RSS limit. Skipping
// such claims here keeps the run on the decoder's logic; the library's own limit is tested in tests/io.
constexpr std::uint64_t max_fuzz_pixels = std::uint64_t(1) << 22;

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  int w = 0, h = 0, n = 0;
  if (size <= std::size_t(INT_MAX) && stbi_info_from_memory(data, int(size), &w, &h, &n) &&
      std::uint64_t(w) * std::uint64_t(h) > max_fuzz_pixels)
    return 0;
  const std::vector<unsigned char> bytes(data, data + size);
  try {
    const btfx::image<float> img = btfx::detail::decode_jpeg(bytes, "fuzz.jpg");
    btfx_fuzz::require(img.width() > 0 && img.height() > 0 && (img.channels() == 1 || img.channels() == 3),
                       "decode_jpeg returned an image of impossible shape");
    for (float v : img.planes().reshaped()) btfx_fuzz::require(v >= 0.f && v <= 1.f, "a JPEG decoded outside [0, 1]");
  } catch (const btfx::error&) {
  }
  return 0;
}
