/// @file
/// Operations on K-data (docs/vision-data.md#k-data, thesis §4.1.1): validation, segment access,
/// arc lengths, points and directions at arc-length fractions, projection onto a segment (a
/// segment's chain as the kernel's `polyline2`, geometry/polyline.hpp), reversal.
#pragma once

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <cstddef>
#include <limits>
#include <string>
#include <utility>
#include <vector>

#include "kpo/core/error.hpp"
#include "kpo/core/format.hpp"
#include "kpo/geometry/kdata.hpp"
#include "kpo/geometry/polyline.hpp"

namespace kpo {

/// Tolerances of `validate_kdata` (and of the operations that validate).
struct kdata_tolerance {
  /// Largest distance (metres) between positions that must coincide: the two passages of a
  /// crossing, and a chain's first/last point and the segment's end points.
  double position = 1e-6;
  /// Largest deviation of a direction vector's length from 1.
  double unit = 1e-6;
};

namespace detail {
template <class = void>
inline std::string kfmt(const Eigen::Vector2d& v) {
  return '(' + format_number(v.x(), 9) + ", " + format_number(v.y(), 9) + ')';
}
template <class = void>
inline const char* kind_word(point_kind k) noexcept {
  switch (k) {
    case point_kind::start:
      return "start";
    case point_kind::end:
      return "end";
    case point_kind::upper:
      return "upper";
    case point_kind::lower:
      return "lower";
  }
  return "?";
}
}  // namespace detail

/// n: the number of passages of a K-data (points minus the two terminals; 0 if malformed).
template <class = void>
[[nodiscard]] inline int passage_count(const kdata& k) noexcept {
  return k.points.size() >= 2 ? static_cast<int>(k.points.size()) - 2 : 0;
}

/// Checks the invariants (docs/vision-data.md#k-data): n+2 points (0 = start terminal, n+1 = end
/// terminal, the others upper or lower passages) and n+1 segments; each passage's `partner` is
/// another passage whose partner is it, of the opposite kind, at the same table position; terminals
/// have partner 0; segment s's chain has ≥ 2 points, starts at point s−1 and ends at point s,
/// and has one unit direction per chain point; every coordinate is finite.
/// @throws invalid_kdata (an `invalid_input`) naming the first offending point or segment.
/// Complexity: O(size).
template <class = void>
inline void validate_kdata(const kdata& k, const kdata_tolerance& tol = {}) {
  const std::size_t np = k.points.size();
  if (np < 2)
    detail::raise<invalid_kdata>("K-data: " + std::to_string(np) +
                                 " point(s), but a rope has at least its two terminals");
  if (k.segments.size() != np - 1)
    detail::raise<invalid_kdata>("K-data: " + std::to_string(np) + " points but " +
                                 std::to_string(k.segments.size()) + " segments (expected " +
                                 std::to_string(np - 1) + ")");
  const int n = static_cast<int>(np) - 2;
  for (int i = 0; i <= n + 1; ++i) {
    const kpoint& p = k.points[static_cast<std::size_t>(i)];
    const std::string at = "K-data point " + std::to_string(i) + ": ";
    const point_kind want = i == 0 ? point_kind::start : point_kind::end;
    if (i == 0 || i == n + 1) {
      if (p.kind != want)
        detail::raise<invalid_kdata>(at + "kind is " + detail::kind_word(p.kind) + " but the " +
                                     (i == 0 ? "first" : "last") + " point must be the " +
                                     detail::kind_word(want) + " terminal");
      if (p.partner != 0)
        detail::raise<invalid_kdata>(at + "a terminal has partner " + std::to_string(p.partner) +
                                     " (expected 0)");
    } else if (p.kind != point_kind::upper && p.kind != point_kind::lower) {
      detail::raise<invalid_kdata>(at + "kind is " + detail::kind_word(p.kind) + " but points 1.." +
                                   std::to_string(n) + " must be upper or lower passages");
    }
    if (!p.table.allFinite() || !p.pixel.allFinite())
      detail::raise<invalid_kdata>(at + "non-finite table or pixel position");
  }
  for (int i = 1; i <= n; ++i) {
    const kpoint& p = k.points[static_cast<std::size_t>(i)];
    const std::string at = "K-data point " + std::to_string(i) + ": ";
    const int q = p.partner;
    if (q < 1 || q > n || q == i)
      detail::raise<invalid_kdata>(at + "partner " + std::to_string(q) +
                                   " is not another passage in 1.." + std::to_string(n));
    const kpoint& o = k.points[static_cast<std::size_t>(q)];
    if (o.partner != i)
      detail::raise<invalid_kdata>(at + "partner is " + std::to_string(q) + " but point " +
                                   std::to_string(q) + "'s partner is " +
                                   std::to_string(o.partner));
    if (o.kind == p.kind)
      detail::raise<invalid_kdata>(at + "it and its partner " + std::to_string(q) + " are both " +
                                   detail::kind_word(p.kind));
    if ((o.table - p.table).norm() > tol.position)
      detail::raise<invalid_kdata>(at + "table position " + detail::kfmt(p.table) +
                                   " differs from its partner " + std::to_string(q) + "'s " +
                                   detail::kfmt(o.table));
  }
  for (std::size_t s = 1; s <= np - 1; ++s) {
    const ksegment& g = k.segments[s - 1];
    const std::string at = "K-data segment " + std::to_string(s) + ": ";
    if (g.chain.size() < 2)
      detail::raise<invalid_kdata>(at + "chain has " + std::to_string(g.chain.size()) +
                                   " point(s), expected at least 2");
    if (g.direction.size() != g.chain.size())
      detail::raise<invalid_kdata>(at + std::to_string(g.chain.size()) + " chain points but " +
                                   std::to_string(g.direction.size()) + " directions");
    for (std::size_t c = 0; c < g.chain.size(); ++c) {
      if (!g.chain[c].allFinite() || !g.direction[c].allFinite())
        detail::raise<invalid_kdata>(at + "chain point " + std::to_string(c) + " is not finite");
      if (std::abs(g.direction[c].norm() - 1.0) > tol.unit)
        detail::raise<invalid_kdata>(at + "direction " + std::to_string(c) + " " +
                                     detail::kfmt(g.direction[c]) + " is not a unit vector");
    }
    if ((g.chain.front() - k.points[s - 1].table).norm() > tol.position)
      detail::raise<invalid_kdata>(at + "chain starts at " + detail::kfmt(g.chain.front()) +
                                   " but point " + std::to_string(s - 1) + " is at " +
                                   detail::kfmt(k.points[s - 1].table));
    if ((g.chain.back() - k.points[s].table).norm() > tol.position)
      detail::raise<invalid_kdata>(at + "chain ends at " + detail::kfmt(g.chain.back()) +
                                   " but point " + std::to_string(s) + " is at " +
                                   detail::kfmt(k.points[s].table));
  }
}

class valid_kdata;
template <class = void>
[[nodiscard]] valid_kdata reversed(const valid_kdata& k);

/// K-data known to satisfy `validate_kdata`: the only way to make one is the factory, which
/// checks once, so the functions that take a `valid_kdata` (`kdata_to_pdata`,
/// `cross_object_parameters`, planning) do not check again. The K-data counterpart of
/// `pdata::from_columns`; read it through `get()` (or the conversion to `const kdata&`).
class valid_kdata {
 public:
  /// Validates `k` (`validate_kdata(k, tol)`) and keeps it.
  /// @throws invalid_kdata naming the first offending point or segment. Complexity: O(size).
  template <class = void>
  [[nodiscard]] static valid_kdata from(kdata k, const kdata_tolerance& tol = {}) {
    validate_kdata(k, tol);
    return valid_kdata(std::move(k));
  }
  /// `from(kdata{points, segments}, tol)`.
  template <class = void>
  [[nodiscard]] static valid_kdata from_parts(std::vector<kpoint> points,
                                              std::vector<ksegment> segments,
                                              const kdata_tolerance& tol = {}) {
    return from(kdata{std::move(points), std::move(segments)}, tol);
  }

  [[nodiscard]] const kdata& get() const& noexcept { return k_; }
  operator const kdata&() const& noexcept { return k_; }  // NOLINT: a valid K-data is a K-data
  /// The K-data itself, for a caller that wants to own (and may then change) it.
  [[nodiscard]] kdata release() && noexcept { return std::move(k_); }

  friend bool operator==(const valid_kdata&, const valid_kdata&) = default;

 private:
  explicit valid_kdata(kdata k) noexcept : k_(std::move(k)) {}
  template <class>
  friend valid_kdata reversed(const valid_kdata& k);
  kdata k_;
};

/// Segment s (1 ≤ s ≤ n+1) of a K-data: `k.segments[s-1]`.
/// @throws invalid_input if s is out of range.
template <class = void>
[[nodiscard]] inline const ksegment& segment(const kdata& k, int s) {
  if (s < 1 || s > static_cast<int>(k.segments.size()))
    detail::raise<invalid_input>("K-data: segment " + std::to_string(s) + " is not in 1.." +
                                 std::to_string(k.segments.size()));
  return k.segments[static_cast<std::size_t>(s - 1)];
}

/// Length (metres) of a segment's chain: the sum of its chord lengths. Complexity: O(chain).
template <class = void>
[[nodiscard]] inline double segment_length(const ksegment& g) noexcept {
  return polyline_length(g.chain);
}

/// Cumulative arc length at every chain point (`[0] = 0`, back = `segment_length`).
template <class = void>
[[nodiscard]] inline std::vector<double> chain_arc_lengths(const ksegment& g) {
  return polyline2(g.chain).arcs();
}

/// Length (metres) of the whole rope: the sum of the segment lengths. Complexity: O(size).
template <class = void>
[[nodiscard]] inline double rope_length(const kdata& k) noexcept {
  double l = 0;
  for (const ksegment& g : k.segments) l += segment_length(g);
  return l;
}

/// Arc length (metres) along the rope from the start terminal to point i (0 ≤ i ≤ n+1).
/// @throws invalid_input if i is out of range.
template <class = void>
[[nodiscard]] inline double arc_length_to_point(const kdata& k, int i) {
  if (i < 0 || i >= static_cast<int>(k.points.size()) || i > static_cast<int>(k.segments.size()))
    detail::raise<invalid_input>("K-data: point " + std::to_string(i) + " is not in 0.." +
                                 std::to_string(static_cast<int>(k.points.size()) - 1));
  double l = 0;
  for (int s = 1; s <= i; ++s) l += segment_length(k.segments[static_cast<std::size_t>(s - 1)]);
  return l;
}

namespace detail {
// The chain of a segment as the kernel's polyline (zero-length chords kept, never located),
// after checking the fraction f.
template <class = void>
inline polyline2 chain_polyline(const ksegment& g, double f, const char* what) {
  if (g.chain.empty()) raise<invalid_input>(std::string(what) + ": the segment's chain is empty");
  if (!(f >= 0.0 && f <= 1.0))
    raise<invalid_input>(std::string(what) + ": fraction " + std::to_string(f) +
                         " is not in [0, 1]");
  return polyline2(g.chain);
}
}  // namespace detail

/// The point at arc-length fraction f ∈ [0, 1] of a segment (0 = its start point, 1 = its end
/// point), linearly interpolated along the chain.
/// @throws invalid_input if f is not in [0, 1] or the chain is empty. Complexity: O(chain).
template <class = void>
[[nodiscard]] inline Eigen::Vector2d point_at_fraction(const ksegment& g, double f) {
  const polyline2 pl = detail::chain_polyline(g, f, "point_at_fraction");
  return pl.at(f * pl.length());
}

/// The unit rope direction at arc-length fraction f ∈ [0, 1] of a segment: the two
/// neighbouring chain directions interpolated and normalised (if they cancel, the chord's
/// direction). Precondition: the directions are unit vectors (`validate_kdata`).
/// @throws invalid_input if f is not in [0, 1], the chain is empty, or there are fewer
/// directions than chain points.
template <class = void>
[[nodiscard]] inline Eigen::Vector2d direction_at_fraction(const ksegment& g, double f) {
  const polyline2 pl = detail::chain_polyline(g, f, "direction_at_fraction");
  const auto [i, t] = pl.locate(f * pl.length());
  if (g.direction.size() != g.chain.size())
    detail::raise<invalid_input>("direction_at_fraction: " + std::to_string(g.chain.size()) +
                                 " chain points but " + std::to_string(g.direction.size()) +
                                 " directions");
  if (g.chain.size() == 1) return g.direction.front();
  Eigen::Vector2d d = (1 - t) * g.direction[i] + t * g.direction[i + 1];
  if (d.norm() < 1e-9) d = g.chain[i + 1] - g.chain[i];
  return d.norm() > 0 ? Eigen::Vector2d(d.normalized()) : g.direction[i];
}

/// The direction at chain point i of a segment (the thesis' direction chain).
/// @throws invalid_input if i is out of range.
template <class = void>
[[nodiscard]] inline const Eigen::Vector2d& direction_at(const ksegment& g, std::size_t i) {
  if (i >= g.direction.size())
    detail::raise<invalid_input>("direction_at: chain point " + std::to_string(i) +
                                 " is not in 0.." +
                                 std::to_string(static_cast<long long>(g.direction.size()) - 1));
  return g.direction[i];
}

/// The rope's unit direction at passage point p (1 ≤ p ≤ n): the mean of the incoming
/// direction (last of segment p) and the outgoing one (first of segment p+1), normalised; the
/// outgoing one if they cancel. Precondition: `validate_kdata(k)` holds.
/// @throws invalid_input if p is not a passage index.
template <class = void>
[[nodiscard]] inline Eigen::Vector2d passage_direction(const kdata& k, int p) {
  const int n = passage_count(k);
  if (p < 1 || p > n || k.segments.size() != k.points.size() - 1)
    detail::raise<invalid_input>("K-data: point " + std::to_string(p) + " is not a passage in 1.." +
                                 std::to_string(n));
  const ksegment& in = k.segments[static_cast<std::size_t>(p - 1)];
  const ksegment& out = k.segments[static_cast<std::size_t>(p)];
  if (in.direction.empty() || out.direction.empty())
    detail::raise<invalid_input>("K-data: a segment at point " + std::to_string(p) +
                                 " has no directions");
  const Eigen::Vector2d sum = in.direction.back() + out.direction.front();
  if (sum.norm() < 1e-9) return out.direction.front().normalized();
  return sum.normalized();
}

/// The nearest point of a segment's chain to a query point.
struct segment_projection {
  Eigen::Vector2d point = Eigen::Vector2d::Zero();  ///< nearest point on the chain
  double distance = 0;                              ///< its distance to the query (metres)
  double arc_length = 0;  ///< arc length from the segment's start point to it (metres)
  double fraction = 0;    ///< arc_length / segment_length (0 for a zero-length segment)
  std::size_t chord = 0;  ///< index i of the chord (chain[i], chain[i+1]) it lies on
};

/// Projects `q` onto a segment's chain (the polyline through its chain points): the nearest
/// point, with its arc-length position. Ties go to the earliest chord.
/// @throws invalid_input if the chain is empty. Complexity: O(chain).
template <class = void>
[[nodiscard]] inline segment_projection project_onto_segment(const ksegment& g,
                                                             const Eigen::Vector2d& q) {
  if (g.chain.empty())
    detail::raise<invalid_input>("project_onto_segment: the segment's chain is empty");
  const polyline2 pl(g.chain);
  const auto pr = pl.project(q);
  segment_projection best;
  best.point = pr.nearest;
  best.distance = pr.distance;
  best.arc_length = pr.arc;
  best.chord = pr.piece;
  best.fraction = pl.length() > 0 ? pr.arc / pl.length() : 0.0;
  return best;
}

/// The same rope traced from the other end: point i becomes point n+1−i (the terminals swap
/// kinds, partners are renumbered), segment s becomes segment n+2−s with its chain reversed
/// and its directions negated. The K-data counterpart of `pdata::reversed()`
/// (docs/topology.md#reversal): `kdata_to_pdata(reversed(k)) == kdata_to_pdata(k).reversed()`. An
/// involution. Complexity: O(size).
template <class = void>
[[nodiscard]] inline kdata reversed(const kdata& k) {
  kdata r;
  const int n = passage_count(k);
  r.points.assign(k.points.rbegin(), k.points.rend());
  for (kpoint& p : r.points) {
    if (p.kind == point_kind::start)
      p.kind = point_kind::end;
    else if (p.kind == point_kind::end)
      p.kind = point_kind::start;
    else if (p.partner >= 1 && p.partner <= n)
      p.partner = n + 1 - p.partner;
  }
  r.segments.assign(k.segments.rbegin(), k.segments.rend());
  for (ksegment& g : r.segments) {
    std::reverse(g.chain.begin(), g.chain.end());
    std::reverse(g.direction.begin(), g.direction.end());
    for (Eigen::Vector2d& d : g.direction) d = -d;
  }
  return r;
}

/// `reversed` of a valid K-data, valid again without a check: reversal renumbers the points
/// and partners consistently, swaps the terminals, reverses the chains and negates the (unit)
/// directions, so every invariant of `validate_kdata` carries over. Complexity: O(size).
template <class>
[[nodiscard]] inline valid_kdata reversed(const valid_kdata& k) {
  return valid_kdata(reversed(k.get()));
}

}  // namespace kpo
