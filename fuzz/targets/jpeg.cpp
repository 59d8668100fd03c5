// Fuzz target: JPEG through btfx's decode_jpeg (its marker and size checks; the pixels are decoded by
// Debian's libstb, which is not instrumented, so only its crashes and btfx's own code are seen).
#include <btfx/io/jpeg.hpp>

#include "fuzz_support.hpp"

#include <cmath>
#include <cstdint>
#include <vector>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::vector<unsigned char> bytes(data, data + size);
  try {
    const btfx::image<float> img = btfx::detail::decode_jpeg(bytes, "fuzz.jpg");
    btfx_fuzz::require(img.width() > 0 && img.height() > 0 && (img.channels() == 1 || img.channels() == 3),
                       "decode_jpeg returned an image of impossible shape");
    for (float v : img.planes().reshaped())
      btfx_fuzz::require(v >= 0.f && v <= 1.f, "a JPEG decoded outside [0, 1]");
  } catch (const btfx::error&) {
  }
  return 0;
}
