/// @file
/// What the constructions of demonstration steps share (internal): random draws, turtle
/// paths, the splice that replaces a part of the rope and slides the rest, and the result type.
#pragma once

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <cstddef>
#include <functional>
#include <numbers>
#include <optional>
#include <utility>
#include <vector>

#include "kpo/core/random.hpp"
#include "kpo/geometry/polyline.hpp"
#include "kpo/sim/detail/rope_layout.hpp"

namespace kpo::detail::demo {

/// A uniform real in [lo, hi) (`random_engine::uniform`).
template <class = void>
[[nodiscard]] inline double uniform(random_engine& rng, double lo, double hi) {
  return rng.uniform(lo, hi);
}

/// Makes the polyline `pts` exactly `len` long by moving its last point along its last piece
/// (or cutting it short): the rope keeps its length through rounding and smoothing.
template <class = void>
inline void set_length(std::vector<Eigen::Vector2d>& pts, double len) {
  const double now = polyline_length(pts);
  if (now > len) {
    pts = path_through(pts).part(0, len);
    return;
  }
  const Eigen::Vector2d dir = (pts.back() - pts[pts.size() - 2]).normalized();
  pts.back() += (len - now) * dir;
}

/// Points of a "turtle" path: from `start` heading `dir`, pieces of (length, signed curvature)
/// sampled every `step` (curvature > 0 turns left).
template <class = void>
[[nodiscard]] inline std::vector<Eigen::Vector2d> turtle(
    const Eigen::Vector2d& start, double heading,
    const std::vector<std::pair<double, double>>& pieces, double step) {
  std::vector<Eigen::Vector2d> out{start};
  Eigen::Vector2d x = start;
  double th = heading;
  for (const auto& [length, kappa] : pieces) {
    const int n = std::max(1, static_cast<int>(std::ceil(length / step)));
    const double ds = length / n;
    for (int i = 0; i < n; ++i) {
      if (std::abs(kappa) < 1e-12) {
        x += ds * Eigen::Vector2d(std::cos(th), std::sin(th));
      } else {
        const double th1 = th + kappa * ds;
        x += Eigen::Vector2d(std::sin(th1) - std::sin(th), std::cos(th) - std::cos(th1)) / kappa;
        th = th1;
      }
      out.push_back(x);
    }
  }
  return out;
}

/// Appends `pts` (skipping its first point, which repeats `out.back()`) to `out`.
template <class = void>
inline void append_tail(std::vector<Eigen::Vector2d>& out,
                        const std::vector<Eigen::Vector2d>& pts) {
  out.insert(out.end(), pts.begin() + 1, pts.end());
}

/// What an R1 or R2 step asks for: the place at arc-length fraction `position` of `segment`,
/// to the left (`side` = +1) or right (−1) of the rope, and the vertical order (`upper`: for
/// an R1 curl its first passage is the upper one, for an R2 tongue the tongue goes over).
struct local_step_request {
  int segment = 1;
  double position = 0.5;
  int side = 1;
  bool upper = true;
};
using curl_request = local_step_request;
using tongue_request = local_step_request;

/// The ground truth a Cross construction measured on its result.
struct cross_truth {
  double position = 0;
  double argument = 0;
  double length = 0;
};

/// A layout after a step, with the Cross move's measured parameters when it was one.
struct layout_step {
  rope_layout after;
  std::optional<cross_truth> cross;
};

/// True if both terminal segments of `l` are at least `reserve` long (rope left for later
/// steps).
template <class = void>
[[nodiscard]] inline bool keeps_reserve(const rope_layout& l, double reserve) {
  const std::vector<double> b = l.breakpoints();
  return b[1] >= reserve && b.back() - b[b.size() - 2] >= reserve;
}

/// Arc positions at least `gap` away from every passage and tip, every `step`.
template <class = void>
[[nodiscard]] inline std::vector<double> free_arcs(const rope_layout& l, double gap, double step) {
  const std::vector<double> b = l.breakpoints();
  std::vector<double> out;
  for (double a = gap; a < l.path.length() - gap; a += step) {
    bool clear = true;
    for (double x : b) clear = clear && std::abs(a - x) >= gap;
    if (clear) out.push_back(a);
  }
  return out;
}

/// Smooths the vertices within `half` of vertex `j` (binomial filter, `passes` times), the
/// vertices at the window's ends fixed: rounds off a corner without moving the rest.
template <class = void>
inline void smooth_around(std::vector<Eigen::Vector2d>& pts, std::size_t j, std::size_t half,
                          int passes) {
  if (pts.size() < 3) return;
  const std::size_t lo = j > half ? j - half : 1;
  const std::size_t hi = std::min(j + half, pts.size() - 2);
  std::vector<Eigen::Vector2d> tmp(pts.begin(), pts.end());
  for (int p = 0; p < passes; ++p) {
    for (std::size_t i = lo; i <= hi; ++i) tmp[i] = 0.25 * (pts[i - 1] + 2 * pts[i] + pts[i + 1]);
    for (std::size_t i = lo; i <= hi; ++i) pts[i] = tmp[i];
  }
}

/// Replaces the part of the rope between arc positions a1 < a2 by `piece` (which starts at
/// path(a1) and ends at path(a2)) and slides the rope after it along its own path, so that
/// the end tip retracts by the extra length: every vertex after a2 keeps its place, crossings
/// after a2 move along the rope by that length. Then checks that the new intersections are
/// exactly `expected` ones, each with an arc in the piece, accepted by `other_ok(arc)` for the
/// other arc, and returns the layout with their crossings (`piece_upper`: the piece's passage is
/// the upper one) if it passes `check_layout`.
template <class OtherOk>
[[nodiscard]] std::optional<rope_layout> splice(const rope_layout& l0, double a1, double a2,
                                                std::vector<Eigen::Vector2d> piece,
                                                std::size_t expected, bool piece_upper,
                                                OtherOk&& other_ok, const layout_limits& lim) {
  const double len = l0.path.length();
  for (const auto& c : l0.crossings)
    for (double s : {c.upper, c.lower})
      if (s > a1 - lim.separation && s < a2 + lim.separation) return std::nullopt;
  const double extra = polyline_length(piece) - (a2 - a1);
  if (extra <= 0 || a2 + lim.separation >= len - extra) return std::nullopt;
  std::vector<Eigen::Vector2d> pts = l0.path.part(0, a1);
  const std::size_t j1 = pts.size() - 1;
  append_tail(pts, piece);
  const std::size_t j2 = pts.size() - 1;
  append_tail(pts, l0.path.part(a2, len - extra));
  // The piece leaves and rejoins the rope along the chord, which may differ from the rope's
  // direction there by a few degrees: round those two corners off (a rope has no kinks).
  for (const std::size_t j : {j1, j2}) smooth_around(pts, j, 8, 20);
  set_length(pts, len);
  rope_layout l1{path_through(pts), {}};  // length ≈ a1 + |piece| + (len − extra − a2) = len
  for (const auto& c : l0.crossings)
    l1.crossings.push_back(
        {c.upper > a2 ? c.upper + extra : c.upper, c.lower > a2 ? c.lower + extra : c.lower});
  const auto xs = self_intersections(l1.path, lim.clearance);
  const auto fresh_x = new_intersections(xs, l1.crossings, 2 * lim.spacing);
  if (!fresh_x || fresh_x->size() != expected) return std::nullopt;
  const double p0 = a1, p1 = a1 + polyline_length(piece);
  const auto in_piece = [&](double s) { return s >= p0 && s <= p1; };
  std::vector<layout_crossing> added;
  for (const auto& c : *fresh_x) {
    if (expected == 1 && in_piece(c.a1) && in_piece(c.a2)) {  // a curl crosses itself
      added.push_back(piece_upper ? layout_crossing{c.a1, c.a2} : layout_crossing{c.a2, c.a1});
      continue;
    }
    const bool first_in = in_piece(c.a1);
    const double mine = first_in ? c.a1 : c.a2;
    const double other = first_in ? c.a2 : c.a1;
    if (!in_piece(mine) || in_piece(other) || !other_ok(other)) return std::nullopt;
    added.push_back(piece_upper ? layout_crossing{mine, other} : layout_crossing{other, mine});
  }
  l1.crossings.insert(l1.crossings.end(), added.begin(), added.end());
  if (auto pr = check_layout(l1, lim)) return std::nullopt;
  return l1;
}

/// The arc position a2 > a1 where the chord from path(a1) first reaches `chord`, if the rope
/// is straight enough there (both tangents within 25° of the chord; the kink this leaves
/// at the junctions is within the bend limit).
template <class = void>
[[nodiscard]] inline std::optional<double> straight_span(const polyline2& path, double a1,
                                                         double chord, double h) {
  const double len = path.length();
  const Eigen::Vector2d p1 = path.at(a1);
  double a2 = a1 + chord;
  while (a2 < len && (path.at(a2) - p1).norm() < chord) a2 += 0.25 * h;
  if (a2 >= len) return std::nullopt;
  const Eigen::Vector2d e = (path.at(a2) - p1).normalized();
  const double cos_max = std::cos(25.0 * std::numbers::pi / 180.0);
  if (tangent(path, a1, h).dot(e) < cos_max || tangent(path, a2, h).dot(e) < cos_max)
    return std::nullopt;
  return a2;
}

/// The step `q` asks for: `build(arc)` at the arc position of fraction `q.position` of segment
/// `q.segment`, or nothing if `l` has no such segment.
template <class Build>
[[nodiscard]] std::optional<layout_step> at_request(const rope_layout& l,
                                                    const local_step_request& q, Build&& build) {
  if (q.segment < 1 || q.segment > l.passages() + 1) return std::nullopt;
  const std::vector<double> b = l.breakpoints();
  const auto s = static_cast<std::size_t>(q.segment);
  return build(b[s - 1] + q.position * (b[s] - b[s - 1]));
}

/// Up to `tries` calls of `step()` (one random draw of a step each): the first result that
/// leaves both terminal segments `reserve` of rope (`keeps_reserve`).
template <class Step>
[[nodiscard]] std::optional<layout_step> first_keeping_reserve(int tries, double reserve,
                                                               Step&& step) {
  for (int attempt = 0; attempt < tries; ++attempt) {
    auto r = step();
    if (r && keeps_reserve(r->after, reserve)) return r;
  }
  return std::nullopt;
}

}  // namespace kpo::detail::demo
