#pragma once
// Small BTFs for the render tests: a simulated leather patch and an exactly Lambertian BTF.
#include <btfx/btfx.hpp>

namespace render_test {

using btfx::index_t;

/// A w × h leather patch on the coarse sampling, k = 8 (randomized SVD: fast).
inline btfx::tsvd_btf<float> leather(index_t w, index_t h, index_t k = 8) {
  const auto map = btfx::sim::surface_map::of(btfx::sim::leather{}, 0, 0, w, h);
  const btfx::sim::dome_simulator<btfx::sim::shading<btfx::sim::lambert, btfx::sim::ggx_specular>> dome(
      map, btfx::angular_sampling::coarse());
  btfx::compression_params p;
  p.components = k;
  return btfx::make_tsvd_btf<float>(btfx::randomized_svd::compress(dome, p), dome.sampling(), w, h);
}

/// An exactly Lambertian BTF of albedo `albedo(x, y)` (grey): value = albedo · cos θ_l when `cosine_included`,
/// else albedo (the renderer must then apply the cosine itself). k = 1.
template <class Albedo>
btfx::tsvd_btf<float> lambertian(const btfx::angular_sampling& s, index_t w, index_t h, bool cosine_included,
                                 Albedo albedo) {
  const index_t nl = s.light_count(), nv = s.view_count();
  btfx::tsvd_btf<float>::matrix u(3 * nl * nv, 1), vs(w * h, 1);
  for (index_t v = 0; v < nv; ++v)
    for (index_t l = 0; l < nl; ++l)
      for (index_t c = 0; c < 3; ++c)
        u(s.row(3, c, l, v), 0) = cosine_included ? float(std::cos(s.lights[size_t(l)].theta)) : 1.f;
  for (index_t y = 0; y < h; ++y)
    for (index_t x = 0; x < w; ++x) vs(x + w * y, 0) = float(albedo(x, y));
  btfx::btf_metadata m;
  m.cosine_included = cosine_included;
  return btfx::tsvd_btf<float>(u, btfx::tsvd_btf<float>::vector::Ones(1), vs, s, w, h, 3, m);
}

}  // namespace render_test
