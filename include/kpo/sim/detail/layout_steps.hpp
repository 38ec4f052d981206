/// @file
/// Geometric constructions of demonstration steps on a rope layout (internal): a Cross move
/// re-routes the terminal part, an R1 inserts a curl, an R2 pushes a tongue over a neighbouring
/// strand, an idle step moves the terminal part without crossing anything.
#pragma once

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <numbers>
#include <optional>
#include <vector>

#include "kpo/core/random.hpp"
#include "kpo/sim/detail/rope_layout.hpp"

namespace kpo::detail::demo {

/// A uniform real in [lo, hi) (`random_engine::uniform`).
[[nodiscard]] inline double uniform(random_engine& rng, double lo, double hi) {
  return rng.uniform(lo, hi);
}

/// Makes the polyline `pts` exactly `len` long by moving its last point along its last piece
/// (or cutting it short): the rope keeps its length through rounding and smoothing.
inline void set_length(std::vector<Eigen::Vector2d>& pts, double len) {
  const double now = path_length(pts);
  if (now > len) {
    pts = polyline2(pts).part(0, len);
    return;
  }
  const Eigen::Vector2d dir = (pts.back() - pts[pts.size() - 2]).normalized();
  pts.back() += (len - now) * dir;
}

/// Points of a "turtle" path: from `start` heading `dir`, pieces of (length, signed curvature)
/// sampled every `step` (curvature > 0 turns left).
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
inline void append_tail(std::vector<Eigen::Vector2d>& out,
                        const std::vector<Eigen::Vector2d>& pts) {
  out.insert(out.end(), pts.begin() + 1, pts.end());
}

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
[[nodiscard]] inline bool keeps_reserve(const rope_layout& l, double reserve) {
  const std::vector<double> b = l.breakpoints();
  return b[1] >= reserve && b.back() - b[b.size() - 2] >= reserve;
}

/// Arc positions at least `gap` away from every passage and tip, every `step`.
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

/// A tail laid down from `start` heading `heading`: it bends with curvature `bend` while the
/// table ahead is free, and turns towards the table's middle as hard as the bend limit allows
/// when the point a look-ahead distance ahead would leave the table (a rope end put down by a
/// hand stays on the table). Points every `lim.spacing / 2`.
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
      k = (cross_z(dir, mid - x) > 0 ? 1.0 : -1.0) * kmax;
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
[[nodiscard]] inline route_target target_of(const rope_layout& l0, double ax, double argument,
                                            const layout_limits& lim) {
  route_target t;
  t.x = l0.path.at(ax);
  t.d = l0.path.tangent(ax, 2 * lim.radius);
  t.u = rotated(t.d, argument * std::numbers::pi / 180.0);
  t.q = t.x - lim.crossing_zone() * t.u;
  return t;
}

/// Re-routes the end terminal's part from the pivot at arc position `ap`: a cubic Bézier to Q,
/// a straight run through X (see `target_of`), then a tail bending with `shape.bend` and
/// steered to stay on the table (`steered_tail`), so that
/// the tail past X is `tail` long and the rope keeps its length. Accepted if exactly one new
/// crossing appears, at X, and the layout passes `check_layout`; `over`: the terminal is the
/// upper strand.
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
  const Eigen::Vector2d tp = l0.path.tangent(ap, 2 * lim.radius);
  // A pivot on the far side of the crossed strand would have to go round it.
  if (cross_z(tg.d, p - tg.x) * cross_z(tg.d, tg.u) > 0) return std::nullopt;
  const double chord = (tg.q - p).norm();
  const double want = len - ap - delta - tail;
  const Eigen::Vector2d e = (tg.q - p) / chord;
  const Eigen::Vector2d side = shape.via * Eigen::Vector2d(-e.y(), e.x());
  const auto curve = [&](double k) {
    if (shape.via == 0)
      return bezier(p, p + k * chord * shape.w1 * tp, tg.q - k * chord * shape.w2 * tg.u, tg.q,
                    160);
    // Via point V off the middle of P–Q by k·chord, passed parallel to P→Q.
    const Eigen::Vector2d v = 0.5 * (p + tg.q) + k * chord * side;
    const double c1 = (v - p).norm(), c2 = (tg.q - v).norm();
    std::vector<Eigen::Vector2d> a = bezier(p, p + shape.w1 * c1 * tp, v - 0.4 * c1 * e, v, 80);
    append_tail(a, bezier(v, v + 0.4 * c2 * e, tg.q - shape.w2 * c2 * tg.u, tg.q, 80));
    return a;
  };
  double klo = 0, khi = 4.0;
  if (path_length(curve(khi)) < want || path_length(curve(klo)) > want) return std::nullopt;
  for (int it = 0; it < 30; ++it) {
    const double km = 0.5 * (klo + khi);
    (path_length(curve(km)) < want ? klo : khi) = km;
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
  rope_layout l1{polyline2(pts), l0.crossings};
  const auto xs = self_intersections(l1.path, lim.clearance);
  const auto fresh_x = new_intersections(xs, l1.crossings, lim.spacing);
  if (!fresh_x || fresh_x->size() != 1) return std::nullopt;
  const intersection& c = fresh_x->front();
  if (c.a2 < ap || (c.x - tg.x).norm() > lim.spacing) return std::nullopt;
  l1.crossings.push_back(over ? layout_crossing{c.a2, c.a1} : layout_crossing{c.a1, c.a2});
  if (auto pr = check_layout(l1, lim)) return std::nullopt;
  const double len1 = l1.path.length();
  const Eigen::Vector2d d0 = l0.path.tangent(c.a1, 2 * lim.radius);
  const Eigen::Vector2d ut = l1.path.tangent(c.a2, 2 * lim.radius);
  const auto seg = static_cast<std::size_t>(std::upper_bound(b.begin(), b.end(), c.a1) - b.begin());
  cross_truth t;
  t.position = (c.a1 - b[seg - 1]) / (b[seg] - b[seg - 1]);
  t.argument = wrap_degrees(std::atan2(cross_z(d0, ut), d0.dot(ut)) * 180.0 / std::numbers::pi);
  t.length = (len1 - c.a2) / len1;
  return layout_step{std::move(l1), t};
}

/// The Cross move of the end terminal that `q` asks for. Each of `tries` draws takes a random
/// route shape and a pivot on the terminal segment where the rope left for the Bézier is 1.05
/// to 3 times the straight distance to Q (or the requested pivot).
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
    const Eigen::Vector2d d = l0.path.tangent(ax, 2 * lim.radius);
    const double sign = cross_z(d, p - x) > 0 ? -1.0 : 1.0;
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

/// Smooths the vertices within `half` of vertex `j` (binomial filter, `passes` times), the
/// vertices at the window's ends fixed: rounds off a corner without moving the rest.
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

/// A smooth curve through `pts` (centripetal Catmull–Rom), leaving `pts[0]` along `start_dir`
/// and ending at the last point; sampled every `step` / 4 or finer.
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
      curve_through(via, l0.path.tangent(ap, 2 * lim.radius), lim.spacing);
  const double have = len - ap, drawn = path_length(curve);
  if (have > drawn) {
    const Eigen::Vector2d dir = (curve.back() - curve[curve.size() - 2]).normalized();
    curve.push_back(curve.back() + (have - drawn) * dir);
  } else {
    curve = polyline2(curve).part(0, have);
  }
  std::vector<Eigen::Vector2d> fresh = resample(curve, lim.spacing);
  std::vector<Eigen::Vector2d> pts = l0.path.part(0, ap);
  append_tail(pts, fresh);
  set_length(pts, len);
  rope_layout l1{polyline2(pts), l0.crossings};
  const auto xs = self_intersections(l1.path, lim.clearance);
  const auto fresh_x = new_intersections(xs, l1.crossings, lim.spacing);
  if (!fresh_x || fresh_x->size() != 1) return std::nullopt;
  const intersection& c = fresh_x->front();
  if (c.a2 < ap) return std::nullopt;
  l1.crossings.push_back(over ? layout_crossing{c.a2, c.a1} : layout_crossing{c.a1, c.a2});
  if (auto pr = check_layout(l1, lim)) return std::nullopt;
  const double len1 = l1.path.length();
  const Eigen::Vector2d d0 = l0.path.tangent(c.a1, 2 * lim.radius);
  const Eigen::Vector2d ut = l1.path.tangent(c.a2, 2 * lim.radius);
  const auto seg = static_cast<std::size_t>(std::upper_bound(b.begin(), b.end(), c.a1) - b.begin());
  cross_truth t;
  t.position = (c.a1 - b[seg - 1]) / (b[seg] - b[seg - 1]);
  t.argument = wrap_degrees(std::atan2(cross_z(d0, ut), d0.dot(ut)) * 180.0 / std::numbers::pi);
  t.length = (len1 - c.a2) / len1;
  return layout_step{std::move(l1), t};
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
  const double extra = path_length(piece) - (a2 - a1);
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
  rope_layout l1{polyline2(pts), {}};  // length ≈ a1 + |piece| + (len − extra − a2) = len
  for (const auto& c : l0.crossings)
    l1.crossings.push_back(
        {c.upper > a2 ? c.upper + extra : c.upper, c.lower > a2 ? c.lower + extra : c.lower});
  const auto xs = self_intersections(l1.path, lim.clearance);
  const auto fresh_x = new_intersections(xs, l1.crossings, 2 * lim.spacing);
  if (!fresh_x || fresh_x->size() != expected) return std::nullopt;
  const double p0 = a1, p1 = a1 + path_length(piece);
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
[[nodiscard]] inline std::optional<double> straight_span(const polyline2& path, double a1,
                                                         double chord, double h) {
  const double len = path.length();
  const Eigen::Vector2d p1 = path.at(a1);
  double a2 = a1 + chord;
  while (a2 < len && (path.at(a2) - p1).norm() < chord) a2 += 0.25 * h;
  if (a2 >= len) return std::nullopt;
  const Eigen::Vector2d e = (path.at(a2) - p1).normalized();
  const double cos_max = std::cos(25.0 * std::numbers::pi / 180.0);
  if (path.tangent(a1, h).dot(e) < cos_max || path.tangent(a2, h).dot(e) < cos_max)
    return std::nullopt;
  return a2;
}

/// What an R1 step asks for: a curl on `segment` at `position`, on the left (`side` = +1) or
/// right (−1) of the rope, its first passage upper or lower.
struct curl_request {
  int segment = 1;
  double position = 0.5;
  int side = 1;
  bool first_upper = true;
};

/// Inserts a curl at arc position `ac`, on the left (`side` = +1) or right (−1), the end tip
/// sliding back by the curl's extra length. The curl is an alpha loop: a turn of θ, a straight
/// run, a turn of 360° − 2θ on a circle of radius ρ, the same run and a turn of θ; the two runs
/// cross at an angle 2θ below the loop. `tries` random shapes.
[[nodiscard]] inline std::optional<layout_step> curl_at(const rope_layout& l0, double ac, int side,
                                                        bool first_upper, const layout_limits& lim,
                                                        random_engine& rng, int tries) {
  const double r = lim.radius;
  const double pi = std::numbers::pi;
  for (int attempt = 0; attempt < tries; ++attempt) {
    const double theta = uniform(rng, 35.0, 60.0) * pi / 180.0;
    const double rho = uniform(rng, 3.5, 5.0) * r;
    const double r1 = uniform(rng, 1.0, 1.5) * lim.min_bend_radius;
    const double beyond = uniform(rng, 0.7, 1.1) * lim.crossing_zone();
    const double run = rho * std::tan(theta) + beyond;
    const double chord = 2 * r1 * std::sin(theta) + 2 * beyond * std::cos(theta);
    const double a1 = ac - 0.5 * chord;
    if (a1 <= 0) continue;
    const auto a2 = straight_span(l0.path, a1, chord, 2 * r);
    if (!a2) continue;
    const Eigen::Vector2d p1 = l0.path.at(a1);
    const Eigen::Vector2d e1 = (l0.path.at(*a2) - p1).normalized();
    const double k = side;
    std::vector<Eigen::Vector2d> piece = turtle(p1, std::atan2(e1.y(), e1.x()),
                                                {{theta * r1, k / r1},
                                                 {run, 0.0},
                                                 {(2 * pi - 2 * theta) * rho, k / rho},
                                                 {run, 0.0},
                                                 {theta * r1, k / r1}},
                                                lim.spacing / 2);
    const Eigen::Vector2d miss = l0.path.at(*a2) - piece.back();
    if (miss.norm() > 2 * lim.spacing) continue;
    for (std::size_t i = 0; i < piece.size(); ++i)
      piece[i] += miss * (static_cast<double>(i) / static_cast<double>(piece.size() - 1));
    piece = resample(piece, lim.spacing);
    auto l1 = splice(
        l0, a1, *a2, std::move(piece), 1, first_upper, [](double) { return false; }, lim);
    if (l1) return layout_step{std::move(*l1), std::nullopt};
  }
  return std::nullopt;
}

/// The R1 step `q` asks for (see `curl_at`).
[[nodiscard]] inline std::optional<layout_step> curl_end(const rope_layout& l0,
                                                         const curl_request& q,
                                                         const layout_limits& lim,
                                                         random_engine& rng, int tries) {
  const std::vector<double> b = l0.breakpoints();
  if (q.segment < 1 || q.segment > l0.passages() + 1) return std::nullopt;
  const auto s = static_cast<std::size_t>(q.segment);
  return curl_at(l0, b[s - 1] + q.position * (b[s] - b[s - 1]), q.side, q.first_upper, lim, rng,
                 tries);
}

/// A random R1 step: a curl at a random free place, side and vertical order, leaving both
/// terminal segments `reserve` of rope.
[[nodiscard]] inline std::optional<layout_step> random_curl_end(const rope_layout& l0,
                                                                const layout_limits& lim,
                                                                random_engine& rng, int tries,
                                                                double reserve) {
  const auto cand = free_arcs(l0, 2.5 * lim.separation, 4 * lim.spacing);
  if (cand.empty()) return std::nullopt;
  for (int attempt = 0; attempt < tries; ++attempt) {
    const double ac = cand[rng.index(cand.size())];
    const int side = rng.integer(0, 1) ? 1 : -1;
    const bool first_upper = rng.integer(0, 1) == 1;
    auto r = curl_at(l0, ac, side, first_upper, lim, rng, 1);
    if (r && keeps_reserve(r->after, reserve)) return r;
  }
  return std::nullopt;
}

/// What an R2 step asks for: a tongue of `segment` at `position` pushed to the left (+1) or
/// right (−1) across the nearest strand there, over it or under it.
struct tongue_request {
  int segment = 1;
  double position = 0.5;
  int side = 1;
  bool tongue_over = true;
};

/// The nearest strand along the normal of the rope at arc position `at` on `side`: distance,
/// arc position and direction of the hit, or nothing within [min_d, max_d] and roughly parallel.
struct strand_hit {
  double distance = 0;
  double arc = 0;
};
[[nodiscard]] inline std::optional<strand_hit> nearest_strand(const rope_layout& l0, double at,
                                                              int side, double min_d, double max_d,
                                                              const layout_limits& lim) {
  const polyline2& path = l0.path;
  const Eigen::Vector2d t0 = path.at(at);
  const Eigen::Vector2d tan = path.tangent(at, 2 * lim.radius);
  const Eigen::Vector2d nrm = side * Eigen::Vector2d(-tan.y(), tan.x());
  double best = std::numeric_limits<double>::infinity(), hit_arc = 0;
  Eigen::Vector2d hit_dir = Eigen::Vector2d::Zero();
  const auto& p = path.points();
  const auto& a = path.arcs();
  for (std::size_t j = 0; j + 1 < p.size(); ++j) {
    if (std::abs(a[j] - at) < 2 * lim.neighbour_arc()) continue;
    const Eigen::Vector2d e = p[j + 1] - p[j];
    const double den = cross_z(nrm, e);
    if (den == 0.0) continue;
    const Eigen::Vector2d w0 = p[j] - t0;
    const double lambda = cross_z(w0, e) / den;
    const double mu = cross_z(w0, nrm) / den;
    if (mu < 0 || mu >= 1 || lambda <= lim.radius || lambda >= best) continue;
    best = lambda;
    hit_arc = a[j] + mu * (a[j + 1] - a[j]);
    hit_dir = e.normalized();
  }
  if (!(best >= min_d && best <= max_d)) return std::nullopt;
  if (std::abs(cross_z(nrm, hit_dir)) < std::cos(40.0 * std::numbers::pi / 180.0))
    return std::nullopt;
  return strand_hit{best, hit_arc};
}

/// Pushes a finger-shaped tongue (quarter turn, straight side, half turn, straight side,
/// quarter turn) from arc position `at` across the nearest strand on `side`, the end tip
/// sliding back by the tongue's extra length. `tries` random shapes.
[[nodiscard]] inline std::optional<layout_step> tongue_at(const rope_layout& l0, double at,
                                                          int side, bool tongue_over,
                                                          const layout_limits& lim,
                                                          random_engine& rng, int tries) {
  const auto hit = nearest_strand(l0, at, side, 1.6 * lim.clearance, 6.0 * lim.clearance, lim);
  if (!hit) return std::nullopt;
  const polyline2& path = l0.path;
  for (int attempt = 0; attempt < tries; ++attempt) {
    const double rho = uniform(rng, 1.0, 1.4) * lim.min_bend_radius;
    const double rho_top = uniform(rng, 0.55, 0.75) * lim.separation * 1.25;
    const double beyond = uniform(rng, 1.4, 2.0) * lim.clearance;
    const double side_len = hit->distance + beyond - rho;
    const double w = rho + rho_top;
    const double a1 = at - w;
    if (a1 <= 0) continue;
    const auto a2 = straight_span(path, a1, 2 * w, 2 * lim.radius);
    if (!a2) continue;
    const Eigen::Vector2d p1 = path.at(a1);
    const Eigen::Vector2d e1 = (path.at(*a2) - p1).normalized();
    const double k = side;
    const double half = std::numbers::pi / 2;
    std::vector<Eigen::Vector2d> piece = turtle(p1, std::atan2(e1.y(), e1.x()),
                                                {{half * rho, k / rho},
                                                 {side_len, 0.0},
                                                 {std::numbers::pi * rho_top, -k / rho_top},
                                                 {side_len, 0.0},
                                                 {half * rho, k / rho}},
                                                lim.spacing / 2);
    // The turtle ends on the chord line up to rounding; land it exactly on path(a2).
    const Eigen::Vector2d miss = path.at(*a2) - piece.back();
    if (miss.norm() > 2 * lim.spacing) continue;
    for (std::size_t i = 0; i < piece.size(); ++i)
      piece[i] += miss * (static_cast<double>(i) / static_cast<double>(piece.size() - 1));
    piece = resample(piece, lim.spacing);
    const double extra = path_length(piece) - (*a2 - a1);
    const double mapped = hit->arc > *a2 ? hit->arc + extra : hit->arc;
    const double reach = lim.crossing_zone() + 2 * rho_top;
    auto l1 = splice(
        l0, a1, *a2, std::move(piece), 2, tongue_over,
        [&](double other) { return std::abs(other - mapped) < reach; }, lim);
    if (l1) return layout_step{std::move(*l1), std::nullopt};
  }
  return std::nullopt;
}

/// The R2 step `q` asks for (see `tongue_at`).
[[nodiscard]] inline std::optional<layout_step> tongue_end(const rope_layout& l0,
                                                           const tongue_request& q,
                                                           const layout_limits& lim,
                                                           random_engine& rng, int tries) {
  const std::vector<double> b = l0.breakpoints();
  if (q.segment < 1 || q.segment > l0.passages() + 1) return std::nullopt;
  const auto s = static_cast<std::size_t>(q.segment);
  return tongue_at(l0, b[s - 1] + q.position * (b[s] - b[s - 1]), q.side, q.tongue_over, lim, rng,
                   tries);
}

/// A random R2 step: a tongue at a random free place that has a strand within reach, leaving
/// both terminal segments `reserve` of rope.
[[nodiscard]] inline std::optional<layout_step> random_tongue_end(const rope_layout& l0,
                                                                  const layout_limits& lim,
                                                                  random_engine& rng, int tries,
                                                                  double reserve) {
  std::vector<std::pair<double, int>> spots;
  for (double a : free_arcs(l0, 2.5 * lim.separation, 4 * lim.spacing))
    for (int side : {1, -1})
      if (nearest_strand(l0, a, side, 1.6 * lim.clearance, 6.0 * lim.clearance, lim))
        spots.emplace_back(a, side);
  if (spots.empty()) return std::nullopt;
  for (int attempt = 0; attempt < tries; ++attempt) {
    const auto [at, side] =
        spots[rng.index(spots.size())];
    const bool over = rng.integer(0, 1) == 1;
    auto r = tongue_at(l0, at, side, over, lim, rng, 1);
    if (r && keeps_reserve(r->after, reserve)) return r;
  }
  return std::nullopt;
}

/// Moves the end terminal's part to a new place without crossing anything (a step the plan
/// must skip): a Bézier from a pivot on the terminal segment to a random tip of the same
/// length.
[[nodiscard]] inline std::optional<layout_step> wiggle_end(const rope_layout& l0,
                                                           const layout_limits& lim,
                                                           random_engine& rng, int tries) {
  const std::vector<double> b = l0.breakpoints();
  const double len = l0.path.length();
  const double lo = b[static_cast<std::size_t>(l0.passages())] + lim.separation;
  const double hi = len - 2 * lim.separation;
  if (hi <= lo) return std::nullopt;
  for (int attempt = 0; attempt < tries; ++attempt) {
    const double ap = uniform(rng, lo, hi);
    const double want = len - ap;
    const Eigen::Vector2d p = l0.path.at(ap);
    const Eigen::Vector2d tp = l0.path.tangent(ap, 2 * lim.radius);
    const double turn = uniform(rng, -1.2, 1.2);
    const Eigen::Vector2d heading = rotated(tp, turn);
    const Eigen::Vector2d tip = p + uniform(rng, 0.55, 0.85) * want * rotated(tp, 0.5 * turn);
    const double chord = (tip - p).norm();
    const auto curve = [&](double k) {
      return bezier(p, p + k * chord * tp, tip - k * chord * heading, tip, 160);
    };
    double klo = 0, khi = 3;
    if (path_length(curve(khi)) < want) continue;
    for (int it = 0; it < 40; ++it) {
      const double km = 0.5 * (klo + khi);
      (path_length(curve(km)) < want ? klo : khi) = km;
    }
    std::vector<Eigen::Vector2d> pts = l0.path.part(0, ap);
    append_tail(pts, resample(curve(0.5 * (klo + khi)), lim.spacing));
    set_length(pts, len);
    rope_layout l1{polyline2(pts), l0.crossings};
    const auto xs = self_intersections(l1.path, lim.clearance);
    const auto fresh_x = new_intersections(xs, l1.crossings, lim.spacing);
    if (!fresh_x || !fresh_x->empty()) continue;
    if (check_layout(l1, lim)) continue;
    return layout_step{std::move(l1), std::nullopt};
  }
  return std::nullopt;
}

/// A random smooth rope with no crossings: two to four arcs whose turns add up to 60°–250°
/// (a J, U, C or S shape), or one time in four a hairpin (two legs side by side), from a
/// random heading, centred on the table with a random offset,
/// kept if it fits in 85% of the table and passes `check_layout`.
[[nodiscard]] inline std::optional<rope_layout> random_rope(double length, const layout_limits& lim,
                                                            random_engine& rng, int tries) {
  const Eigen::Vector2d mid = 0.5 * (lim.table_min + lim.table_max);
  const Eigen::Vector2d ext = lim.table_max - lim.table_min;
  const double pi = std::numbers::pi;
  for (int attempt = 0; attempt < tries; ++attempt) {
    const double heading = uniform(rng, -pi, pi);
    std::vector<std::pair<double, double>> pieces;
    if (rng.integer(0, 3) == 0) {
      // A hairpin: two legs side by side (a neighbouring strand for R2 tongues).
      const double rho = uniform(rng, 2.0, 3.0) * lim.clearance;
      const double turn = (rng.integer(0, 1) ? 1.0 : -1.0) * pi;
      const double legs = length - pi * rho;
      const double l1 = legs * uniform(rng, 0.35, 0.65);
      pieces = {{l1, uniform(rng, -0.5, 0.5) / length},
                {pi * rho, turn / (pi * rho)},
                {legs - l1, uniform(rng, -0.5, 0.5) / length}};
    } else {
      const int k = rng.integer(2, 4);
      std::vector<double> w(static_cast<std::size_t>(k));
      double sw = 0;
      for (double& x : w) sw += (x = uniform(rng, 0.5, 1.5));
      const double total = uniform(rng, 60.0, 250.0) * pi / 180.0;
      const bool s_shape = rng.integer(0, 3) == 0;
      for (int i = 0; i < k; ++i) {
        const double l = length * w[static_cast<std::size_t>(i)] / sw;
        const double turn = total * uniform(rng, 0.3, 1.7) / k * (s_shape && i % 2 ? -1 : 1);
        pieces.emplace_back(l, turn / l);
      }
    }
    std::vector<Eigen::Vector2d> pts =
        turtle(Eigen::Vector2d::Zero(), heading, pieces, lim.spacing);
    Eigen::Vector2d lo = pts[0], hi = pts[0];
    for (const auto& x : pts) lo = lo.cwiseMin(x), hi = hi.cwiseMax(x);
    if (((hi - lo).array() > 0.85 * ext.array() - 2 * lim.margin).any()) continue;
    const Eigen::Vector2d slack = 0.5 * (ext - (hi - lo)) - Eigen::Vector2d::Constant(lim.margin);
    const double jx = uniform(rng, -0.5, 0.5) * slack.x();  // x, then y: a fixed order
    const double jy = uniform(rng, -0.5, 0.5) * slack.y();
    const Eigen::Vector2d jitter(jx, jy);
    const Eigen::Vector2d shift = mid - 0.5 * (lo + hi) + jitter;
    for (auto& x : pts) x += shift;
    rope_layout l{polyline2(pts), {}};
    if (!self_intersections(l.path, lim.clearance).empty()) continue;
    if (check_layout(l, lim)) continue;
    return l;
  }
  return std::nullopt;
}

}  // namespace kpo::detail::demo
