#pragma once
/// \file
/// \brief `dome_simulator`: "measures" a surface map on a virtual dome, as a ColumnSource of texel ABRDFs
/// (so compression streams it) and as single images (the topview constraint images).

#include <btfx/btf/column_source.hpp>
#include <btfx/core/angular_sampling.hpp>
#include <btfx/core/image.hpp>
#include <btfx/core/parallel.hpp>
#include <btfx/sim/shading.hpp>
#include <btfx/sim/surface_map.hpp>

BTFX_BEGIN_NAMESPACE
namespace sim {

/// \brief Measurement of a `surface_map` under an angular sampling; models ColumnSource.
/// \tparam Shading e.g. `shading<lambert, ggx_specular>`.
template <class Shading = default_shading>
class dome_simulator {
 public:
  dome_simulator(const surface_map& map, angular_sampling sampling, unsigned threads = 0)
      : map_(map), sampling_(std::move(sampling)), threads_(threads) {
    for (const auto& d : sampling_.lights) light_vec_.push_back(d.vector());
    for (const auto& d : sampling_.views) view_vec_.push_back(d.vector());
  }

  index_t rows() const noexcept { return 3 * sampling_.light_count() * sampling_.view_count(); }
  index_t cols() const noexcept { return map_.width * map_.height; }
  const angular_sampling& sampling() const noexcept { return sampling_; }

  /// Fills `out` (rows × count) with the ABRDFs of texels first … first + count − 1 (row c + 3·(l + nL·v)).
  void read_columns(index_t first, index_t count, Eigen::Ref<Eigen::MatrixXd> out) const {
    const index_t nl = sampling_.light_count(), nv = sampling_.view_count();
    parallel_for(count, threads_, [&](index_t b, index_t e) {
      for (index_t j = b; j < e; ++j) {
        const size_t t = size_t(first + j);
        for (index_t v = 0; v < nv; ++v)
          for (index_t l = 0; l < nl; ++l) {
            const Eigen::Array3d rgb = Shading::eval(map_.points[t], map_.normals[t], light_vec_[size_t(l)], view_vec_[size_t(v)]);
            out.block<3, 1>(3 * (l + nl * v), j) = rgb.matrix();
          }
      }
    });
  }

  /// The image of the whole map under one light and view direction (any direction, not only measured ones).
  image<float> render(const direction& light, const direction& view) const {
    image<float> img(map_.width, map_.height, 3);
    const Eigen::Vector3d wi = light.vector(), wo = view.vector();
    parallel_for(img.texels(), threads_, [&](index_t b, index_t e) {
      for (index_t t = b; t < e; ++t) {
        const Eigen::Array3d rgb = Shading::eval(map_.points[size_t(t)], map_.normals[size_t(t)], wi, wo);
        for (index_t c = 0; c < 3; ++c) img.planes()(t, c) = float(rgb(c));
      }
    });
    return img;
  }

 private:
  const surface_map& map_;
  angular_sampling sampling_;
  unsigned threads_;
  std::vector<Eigen::Vector3d> light_vec_, view_vec_;
};

}  // namespace sim
BTFX_END_NAMESPACE
