#pragma once
/// \file
/// \brief Measured BTFs that come as folders of images (UBO2003, UTIA, or any folder with a sampling list):
/// found, linearised (sRGB decode) and compressed by streaming to a `tsvd_btf` (docs/formats.md#image-folders).
///
/// Two ways to name the images:
/// - **UBO2003 names**: a file name containing `tl<θ_l> pl<φ_l> tv<θ_v> pv<φ_v>` in degrees (separators
///   `_`, ` `, `-` or none; case-insensitive; integer or decimal), e.g.
///   `WoolPKNT256_00084_tl015_pl000_tv015_pv120.jpg`, matched against a given sampling within 0.5° (any φ at θ = 0).
///   Every (light, view) needs exactly one file.
/// - **a sampling list**: a text file of lines `θ_l φ_l θ_v φ_v FILE` (degrees; `#` starts a comment; FILE
///   relative to the list's folder). Lights and views are the distinct directions in order of appearance,
///   and every pair must be listed once.
///
/// Images are 8- or 16-bit sRGB PNG, JPEG (or PGM/PPM), all of one size, gray or RGB (gray counts as R = G = B).
/// Each is decoded once into a scratch file (2 bytes per sample, memory-mapped and unlinked at once), so the
/// passes of `randomized_svd` read texel blocks from the page cache, not from the images, and RAM holds
/// only the factors and one block.

#if !defined(BTFX_HAS_IMAGE_IO)
#error "btfx/io/image_folder.hpp needs stb and libpng: link the CMake target btfx::image_io"
#endif

#include <btfx/btf/randomized_svd.hpp>
#include <btfx/btf/svd_factors.hpp>
#include <btfx/btf/tsvd_btf.hpp>
#include <btfx/core/colour.hpp>
#include <btfx/io/image_file.hpp>
#include <btfx/io/jpeg.hpp>

#include <Eigen/Core>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <regex>
#include <sstream>
#include <string>
#include <vector>

#include <fcntl.h>
#include <sys/mman.h>
#include <unistd.h>

BTFX_BEGIN_NAMESPACE

/// \brief The images of a measured BTF: `paths[l + nL·v]` is the image under light l and view v.
struct image_folder {
  angular_sampling sampling;
  std::vector<std::string> paths;
};

/// \brief The angles (degrees) in a UBO2003 file name; false when the name has no `tl… pl… tv… pv…`.
inline bool parse_ubo2003_name(const std::string& file_name, double& theta_l, double& phi_l, double& theta_v,
                               double& phi_v) {
  static const std::regex pattern(
      R"(tl(\d+(?:\.\d+)?)[ _-]*pl(\d+(?:\.\d+)?)[ _-]*tv(\d+(?:\.\d+)?)[ _-]*pv(\d+(?:\.\d+)?))", std::regex::icase);
  std::smatch m;
  if (!std::regex_search(file_name, m, pattern)) return false;
  theta_l = std::stod(m[1]), phi_l = std::stod(m[2]), theta_v = std::stod(m[3]), phi_v = std::stod(m[4]);
  return true;
}

namespace detail {
inline bool is_image_name(const std::string& name) {
  const std::string ext = lower_extension(name);
  return ext == ".jpg" || ext == ".jpeg" || ext == ".png" || ext == ".ppm" || ext == ".pgm";
}
inline index_t nearest_within(const std::vector<direction>& list, const direction& d, double tol_deg) {
  const index_t i = angular_sampling::nearest(list, d);
  return angle_between(list[size_t(i)], d) <= deg_to_rad(tol_deg) ? i : -1;
}
}  // namespace detail

/// \brief Finds the images of `dir` by their UBO2003 names for `sampling` (e.g. `angular_sampling::ubo2003()`).
/// \throws btfx::error errc::invalid_input naming the file for a name outside the sampling or a duplicate,
///         and the first missing (light, view) pair.
inline image_folder find_ubo2003_images(const std::string& dir, const angular_sampling& sampling,
                                        double tolerance_deg = 0.5) {
  namespace fs = std::filesystem;
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) detail::fail(errc::io, "'", dir, "' is not a folder");
  image_folder f;
  f.sampling = sampling;
  const index_t nl = sampling.light_count(), nv = sampling.view_count();
  f.paths.assign(size_t(nl * nv), std::string());
  std::vector<std::string> names;
  for (const auto& e : fs::directory_iterator(dir)) names.push_back(e.path().filename().string());
  std::sort(names.begin(), names.end());  // deterministic messages
  for (const std::string& name : names) {
    double tl = 0, pl = 0, tv = 0, pv = 0;
    if (!detail::is_image_name(name) || !parse_ubo2003_name(name, tl, pl, tv, pv)) continue;
    const index_t l = detail::nearest_within(sampling.lights, direction::from_degrees(tl, pl), tolerance_deg);
    const index_t v = detail::nearest_within(sampling.views, direction::from_degrees(tv, pv), tolerance_deg);
    if (l < 0 || v < 0)
      detail::fail(errc::invalid_input, "'", dir, "/", name, "': ", l < 0 ? "light" : "view", " direction (",
                   l < 0 ? tl : tv, "°, ", l < 0 ? pl : pv, "°) is not in the '", sampling.name, "' sampling");
    std::string& slot = f.paths[size_t(l + nl * v)];
    if (!slot.empty())
      detail::fail(errc::invalid_input, "'", dir, "/", name, "' and '", slot, "' both name light ", l, " and view ", v);
    slot = (fs::path(dir) / name).string();
  }
  for (index_t i = 0; i < nl * nv; ++i)
    if (f.paths[size_t(i)].empty())
      detail::fail(errc::invalid_input, "'", dir, "': no image for light ", i % nl, " (",
                   rad_to_deg(sampling.lights[size_t(i % nl)].theta), "°, ",
                   rad_to_deg(sampling.lights[size_t(i % nl)].phi), "°) and view ", i / nl, " (",
                   rad_to_deg(sampling.views[size_t(i / nl)].theta), "°, ",
                   rad_to_deg(sampling.views[size_t(i / nl)].phi), "°) of the '", sampling.name, "' sampling (",
                   nl * nv, " images expected, names like tl000_pl000_tv000_pv000.jpg)");
  return f;
}

/// \brief Reads a sampling list (`θ_l φ_l θ_v φ_v FILE` per line, degrees) and the images it names.
/// \throws btfx::error errc::format naming the line for a malformed line, errc::invalid_input for a
///         duplicate or missing (light, view) pair.
inline image_folder read_sampling_list(const std::string& list_path) {
  std::ifstream in(list_path);
  if (!in) detail::fail(errc::io, "cannot open sampling list '", list_path, "'");
  const std::filesystem::path base = std::filesystem::path(list_path).parent_path();
  struct entry {
    direction light, view;
    std::string file;
    int line;
  };
  std::vector<entry> entries;
  std::string line;
  for (int n = 1; std::getline(in, line); ++n) {
    if (const auto hash = line.find('#'); hash != std::string::npos) line.erase(hash);
    std::istringstream ls(line);
    double tl = 0, pl = 0, tv = 0, pv = 0;
    std::string file;
    if (!(ls >> tl)) continue;  // blank line
    if (!(ls >> pl >> tv >> pv >> file) || !std::isfinite(tl) || !std::isfinite(pl) || !std::isfinite(tv) ||
        !std::isfinite(pv) || tl < 0 || tl > 90 || tv < 0 || tv > 90)
      detail::fail(errc::format, "'", list_path, "' line ", n,
                   ": expected 'θ_l φ_l θ_v φ_v FILE' in degrees with θ in [0, 90]");
    entries.push_back({direction::from_degrees(tl, pl), direction::from_degrees(tv, pv), file, n});
  }
  if (entries.empty()) detail::fail(errc::format, "'", list_path, "': no images listed");
  constexpr double tol = 1e-6;  // radians: the same direction written twice
  image_folder f;
  f.sampling.name = std::filesystem::path(list_path).filename().string();
  auto index_of = [&](std::vector<direction>& list, const direction& d) {
    for (size_t i = 0; i < list.size(); ++i)
      if (angle_between(list[i], d) < tol) return index_t(i);
    list.push_back(d);
    return index_t(list.size() - 1);
  };
  std::vector<std::pair<index_t, index_t>> at;
  for (const entry& e : entries)
    at.emplace_back(index_of(f.sampling.lights, e.light), index_of(f.sampling.views, e.view));
  const index_t nl = f.sampling.light_count(), nv = f.sampling.view_count();
  f.paths.assign(size_t(nl * nv), std::string());
  for (size_t i = 0; i < entries.size(); ++i) {
    std::string& slot = f.paths[size_t(at[i].first + nl * at[i].second)];
    if (!slot.empty())
      detail::fail(errc::invalid_input, "'", list_path, "' line ", entries[i].line, ": light ", at[i].first,
                   " and view ", at[i].second, " are listed twice");
    const std::filesystem::path p(entries[i].file);
    slot = p.is_absolute() ? p.string() : (base / p).string();
  }
  for (index_t i = 0; i < nl * nv; ++i)
    if (f.paths[size_t(i)].empty())
      detail::fail(errc::invalid_input, "'", list_path, "': ", nl, " lights and ", nv, " views need ", nl * nv,
                   " images, but light ", i % nl, " with view ", i / nl, " is not listed");
  return f;
}

/// \brief Reads a display-encoded image (PNG, JPEG, PGM/PPM) as values v / maxval.
inline image<float> read_display_image(const std::string& path) {
  const std::string ext = detail::lower_extension(path);
  return (ext == ".jpg" || ext == ".jpeg") ? read_jpeg(path) : read_image(path);
}

/// \brief A ColumnSource over the images of an `image_folder`, linearised by the sRGB decode: rows
/// c + 3·(l + nL·v), columns texels x + width·y (y = 0 the top image row); with a `texel_share`, only the
/// columns of that share (`first_texel()` … + `cols()`).
class image_folder_source {
 public:
  /// Decodes every image once into a scratch file in `scratch_dir` (default: the system temporary folder),
  /// keeping the texels of `share`.
  explicit image_folder_source(const image_folder& f, const std::string& scratch_dir = {}, texel_share share = {}) {
    share.check("image_folder_source");
    if (f.paths.empty()) detail::fail(errc::invalid_argument, "image_folder_source: no images");
    for (int i = 0; i < 65536; ++i) lut_[size_t(i)] = srgb_decode(double(i) / 65535.0);
    images_ = index_t(f.paths.size());
    for (index_t i = 0; i < images_; ++i) {
      const image<float> img = read_display_image(f.paths[size_t(i)]);
      if (i == 0) {
        width_ = img.width(), height_ = img.height();
        first_ = share.first(texels()), count_ = share.count(texels());
        open_scratch(scratch_dir);
      }
      if (img.width() != width_ || img.height() != height_)
        detail::fail(errc::invalid_input, "'", f.paths[size_t(i)], "' is ", img.width(), "x", img.height(), ", but '",
                     f.paths[0], "' is ", width_, "x", height_, ": all images of a BTF must have one size");
      if (img.channels() != 1 && img.channels() != 3)
        detail::fail(errc::invalid_input, "'", f.paths[size_t(i)], "' has ", img.channels(),
                     " channels; gray or RGB needed");
      std::uint16_t* out = data_ + std::size_t(i) * std::size_t(count_) * 3;
      for (index_t t = 0; t < count_; ++t)
        for (index_t c = 0; c < 3; ++c) {
          const double v = double(img.planes()(first_ + t, img.channels() == 3 ? c : 0));
          out[std::size_t(t) * 3 + std::size_t(c)] = std::uint16_t(std::lround(std::clamp(v, 0.0, 1.0) * 65535.0));
        }
    }
  }
  image_folder_source(const image_folder_source&) = delete;
  image_folder_source& operator=(const image_folder_source&) = delete;
  ~image_folder_source() {
    if (data_ != nullptr) ::munmap(data_, bytes_);
  }

  index_t width() const noexcept { return width_; }
  index_t height() const noexcept { return height_; }
  index_t texels() const noexcept { return width_ * height_; }
  index_t rows() const noexcept { return 3 * images_; }
  index_t cols() const noexcept { return count_; }
  index_t first_texel() const noexcept { return first_; }
  void read_columns(index_t first, index_t count, Eigen::Ref<Eigen::MatrixXd> out) const {
    for (index_t i = 0; i < images_; ++i) {
      const std::uint16_t* img = data_ + std::size_t(i) * std::size_t(count_) * 3;
      for (index_t t = 0; t < count; ++t)
        for (index_t c = 0; c < 3; ++c) out(c + 3 * i, t) = lut_[img[std::size_t(first + t) * 3 + std::size_t(c)]];
    }
  }

 private:
  void open_scratch(const std::string& dir) {
    const std::string base = dir.empty() ? std::filesystem::temp_directory_path().string() : dir;
    std::string name = base + "/btfx-import-XXXXXX";
    const int fd = ::mkstemp(name.data());
    if (fd < 0) detail::fail(errc::io, "cannot create a scratch file in '", base, "': ", std::strerror(errno));
    ::unlink(name.c_str());  // gone when unmapped, whatever happens
    bytes_ = std::max<std::size_t>(1, std::size_t(images_) * std::size_t(count_) * 3 * sizeof(std::uint16_t));
    if (::ftruncate(fd, off_t(bytes_)) != 0) {
      const int e = errno;
      ::close(fd);
      detail::fail(errc::io, "cannot size a ", bytes_, "-byte scratch file in '", base, "': ", std::strerror(e));
    }
    void* p = ::mmap(nullptr, bytes_, PROT_READ | PROT_WRITE, MAP_SHARED, fd, 0);
    const int e = errno;
    ::close(fd);
    if (p == MAP_FAILED) detail::fail(errc::io, "cannot map the scratch file: ", std::strerror(e));
    data_ = static_cast<std::uint16_t*>(p);
  }

  std::vector<double> lut_ = std::vector<double>(65536);
  index_t images_ = 0, width_ = 0, height_ = 0, first_ = 0, count_ = 0;
  std::uint16_t* data_ = nullptr;
  std::size_t bytes_ = 0;
};

/// The metadata of a BTF imported from images: `meta` with the channels R, G, B and no cosine factor (a
/// photograph is radiance, not reflectance times cos θ_i).
inline btf_metadata imported_metadata(btf_metadata meta) {
  meta.channel_names = {"R", "G", "B"};
  meta.cosine_included = false;
  return meta;
}

/// \brief Imports an image folder as a `tsvd_btf`: linearised, compressed by `randomized_svd` (2 + 2q
/// streamed passes) to `p.components`.
template <class Real = float>
tsvd_btf<Real> import_image_folder(const image_folder& f, const compression_params& p = {}, btf_metadata meta = {},
                                   const std::string& scratch_dir = {}) {
  const image_folder_source src(f, scratch_dir);
  return make_tsvd_btf<Real>(randomized_svd::compress(src, p), f.sampling, src.width(), src.height(), 3,
                             imported_metadata(std::move(meta)));
}

BTFX_END_NAMESPACE
