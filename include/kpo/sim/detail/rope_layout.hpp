/// @file
/// The plane layout of a simulated rope (internal to the demonstration generator): an
/// arc-length parametrised centreline on the table with its crossings, the checks that keep a
/// layout readable by the vision pipeline, and the geometric constructions of the steps.
#pragma once

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <cstddef>
#include <numbers>
#include <optional>
#include <span>
#include <string>
#include <utility>
#include <vector>

#include "kpo/core/assert.hpp"
#include "kpo/geometry/bezier.hpp"
#include "kpo/geometry/intersect.hpp"
#include "kpo/geometry/polyline.hpp"

namespace kpo::detail::demo {

/// `v` turned counter-clockwise by `rad`.
template <class = void>
[[nodiscard]] inline Eigen::Vector2d rotated(const Eigen::Vector2d& v, double rad) noexcept {
  const double c = std::cos(rad), s = std::sin(rad);
  return {c * v.x() - s * v.y(), s * v.x() + c * v.y()};
}
/// An angle in degrees wrapped into (−180, 180].
template <class = void>
[[nodiscard]] inline double wrap_degrees(double deg) noexcept {
  deg = std::fmod(deg, 360.0);
  if (deg <= -180.0) deg += 360.0;
  if (deg > 180.0) deg -= 360.0;
  return deg;
}

/// A layout's centreline through `pts`: the kernel's polyline with exact repeats dropped.
/// Precondition: at least one point.
template <class = void>
[[nodiscard]] inline polyline2 path_through(const std::vector<Eigen::Vector2d>& pts) {
  KPO_ASSERT(!pts.empty(), "a polyline needs a vertex");
  return polyline2::without_repeats(pts);
}

/// Unit tangent of a layout's centreline at s from the chord s − h … s + h (clamped), or the
/// x axis where the chord vanishes.
template <class = void>
[[nodiscard]] inline Eigen::Vector2d tangent(const polyline2& path, double s, double h) noexcept {
  const Eigen::Vector2d d = path.chord_direction(s, h);
  return d.norm() > 0 ? d : Eigen::Vector2d(1, 0);
}

/// A crossing of a layout: the arc positions of its upper and lower passages.
struct layout_crossing {
  double upper = 0;
  double lower = 0;
};

/// A proper intersection of two non-adjacent pieces of a polyline: arc positions a1 < a2, the
/// point, and |sin| of the angle between the two pieces.
struct intersection {
  double a1 = 0;
  double a2 = 0;
  Eigen::Vector2d x = Eigen::Vector2d::Zero();
  double sin_angle = 0;
};

/// Every proper intersection of non-adjacent pieces of `pl` (`self_crossings` with grid cells
/// of the given size; collinear pieces do not cross), sorted by a1.
/// Complexity: O(N) for a rope that keeps its clearance.
template <class = void>
[[nodiscard]] inline std::vector<intersection> self_intersections(const polyline2& pl,
                                                                  double cell) {
  std::vector<intersection> out;
  const auto xs = self_crossings(std::span<const Eigen::Vector2d>(pl.points()), cell);
  out.reserve(xs.size());
  for (const polyline_crossing& x : xs)
    out.push_back({pl.arc_at({x.first_piece, x.first_t}), pl.arc_at({x.second_piece, x.second_t}),
                   x.point, x.sin_angle});
  return out;
}

/// The limits that keep a layout readable by the vision pipeline, all derived from the rope's
/// radius unless set otherwise: strands apart by `clearance` except near a crossing, crossings
/// apart by `separation` and at least `min_angle_deg` steep, bends no tighter than
/// `min_bend_radius`, and everything inside the table box shrunk by `margin`.
struct layout_limits {
  double radius = 0.004;
  double spacing = 0.002;
  double clearance = 0.020;
  double separation = 0.036;
  double min_angle_deg = 50.0;
  double min_bend_radius = 0.010;
  Eigen::Vector2d table_min = Eigen::Vector2d(0, -0.6);
  Eigen::Vector2d table_max = Eigen::Vector2d(0.8, 0);
  double margin = 0.015;

  /// Limits for a rope of radius r on the table box [lo, hi].
  template <class = void>
  [[nodiscard]] static layout_limits for_radius(double r, const Eigen::Vector2d& lo,
                                                const Eigen::Vector2d& hi) {
    layout_limits l;
    l.radius = r;
    l.spacing = r / 2;
    l.clearance = 5 * r;
    l.separation = 9 * r;
    l.min_bend_radius = 2.5 * r;
    l.margin = 4 * r;
    l.table_min = lo;
    l.table_max = hi;
    return l;
  }
  /// Arc distance from a crossing within which the two strands may be closer than `clearance`.
  [[nodiscard]] double crossing_zone() const noexcept {
    return 1.25 * clearance / std::sin(min_angle_deg * std::numbers::pi / 180.0);
  }
  /// Points closer than this along the rope are neighbours, not strands that meet.
  [[nodiscard]] double neighbour_arc() const noexcept { return 0.5 * std::numbers::pi * clearance; }
};

/// A rope's plane layout: the centreline (start tip first) and its crossings.
struct rope_layout {
  polyline2 path;
  std::vector<layout_crossing> crossings;

  /// The passages' arc positions in tracing order, with the tips: A_0 = 0, A_1..A_n, A_{n+1}.
  template <class = void>
  [[nodiscard]] std::vector<double> breakpoints() const {
    std::vector<double> b{0.0};
    for (const auto& c : crossings) b.push_back(c.upper), b.push_back(c.lower);
    std::sort(b.begin() + 1, b.end());
    b.push_back(path.length());
    return b;
  }
  /// Number of passages n.
  [[nodiscard]] int passages() const noexcept { return 2 * static_cast<int>(crossings.size()); }

  /// The same rope traced from the other end.
  template <class = void>
  [[nodiscard]] rope_layout reversed() const {
    std::vector<Eigen::Vector2d> p(path.points().rbegin(), path.points().rend());
    rope_layout r{path_through(p), {}};
    const double len = path.length();
    for (const auto& c : crossings) r.crossings.push_back({len - c.upper, len - c.lower});
    return r;
  }
};

/// Why `check_layout` rejected a layout, or nothing when it is fine.
using layout_problem = std::optional<std::string>;

/// Checks the vision-friendliness of a layout whose crossings are exactly `l.crossings`:
/// inside the table, bends, crossing angles and separation, tips away from crossings, and
/// the clearance between strands away from crossings.
/// Complexity: O(N) with the grid (N vertices).
template <class = void>
[[nodiscard]] inline layout_problem check_layout(const rope_layout& l, const layout_limits& lim) {
  const auto& p = l.path.points();
  const auto& a = l.path.arcs();
  const double len = l.path.length();
  for (const auto& q : p)
    if ((q.array() < lim.table_min.array() + lim.margin).any() ||
        (q.array() > lim.table_max.array() - lim.margin).any())
      return "off the table";
  // Bends: the turn between chords of length ~2r on either side of each vertex.
  const double h = 2 * lim.radius;
  for (std::size_t i = 0; i < p.size(); ++i) {
    if (a[i] < h || a[i] > len - h) continue;
    const Eigen::Vector2d d0 = (p[i] - l.path.at(a[i] - h)).normalized();
    const Eigen::Vector2d d1 = (l.path.at(a[i] + h) - p[i]).normalized();
    const double turn = std::atan2(std::abs(cross2(d0, d1)), d0.dot(d1));
    if (turn > h / lim.min_bend_radius) return "bend too tight";
  }
  const double sin_min = std::sin(lim.min_angle_deg * std::numbers::pi / 180.0);
  std::vector<Eigen::Vector2d> xs;
  for (const auto& c : l.crossings) {
    const Eigen::Vector2d x = l.path.at(c.upper);
    const Eigen::Vector2d tu = tangent(l.path, c.upper, h);
    const Eigen::Vector2d tl = tangent(l.path, c.lower, h);
    if (std::abs(cross2(tu, tl)) < sin_min) return "crossing too shallow";
    for (const auto& y : xs)
      if ((x - y).norm() < lim.separation) return "crossings too close";
    for (double s : {c.upper, c.lower})
      if (s < lim.separation || s > len - lim.separation) return "crossing too near a tip";
    xs.push_back(x);
  }
  // Clearance between vertices far apart along the rope, except the two strands of a crossing.
  const double zone = lim.crossing_zone();
  const double nb = lim.neighbour_arc();
  Eigen::Vector2d lo = p.front(), hi = p.front();
  for (const auto& q : p) lo = lo.cwiseMin(q), hi = hi.cwiseMax(q);
  uniform_grid grid(lo, hi, lim.clearance);
  for (std::size_t j = 0; j + 1 < p.size(); ++j)
    grid.insert(j, p[j].cwiseMin(p[j + 1]), p[j].cwiseMax(p[j + 1]));
  const Eigen::Vector2d pad = Eigen::Vector2d::Constant(lim.clearance);
  for (std::size_t i = 0; i < p.size(); ++i) {
    bool bad = false;
    grid.for_each_in(p[i] - pad, p[i] + pad, [&](std::size_t j) {
      for (std::size_t k : {j, j + 1}) {
        if (bad || a[k] < a[i] + nb) continue;  // each pair once, neighbours skipped
        if ((p[k] - p[i]).norm() >= lim.clearance) continue;
        bool explained = false;
        for (const auto& c : l.crossings) {
          const bool ul = std::abs(a[i] - c.upper) < zone && std::abs(a[k] - c.lower) < zone;
          const bool lu = std::abs(a[i] - c.lower) < zone && std::abs(a[k] - c.upper) < zone;
          explained = explained || ul || lu;
        }
        bad = !explained;
      }
    });
    if (bad) return "strands too close";
  }
  return std::nullopt;
}

/// Matches the intersections of a new path against the crossings carried over from the old one
/// (`kept`, already in the new path's arc positions, within `tol`), refining `kept` to the
/// exact intersections: returns the intersections that are new, or nothing if a kept crossing
/// is missing.
template <class = void>
[[nodiscard]] inline std::optional<std::vector<intersection>> new_intersections(
    const std::vector<intersection>& xs, std::vector<layout_crossing>& kept, double tol) {
  std::vector<bool> used(xs.size(), false);
  for (auto& c : kept) {
    const bool upper_first = c.upper < c.lower;
    const double lo = std::min(c.upper, c.lower), hi = std::max(c.upper, c.lower);
    bool found = false;
    for (std::size_t i = 0; i < xs.size() && !found; ++i)
      if (!used[i] && std::abs(xs[i].a1 - lo) < tol && std::abs(xs[i].a2 - hi) < tol) {
        used[i] = found = true;
        // The exact arc positions of the new path (smoothing may have moved them a little).
        c = upper_first ? layout_crossing{xs[i].a1, xs[i].a2} : layout_crossing{xs[i].a2, xs[i].a1};
      }
    if (!found) return std::nullopt;
  }
  std::vector<intersection> out;
  for (std::size_t i = 0; i < xs.size(); ++i)
    if (!used[i]) out.push_back(xs[i]);
  return out;
}

/// The cubic Bézier of the layout steps is the library's (kpo/geometry/bezier.hpp).
using kpo::bezier_points;

}  // namespace kpo::detail::demo
