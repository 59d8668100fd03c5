#pragma once
/// \file
/// \brief `dome_simulator`: "measures" a surface map on a virtual dome, as a ColumnSource of texel ABRDFs
/// (so compression streams it) and as single images (the topview constraint images).

#include <btfx/btf/column_source.hpp>
#include <btfx/core/angular_sampling.hpp>
#include <btfx/core/detail/separable_filter.hpp>
#include <btfx/core/image.hpp>
#include <btfx/core/parallel.hpp>
#include <btfx/sim/shading.hpp>
#include <btfx/sim/surface_map.hpp>

#include <cstdint>
#include <memory>
#include <mutex>
#include <tuple>
#include <vector>

BTFX_BEGIN_NAMESPACE
namespace sim {
namespace detail {

/// What the neighbourhood effects leave for one light: visibility and the (transported) diffuse light.
struct light_state {
  std::vector<float> visibility;     ///< per padded texel
  btfx::detail::planar_map diffuse;  ///< padded texels × 3
};

template <class E, class = void>
struct map_state_of {
  struct type {};
};
template <class E>
struct map_state_of<E, std::enable_if_t<E::kind == effect_kind::diffuse_transport>> {
  using type = typename E::map_state;
};

/// Per-map, per-light and per-view results of the neighbourhood effects of `shading<Effects...>`.
template <class Shading>
class neighbourhood_effects;
template <class... Effects>
class neighbourhood_effects<shading<Effects...>> {
  using config = shading<Effects...>;

 public:
  neighbourhood_effects(const surface_map& m, const effect_params& ep, unsigned threads)
      : map_states_{prepare<Effects>(m, ep, threads)...} {}

  /// Runs the light-visibility and transport effects of the configuration for light `wi`.
  light_state light(const surface_map& m, const Eigen::Vector3d& wi, const effect_params& ep, unsigned threads) const {
    light_state s;
    s.visibility.assign(size_t(m.padded_texels()), 1.0f);
    auto visibility = [&](auto tag) {
      using E = typename decltype(tag)::type;
      if constexpr (E::kind == effect_kind::light_visibility) E::visibility(m, wi, ep, s.visibility, threads);
    };
    (visibility(std::common_type<Effects>{}), ...);
    s.diffuse.resize(m.padded_texels(), 3);
    parallel_for(m.padded_texels(), threads, [&](index_t b, index_t e) {
      for (index_t t = b; t < e; ++t) {
        const Eigen::Vector3d& n = m.padded_normals[size_t(t)];
        // Diffuse terms are view-independent: evaluated with ω_o = n, masked per view at lookup.
        const Eigen::Array3d d = config::template eval_part<1>(m.padded_points[size_t(t)], n, wi, n);
        const double vis = double(s.visibility[size_t(t)]);
        for (index_t c = 0; c < 3; ++c) s.diffuse(t, c) = float(d.data()[c] * vis);
      }
    });
    transport<0>(m, ep, s.diffuse);
    return s;
  }

  /// The padded texel seen through each padded texel from `wo` (identity without a view-visibility effect).
  std::vector<std::int32_t> view(const surface_map& m, const Eigen::Vector3d& wo, const effect_params& ep,
                                 unsigned threads) const {
    std::vector<std::int32_t> seen(size_t(m.padded_texels()));
    for (index_t t = 0; t < m.padded_texels(); ++t) seen[size_t(t)] = std::int32_t(t);
    auto remap = [&](auto tag) {
      using E = typename decltype(tag)::type;
      if constexpr (E::kind == effect_kind::view_visibility) E::seen(m, wo, ep, seen, threads);
    };
    (remap(std::common_type<Effects>{}), ...);
    return seen;
  }

  /// The value of padded texel `q` for a computed light and view direction, into rgb[0 … 2]. In scalars: it
  /// runs per texel, light and view, where Eigen's 3-vector expressions are calls in the -O1 sanitizer build.
  static void value(const surface_map& m, const light_state& ls, index_t q, const Eigen::Vector3d& wi,
                    const Eigen::Vector3d& wo, double* rgb) noexcept {
    const Eigen::Vector3d& n = m.padded_normals[size_t(q)];
    if (!(dot3(n, wo) > 0) || !(wo.z() > 0)) {
      rgb[0] = rgb[1] = rgb[2] = 0;
      return;
    }
    for (index_t c = 0; c < 3; ++c) rgb[c] = double(ls.diffuse(q, c));
    if constexpr (has_specular) {
      const Eigen::Array3d s = config::template eval_part<0>(m.padded_points[size_t(q)], n, wi, wo);
      const double vis = double(ls.visibility[size_t(q)]);
      for (index_t c = 0; c < 3; ++c) rgb[c] += vis * s.data()[c];
    }
  }

 private:
  static constexpr bool has_specular =
      ((Effects::kind == effect_kind::local_term && !detail::is_term_v<Effects, true>()) || ...);

  template <class E>
  static typename map_state_of<E>::type prepare(const surface_map& m, const effect_params& ep, unsigned threads) {
    if constexpr (E::kind == effect_kind::diffuse_transport) return E::prepare(m, ep, threads);
    else return {};
  }
  template <size_t I>
  void transport(const surface_map& m, const effect_params& ep, btfx::detail::planar_map& diffuse) const {
    if constexpr (I < sizeof...(Effects)) {
      using E = std::tuple_element_t<I, std::tuple<Effects...>>;
      if constexpr (E::kind == effect_kind::diffuse_transport) E::transport(m, std::get<I>(map_states_), ep, diffuse);
      transport<I + 1>(m, ep, diffuse);
    }
  }
  std::tuple<typename map_state_of<Effects>::type...> map_states_;
};

/// Holds the neighbourhood state when the configuration has any; empty (and an empty base) otherwise.
template <class Shading, bool Local = Shading::local_only>
struct effects_holder {
  effects_holder(const surface_map&, const effect_params&, unsigned) {}
};
template <class Shading>
struct effects_holder<Shading, false> {
  struct cache {
    std::once_flag lights_once, views_once;
    std::vector<light_state> lights;
    std::vector<std::vector<std::int32_t>> views;
  };
  effects_holder(const surface_map& m, const effect_params& ep, unsigned threads)
      : effects(m, ep, threads), cached(std::make_unique<cache>()) {}
  neighbourhood_effects<Shading> effects;
  std::unique_ptr<cache> cached;  // filled on first read, so a render() alone computes one light only
};

}  // namespace detail

/// \brief Measurement of a `surface_map` under an angular sampling; models ColumnSource.
/// \tparam Shading e.g. `shading<lambert, ggx_specular>`; with neighbourhood effects (self-shadowing,
/// masking, interreflection, subsurface blur), their per-light and per-view maps are computed once, on the
/// first `read_columns`, and reused by every later pass (the randomized SVD reads 2 + 2q times). Memory for
/// them: (#lights · 16 B + #views · 4 B) per padded texel. A configuration of local terms only keeps no state.
///
/// The neighbourhood effects see the map's halo; a halo narrower than `Shading::halo(params)` makes texels
/// near the window border see a clamped neighbourhood (fine for tests, not for ground truth).
template <class Shading = default_shading>
class dome_simulator : private detail::effects_holder<Shading> {
  using holder = detail::effects_holder<Shading>;

 public:
  using shading_type = Shading;

  dome_simulator(const surface_map& map, angular_sampling sampling, unsigned threads = 0,
                 const effect_params& params = {})
      : holder(map, params, threads), map_(map), sampling_(std::move(sampling)), threads_(threads), params_(params) {
    for (const auto& d : sampling_.lights) light_vec_.push_back(d.vector());
    for (const auto& d : sampling_.views) view_vec_.push_back(d.vector());
  }

  index_t rows() const noexcept { return 3 * sampling_.light_count() * sampling_.view_count(); }
  index_t cols() const noexcept { return map_.width * map_.height; }
  const angular_sampling& sampling() const noexcept { return sampling_; }
  const effect_params& params() const noexcept { return params_; }

  /// Fills `out` (rows × count) with the ABRDFs of texels first … first + count − 1 (row c + 3·(l + nL·v)).
  void read_columns(index_t first, index_t count, Eigen::Ref<Eigen::MatrixXd> out) const {
    const index_t nl = sampling_.light_count(), nv = sampling_.view_count();
    if constexpr (Shading::local_only) {
      parallel_for(count, threads_, [&](index_t b, index_t e) {
        for (index_t j = b; j < e; ++j) {
          const size_t t = size_t(first + j);
          for (index_t v = 0; v < nv; ++v)
            for (index_t l = 0; l < nl; ++l) {
              const Eigen::Array3d rgb =
                  Shading::eval(map_.points[t], map_.normals[t], light_vec_[size_t(l)], view_vec_[size_t(v)]);
              double* o = &out(3 * (l + nl * v), j);  // as value(): no Eigen expression per value
              for (index_t c = 0; c < 3; ++c) o[c] = rgb.data()[c];
            }
        }
      });
    } else {
      auto& c = *this->cached;
      std::call_once(c.lights_once, [&] {
        for (const auto& wi : light_vec_) c.lights.push_back(this->effects.light(map_, wi, params_, threads_));
      });
      std::call_once(c.views_once, [&] {
        for (const auto& wo : view_vec_) c.views.push_back(this->effects.view(map_, wo, params_, threads_));
      });
      using effects_type = detail::neighbourhood_effects<Shading>;
      parallel_for(count, threads_, [&](index_t b, index_t e) {
        for (index_t j = b; j < e; ++j) {
          const index_t p = map_.padded_index(first + j);
          for (index_t v = 0; v < nv; ++v) {
            const index_t q = c.views[size_t(v)][size_t(p)];
            for (index_t l = 0; l < nl; ++l)
              effects_type::value(map_, c.lights[size_t(l)], q, light_vec_[size_t(l)], view_vec_[size_t(v)],
                                  &out(3 * (l + nl * v), j));
          }
        }
      });
    }
  }

  /// The image of the whole map under one light and view direction (any direction, not only measured ones).
  image<float> render(const direction& light, const direction& view) const {
    image<float> img(map_.width, map_.height, 3);
    const Eigen::Vector3d wi = light.vector(), wo = view.vector();
    if constexpr (Shading::local_only) {
      parallel_for(img.texels(), threads_, [&](index_t b, index_t e) {
        for (index_t t = b; t < e; ++t) {
          const Eigen::Array3d rgb = Shading::eval(map_.points[size_t(t)], map_.normals[size_t(t)], wi, wo);
          for (index_t c = 0; c < 3; ++c) img.planes()(t, c) = float(rgb(c));
        }
      });
    } else {
      const detail::light_state ls = this->effects.light(map_, wi, params_, threads_);
      const std::vector<std::int32_t> seen = this->effects.view(map_, wo, params_, threads_);
      parallel_for(img.texels(), threads_, [&](index_t b, index_t e) {
        for (index_t t = b; t < e; ++t) {
          const index_t q = seen[size_t(map_.padded_index(t))];
          double rgb[3];
          detail::neighbourhood_effects<Shading>::value(map_, ls, q, wi, wo, rgb);
          for (index_t c = 0; c < 3; ++c) img.planes()(t, c) = float(rgb[c]);
        }
      });
    }
    return img;
  }

 private:
  const surface_map& map_;
  angular_sampling sampling_;
  unsigned threads_;
  effect_params params_;
  std::vector<Eigen::Vector3d> light_vec_, view_vec_;
};

}  // namespace sim
BTFX_END_NAMESPACE
