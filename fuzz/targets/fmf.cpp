// Fuzz target: FMF (.btf) files from memory. A decoded file must re-encode and decode to the same layout.
#include <btfx/io/fmf.hpp>

#include "fuzz_support.hpp"

#include <cstdint>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  try {
    (void)btfx::decode_fmf_info(data, size, "fuzz.btf");
  } catch (const btfx::error&) {
  }
  btfx::tsvd_btf<float> b;
  try {
    btfx::fmf_read_options o;
    o.max_components = size % 3 == 0 ? 1 : 0;  // also the partial read
    b = btfx::decode_fmf<float>(data, size, o, "fuzz.btf");
  } catch (const btfx::error&) {
    return 0;
  }
  btfx_fuzz::require(b.eigen_abrdfs().array().isFinite().all() && b.eigen_textures().array().isFinite().all(),
                     "decode_fmf returned non-finite factors");
  std::vector<std::uint8_t> again;
  try {
    again = btfx::encode_fmf(b);  // may refuse (e.g. a value beyond the chosen precision)
  } catch (const btfx::error&) {
    return 0;
  }
  try {
    const auto c = btfx::decode_fmf<float>(again.data(), again.size(), {}, "re-encoded");
    btfx_fuzz::require(c.rows() == b.rows() && c.texels() == b.texels() && c.components() == b.components(),
                       "re-encoded FMF decodes to another layout");
  } catch (const btfx::error&) {
    btfx_fuzz::finding("encode_fmf wrote a file decode_fmf refuses");
  }
  return 0;
}
