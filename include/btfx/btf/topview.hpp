#pragma once
/// \file
/// \brief Topview images I^B of a BTF (Sec. 3.2.2): topmost view, light ring nearest θ_i = 22° at φ_i = 0, 90, 180,
/// 270°.

#include <btfx/btf/tsvd_btf.hpp>
#include <btfx/core/finite.hpp>
#include <btfx/core/image.hpp>
#include <btfx/core/scan_frame.hpp>

#include <algorithm>
#include <array>
#include <limits>
#include <cmath>
#include <vector>

BTFX_BEGIN_NAMESPACE

/// The measured directions that play the role of the four flatbed scans.
struct topview_selection {
  index_t view = 0;                 ///< the topmost view (smallest θ_v)
  std::array<index_t, 4> lights{};  ///< lights at φ_i = 0°, 90°, 180°, 270°
  double light_theta = 0;           ///< θ_i of that ring, radians
};

/// \brief Finds the topview directions in any sampling: the ring of measured lights whose θ is nearest
/// `theta_deg` among the rings that contain all four azimuths (φ may be stored as −180° and −90°).
/// \throws btfx::error when no ring contains all four.
inline topview_selection find_topview(const angular_sampling& s, double theta_deg = 22.0) {
  constexpr double tol = 1e-3;  // radians; file angles are f32
  topview_selection sel;
  for (index_t v = 1; v < s.view_count(); ++v)
    if (s.views[size_t(v)].theta < s.views[size_t(sel.view)].theta) sel.view = v;
  double best = 1e300;
  for (const direction& ring : s.lights) {
    std::array<index_t, 4> found{-1, -1, -1, -1};
    for (index_t l = 0; l < s.light_count(); ++l) {
      const direction& d = s.lights[size_t(l)];
      if (std::abs(d.theta - ring.theta) > tol) continue;
      for (size_t o = 0; o < 4; ++o)
        if (found[o] < 0 && std::abs(wrap_phi(d.phi - deg_to_rad(scan_orientations_deg[o]))) < tol) found[o] = l;
    }
    const double dist = std::abs(ring.theta - deg_to_rad(theta_deg));
    if (found[0] >= 0 && found[1] >= 0 && found[2] >= 0 && found[3] >= 0 && dist < best - 1e-12)
      best = dist, sel.lights = found, sel.light_theta = ring.theta;
  }
  if (best == 1e300)
    detail::fail(errc::invalid_input, "angular sampling '", s.name,
                 "': no ring of measured lights contains φ = 0°, 90°, 180° and 270°, so the BTF has no "
                 "topview images to match the four scans against");
  return sel;
}

/// \brief The four RGB topview images I^B_{0°…270°} of a BTF, decompressed for the selected directions only.
template <class Real>
std::array<image<float>, 4> topview_images(const tsvd_btf<Real>& btf, const topview_selection& sel) {
  const index_t nc = btf.channels();
  Eigen::Matrix<Real, Eigen::Dynamic, Eigen::Dynamic> u_sel(btf.components(), 4 * nc);
  for (index_t o = 0; o < 4; ++o)
    for (index_t c = 0; c < nc; ++c)
      u_sel.col(o * nc + c) = btf.eigen_abrdfs().row(btf.row(c, sel.lights[size_t(o)], sel.view)).transpose();
  // Screened first: Inf · 0 in the product would raise FE_INVALID, and values past float range overflow.
  if (!detail::all_finite(u_sel))
    detail::fail(errc::invalid_input,
                 "sample topview images: the BTF's eigen-ABRDFs of the topview directions are not finite");
  for (index_t t = 0; t < btf.eigen_textures().rows(); ++t)
    if (!detail::all_finite(btf.eigen_textures().row(t)))
      detail::fail(errc::invalid_input, "sample topview images: the eigen-texture row of texel (", t % btf.width(),
                   ", ", t / btf.width(), ") is not finite");
  // The product in double (k-term sums), a block of texels at a time: a double copy of all of VΣ (13 MB for
  // a 128² sample at k = 100) cost more in fresh pages than the product itself.
  std::array<image<float>, 4> out;
  for (index_t o = 0; o < 4; ++o) out[size_t(o)] = image<float>(btf.width(), btf.height(), nc);
  const Eigen::MatrixXd u_d = u_sel.template cast<double>();
  constexpr index_t block = 512;
  Eigen::MatrixXd rows, values;
  for (index_t t0 = 0; t0 < btf.texels(); t0 += block) {
    const index_t n = std::min(block, btf.texels() - t0);
    rows = btf.eigen_textures().middleRows(t0, n).template cast<double>();
    values.noalias() = rows * u_d;
    if (!detail::all_finite(values) || values.cwiseAbs().maxCoeff() > double(std::numeric_limits<float>::max()))
      detail::fail(errc::invalid_input, "sample topview images: the BTF's values exceed the float range");
    for (index_t o = 0; o < 4; ++o)
      out[size_t(o)].planes().middleRows(t0, n) = values.middleCols(o * nc, nc).template cast<float>();
  }
  return out;
}

BTFX_END_NAMESPACE
