#pragma once
/// \file
/// \brief `viewer_data`: a TSVD BTF packed as half-float textures for a GPU viewer (docs/viewer.md), at a level of
/// detail that fits a memory budget, and `viewer_data_script`, the JavaScript file that carries it to a page.
///
/// The BTF is B = U (VΣ)ᵀ (Sec. 2.1 of the paper). A fragment shader evaluates it as the CPU renderer does: the
/// eigen-texture row of the texel (bilinear, wrapping) dotted with the U rows of the nearest measured (light, view)
/// pairs. The textures:
/// - U: rows × k' values, padded to ⌈k'/4⌉ RGBA texels per row, laid out row after row in a texture 4096 texels
///   wide (row-major in `u`, so row r, component j is texel r·⌈k'/4⌉ + j/4);
/// - VΣ: ⌈k'/4⌉ layers of w_m × h_m RGBA texels (`vs`: layer, then row, then column), the 2^mip box-filtered
///   eigen-textures — the mip of the ABRDF images themselves, since B is linear in VΣ.
/// Both are IEEE binary16, scaled by s and 1/s (s = √(max|VΣ| / max|U|), which leaves the product unchanged) so
/// neither leaves half's range. Level of detail: keep at most `max_components`; if the textures still exceed
/// `budget_bytes`, drop components down to `min_components`, then halve the texture (mip + 1) until they fit.

#include <btfx/btf/tsvd_btf.hpp>
#include <btfx/core/half.hpp>
#include <btfx/core/image.hpp>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <string>
#include <vector>

BTFX_BEGIN_NAMESPACE

/// \brief Level of detail of `prepare_viewer_data`.
struct viewer_lod_params {
  index_t max_components = 0;              ///< 0 = all
  index_t min_components = 32;             ///< the budget drops components down to this before it lowers the resolution
  int mip = -1;                            ///< −1 = the finest level that fits the budget; else exactly this level
  double budget_bytes = 96.0 * (1 << 20);  ///< U and VΣ as half textures
};

/// \brief The texture width of the U texture (texels); rows wrap onto the next texture row.
inline constexpr index_t viewer_u_texture_width = 4096;

/// \brief A BTF as the viewer's textures (see the file comment).
struct viewer_data {
  index_t width = 0, height = 0;  ///< of the eigen-textures at `mip`
  index_t source_width = 0, source_height = 0, source_components = 0;
  index_t components = 0, channels = 0;
  int mip = 0;
  bool cosine_included = true;
  double scale = 1;  ///< s: U was multiplied, VΣ divided by it
  std::vector<direction> lights, views;
  std::vector<std::uint16_t> u;      ///< binary16 bits, rows × 4⌈k/4⌉, padded to whole texture rows
  std::vector<std::uint16_t> vs;     ///< binary16 bits, ⌈k/4⌉ layers × h × w × 4
  std::vector<std::uint16_t> error;  ///< optional per-texel error at `mip` (binary16, h × w), e.g. texel_relative_error
  index_t layers() const noexcept { return (components + 3) / 4; }
  index_t rows() const noexcept { return channels * index_t(lights.size()) * index_t(views.size()); }
  double texture_bytes() const noexcept { return 2.0 * double(u.size() + vs.size() + error.size()); }
};

namespace detail {
/// Bytes of the two textures for `k` components at `mip` of a w × h BTF with `rows` measurement rows.
inline double viewer_bytes(index_t rows, index_t w, index_t h, index_t k, int mip) noexcept {
  const double layers = double((k + 3) / 4), wm = double(std::max<index_t>(1, w >> mip)),
               hm = double(std::max<index_t>(1, h >> mip));
  const double u_texels =
      std::ceil(double(rows) * layers / double(viewer_u_texture_width)) * double(viewer_u_texture_width);
  return 8.0 * (u_texels + layers * wm * hm);
}
inline std::uint16_t half_bits(double v) noexcept { return Eigen::numext::bit_cast<std::uint16_t>(half(float(v))); }
/// The 2^mip box filter of a w × h plane (row-major); the last box of an odd size takes what is there.
inline std::vector<double> box_reduce(const std::vector<double>& in, index_t w, index_t h, int mip) {
  const index_t f = index_t(1) << mip, wm = std::max<index_t>(1, w >> mip), hm = std::max<index_t>(1, h >> mip);
  std::vector<double> out(size_t(wm * hm), 0.0);
  for (index_t y = 0; y < hm; ++y)
    for (index_t x = 0; x < wm; ++x) {
      double s = 0;
      index_t n = 0;
      for (index_t yy = y * f; yy < std::min(h, (y + 1) * f); ++yy)
        for (index_t xx = x * f; xx < std::min(w, (x + 1) * f); ++xx) s += in[size_t(xx + w * yy)], ++n;
      out[size_t(x + wm * y)] = n > 0 ? s / double(n) : 0.0;
    }
  return out;
}
}  // namespace detail

/// \brief The components and mip level `prepare_viewer_data` chooses (see the file comment).
inline std::pair<index_t, int> viewer_level_of_detail(index_t rows, index_t w, index_t h, index_t k,
                                                      const viewer_lod_params& p) {
  if (!(p.budget_bytes > 0) || !std::isfinite(p.budget_bytes) || p.max_components < 0 || p.min_components < 1 ||
      p.mip < -1 || p.mip > 20)
    detail::fail(errc::invalid_argument, "viewer level of detail: budget ", p.budget_bytes, ", components ",
                 p.max_components, " / ", p.min_components, ", mip ", p.mip,
                 " (need a positive budget, components ≥ 0, mip −1 … 20)");
  index_t kk = p.max_components > 0 ? std::min(k, p.max_components) : k;
  if (p.mip >= 0) return {kk, p.mip};
  const index_t floor_k = std::min(kk, p.min_components);
  while (kk > floor_k && detail::viewer_bytes(rows, w, h, kk, 0) > p.budget_bytes) --kk;
  int mip = 0;
  while (detail::viewer_bytes(rows, w, h, kk, mip) > p.budget_bytes && ((w >> (mip + 1)) >= 1 || (h >> (mip + 1)) >= 1))
    ++mip;
  return {kk, mip};
}

/// \brief Packs `btf` for the viewer at the level of detail `p` chooses.
/// \throws btfx::error `errc::invalid_argument` for bad parameters or an empty BTF, `errc::invalid_input` for
/// non-finite factors.
inline viewer_data prepare_viewer_data(const tsvd_btf<float>& btf, const viewer_lod_params& p = {}) {
  if (btf.texels() < 1 || btf.components() < 1) detail::fail(errc::invalid_argument, "viewer: the BTF is empty");
  const auto& U = btf.eigen_abrdfs();
  const auto& VS = btf.eigen_textures();
  viewer_data d;
  d.source_width = btf.width(), d.source_height = btf.height(), d.source_components = btf.components();
  d.channels = std::min<index_t>(3, btf.channels());
  d.lights = btf.sampling().lights, d.views = btf.sampling().views;
  d.cosine_included = btf.metadata().cosine_included;
  const index_t rows_all = U.rows(), rows_used = d.rows();
  const auto [k, mip] = viewer_level_of_detail(rows_used, btf.width(), btf.height(), btf.components(), p);
  d.components = k, d.mip = mip;
  d.width = std::max<index_t>(1, btf.width() >> mip), d.height = std::max<index_t>(1, btf.height() >> mip);
  double umax = 0, vmax = 0;
  for (index_t r = 0; r < rows_all; ++r)
    for (index_t j = 0; j < k; ++j) umax = std::max(umax, std::abs(double(U(r, j))));
  for (index_t t = 0; t < VS.rows(); ++t)
    for (index_t j = 0; j < k; ++j) vmax = std::max(vmax, std::abs(double(VS(t, j))));
  if (!std::isfinite(umax) || !std::isfinite(vmax))
    detail::fail(errc::invalid_input, "viewer: the BTF has non-finite factors");
  d.scale = umax > 0 && vmax > 0 ? std::sqrt(vmax / umax) : 1.0;
  const index_t layers = d.layers(), stride = 4 * layers;
  const index_t u_texels =
      (rows_used * layers + viewer_u_texture_width - 1) / viewer_u_texture_width * viewer_u_texture_width;
  d.u.assign(size_t(4 * u_texels), 0);
  // Rows c + nC·(l + nL·v) of the first min(3, channels) channels, renumbered for nC' = d.channels.
  const index_t nl = index_t(d.lights.size()), nv = index_t(d.views.size());
  for (index_t v = 0; v < nv; ++v)
    for (index_t l = 0; l < nl; ++l)
      for (index_t c = 0; c < d.channels; ++c) {
        const index_t src = btf.row(c, l, v), dst = c + d.channels * (l + nl * v);
        for (index_t j = 0; j < k; ++j) d.u[size_t(dst * stride + j)] = detail::half_bits(double(U(src, j)) * d.scale);
      }
  const index_t texels = d.width * d.height;
  d.vs.assign(size_t(texels * stride), 0);
  std::vector<double> plane(size_t(btf.texels()));
  for (index_t j = 0; j < k; ++j) {
    for (index_t t = 0; t < btf.texels(); ++t) plane[size_t(t)] = double(VS(t, j)) / d.scale;
    const std::vector<double> reduced = mip > 0 ? detail::box_reduce(plane, btf.width(), btf.height(), mip) : plane;
    const index_t layer = j / 4, lane = j % 4;
    for (index_t t = 0; t < texels; ++t)
      d.vs[size_t((layer * texels + t) * 4 + lane)] = detail::half_bits(reduced[size_t(t)]);
  }
  return d;
}

/// \brief Attaches a per-texel map of the BTF's full size (e.g. `texel_relative_error`), box-filtered to the mip.
inline void set_viewer_error(viewer_data& d, const image<float>& map) {
  if (map.width() != d.source_width || map.height() != d.source_height || map.channels() < 1)
    detail::fail(errc::invalid_argument, "viewer: the error map is ", map.width(), "x", map.height(), ", the BTF ",
                 d.source_width, "x", d.source_height);
  std::vector<double> plane(size_t(map.texels()));
  for (index_t t = 0; t < map.texels(); ++t)
    plane[size_t(t)] = std::isfinite(map.planes()(t, 0)) ? double(map.planes()(t, 0)) : 0.0;
  const std::vector<double> reduced = detail::box_reduce(plane, d.source_width, d.source_height, d.mip);
  d.error.resize(reduced.size());
  for (size_t t = 0; t < reduced.size(); ++t) d.error[t] = detail::half_bits(std::min(reduced[t], 6e4));
}

namespace detail {
inline std::string base64(const std::uint16_t* data, std::size_t count) {
  static const char* abc = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  const auto* b = reinterpret_cast<const unsigned char*>(data);  // little-endian binary16, as WebGL reads a Uint16Array
  const std::size_t n = 2 * count;
  std::string s;
  s.reserve((n + 2) / 3 * 4);
  for (std::size_t i = 0; i < n; i += 3) {
    const unsigned v =
        unsigned(b[i]) << 16 | (i + 1 < n ? unsigned(b[i + 1]) << 8 : 0u) | (i + 2 < n ? unsigned(b[i + 2]) : 0u);
    s += abc[v >> 18 & 63], s += abc[v >> 12 & 63];
    s += i + 1 < n ? abc[v >> 6 & 63] : '=';
    s += i + 2 < n ? abc[v & 63] : '=';
  }
  return s;
}
inline std::string js_string(const std::string& s) {
  std::string r = "\"";
  for (const char c : s) {
    if (c == '"' || c == '\\') r += '\\', r += c;
    else if (c == '<') r += "\\u003c";  // never closes a <script>
    else if (static_cast<unsigned char>(c) < 0x20) r += ' ';
    else r += c;
  }
  return r + "\"";
}
}  // namespace detail

/// \brief The JavaScript that hands `d` to the viewer page: `(window.btfxViewer = window.btfxViewer || {})[key] =
/// {…}`, the textures as base64 strings. A page opened from a file may not fetch() files beside it, but it may load
/// them with `<script src>`, so this is how the data travels (about 4/3 of `texture_bytes()`).
inline std::string viewer_data_script(const viewer_data& d, const std::string& key, const std::string& name) {
  std::string js = "(window.btfxViewer = window.btfxViewer || {})[" + detail::js_string(key) + "] = {\n";
  char buf[256];
  std::snprintf(
      buf, sizeof buf,
      "width: %lld, height: %lld, sourceWidth: %lld, sourceHeight: %lld, components: %lld, sourceComponents: %lld, "
      "channels: %lld, mip: %d, cosineIncluded: %s, uTextureWidth: %lld,\n",
      (long long)d.width, (long long)d.height, (long long)d.source_width, (long long)d.source_height,
      (long long)d.components, (long long)d.source_components, (long long)d.channels, d.mip,
      d.cosine_included ? "true" : "false", (long long)viewer_u_texture_width);
  js += buf;
  js += "name: " + detail::js_string(name) + ",\n";
  auto dirs = [&](const char* what, const std::vector<direction>& v) {
    js += what;
    js += ": [";
    for (size_t i = 0; i < v.size(); ++i) {
      const Eigen::Vector3d x = v[i].vector();
      std::snprintf(buf, sizeof buf, "%s%.9g,%.9g,%.9g", i ? "," : "", x.x(), x.y(), std::max(0.0, x.z()));
      js += buf;
    }
    js += "],\n";
  };
  dirs("lights", d.lights);
  dirs("views", d.views);
  js += "u: \"" + detail::base64(d.u.data(), d.u.size()) + "\",\n";
  js += "vs: \"" + detail::base64(d.vs.data(), d.vs.size()) + "\",\n";
  js += "error: \"" + detail::base64(d.error.data(), d.error.size()) + "\"\n};\n";
  return js;
}

BTFX_END_NAMESPACE
