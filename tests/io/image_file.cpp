#include <btfx/io/image_io.hpp>

#include "../test_support.hpp"
#include "image_samples.hpp"

#include <catch2/catch.hpp>

#include <cstdio>
#include <cstdint>
#include <filesystem>
#include <limits>
#include <string>
#include <vector>

#if defined(__linux__)
#include <csignal>
#include <sys/resource.h>
#endif

using btfx::errc;
using btfx::index_t;
using btfx_test::data_path;
using btfx_test::temporaries;
using io_test::code_mismatches;
using io_test::coded_image;
using io_test::is_error;

namespace {
/// Noise in [0, 1] from a fixed LCG: it does not compress, so a PNG of it is about as large as its samples.
btfx::image<float> noise(index_t w, index_t h, index_t channels) {
  btfx::image<float> img(w, h, channels);
  std::uint32_t s = 12345;
  for (index_t c = 0; c < channels; ++c)
    for (index_t t = 0; t < img.texels(); ++t) {
      s = s * 1664525u + 1013904223u;
      img.planes()(t, c) = float(double(s >> 8) / double(1u << 24));
    }
  return img;
}

#if defined(__linux__)
/// Lowers the file size limit so writes past `bytes` fail with EFBIG (a full disk, reproducibly).
class file_size_limit {
 public:
  explicit file_size_limit(rlim_t bytes) {
    REQUIRE(getrlimit(RLIMIT_FSIZE, &saved_) == 0);
    handler_ = std::signal(SIGXFSZ, SIG_IGN);  // the write fails with EFBIG instead of the signal killing us
    rlimit lowered = saved_;
    lowered.rlim_cur = bytes;
    REQUIRE(setrlimit(RLIMIT_FSIZE, &lowered) == 0);
  }
  ~file_size_limit() {
    setrlimit(RLIMIT_FSIZE, &saved_);
    std::signal(SIGXFSZ, handler_);
  }
  file_size_limit(const file_size_limit&) = delete;
  file_size_limit& operator=(const file_size_limit&) = delete;

 private:
  rlimit saved_{};
  void (*handler_)(int) = SIG_DFL;
};
#endif
}  // namespace

TEST_CASE("write_image and read_image round trip every extension", "[io][image]") {
  struct io_case {
    const char* name;
    index_t channels;
    int bit_depth;
    double maxval;  // 0: float file, compared bit for bit
    const char* magic;
  };
  const io_case cases[] = {{"io_file_gray16.png", 1, 16, 65535, "\x89PNG"},
                           {"io_file_rgba8.PNG", 4, 8, 255, "\x89PNG"},
                           {"io_file_gray.pgm", 1, 16, 65535, "P5"},
                           {"io_file_rgb8.ppm", 3, 8, 255, "P6"},
                           {"io_file_gray.pnm", 1, 8, 255, "P5"},
                           {"io_file_rgb.pnm", 3, 16, 65535, "P6"},
                           {"io_file_gray.pfm", 1, 16, 0, "Pf"},
                           {"io_file_rgb.PFM", 3, 16, 0, "PF"}};
  for (const io_case& k : cases) {
    INFO(k.name);
    const std::string path = data_path(k.name);
    const double maxval = k.maxval > 0 ? k.maxval : 65535;
    const unsigned step = maxval > 255 ? 301 : 1;
    btfx::image_write_options options;
    options.bit_depth = k.bit_depth;
    btfx::write_image(coded_image(10, 5, k.channels, maxval, step), path, options);
    const auto bytes = io_test::file_bytes(path);
    const std::string magic = k.magic;
    REQUIRE(bytes.size() > magic.size());
    CHECK(std::string(bytes.begin(), bytes.begin() + std::ptrdiff_t(magic.size())) == magic);
    CHECK(code_mismatches(btfx::read_image(path), 10, 5, k.channels, maxval, step) == 0);
  }
}

TEST_CASE("read_image recognises files by their content, not their extension", "[io][image]") {
  const std::string png_named_pfm = data_path("io_file_png_inside.pfm");
  btfx::write_png(coded_image(10, 5, 3, 65535, 301), png_named_pfm);
  CHECK(code_mismatches(btfx::read_image(png_named_pfm), 10, 5, 3, 65535, 301) == 0);
  const std::string pfm_named_dat = data_path("io_file_pfm_inside.dat");
  btfx::write_pfm(coded_image(10, 5, 1, 255), pfm_named_dat);
  CHECK(code_mismatches(btfx::read_image(pfm_named_dat), 10, 5, 1, 255) == 0);
}

TEST_CASE("read_image and write_image reject what they cannot handle", "[io][image]") {
  const std::string missing = data_path("io_file_missing.png");
  std::remove(missing.c_str());
  CHECK_THROWS_MATCHES(btfx::read_image(missing), btfx::error,
                       is_error(errc::io, {"cannot open", "io_file_missing.png"}));

  CHECK_THROWS_MATCHES(btfx::read_image(data_path("")), btfx::error, is_error(errc::io, {"not a regular file"}));

  const std::string gif = data_path("io_file_gif.png");
  io_test::write_bytes(gif, {'G', 'I', 'F', '8', '9', 'a', 1, 0, 1, 0});
  CHECK_THROWS_MATCHES(
      btfx::read_image(gif), btfx::error,
      is_error(errc::format, {"io_file_gif.png", "not a PNG, binary PGM/PPM (P5/P6), PFM or GIMP pattern file"}));
  io_test::write_bytes(gif, {});
  CHECK_THROWS_MATCHES(btfx::read_image(gif), btfx::error, is_error(errc::format, {"the file is empty"}));
  io_test::write_bytes(gif, {'P', '2', '\n'});
  CHECK_THROWS_MATCHES(btfx::read_image(gif), btfx::error, is_error(errc::format, {"P2 is not supported"}));

  const auto rgb = coded_image(4, 3, 3, 255);
  for (const std::string ext : {".tif", ".jpeg"})
    CHECK_THROWS_MATCHES(
        btfx::write_image(rgb, data_path("io_file_unknown" + ext)), btfx::error,
        is_error(errc::invalid_argument, {"io_file_unknown" + ext, "unknown image extension '" + ext + "'"}));
  CHECK_THROWS_MATCHES(btfx::write_image(rgb, data_path("io_file_no_extension")), btfx::error,
                       is_error(errc::invalid_argument, {"io_file_no_extension", "no extension"}));
  CHECK_THROWS_MATCHES(btfx::write_image(rgb, data_path("io_file_rgb_as.pgm")), btfx::error,
                       is_error(errc::invalid_argument, {"a .pgm file holds 1 channel(s), the image has 3"}));
  CHECK_THROWS_MATCHES(btfx::write_image(coded_image(4, 3, 1, 255), data_path("io_file_gray_as.ppm")), btfx::error,
                       is_error(errc::invalid_argument, {"a .ppm file holds 3 channel(s), the image has 1"}));
  CHECK_THROWS_MATCHES(btfx::write_image(rgb, data_path("io_no_such_folder/x.png")), btfx::error,
                       is_error(errc::io, {"cannot create", "io_no_such_folder"}));
  for (const char* name : {"io_file_unknown.tif", "io_file_unknown.jpeg", "io_file_no_extension", "io_file_rgb_as.pgm",
                           "io_file_gray_as.ppm"})
    CHECK_FALSE(std::filesystem::exists(data_path(name)));
}

TEST_CASE("a write that fails on bad pixels leaves no file and keeps an existing one", "[io][image]") {
  btfx::image<float> bad = coded_image(6, 4, 3, 255);
  {
    btfx_test::fp_traps_off guard;
    bad(2, 1, 0) = std::numeric_limits<float>::quiet_NaN();
  }
  for (const std::string ext : {".png", ".ppm", ".pnm"}) {
    INFO(ext);
    const std::string fresh = data_path("io_atomic_fresh" + ext), existing = data_path("io_atomic_existing" + ext);
    std::remove(fresh.c_str());
    CHECK_THROWS_MATCHES(btfx::write_image(bad, fresh), btfx::error, is_error(errc::invalid_input, {"pixel (2, 1)"}));
    CHECK_FALSE(std::filesystem::exists(fresh));

    btfx::write_image(coded_image(3, 2, 3, 255), existing);
    const auto before = io_test::file_bytes(existing);
    CHECK_THROWS_AS(btfx::write_image(bad, existing), btfx::error);
    CHECK(io_test::file_bytes(existing) == before);
  }
  CHECK(temporaries("io_atomic_").empty());
}

#if defined(__linux__)
TEST_CASE("a write that fails half-way (file size limit) leaves no file and keeps an existing one", "[io][image]") {
  // 64 × 64 RGB noise: 24 KiB as 16-bit PNG or PPM, 48 KiB as PFM, all far over the 4 KiB limit.
  const auto big = noise(64, 64, 3);
  for (const std::string ext : {".png", ".ppm", ".pfm"}) {
    INFO(ext);
    const std::string fresh = data_path("io_halfway_fresh" + ext), existing = data_path("io_halfway_existing" + ext);
    std::remove(fresh.c_str());
    btfx::write_image(coded_image(3, 2, 3, 255), existing);
    const auto before = io_test::file_bytes(existing);
    {
      file_size_limit limit(4096);
      CHECK_THROWS_MATCHES(btfx::write_image(big, fresh), btfx::error, is_error(errc::io, {"io_halfway_fresh" + ext}));
      CHECK_THROWS_MATCHES(btfx::write_image(big, existing), btfx::error, is_error(errc::io, {"failed"}));
    }
    CHECK_FALSE(std::filesystem::exists(fresh));
    CHECK(io_test::file_bytes(existing) == before);
    btfx::write_image(big, fresh);  // and without the limit the same write succeeds
    CHECK(std::filesystem::file_size(fresh) > 4096);
  }
  CHECK(temporaries("io_halfway_").empty());
}
#endif
