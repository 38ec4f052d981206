/// @file
/// Robot commands as values (Miyazaki 2005 §4.1.2, §4.5; docs/manipulation.md): grasp_rope,
/// lift_rope, move_rope, release_rope, each naming its arm, and the command sequences of a Cross
/// move over the crossed segment (the thesis) and under it (the helper arm lifts the segment
/// into an arch and the main arm passes the terminal under it).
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
[[nodiscard]] inline arm_id arm_of(const robot_command& c) noexcept {
  return std::visit([](const auto& x) { return x.arm; }, c);
}

/// "grasp_rope", "lift_rope", "move_rope" or "release_rope".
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

inline std::ostream& operator<<(std::ostream& os, const robot_command& c) { return os << to_string(c); }

/// Checks a command: finite numbers, θ finite, a lift that is positive.
/// @throws invalid_command naming the command (index `i`) and the field.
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

/// Options of `cross_commands`. Heights in metres.
struct command_options {
  double lift = 0.10;  ///< over-crossing: lift at G (the thesis' 10 cm)
  /// Under-crossing: the main arm carries the terminal this high above the rope, just above the
  /// table, under the arch.
  double under_lift = 0.015;
  double arch = 0.06;  ///< under-crossing: the helper lifts the crossed segment this high
  /// Under-crossing: the helper grasps the crossed segment this far (arc length) from C (at most:
  /// within `helper_margin` of the segment's ends).
  double helper_offset = 0.10;
  double helper_margin = 0.05;  ///< fraction of the crossed segment kept free at each end
  /// Of the two sides of C, the helper takes the one farther along `helper_side` (the direction
  /// from the main arm's base towards the helper's: its own side, so that the arms do not reach
  /// across each other) unless it comes closer than `path_clearance` to the main arm's path
  /// and the other side does not.
  Eigen::Vector2d helper_side = Eigen::Vector2d(1, 0);
  double path_clearance = 0.06;
  /// Overrides the rule: +1 takes the side towards the segment's end, −1 towards its start.
  int helper_choice = 0;
};

/// The helper's grasp point for an under-crossing (see `command_options::helper_offset`), with
/// θ the crossed segment's direction there and z from `heights`.
template <HeightSource H>
[[nodiscard]] rope_point helper_grasp_point(const robot_parameters& p, const kdata& present,
                                            const H& heights, const command_options& opt = {}) {
  const ksegment& s = segment(present, p.cross_move.segment);
  const double len = segment_length(s);
  const double lo = opt.helper_margin, hi = 1 - opt.helper_margin;
  const double df = len > 0 ? opt.helper_offset / len : 0.0;
  const std::vector<Eigen::Vector2d> path = p.path.sample(32);
  const Eigen::Vector2d c = p.cross.position.head<2>(), d = p.destination.position.head<2>();
  const auto clearance = [&](const Eigen::Vector2d& x) {
    double m = (x - d).norm();
    for (const Eigen::Vector2d& q : path) m = std::min(m, (x - q).norm());
    const Eigen::Vector2d cd = d - c;
    const double t = cd.squaredNorm() > 0 ? std::clamp((x - c).dot(cd) / cd.squaredNorm(), 0.0, 1.0) : 0.0;
    return std::min(m, (c + t * cd - x).norm());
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

/// The robot commands of a Cross move (Miyazaki 2005 §4.5; docs/manipulation.md).
///
/// Over (`direction == upper`, the thesis): main grasp_rope(G), lift_rope(lift), move_rope
/// through every via point and C at the lift height z_G + lift, move_rope(D) down on the rope's
/// height, release_rope.
/// Under (`direction == lower`): helper grasp_rope(H) on the crossed segment beside C
/// (`helper_grasp_point`), helper lift_rope(arch); main grasp_rope(G), lift_rope(under_lift),
/// move_rope through the via points and C at max(z_G, z_C) + under_lift, move_rope(D),
/// release_rope; helper move_rope(H) back down, release_rope.
/// @throws invalid_command for unusable heights (not positive and finite).
template <HeightSource H>
[[nodiscard]] std::vector<robot_command> cross_commands(const robot_parameters& p,
                                                        const kdata& present, const H& heights,
                                                        const command_options& opt = {}) {
  for (const double v : {opt.lift, opt.under_lift, opt.arch, opt.helper_offset})
    if (!(v > 0) || !std::isfinite(v))
      detail::raise<invalid_command>("command options: a height or offset is not > 0");
  std::vector<robot_command> out;
  const bool under = p.cross_move.direction == level::lower;
  const double dz = under ? opt.under_lift : opt.lift;
  const double carry =
      (under ? std::max(p.grasp.position.z(), p.cross.position.z()) : p.grasp.position.z()) + dz;
  rope_point h;
  if (under) {
    h = helper_grasp_point(p, present, heights, opt);
    out.push_back(grasp_rope{arm_id::helper, h});
    out.push_back(lift_rope{arm_id::helper, opt.arch});
  }
  out.push_back(grasp_rope{arm_id::main, p.grasp});
  out.push_back(lift_rope{arm_id::main, carry - p.grasp.position.z()});
  for (const rope_point& v : p.via)
    out.push_back(move_rope{arm_id::main, {{v.position.x(), v.position.y(), carry}, v.theta}});
  out.push_back(move_rope{arm_id::main, {{p.cross.position.x(), p.cross.position.y(), carry}, p.cross.theta}});
  out.push_back(move_rope{arm_id::main, p.destination});
  out.push_back(release_rope{arm_id::main});
  if (under) {
    out.push_back(move_rope{arm_id::helper, h});
    out.push_back(release_rope{arm_id::helper});
  }
  return out;
}

/// The table points the arms must reach for `commands` (grasp and move targets, the approach
/// and retreat points above them, lift tops), named for `check_reach`, for arm `a`.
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
