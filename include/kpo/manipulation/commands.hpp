/// @file
/// Robot commands as values (Miyazaki 2005 §4.1.2, §4.5; docs/manipulation.md): grasp_rope,
/// lift_rope, move_rope, release_rope, each naming its arm, and the command sequences of a Cross
/// move over the crossed segment (the thesis) and under it (the helper arm lifts the crossed
/// strand and swings it aside, the main arm drags the terminal through, the helper lays the
/// strand back over it).
#pragma once

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <numbers>
#include <ostream>
#include <string>
#include <variant>
#include <vector>

#include "kpo/core/error.hpp"
#include "kpo/manipulation/parameters.hpp"
#include "kpo/manipulation/workcell.hpp"

namespace kpo {

/// `graspRope(x, y, z, θ)`: close the gripper on the rope at `at`, the hand along θ.
struct grasp_rope {
  arm_id arm = arm_id::main;
  rope_point at;
  friend bool operator==(const grasp_rope&, const grasp_rope&) = default;
};
/// `liftRope(dz)`: raise the hand by `dz` metres.
struct lift_rope {
  arm_id arm = arm_id::main;
  double dz = 0.10;
  friend bool operator==(const lift_rope&, const lift_rope&) = default;
};
/// `moveRope(x, y, z, θ)`: carry the hand (and what it holds) straight to `to`, the hand along θ.
struct move_rope {
  arm_id arm = arm_id::main;
  rope_point to;
  friend bool operator==(const move_rope&, const move_rope&) = default;
};
/// `releaseRope()`: open the gripper (the hand then retreats upwards).
struct release_rope {
  arm_id arm = arm_id::main;
  friend bool operator==(const release_rope&, const release_rope&) = default;
};

/// One robot command.
using robot_command = std::variant<grasp_rope, lift_rope, move_rope, release_rope>;

/// The arm a command names.
template <class = void>
[[nodiscard]] inline arm_id arm_of(const robot_command& c) noexcept {
  return std::visit([](const auto& x) { return x.arm; }, c);
}

/// "grasp_rope", "lift_rope", "move_rope" or "release_rope".
template <class = void>
[[nodiscard]] inline std::string command_name(const robot_command& c) {
  switch (c.index()) {
    case 0:
      return "grasp_rope";
    case 1:
      return "lift_rope";
    case 2:
      return "move_rope";
    default:
      return "release_rope";
  }
}

/// One-line text form, e.g. `main grasp_rope x=0.5123 y=-0.1020 z=0.0040 theta=1.5708` (metres,
/// radians), `helper lift_rope dz=0.0600`, `main release_rope`.
template <class = void>
[[nodiscard]] inline std::string to_string(const robot_command& c) {
  char buf[160];
  std::string s = to_string(arm_of(c)) + " " + command_name(c);
  const auto point = [&](const rope_point& p) {
    std::snprintf(buf, sizeof buf, " x=%.4f y=%.4f z=%.4f theta=%.4f", p.position.x(),
                  p.position.y(), p.position.z(), p.theta);
    s += buf;
  };
  if (const auto* g = std::get_if<grasp_rope>(&c)) point(g->at);
  if (const auto* m = std::get_if<move_rope>(&c)) point(m->to);
  if (const auto* l = std::get_if<lift_rope>(&c)) {
    std::snprintf(buf, sizeof buf, " dz=%.4f", l->dz);
    s += buf;
  }
  return s;
}

template <class = void>
inline std::ostream& operator<<(std::ostream& os, const robot_command& c) { return os << to_string(c); }

/// Checks a command: finite numbers, θ finite, a lift that is positive.
/// @throws invalid_command naming the command (index `i`) and the field.
template <class = void>
inline void validate_command(const robot_command& c, std::size_t i) {
  const auto bad = [&](const std::string& what) {
    detail::raise<invalid_command>("command " + std::to_string(i + 1) + " (" + command_name(c) +
                                   "): " + what);
  };
  const auto point = [&](const rope_point& p) {
    if (!p.position.allFinite() || !std::isfinite(p.theta)) bad("a coordinate is not finite");
  };
  if (const auto* g = std::get_if<grasp_rope>(&c)) point(g->at);
  if (const auto* m = std::get_if<move_rope>(&c)) point(m->to);
  if (const auto* l = std::get_if<lift_rope>(&c))
    if (!(l->dz > 0) || !std::isfinite(l->dz)) bad("dz = " + std::to_string(l->dz) + " is not > 0");
}

/// Options of `cross_commands`. Heights and lengths in metres, angles in radians.
struct command_options {
  double lift = 0.10;  ///< over-crossing: lift at G (the thesis' 10 cm)
  /// Under-crossing: the main arm drags the terminal this high above the rope, just above the
  /// table.
  double under_lift = 0.015;
  /// Under-crossing: the helper lifts the crossed strand this high at H ...
  double strand_lift = 0.10;
  /// ... and carries it this far (horizontally) from H, to the park point P on the side of the
  /// strand where D lies, out of the main arm's way.
  double aside = 0.20;
  /// The direction of the carry, as an angle from the strand's normal towards D (positive
  /// counter-clockwise); NaN: the rule of `strand_park_point` chooses it.
  double aside_angle = std::numeric_limits<double>::quiet_NaN();
  /// The helper lays the strand back over C this high above its height at H, on top of the
  /// terminal (which then lies under it), and lets it drop.
  double lay = 0.015;
  /// The helper grasps the crossed segment this far (arc length) from C (at most: within
  /// `helper_margin` of the segment's ends); 0 is C itself.
  double helper_offset = 0.0;
  double helper_margin = 0.05;  ///< fraction of the crossed segment kept free at each end
  /// Of the two sides of C, the helper takes the one farther along `helper_side` (the direction
  /// from the main arm's base towards the helper's: its own side) unless it comes closer than
  /// `path_clearance` to the main arm's path and the other side does not. The park point is
  /// chosen alike: towards `helper_side`, among those whose lifted strand keeps
  /// `path_clearance` from the main arm's path in top view.
  Eigen::Vector2d helper_side = Eigen::Vector2d(1, 0);
  double path_clearance = 0.05;
  /// The lifted strand keeps this far from the rope ahead of the hand, in top view.
  double tip_clearance = 0.02;
  /// The park point keeps this far from the hand trace in top view (the two hands and wrists
  /// stand side by side).
  double column_clearance = 0.15;
  /// The rule's park point lies in this area where a clear one does (the work area: both
  /// arms reach it hand-down).
  work_area park_area{};
  /// The lifted strand is modelled, in top view, as straight from the park point down to the
  /// strand's points this far (arc length) from H on either side.
  double strand_anchor = 0.10;
  /// Overrides the rule: +1 takes the side towards the segment's end, −1 towards its start.
  int helper_choice = 0;
};

namespace detail {
inline double point_segment_distance_2d(const Eigen::Vector2d& x, const Eigen::Vector2d& a,
                                        const Eigen::Vector2d& b) {
  const Eigen::Vector2d ab = b - a;
  const double t = ab.squaredNorm() > 0 ? std::clamp((x - a).dot(ab) / ab.squaredNorm(), 0.0, 1.0) : 0.0;
  return (a + t * ab - x).norm();
}
// The top-view trace of the main arm's hand: the Bézier G → C, then C → D.
inline std::vector<Eigen::Vector2d> hand_trace_2d(const robot_parameters& p) {
  std::vector<Eigen::Vector2d> t = p.path.sample(32);
  const Eigen::Vector2d c = p.cross.position.head<2>(), d = p.destination.position.head<2>();
  for (int k = 1; k <= 8; ++k) t.push_back(c + (d - c) * (k / 8.0));
  return t;
}
// Where the rope ahead of the hand (the grasp arc g) ends up: D → D + g·(cos θ_C, sin θ_C).
inline std::vector<Eigen::Vector2d> tip_trace_2d(const robot_parameters& p) {
  const Eigen::Vector2d d = p.destination.position.head<2>();
  const Eigen::Vector2d tip = d + p.grasp_arc * Eigen::Vector2d(std::cos(p.cross.theta), std::sin(p.cross.theta));
  std::vector<Eigen::Vector2d> t;
  for (int k = 1; k <= 8; ++k) t.push_back(d + (tip - d) * (k / 8.0));
  return t;
}
}  // namespace detail

/// The helper's grasp point for an under-crossing (see `command_options::helper_offset`), with
/// θ the crossed segment's direction there and z from `heights`.
template <HeightSource H>
[[nodiscard]] rope_point helper_grasp_point(const robot_parameters& p, const kdata& present,
                                            const H& heights, const command_options& opt = {}) {
  const ksegment& s = segment(present, p.cross_move.segment);
  const double len = segment_length(s);
  const double lo = opt.helper_margin, hi = 1 - opt.helper_margin;
  const double df = len > 0 ? opt.helper_offset / len : 0.0;
  const std::vector<Eigen::Vector2d> path = detail::hand_trace_2d(p);
  const auto clearance = [&](const Eigen::Vector2d& x) {
    double m = std::numeric_limits<double>::infinity();
    for (const Eigen::Vector2d& q : path) m = std::min(m, (x - q).norm());
    return m;
  };
  double best_f = 0, best_key = -std::numeric_limits<double>::infinity();
  for (const double f : {p.cross_move.position + df, p.cross_move.position - df}) {
    if (opt.helper_choice != 0 && (f > p.cross_move.position) != (opt.helper_choice > 0)) continue;
    const double fc = std::clamp(f, lo, hi);
    const Eigen::Vector2d x = point_at_fraction(s, fc);
    const double key = (clearance(x) >= opt.path_clearance ? 1e3 : 0.0) + x.dot(opt.helper_side);
    if (key > best_key) {
      best_key = key;
      best_f = fc;
    }
  }
  const Eigen::Vector2d x = point_at_fraction(s, best_f);
  const Eigen::Vector2d u = direction_at_fraction(s, best_f);
  return {{x.x(), x.y(), heights.height_at(x)}, std::atan2(u.y(), u.x())};
}

/// Where the helper parks the lifted strand of an under-crossing, in top view.
struct strand_park {
  Eigen::Vector2d point = Eigen::Vector2d::Zero();  ///< P
  double angle = 0;  ///< the carry's direction from the strand's normal towards D [rad]
  /// The smallest top-view distances between the lifted strand (straight from P to the
  /// strand's points `strand_anchor` from H on either side) and the main arm's hand trace
  /// (G → C → D), and the rope ahead of the hand [m].
  double hand_clearance = 0;
  double tip_clearance = 0;
  /// The smallest top-view distance between P and the hand trace [m]: the two hands' columns.
  double column_clearance = 0;
  /// Both strand clearances at least those of `opt` (`path_clearance`, `tip_clearance`).
  [[nodiscard]] bool clear(const command_options& opt) const noexcept {
    return hand_clearance >= opt.path_clearance && tip_clearance >= opt.tip_clearance;
  }
};

/// The park point of the strand grasped at `h`, carried `opt.aside` along the direction at
/// `angle` from the crossed strand's normal on D's side, and its top-view clearance from the
/// terminal's trace (`strand_park::clearance`).
[[nodiscard]] inline strand_park strand_park_at(const robot_parameters& p, const kdata& present,
                                                const rope_point& h, double angle,
                                                const command_options& opt = {}) {
  const ksegment& s = segment(present, p.cross_move.segment);
  const double len = segment_length(s);
  const Eigen::Vector2d hx = h.position.head<2>();
  const Eigen::Vector2d sd(std::cos(h.theta), std::sin(h.theta));
  Eigen::Vector2d n(-sd.y(), sd.x());
  const Eigen::Vector2d u(std::cos(p.cross.theta), std::sin(p.cross.theta));
  if (n.dot(u) < 0) n = -n;
  const Eigen::Vector2d w(std::cos(angle) * n.x() - std::sin(angle) * n.y(),
                          std::sin(angle) * n.x() + std::cos(angle) * n.y());
  strand_park out;
  out.angle = angle;
  out.point = hx + opt.aside * w;
  const double fh = len > 0 ? project_onto_segment(s, hx).arc_length / len : 0.0;
  const double da = len > 0 ? opt.strand_anchor / len : 0.0;
  const Eigen::Vector2d a1 = point_at_fraction(s, std::clamp(fh - da, 0.0, 1.0));
  const Eigen::Vector2d a2 = point_at_fraction(s, std::clamp(fh + da, 0.0, 1.0));
  out.hand_clearance = out.tip_clearance = out.column_clearance =
      std::numeric_limits<double>::infinity();
  for (const Eigen::Vector2d& q : detail::hand_trace_2d(p)) {
    out.hand_clearance = std::min({out.hand_clearance, detail::point_segment_distance_2d(q, a1, out.point),
                                   detail::point_segment_distance_2d(q, a2, out.point)});
    out.column_clearance = std::min(out.column_clearance, (q - out.point).norm());
  }
  for (const Eigen::Vector2d& q : detail::tip_trace_2d(p))
    out.tip_clearance = std::min({out.tip_clearance, detail::point_segment_distance_2d(q, a1, out.point),
                                  detail::point_segment_distance_2d(q, a2, out.point)});
  return out;
}

/// The carry directions `strand_park_point` and `plan_step_motion` consider, as angles from the
/// strand's normal towards D: every 30°, 0 first. (Those along the strand leave it over the
/// terminal's trace and never pass the top-view test.)
[[nodiscard]] inline std::vector<double> strand_park_angles() {
  std::vector<double> out{0.0};
  for (int k = 1; k <= 5; ++k)
    for (const int sgn : {1, -1}) out.push_back(sgn * k * 30.0 * std::numbers::pi / 180);
  out.push_back(std::numbers::pi);
  return out;
}

/// The rule's park point (`command_options::aside_angle`, or when NaN: of the directions of
/// `strand_park_angles`, among those that are clear (`strand_park::clear`, and P
/// `column_clearance` from the hand's trace), the one farthest along `helper_side`, in
/// `park_area` if one is; else the clearest).
[[nodiscard]] inline strand_park strand_park_point(const robot_parameters& p, const kdata& present,
                                                   const rope_point& h,
                                                   const command_options& opt = {}) {
  if (!std::isnan(opt.aside_angle)) return strand_park_at(p, present, h, opt.aside_angle, opt);
  strand_park best;
  double best_key = -std::numeric_limits<double>::infinity();
  for (const double a : strand_park_angles()) {
    const strand_park x = strand_park_at(p, present, h, a, opt);
    const double key = x.clear(opt) && x.column_clearance >= opt.column_clearance
                           ? 1e3 + (opt.park_area.contains(x.point) ? 1e2 : 0.0) +
                                 (x.point - h.position.head<2>()).dot(opt.helper_side)
                           : std::min(x.hand_clearance, x.tip_clearance);
    if (key > best_key) {
      best_key = key;
      best = x;
    }
  }
  return best;
}

/// The robot commands of a Cross move (Miyazaki 2005 §4.5; docs/manipulation.md).
///
/// Over (`direction == upper`, the thesis): main grasp_rope(G), lift_rope(lift), move_rope
/// through every via point and C at the lift height z_G + lift, move_rope(D) down on the rope's
/// height, release_rope.
/// Under (`direction == lower`), lift and swing aside: helper grasp_rope(H) on the crossed
/// segment at C (`helper_grasp_point`), lift_rope(strand_lift), move_rope(P) — the strand is
/// carried out of the terminal's way (`strand_park_point`); main grasp_rope(G),
/// lift_rope(under_lift), move_rope through the via points and C at max(z_G, z_C) + under_lift,
/// move_rope(D), release_rope (the main arm then goes home, `motion_options::return_home`);
/// helper move_rope back above H, move_rope down to z_H + lay, release_rope: the strand lies
/// over the terminal.
/// @throws invalid_command for unusable heights (not positive and finite).
template <HeightSource H>
[[nodiscard]] std::vector<robot_command> cross_commands(const robot_parameters& p,
                                                        const kdata& present, const H& heights,
                                                        const command_options& opt = {}) {
  for (const double v : {opt.lift, opt.under_lift, opt.strand_lift, opt.aside, opt.lay})
    if (!(v > 0) || !std::isfinite(v))
      detail::raise<invalid_command>("command options: a height or offset is not > 0");
  if (!(opt.helper_offset >= 0) || !std::isfinite(opt.helper_offset))
    detail::raise<invalid_command>("command options: helper_offset is not >= 0");
  std::vector<robot_command> out;
  const bool under = p.cross_move.direction == level::lower;
  const double dz = under ? opt.under_lift : opt.lift;
  const double carry =
      (under ? std::max(p.grasp.position.z(), p.cross.position.z()) : p.grasp.position.z()) + dz;
  rope_point h;
  if (under) {
    h = helper_grasp_point(p, present, heights, opt);
    const strand_park park = strand_park_point(p, present, h, opt);
    const double top = h.position.z() + opt.strand_lift;
    out.push_back(grasp_rope{arm_id::helper, h});
    out.push_back(lift_rope{arm_id::helper, opt.strand_lift});
    out.push_back(move_rope{arm_id::helper, {{park.point.x(), park.point.y(), top}, h.theta}});
  }
  out.push_back(grasp_rope{arm_id::main, p.grasp});
  out.push_back(lift_rope{arm_id::main, carry - p.grasp.position.z()});
  for (const rope_point& v : p.via)
    out.push_back(move_rope{arm_id::main, {{v.position.x(), v.position.y(), carry}, v.theta}});
  out.push_back(move_rope{arm_id::main, {{p.cross.position.x(), p.cross.position.y(), carry}, p.cross.theta}});
  out.push_back(move_rope{arm_id::main, p.destination});
  out.push_back(release_rope{arm_id::main});
  if (under) {
    const Eigen::Vector3d x = h.position;
    out.push_back(move_rope{arm_id::helper, {x + Eigen::Vector3d(0, 0, opt.strand_lift), h.theta}});
    out.push_back(move_rope{arm_id::helper, {x + Eigen::Vector3d(0, 0, opt.lay), h.theta}});
    out.push_back(release_rope{arm_id::helper});
  }
  return out;
}

/// The table points the arms must reach for `commands` (grasp and move targets, the approach
/// and retreat points above them, lift tops), named for `check_reach`, for arm `a`.
template <class = void>
[[nodiscard]] inline std::vector<named_point> command_points(const std::vector<robot_command>& commands,
                                                             arm_id a, double approach = 0.05) {
  std::vector<named_point> out;
  rope_point cur;
  for (std::size_t i = 0; i < commands.size(); ++i) {
    const robot_command& c = commands[i];
    if (arm_of(c) != a) continue;
    const std::string name = "command " + std::to_string(i + 1) + " (" + command_name(c) + ")";
    if (const auto* g = std::get_if<grasp_rope>(&c)) {
      cur = g->at;
      out.push_back({name + " approach", cur.position + Eigen::Vector3d(0, 0, approach), cur.theta});
      out.push_back({name, cur.position, cur.theta});
    } else if (const auto* l = std::get_if<lift_rope>(&c)) {
      cur.position.z() += l->dz;
      out.push_back({name, cur.position, cur.theta});
    } else if (const auto* m = std::get_if<move_rope>(&c)) {
      cur = m->to;
      out.push_back({name, cur.position, cur.theta});
    } else {
      out.push_back({name + " retreat", cur.position + Eigen::Vector3d(0, 0, approach), cur.theta});
    }
  }
  return out;
}

}  // namespace kpo
