/// @file
/// Cross moves on a rope layout (internal): the terminal part re-routed along a Bézier, a
/// straight run through the crossing and a steered tail, or laid by hand through waypoints.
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
#include "kpo/geometry/intersect.hpp"
#include "kpo/sim/detail/rope_layout.hpp"
#include "kpo/sim/detail/step_common.hpp"

namespace kpo::detail::demo {

/// What a Cross move of the end terminal asks for (the start terminal's goes through reversal).
struct cross_request {
  int segment = 1;         ///< crossed segment, 1..n+1 of the state before
  double position = 0.5;   ///< arc-length fraction along it
  bool over = true;        ///< terminal passes over the crossed strand
  double argument = 90.0;  ///< degrees from the segment's direction to the terminal's heading
  double length = 0.1;     ///< tail past the crossing over the rope's length
  /// Where the re-routed part starts, as a fraction of the terminal segment from its passage
  /// end (its crossing, or the start tip when there is none); drawn when not given.
  std::optional<double> pivot;
};

/// A tail laid down from `start` heading `heading`: it bends with curvature `bend` while the
/// table ahead is free, and turns towards the table's middle as hard as the bend limit allows
/// when the point a look-ahead distance ahead would leave the table (a rope end put down by a
/// hand stays on the table). Points every `lim.spacing / 2`.
template <class = void>
[[nodiscard]] inline std::vector<Eigen::Vector2d> steered_tail(const Eigen::Vector2d& start,
                                                               double heading, double length,
                                                               double bend,
                                                               const layout_limits& lim) {
  const double ds = lim.spacing / 2;
  const double ahead = 4 * lim.clearance;
  const double kmax = 1.0 / (3 * lim.clearance);
  const Eigen::Vector2d lo = lim.table_min + Eigen::Vector2d::Constant(lim.margin + lim.clearance);
  const Eigen::Vector2d hi = lim.table_max - Eigen::Vector2d::Constant(lim.margin + lim.clearance);
  const Eigen::Vector2d mid = 0.5 * (lim.table_min + lim.table_max);
  std::vector<Eigen::Vector2d> out{start};
  Eigen::Vector2d x = start;
  double th = heading;
  const int n = std::max(1, static_cast<int>(std::ceil(length / ds)));
  const double step = length / n;
  for (int i = 0; i < n; ++i) {
    const Eigen::Vector2d dir(std::cos(th), std::sin(th));
    const Eigen::Vector2d a = x + ahead * dir;
    double k = bend;
    if ((a.array() < lo.array()).any() || (a.array() > hi.array()).any())
      k = (cross2(dir, mid - x) > 0 ? 1.0 : -1.0) * kmax;
    th += k * step;
    x += step * Eigen::Vector2d(std::cos(th), std::sin(th));
    out.push_back(x);
  }
  return out;
}

/// The free shape of a re-routed terminal part: the Bézier's handle weights and the curvature
/// of the tail past the crossing's straight run.
struct route_shape {
  double w1 = 0.5;
  double w2 = 0.5;
  double bend = 0;
  /// 0: one cubic Bézier whose handles grow until it is long enough; ±1: two cubic Béziers
  /// through a via point pushed off the straight line to the left (+1) or right (−1) until the
  /// route is long enough — a round loop where one Bézier would kink.
  int via = 0;
};

/// A random route shape.
template <class = void>
[[nodiscard]] inline route_shape random_shape(double len, random_engine& rng) {
  route_shape s;
  s.w1 = uniform(rng, 0.35, 1.0);
  s.w2 = uniform(rng, 0.35, 1.0);
  s.bend = uniform(rng, -1.0, 1.0) * 10.0 / len;
  s.via = rng.integer(-1, 1);
  return s;
}

/// Where a Cross move's terminal heads: the point X at arc position `ax` and the unit heading
/// `argument` degrees from the rope's direction there, and the start Q of the straight run
/// through X (a crossing zone before it).
struct route_target {
  Eigen::Vector2d x, d, u, q;
};
template <class = void>
[[nodiscard]] inline route_target target_of(const rope_layout& l0, double ax, double argument,
                                            const layout_limits& lim) {
  route_target t;
  t.x = l0.path.at(ax);
  t.d = tangent(l0.path, ax, 2 * lim.radius);
  t.u = rotated(t.d, argument * std::numbers::pi / 180.0);
  t.q = t.x - lim.crossing_zone() * t.u;
  return t;
}

/// Accepts `l1`, the rope after re-routing the end terminal's part of `l0` (breakpoints `b`)
/// from arc position `ap`, as a Cross move if exactly one new crossing appeared, on the
/// re-routed part (within a sample spacing of `at`, when given), and the layout passes
/// `check_layout`; the terminal is the upper strand when `over`. Measures the move's
/// parameters on the construction.
template <class = void>
[[nodiscard]] inline std::optional<layout_step> accept_cross(
    const rope_layout& l0, rope_layout l1, const std::vector<double>& b, double ap, bool over,
    const layout_limits& lim, const std::optional<Eigen::Vector2d>& at) {
  const auto xs = self_intersections(l1.path, lim.clearance);
  const auto fresh_x = new_intersections(xs, l1.crossings, lim.spacing);
  if (!fresh_x || fresh_x->size() != 1) return std::nullopt;
  const intersection& c = fresh_x->front();
  if (c.a2 < ap || (at && (c.x - *at).norm() > lim.spacing)) return std::nullopt;
  l1.crossings.push_back(over ? layout_crossing{c.a2, c.a1} : layout_crossing{c.a1, c.a2});
  if (auto pr = check_layout(l1, lim)) return std::nullopt;
  const double len1 = l1.path.length();
  const Eigen::Vector2d d0 = tangent(l0.path, c.a1, 2 * lim.radius);
  const Eigen::Vector2d ut = tangent(l1.path, c.a2, 2 * lim.radius);
  const auto seg = static_cast<std::size_t>(std::upper_bound(b.begin(), b.end(), c.a1) - b.begin());
  cross_truth t;
  t.position = (c.a1 - b[seg - 1]) / (b[seg] - b[seg - 1]);
  t.argument = wrap_degrees(std::atan2(cross2(d0, ut), d0.dot(ut)) * 180.0 / std::numbers::pi);
  t.length = (len1 - c.a2) / len1;
  return layout_step{std::move(l1), t};
}

/// Re-routes the end terminal's part from the pivot at arc position `ap`: a cubic Bézier to Q,
/// a straight run through X (see `target_of`), then a tail bending with `shape.bend` and
/// steered to stay on the table (`steered_tail`), so that
/// the tail past X is `tail` long and the rope keeps its length. Accepted if exactly one new
/// crossing appears, at X, and the layout passes `check_layout`; `over`: the terminal is the
/// upper strand.
template <class = void>
[[nodiscard]] inline std::optional<layout_step> route_end(const rope_layout& l0, double ax,
                                                          double argument, bool over, double tail,
                                                          double ap, const route_shape& shape,
                                                          const layout_limits& lim) {
  const std::vector<double> b = l0.breakpoints();
  const double len = l0.path.length();
  const double delta = lim.crossing_zone();  // straight on both sides: a clean crossing
  if (ap <= std::max(b[b.size() - 2], ax) || ap + delta + tail >= len) return std::nullopt;
  const route_target tg = target_of(l0, ax, argument, lim);
  const Eigen::Vector2d p = l0.path.at(ap);
  const Eigen::Vector2d tp = tangent(l0.path, ap, 2 * lim.radius);
  // A pivot on the far side of the crossed strand would have to go round it.
  if (cross2(tg.d, p - tg.x) * cross2(tg.d, tg.u) > 0) return std::nullopt;
  const double chord = (tg.q - p).norm();
  const double want = len - ap - delta - tail;
  const Eigen::Vector2d e = (tg.q - p) / chord;
  const Eigen::Vector2d side = shape.via * Eigen::Vector2d(-e.y(), e.x());
  const auto curve = [&](double k) {
    if (shape.via == 0)
      return bezier_points(p, p + k * chord * shape.w1 * tp,
                           tg.q - k * chord * shape.w2 * tg.u, tg.q, 160);
    // Via point V off the middle of P–Q by k·chord, passed parallel to P→Q.
    const Eigen::Vector2d v = 0.5 * (p + tg.q) + k * chord * side;
    const double c1 = (v - p).norm(), c2 = (tg.q - v).norm();
    std::vector<Eigen::Vector2d> a =
        bezier_points(p, p + shape.w1 * c1 * tp, v - 0.4 * c1 * e, v, 80);
    append_tail(a, bezier_points(v, v + 0.4 * c2 * e, tg.q - shape.w2 * c2 * tg.u, tg.q, 80));
    return a;
  };
  double klo = 0, khi = 4.0;
  if (polyline_length(curve(khi)) < want || polyline_length(curve(klo)) > want) return std::nullopt;
  for (int it = 0; it < 30; ++it) {
    const double km = 0.5 * (klo + khi);
    (polyline_length(curve(km)) < want ? klo : khi) = km;
  }
  std::vector<Eigen::Vector2d> fresh = curve(0.5 * (klo + khi));
  const double run = std::min(tail, delta);
  const double heading = std::atan2(tg.u.y(), tg.u.x());
  append_tail(fresh, turtle(tg.q, heading, {{delta + run, 0.0}}, lim.spacing / 2));
  if (tail > run)
    append_tail(fresh, steered_tail(fresh.back(), heading, tail - run, shape.bend, lim));
  fresh = resample(fresh, lim.spacing);
  std::vector<Eigen::Vector2d> pts = l0.path.part(0, ap);
  append_tail(pts, fresh);
  set_length(pts, len);  // the rope keeps its length exactly
  rope_layout l1{path_through(pts), l0.crossings};
  return accept_cross(l0, std::move(l1), b, ap, over, lim, tg.x);
}

/// The Cross move of the end terminal that `q` asks for. Each of `tries` draws takes a random
/// route shape and a pivot on the terminal segment where the rope left for the Bézier is 1.05
/// to 3 times the straight distance to Q (or the requested pivot).
template <class = void>
[[nodiscard]] inline std::optional<layout_step> cross_end(const rope_layout& l0,
                                                          const cross_request& q,
                                                          const layout_limits& lim,
                                                          random_engine& rng, int tries) {
  const std::vector<double> b = l0.breakpoints();
  if (q.segment < 1 || q.segment > l0.passages() + 1) return std::nullopt;
  const auto s = static_cast<std::size_t>(q.segment);
  const double len = l0.path.length();
  const double ax = b[s - 1] + q.position * (b[s] - b[s - 1]);
  const double tail = q.length * len;
  const double delta = lim.crossing_zone();
  const route_target tg = target_of(l0, ax, q.argument, lim);
  const double lo = std::max(b[b.size() - 2], ax) + lim.separation;
  const double hi = len - tail - delta - lim.spacing;
  const double step = 2 * lim.spacing;
  if (q.pivot) {
    const double last = b[b.size() - 2];
    const double ap = last + *q.pivot * (len - last);
    for (int attempt = 0; attempt < tries; ++attempt)
      if (auto r = route_end(l0, ax, q.argument, q.over, tail, ap, random_shape(len, rng), lim))
        return r;
    return std::nullopt;
  }
  // Pivots where the rope left for the Bézier is 1.05 to 3 times the straight distance to Q
  // (three times: a requested crossing may need a loop).
  std::vector<double> pivots;
  for (double a = lo; a < hi; a += step) {
    const double stretch = (len - a - delta - tail) / (tg.q - l0.path.at(a)).norm();
    if (stretch >= 1.05 && stretch <= 3.0) pivots.push_back(a);
  }
  if (pivots.empty()) return std::nullopt;
  for (int attempt = 0; attempt < tries; ++attempt) {
    const double ap = pivots[rng.index(pivots.size())];
    if (auto r = route_end(l0, ax, q.argument, q.over, tail, ap, random_shape(len, rng), lim))
      return r;
  }
  return std::nullopt;
}

/// A random Cross move of the end terminal: a pair of a crossing point X (away from the
/// passages) and a pivot on the terminal segment that can be joined with a tail in
/// [min_length, max_length] of the rope and a Bézier 1.1 to 1.8 times as long as the straight
/// distance; a steep argument whose sign makes the terminal come from the pivot's side of the
/// crossed strand; over or under. At most 45% of the rope is re-routed (a hand moves the end
/// part, not most of the rope) and both terminal segments keep `reserve` of rope. `tries`
/// draws.
template <class = void>
[[nodiscard]] inline std::optional<layout_step> random_cross_end(
    const rope_layout& l0, const layout_limits& lim, random_engine& rng, int tries,
    double min_length, double max_length, double reserve) {
  const double len = l0.path.length();
  const std::vector<double> b = l0.breakpoints();
  const double last = b[b.size() - 2];
  const double delta = lim.crossing_zone();
  const double tail_lo = std::max(min_length * len, reserve);
  const double tail_hi = std::max(max_length * len, tail_lo);
  const auto cand = free_arcs(l0, lim.separation, 4 * lim.spacing);
  // Feasible (X, pivot) pairs, weighted towards short routes: a short route leaves the
  // terminal rope for later steps.
  std::vector<std::pair<double, double>> pairs;
  std::vector<double> weight;
  for (double ap = std::max(last, 0.55 * len) + lim.separation; ap < len - tail_lo - delta;
       ap += 4 * lim.spacing) {
    const Eigen::Vector2d p = l0.path.at(ap);
    const double rope = len - ap - delta;  // for the Bézier and the tail
    for (double ax : cand) {
      if (ax > ap - lim.separation) break;
      if (ax < b[1] && ax < reserve) continue;  // the start's segment keeps its reserve
      const double dist = (l0.path.at(ax) - p).norm() + delta;
      if (rope - 1.8 * dist <= tail_hi && rope - 1.1 * dist >= tail_lo) {
        pairs.emplace_back(ax, ap);
        weight.push_back(std::exp(-dist / (6 * lim.clearance)));
      }
    }
  }
  if (pairs.empty()) return std::nullopt;
  for (int attempt = 0; attempt < tries; ++attempt) {
    const auto [ax, ap] = pairs[rng.weighted_index(weight)];
    const Eigen::Vector2d p = l0.path.at(ap);
    const Eigen::Vector2d x = l0.path.at(ax);
    const Eigen::Vector2d d = tangent(l0.path, ax, 2 * lim.radius);
    const double sign = cross2(d, p - x) > 0 ? -1.0 : 1.0;
    const double argument = sign * uniform(rng, 180.0 - 130.0, 130.0);
    const route_target tg = target_of(l0, ax, argument, lim);
    const double chord = (tg.q - p).norm();
    const double rope = len - ap - delta;
    // The stretch range that keeps the tail in range, then a stretch in it.
    const double s_lo = std::max(1.1, (rope - tail_hi) / chord);
    const double s_hi = std::min(1.8, (rope - tail_lo) / chord);
    if (s_hi <= s_lo) continue;
    // Long tails (low stretch) more often than short ones: rope for later steps.
    const double tail =
        rope - (s_lo + (s_hi - s_lo) * std::pow(uniform(rng, 0.0, 1.0), 2.0)) * chord;
    const bool over = rng.integer(0, 1) == 1;
    auto r = route_end(l0, ax, argument, over, tail, ap, random_shape(len, rng), lim);
    if (r && keeps_reserve(r->after, reserve)) return r;
  }
  return std::nullopt;
}

/// A smooth curve through `pts` (centripetal Catmull–Rom), leaving `pts[0]` along `start_dir`
/// and ending at the last point; sampled every `step` / 4 or finer.
template <class = void>
[[nodiscard]] inline std::vector<Eigen::Vector2d> curve_through(std::vector<Eigen::Vector2d> pts,
                                                                const Eigen::Vector2d& start_dir,
                                                                double step) {
  // Phantom end points: one behind the start along its direction, one mirroring the last
  // piece past the end.
  const double first = (pts[1] - pts[0]).norm();
  pts.insert(pts.begin(), pts[0] - first * start_dir);
  pts.push_back(2 * pts.back() - pts[pts.size() - 2]);
  std::vector<Eigen::Vector2d> out{pts[1]};
  for (std::size_t i = 1; i + 2 < pts.size(); ++i) {
    const Eigen::Vector2d &p0 = pts[i - 1], &p1 = pts[i], &p2 = pts[i + 1], &p3 = pts[i + 2];
    const double t01 = std::sqrt((p1 - p0).norm()), t12 = std::sqrt((p2 - p1).norm()),
                 t23 = std::sqrt((p3 - p2).norm());
    if (t12 == 0.0) continue;
    // Tangents of the centripetal parametrisation, scaled to the piece.
    const Eigen::Vector2d m1 = (p1 - p0) / t01 - (p2 - p0) / (t01 + t12) + (p2 - p1) / t12;
    const Eigen::Vector2d m2 = (p2 - p1) / t12 - (p3 - p1) / (t12 + t23) + (p3 - p2) / t23;
    const Eigen::Vector2d ta = m1 * t12, tb = m2 * t12;
    const int n = std::max(2, static_cast<int>(std::ceil((p2 - p1).norm() / (step / 4))));
    for (int k = 1; k <= n; ++k) {
      const double t = static_cast<double>(k) / n, t2 = t * t, t3 = t2 * t;
      out.push_back((2 * t3 - 3 * t2 + 1) * p1 + (t3 - 2 * t2 + t) * ta + (-2 * t3 + 3 * t2) * p2 +
                    (t3 - t2) * tb);
    }
  }
  return out;
}

/// Lays the end terminal's part along a smooth curve through `waypoints` (table positions):
/// the rope leaves its old path at the point of the terminal segment nearest the first
/// waypoint, runs through the others and on straight past the last one — or stops before it —
/// so that the rope keeps its length. Accepted if exactly one new crossing appears (a Cross
/// move: the terminal over the crossed strand when `over`) and the layout passes
/// `check_layout`; its parameters are measured on the construction.
template <class = void>
[[nodiscard]] inline std::optional<layout_step> lay_end(
    const rope_layout& l0, const std::vector<Eigen::Vector2d>& waypoints, bool over,
    const layout_limits& lim) {
  if (waypoints.size() < 2) return std::nullopt;
  const std::vector<double> b = l0.breakpoints();
  const double len = l0.path.length();
  const double last = b[b.size() - 2];
  double ap = last + lim.separation / 2, best = std::numeric_limits<double>::infinity();
  for (double a = ap; a < len; a += lim.spacing / 2) {
    const double d = (l0.path.at(a) - waypoints[0]).norm();
    if (d < best) best = d, ap = a;
  }
  std::vector<Eigen::Vector2d> via{l0.path.at(ap)};
  via.insert(via.end(), waypoints.begin() + 1, waypoints.end());
  std::vector<Eigen::Vector2d> curve =
      curve_through(via, tangent(l0.path, ap, 2 * lim.radius), lim.spacing);
  const double have = len - ap, drawn = polyline_length(curve);
  if (have > drawn) {
    const Eigen::Vector2d dir = (curve.back() - curve[curve.size() - 2]).normalized();
    curve.push_back(curve.back() + (have - drawn) * dir);
  } else {
    curve = path_through(curve).part(0, have);
  }
  std::vector<Eigen::Vector2d> fresh = resample(curve, lim.spacing);
  std::vector<Eigen::Vector2d> pts = l0.path.part(0, ap);
  append_tail(pts, fresh);
  set_length(pts, len);
  rope_layout l1{path_through(pts), l0.crossings};
  return accept_cross(l0, std::move(l1), b, ap, over, lim, std::nullopt);
}

}  // namespace kpo::detail::demo
