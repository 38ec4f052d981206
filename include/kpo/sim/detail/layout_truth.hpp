/// @file
/// Ground truth of a rope layout (internal): its exact K-data and P-data, and the 3-D centreline
/// with every crossing's upper strand lifted over the lower one.
#pragma once

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <numbers>
#include <vector>

#include "kpo/geometry/curve_kdata.hpp"
#include "kpo/geometry/intersect.hpp"
#include "kpo/geometry/kdata.hpp"
#include "kpo/sim/detail/rope_layout.hpp"
#include "kpo/sim/rope_centreline.hpp"
#include "kpo/topology/pdata.hpp"

namespace kpo::detail::demo {

/// One passage of a layout in tracing order: its arc position, whether it is the upper one, and
/// the index (0-based, in tracing order) of the other passage of its crossing.
struct layout_passage {
  double arc = 0;
  bool upper = false;
  std::size_t partner = 0;
  std::size_t crossing = 0;
};

/// The passages of `l` sorted along the rope.
template <class = void>
[[nodiscard]] inline std::vector<layout_passage> passages_of(const rope_layout& l) {
  std::vector<layout_passage> ps;
  for (std::size_t c = 0; c < l.crossings.size(); ++c) {
    ps.push_back({l.crossings[c].upper, true, 0, c});
    ps.push_back({l.crossings[c].lower, false, 0, c});
  }
  std::sort(ps.begin(), ps.end(), [](const auto& x, const auto& y) { return x.arc < y.arc; });
  for (std::size_t i = 0; i < ps.size(); ++i)
    for (std::size_t j = 0; j < ps.size(); ++j)
      if (j != i && ps[j].crossing == ps[i].crossing) ps[i].partner = j;
  return ps;
}

/// The crossing signs of `l`, by crossing index: sign((l_upper × l_lower) · e_z)
/// (docs/topology.md#crossing-sign).
template <class = void>
[[nodiscard]] inline std::vector<int> crossing_signs(const rope_layout& l, double h) {
  std::vector<int> s;
  for (const auto& c : l.crossings)
    s.push_back(cross2(tangent(l.path, c.upper, h), tangent(l.path, c.lower, h)) > 0 ? 1 : -1);
  return s;
}

/// The exact P-data of a layout (docs/topology.md#p-data).
template <class = void>
[[nodiscard]] inline pdata layout_pdata(const rope_layout& l, double h) {
  const auto ps = passages_of(l);
  const auto signs = crossing_signs(l, h);
  std::vector<int> sigma, attr;
  for (const auto& p : ps) {
    sigma.push_back(static_cast<int>(p.partner) + 1);
    attr.push_back(attr_code(p.upper ? level::upper : level::lower, signs[p.crossing]));
  }
  return pdata::from_columns(sigma, attr);
}

/// The exact K-data of a layout (docs/vision-data.md#k-data), by `kdata_from_curve`: points at the
/// tips and passages, segments with the layout's vertices between them and unit tangents (chords of
/// half-width `h`) along the tracing direction. `to_pixel` maps a table position to its pixel
/// position.
template <class ToPixel>
[[nodiscard]] kdata layout_kdata(const rope_layout& l, double h, ToPixel&& to_pixel) {
  const auto& a = l.path.arcs();
  std::vector<Eigen::Vector2d> dirs(a.size());
  for (std::size_t i = 0; i < a.size(); ++i) dirs[i] = tangent(l.path, a[i], h);
  std::vector<curve_passage> ps;
  for (const auto& p : passages_of(l))
    ps.push_back(
        {l.path.locate(p.arc), l.path.at(p.arc), tangent(l.path, p.arc, h), p.upper, p.crossing});
  return kdata_from_curve(l.path.points(), dirs, ps, to_pixel);
}

/// The height of the rope's centre above the table at every vertex: the radius, plus a lift of
/// two radii on the upper strand around each crossing (a plateau over the lower strand's width,
/// then a cosine ramp), so the upper strand rests on the lower one.
template <class = void>
[[nodiscard]] inline std::vector<double> layout_heights(const rope_layout& l, double radius,
                                                        double sin_min_angle) {
  const double plateau = 1.5 * radius / sin_min_angle;
  const double ramp = 6.0 * radius;
  const auto& a = l.path.arcs();
  std::vector<double> z(a.size(), radius);
  for (const auto& c : l.crossings)
    for (std::size_t i = 0; i < a.size(); ++i)
      z[i] = std::max(z[i], radius + 2 * radius * lift_profile(a[i] - c.upper, plateau, ramp));
  return z;
}

/// The 3-D centreline of a layout (table frame, metres, z up).
template <class = void>
[[nodiscard]] inline std::vector<Eigen::Vector3d> layout_centreline(const rope_layout& l,
                                                                    double radius,
                                                                    double sin_min_angle) {
  const auto z = layout_heights(l, radius, sin_min_angle);
  std::vector<Eigen::Vector3d> out;
  out.reserve(z.size());
  for (std::size_t i = 0; i < z.size(); ++i)
    out.emplace_back(l.path.points()[i].x(), l.path.points()[i].y(), z[i]);
  return out;
}

}  // namespace kpo::detail::demo
