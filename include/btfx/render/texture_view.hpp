#pragma once
/// \file
/// \brief `texture_view`: the image of a BTF seen orthographically as a flat plane under one light and
/// one view, at the nearest measured directions (the simplest renderer of the eval API). `side_by_side` and
/// `enlarge` (core/image_montage.hpp) lay such views out.

#include <btfx/btf/tsvd_btf.hpp>
#include <btfx/core/image.hpp>
#include <btfx/core/image_montage.hpp>
#include <btfx/core/parallel.hpp>

#include <vector>

BTFX_BEGIN_NAMESPACE

/// \brief Decompresses the texture of the measured (light, view) pair nearest to the given directions.
template <class Real>
image<float> texture_view(const tsvd_btf<Real>& btf, const direction& light, const direction& view,
                          unsigned threads = 0) {
  const index_t l = angular_sampling::nearest(btf.sampling().lights, light);
  const index_t v = angular_sampling::nearest(btf.sampling().views, view);
  const index_t nc = btf.channels();
  image<float> out(btf.width(), btf.height(), nc);
  std::vector<index_t> rows;
  for (index_t c = 0; c < nc; ++c) rows.push_back(btf.row(c, l, v));
  parallel_for(btf.texels(), threads, [&](index_t b, index_t e) {
    for (index_t t = b; t < e; ++t)
      for (index_t c = 0; c < nc; ++c) out.planes()(t, c) = float(btf.value(rows[size_t(c)], t));
  });
  return out;
}

BTFX_END_NAMESPACE
