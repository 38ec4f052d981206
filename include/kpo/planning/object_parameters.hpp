/// @file
/// Object-level parameters of a Cross move, measured on the K-data before and after the step
/// (docs/planning.md#object-level-parameters, thesis §4.2).
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <numbers>
#include <string>

#include "kpo/core/error.hpp"
#include "kpo/core/format.hpp"
#include "kpo/geometry/intersect.hpp"
#include "kpo/geometry/kdata.hpp"
#include "kpo/geometry/kdata_ops.hpp"
#include "kpo/planning/detail/rope_curve.hpp"
#include "kpo/topology/pdata.hpp"

namespace kpo {

/// Which terminal of the rope a Cross move moves.
enum class rope_terminal : std::uint8_t { start = 0, end = 1 };

/// "start" or "end".
template <class = void>
[[nodiscard]] inline std::string to_string(rope_terminal t) {
  return t == rope_terminal::start ? "start" : "end";
}

/// The object-level parameters of one Cross move (docs/planning.md#object-level-parameters, thesis
/// §4.2): everything a robot needs to repeat the move on a rope of another shape, in terms of the
/// rope itself.
///
/// - `terminal`: the moved terminal;
/// - `segment`: the crossed segment, numbered in the state *before* the step (1..n+1);
/// - `position` ∈ (0, 1): where the crossed point lies along that segment, as an arc-length
///   fraction from the segment's start point in the state before — the material point of the
///   rope, found along the rope from its fixed end (correct when the crossed part moves too);
/// - `direction`: the terminal's vertical position at the new crossing (`upper` = over);
/// - `argument`: degrees in (−180, 180], the counter-clockwise angle (table frame, z up) from
///   the crossed segment's tracing direction to the terminal's direction at the new crossing,
///   the terminal's direction pointing from the crossing towards its tip (the way the hand
///   carries it, docs/manipulation.md);
/// - `length` ∈ (0, 1): the arc length from the new crossing to the terminal's tip over the
///   rope's length (the length of the new terminal segment).
struct cross_parameters {
  rope_terminal terminal = rope_terminal::start;
  int segment = 1;
  double position = 0.5;
  level direction = level::upper;
  double argument = 0.0;
  double length = 0.0;
  friend bool operator==(const cross_parameters&, const cross_parameters&) = default;
};

/// "over" for `level::upper`, "under" for `level::lower`.
template <class = void>
[[nodiscard]] inline std::string over_under(level v) {
  return v == level::upper ? "over" : "under";
}

/// One-line text form, e.g. `terminal=end segment=1 position=0.25 direction=under argument=90
/// length=0.1` (the thesis' Fig. 4.2 example); numbers with 3 decimals (argument with 1).
template <class = void>
[[nodiscard]] inline std::string to_string(const cross_parameters& c) {
  return "terminal=" + to_string(c.terminal) + " segment=" + std::to_string(c.segment) +
         " position=" + detail::format_number(c.position, 3, true) +
         " direction=" + over_under(c.direction) +
         " argument=" + detail::format_number(c.argument, 1, true) +
         " length=" + detail::format_number(c.length, 3, true);
}

/// Options of `cross_object_parameters`. Lengths are fractions of the rope's length, so that
/// they scale with the rope (defaults for a 1.6 m rope 8 mm thick: see docs/planning.md).
struct object_parameter_options {
  /// Where the strands' directions at the new crossing come from: `true` (default) the K-data's
  /// own direction chain at the crossing's passages (the thesis' direction chain; the vision
  /// pipeline puts there each strand's through-direction, measured beyond the overlap with the
  /// rope's width known, docs/vision.md), the chain fit below only where a passage's two
  /// directions cancel; `false` the chain fit alone (for K-data whose direction chain is not a
  /// tangent).
  bool direction_chain = true;
  /// A strand's direction at a crossing is the derivative there of the least-squares parabola
  /// through the chain points within a window w of the crossing along the rope, leaving out
  /// those within `direction_core` of it (the kink a thinned crossing leaves in a vision chain).
  /// The window follows the rope's curvature: it starts at `direction_window` and, while the
  /// fitted parabola turns more than `direction_max_turn` radians over it (a tight loop), shrinks
  /// to the length over which it turns that much, not below `direction_min_window`
  /// (`rope_curve::adaptive_direction`). A long window averages out a vision chain's pixel steps
  /// on a gentle bend; a short one stays on the part of a loop the crossing is on.
  double direction_window = 0.012;
  double direction_min_window = 0.007;
  double direction_core = 0.004;
  double direction_max_turn = 0.35;
  /// `position` is measured along the rope: the crossed point's arc length from the fixed end
  /// (the end that does not move, a material point of an inextensible rope) in the state after,
  /// laid off from the same end in the state before, then refined to the nearest point of the
  /// state before's chain within `position_window` of it along the rope when that point lies
  /// within `position_match` of the crossing (the crossed part did not move there: the table
  /// position is more precise than an arc length summed along a vision chain).
  double position_window = 0.03;
  double position_match = 0.006;
};

/// Measures the object-level parameters of a Cross move of terminal `t` across segment
/// `segment` of `before` that turned `before` into `after`
/// (docs/planning.md#object-level-parameters, thesis §4.2).
///
/// The new crossing is found in `after` by its P-data signature (docs/topology.md#moves: a Cs
/// move's terminal passage is passage 1, paired with passage segment+1; a Ce move's is passage n+2,
/// paired with passage segment). The crossed passage's arc length from the fixed end in `after`,
/// laid off along `before` from the same end and refined by the table position where the
/// crossed part did not move, gives `position`; the directions of both strands are measured at
/// the crossing in `after` by fits whose window follows the curvature (see
/// `object_parameter_options`); `length` is the new terminal segment's arc length over the rope's
/// length in `after`.
///
/// Both K-data are validated already (`valid_kdata`); the overload on plain `kdata` validates
/// them first. Complexity: O(total chain length).
/// @throws invalid_input if `after` does not have two passages more than `before`, if
/// `segment` is not in 1..n+1 of `before`, or if the terminal's passage in `after` is not paired
/// as such a Cross move pairs it; the message names the passage.
template <class = void>
[[nodiscard]] inline cross_parameters cross_object_parameters(
    const valid_kdata& before_k, const valid_kdata& after_k, rope_terminal t, int segment,
    const object_parameter_options& options = {}) {
  const kdata& before = before_k.get();
  const kdata& after = after_k.get();
  const detail::rope_curve ra(after);
  const int n0 = static_cast<int>(before.points.size()) - 2;
  const int n1 = static_cast<int>(after.points.size()) - 2;
  if (n1 != n0 + 2)
    detail::raise<invalid_input>("Cross move parameters: the state after has " +
                                 std::to_string(n1) + " passages, the state before " +
                                 std::to_string(n0) + " (a Cross move adds 2)");
  if (segment < 1 || segment > n0 + 1)
    detail::raise<invalid_input>("Cross move parameters: segment " + std::to_string(segment) +
                                 " is not in 1.." + std::to_string(n0 + 1));
  const bool start = t == rope_terminal::start;
  const int tp = start ? 1 : n1;                 // the terminal's passage in `after`
  const int cp = start ? segment + 1 : segment;  // the crossed strand's passage
  const kpoint& term = after.points[static_cast<std::size_t>(tp)];
  if (term.partner != cp || (term.kind != point_kind::upper && term.kind != point_kind::lower))
    detail::raise<invalid_input>(
        "Cross move parameters: in the state after, passage " + std::to_string(tp) +
        " is paired with " + std::to_string(term.partner) + ", but a C" + (start ? "s" : "e") +
        " move across segment " + std::to_string(segment) + " pairs it with " + std::to_string(cp));
  cross_parameters c;
  c.terminal = t;
  c.segment = segment;
  c.direction = term.kind == point_kind::upper ? level::upper : level::lower;

  // position: along the rope from the fixed end (a material point), refined by the table
  // position where the crossed part did not move (`object_parameter_options`).
  const detail::rope_curve rb(before);
  const double from_fixed = start ? ra.length() - ra.point_arc(cp) : ra.point_arc(cp);
  const double estimate = start ? rb.length() - from_fixed : from_fixed;
  const double s0 = rb.point_arc(segment - 1), s1 = rb.point_arc(segment);
  const Eigen::Vector2d x = 0.5 * (term.table + after.points[static_cast<std::size_t>(cp)].table);
  const double win = options.position_window * rb.length();
  const auto near =
      rb.nearest_between(x, std::max(s0, estimate - win), std::min(s1, estimate + win));
  const double a = near.distance <= options.position_match * rb.length()
                       ? near.arc
                       : std::clamp(estimate, s0, s1);
  c.position = s1 > s0 ? std::clamp((a - s0) / (s1 - s0), 1e-6, 1.0 - 1e-6) : 0.5;

  // argument: from the crossed strand's direction to the terminal's (towards its tip).
  const double w = options.direction_window * ra.length();
  const double w_min = options.direction_min_window * ra.length();
  const double core = options.direction_core * ra.length();
  const double turn = options.direction_max_turn;
  const auto strand = [&](int p) -> Eigen::Vector2d {
    if (options.direction_chain) {
      const auto up = static_cast<std::size_t>(p);
      const Eigen::Vector2d m =
          after.segments[up - 1].direction.back() + after.segments[up].direction.front();
      if (m.norm() > 1e-6) return m.normalized();
    }
    return ra.adaptive_direction(ra.point_arc(p), w, w_min, core, turn);
  };
  const Eigen::Vector2d d = strand(cp);
  Eigen::Vector2d u = strand(tp);
  if (start) u = -u;
  double deg = std::atan2(cross2(d, u), d.dot(u)) * 180.0 / std::numbers::pi;
  if (deg <= -180.0) deg += 360.0;
  c.argument = deg;

  // length: the new terminal segment over the rope.
  const double tail = start ? ra.point_arc(1) : ra.length() - ra.point_arc(n1);
  c.length = ra.length() > 0 ? tail / ra.length() : 0.0;
  return c;
}

/// `cross_object_parameters` of K-data not validated yet: validates both once.
/// @throws invalid_kdata if either breaks the K-data invariants (`validate_kdata`), or as the
/// overload on `valid_kdata`.
template <class = void>
[[nodiscard]] inline cross_parameters cross_object_parameters(
    const kdata& before, const kdata& after, rope_terminal t, int segment,
    const object_parameter_options& options = {}) {
  return cross_object_parameters(valid_kdata::from(before), valid_kdata::from(after), t, segment,
                                 options);
}

}  // namespace kpo
