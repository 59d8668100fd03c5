#pragma once
/// \file
/// \brief `angular_sampling`: the measured view and light directions of a BTF (Dome I, UBO2003, custom).

#include <btfx/core/direction.hpp>
#include <btfx/core/error.hpp>

#include <cmath>
#include <string>
#include <vector>

BTFX_BEGIN_NAMESPACE

/// \brief Measured directions; the measurement row of (channel c, light l, view v) is c + nC·(l + nL·v).
struct angular_sampling {
  std::string name = "custom";
  std::vector<direction> views;
  std::vector<direction> lights;

  index_t view_count() const noexcept { return index_t(views.size()); }
  index_t light_count() const noexcept { return index_t(lights.size()); }
  /// Row of the measurement matrix for channel c of `channels`, light l and view v (FORMATS.md).
  index_t row(index_t channels, index_t c, index_t l, index_t v) const noexcept {
    return c + channels * (l + light_count() * v);
  }

  /// A sampling with the same list for lights and views (what the Bonn files and `btf.hh` require).
  static angular_sampling symmetric(std::string name, std::vector<direction> dirs) {
    if (dirs.empty()) detail::fail(errc::invalid_argument, "angular_sampling '", name, "': no directions");
    angular_sampling s;
    s.name = std::move(name);
    s.views = dirs;
    s.lights = std::move(dirs);
    return s;
  }

  /// Rings of constant θ (degrees) with `count` azimuths starting at `offset` degrees.
  struct ring {
    double theta_deg;
    int count;
    double offset_deg;
  };
  static std::vector<direction> from_rings(const std::vector<ring>& rings) {
    std::vector<direction> d;
    for (const ring& r : rings)
      for (int j = 0; j < r.count; ++j)
        d.push_back(direction::from_degrees(r.theta_deg, r.offset_deg + 360.0 * j / r.count));
    return d;
  }

  /// Dome I: 151 directions (FORMATS.md).
  static angular_sampling dome1() {
    return symmetric("dome1", from_rings({{0, 1, 0},
                                          {11, 6, 15},
                                          {23.5, 12, 0},
                                          {30, 12, 15},
                                          {37.5, 12, 0},
                                          {45, 18, 0},
                                          {52.5, 18, 7.5},
                                          {60, 24, 0},
                                          {67.5, 24, 7.5},
                                          {75, 24, 0}}));
  }
  /// UBO2003 / UTIA: 81 directions.
  static angular_sampling ubo2003() {
    return symmetric("ubo2003",
                     from_rings({{0, 1, 0}, {15, 6, 0}, {30, 12, 0}, {45, 18, 0}, {60, 20, 0}, {75, 24, 0}}));
  }
  /// A coarse 25-direction sampling for quick runs (tests, the demo): θ 0, 23.5, 45, 67.5°.
  static angular_sampling coarse() {
    return symmetric("coarse", from_rings({{0, 1, 0}, {23.5, 8, 0}, {45, 8, 22.5}, {67.5, 8, 0}}));
  }
  /// By name: "dome1", "ubo2003" or "coarse".
  static angular_sampling by_name(const std::string& n) {
    if (n == "dome1") return dome1();
    if (n == "ubo2003") return ubo2003();
    if (n == "coarse") return coarse();
    detail::fail(errc::invalid_argument, "unknown angular sampling '", n, "' (known: coarse, dome1, ubo2003)");
  }

  /// Index of the measured direction nearest to `d` in `list`.
  static index_t nearest(const std::vector<direction>& list, const direction& d) noexcept {
    index_t best = 0;
    double best_angle = 1e300;
    for (index_t i = 0; i < index_t(list.size()); ++i) {
      const double a = angle_between(list[size_t(i)], d);
      if (a < best_angle) best_angle = a, best = i;
    }
    return best;
  }
};

BTFX_END_NAMESPACE
