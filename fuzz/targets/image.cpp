// Fuzz target: PNG, PNM (P5/P6) and PFM through btfx's decode_image (its own header, chunk and size checks;
// PNG pixels are then decoded by Debian's uninstrumented libstb). A decoded image must be what it claims.
#include <btfx/io/image_file.hpp>

#include "fuzz_support.hpp"

#include <cmath>
#include <cstdint>
#include <vector>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::vector<unsigned char> bytes(data, data + size);
  try {
    const btfx::image<float> img = btfx::decode_image(bytes, "fuzz.img");
    btfx_fuzz::require(img.width() > 0 && img.height() > 0 && img.channels() >= 1 && img.channels() <= 4,
                       "decode_image returned an image of impossible shape");
    btfx_fuzz::require(img.planes().size() == img.texels() * img.channels(), "planes do not match the shape");
    // Integer formats give values in [0, 1]; PFM may hold anything, non-finite included.
    const bool pfm = size >= 2 && data[0] == 'P' && (data[1] == 'F' || data[1] == 'f');
    if (!pfm)
      for (float v : img.planes().reshaped())
        btfx_fuzz::require(std::isfinite(v) && v >= 0.f && v <= 1.f, "an integer format decoded outside [0, 1]");
  } catch (const btfx::error&) {
  }
  return 0;
}
