// btfx ssim: how alike two 8-bit renderings look (SSIM of their sRGB luma, docs/rendering.md#perceptual-error).
#include "cli.hpp"

#include <btfx/render/ssim.hpp>

#include <cstdio>

namespace cli {

namespace {
/// Luma Y' = 0.2126 R' + 0.7152 G' + 0.0722 B' of the 8-bit codes (grey images are taken as they are).
btfx::image<float> ssim_luma(const btfx::image<float>& img) {
  btfx::image<float> y(img.width(), img.height(), 1);
  for (index_t t = 0; t < img.texels(); ++t) {
    const auto& p = img.planes();
    y.planes()(t, 0) =
        img.channels() < 3 ? 255 * p(t, 0) : 255 * (0.2126f * p(t, 0) + 0.7152f * p(t, 1) + 0.0722f * p(t, 2));
  }
  return y;
}
double ssim_mean_luma(const btfx::image<float>& y) {
  double s = 0;
  for (index_t t = 0; t < y.texels(); ++t) s += y.planes()(t, 0);
  return y.texels() > 0 ? s / double(y.texels()) : 0.0;
}

/// The top-left w × h of `img` (a browser screenshot is the window; the picture sits in its corner).
btfx::image<float> ssim_top_left(const btfx::image<float>& img, index_t w, index_t h, const std::string& name) {
  if (img.width() < w || img.height() < h)
    btfx::fail(btfx::errc::invalid_argument, "--crop: '", name, "' is ", img.width(), "x", img.height(),
               ", smaller than the other image's ", w, "x", h);
  btfx::image<float> out(w, h, img.channels());
  for (index_t y = 0; y < h; ++y)
    for (index_t x = 0; x < w; ++x)
      for (index_t c = 0; c < img.channels(); ++c) out(x, y, c) = img(x, y, c);
  return out;
}
}  // namespace

int ssim(const std::vector<std::string>& argv) {
  const args a(argv, {}, {"crop"});
  if (a.positional().size() != 2) btfx::fail(btfx::errc::invalid_argument, "usage: btfx ssim A.png B.png [--crop]");
  auto ia = btfx::read_image(a.positional()[0]);
  const auto ib = btfx::read_image(a.positional()[1]);
  if (a.has("crop")) ia = ssim_top_left(ia, ib.width(), ib.height(), a.positional()[0]);
  const auto ya = ssim_luma(ia), yb = ssim_luma(ib);
  std::printf("ssim: %.6f\nmean_luma_a: %.4f\nmean_luma_b: %.4f\n", btfx::ssim(ya, yb).mean, ssim_mean_luma(ya),
              ssim_mean_luma(yb));
  return 0;
}

namespace {
const command_registrar ssim_registrar{{"ssim", "A.png B.png [--crop]", &ssim}};
}  // namespace

}  // namespace cli
