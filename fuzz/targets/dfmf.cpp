// Fuzz target: DFMF (.btf, UBO2014) files from memory. A decoded file must re-encode and decode again.
#include <btfx/io/dfmf.hpp>

#include "fuzz_support.hpp"

#include <cstdint>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  try {
    (void)btfx::decode_dfmf_info(data, size, "fuzz.btf");
  } catch (const btfx::error&) {
  }
  btfx::dfmf_btf<float> b;
  try {
    btfx::dfmf_read_options o;
    o.max_components = size % 3 == 0 ? 1 : 0;
    b = btfx::decode_dfmf<float>(data, size, o, "fuzz.btf");
  } catch (const btfx::error&) {
    return 0;
  }
  std::vector<std::uint8_t> again;
  try {
    again = btfx::encode_dfmf(b);
  } catch (const btfx::error&) {
    return 0;
  }
  try {
    (void)btfx::decode_dfmf<float>(again.data(), again.size(), {}, "re-encoded");
  } catch (const btfx::error&) {
    btfx_fuzz::finding("encode_dfmf wrote a file decode_dfmf refuses");
  }
  return 0;
}
