// File helpers shared by the btfx commands.
#include "cli.hpp"

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <sys/stat.h>

namespace cli {

std::vector<command>& commands() {
  static std::vector<command> all;
  return all;
}

std::vector<device_opener>& device_openers() {
  static std::vector<device_opener> all;
  return all;
}

opened_device open_device(const std::string& name) {
  const device_opener* best = nullptr;
  for (const auto& o : device_openers())
    if (name.rfind(o.prefix, 0) == 0 && (!best || o.prefix.size() > best->prefix.size())) best = &o;
  if (!best) {
    std::string known;
    for (const auto& o : device_openers())
      known += (known.empty() ? "" : ", ") + (o.prefix.empty() ? std::string("<SANE name>") : o.prefix + "NAME");
    btfx::fail(btfx::errc::device, "no scan device '", name, "': this btfx knows ",
               known.empty() ? std::string("no devices") : known);
  }
  return best->open(name);
}

void make_folder(const std::string& dir) {
  std::string partial;
  for (size_t i = 0; i <= dir.size(); ++i) {
    if (i == dir.size() || dir[i] == '/') {
      if (!partial.empty() && ::mkdir(partial.c_str(), 0777) != 0 && errno != EEXIST)
        btfx::fail(btfx::errc::io, "cannot create folder '", partial, "': ", std::strerror(errno));
    }
    if (i < dir.size()) partial += dir[i];
  }
  struct stat st {};
  if (::stat(dir.c_str(), &st) != 0 || !S_ISDIR(st.st_mode)) btfx::fail(btfx::errc::io, "'", dir, "' is not a folder");
}

void write_text(const std::string& path, const std::string& text) {
  btfx::atomic_file f(path);
  f.write(text.data(), text.size());
  f.commit();
}

void write_preview(const btfx::image<float>& img, const std::string& path, double white) {
  std::vector<float> lum(size_t(img.texels()));
  for (index_t t = 0; t < img.texels(); ++t) lum[size_t(t)] = img.planes().row(t).maxCoeff();
  const size_t at = std::min(lum.size() - 1, size_t(0.99 * double(lum.size())));
  std::nth_element(lum.begin(), lum.begin() + std::ptrdiff_t(at), lum.end());
  const double p99 = lum.empty() ? 1.0 : double(lum[at]);
  // Small BTFs are enlarged by whole texels (nearest), so a 128² result is not a thumbnail.
  const index_t scale = std::max<index_t>(1, 384 / std::max<index_t>(1, std::min(img.width(), img.height())));
  btfx::image<float> big(img.width() * scale, img.height() * scale, img.channels());
  for (index_t y = 0; y < big.height(); ++y)
    for (index_t x = 0; x < big.width(); ++x)
      for (index_t c = 0; c < img.channels(); ++c) big(x, y, c) = img(x / scale, y / scale, c);
  btfx::write_png_srgb8(big, path, p99 > 1e-12 ? white / p99 : 1.0);
}

}  // namespace cli
