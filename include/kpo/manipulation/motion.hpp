/// @file
/// Robot commands → hand poses → joint trajectories of both arms, the two arms' clearance, and
/// the execution of the result on two `RobotBackend`s (docs/manipulation.md).
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <numbers>
#include <cstdio>
#include <optional>
#include <string>
#include <variant>
#include <vector>

#include "kpo/core/error.hpp"
#include "kpo/manipulation/commands.hpp"
#include "kpo/manipulation/workcell.hpp"
#include "kpo/robot/backend.hpp"
#include "kpo/robot/joint_path.hpp"

namespace kpo {

/// Options of `plan_motion`.
struct motion_options {
  double approach = 0.05;  ///< the hand comes down onto a grasp from this high above it [m]
  double retreat = 0.05;   ///< and leaves a release upwards by this much [m]
  /// After its last command an arm returns to its home joints (a joint-space move), out of the
  /// other arm's way and out of the camera's view.
  bool return_home = true;
  /// The joint-space moves (from the present joints to the path, and home) keep the hand's
  /// lowest point (the tool centre point less `hand_radius` times the sine of the hand's tilt)
  /// this high above the table [m], or no lower than the move's lower end; a line that dips
  /// below it is replaced by a straight rise from its lower end and the line from there
  /// (`detail::clear_joint_move`, docs/manipulation.md#the-way-home). Off by default (−∞) until
  /// the rise is chosen against the arms' clearance too; 0.02 is the measured working value.
  double transit_floor = -std::numeric_limits<double>::infinity();
  double hand_radius = 0.03;  ///< the hand's reach about the tool axis [m]
  joint_path_options path;  ///< sampling, continuity and speeds of the joint paths
  /// The smallest gap the two arms' capsules may leave between them [m]: a motion that comes
  /// closer is not `ok()` (docs/manipulation.md#clearance). Negative only in tests of other
  /// parts (it accepts overlapping capsules).
  double min_clearance = 0.02;
  /// When the arms' first paths come closer than `min_clearance`, at most this many other start
  /// candidates of each arm's path are tried (`plan_motion`).
  std::size_t clearance_search = 4;
};

/// One arm's hand poses for a command list: pose k was made by command `command[k]`;
/// `yaw[k]` is the hand's yaw about the table normal, unwrapped along the poses.
struct hand_path {
  std::vector<Eigen::Isometry3d> poses;
  std::vector<std::size_t> command;
  std::vector<double> yaw;
};

/// The hand poses of arm `a` for `commands` (docs/manipulation.md): hand down (tool z towards
/// the table), tool x along the hand yaw, which is the command's θ modulo π, unwrapped so that
/// consecutive poses differ by at most π/2; grasp_rope gives an approach pose `approach` above
/// the point and the point; lift_rope the pose `dz` higher; move_rope its target; release_rope
/// a retreat pose `retreat` above the hand.
/// @throws invalid_command naming the command if the arm's first command is not grasp_rope, or
///   a command is malformed (`validate_command`).
template <class = void>
[[nodiscard]] inline hand_path hand_poses(const std::vector<robot_command>& commands, arm_id a,
                                          const motion_options& opt = {}) {
  hand_path out;
  std::optional<double> yaw;
  Eigen::Vector3d cur = Eigen::Vector3d::Zero();
  const auto unwrap = [&](double theta) {
    yaw = yaw ? *yaw + std::remainder(theta - *yaw, std::numbers::pi)
              : std::remainder(theta, std::numbers::pi);
    return *yaw;
  };
  const auto add = [&](const Eigen::Vector3d& p, std::size_t i) {
    out.poses.push_back(hand_down_pose(p, *yaw));
    out.command.push_back(i);
    out.yaw.push_back(*yaw);
  };
  for (std::size_t i = 0; i < commands.size(); ++i) {
    const robot_command& c = commands[i];
    if (arm_of(c) != a) continue;
    validate_command(c, i);
    if (!yaw && !std::holds_alternative<grasp_rope>(c))
      detail::raise<invalid_command>("command " + std::to_string(i + 1) + " (" + to_string(c) +
                                     "): the " + to_string(a) +
                                     " arm's first command must be grasp_rope");
    if (const auto* g = std::get_if<grasp_rope>(&c)) {
      unwrap(g->at.theta);
      cur = g->at.position;
      add(cur + Eigen::Vector3d(0, 0, opt.approach), i);
      add(cur, i);
    } else if (const auto* l = std::get_if<lift_rope>(&c)) {
      cur.z() += l->dz;
      add(cur, i);
    } else if (const auto* m = std::get_if<move_rope>(&c)) {
      unwrap(m->to.theta);
      cur = m->to.position;
      add(cur, i);
    } else {
      cur.z() += opt.retreat;
      add(cur, i);
    }
  }
  return out;
}

/// One action of a motion: a joint trajectory or a gripper command of one arm, made for
/// command `command` (an index into the command list).
struct motion_action {
  arm_id arm = arm_id::main;
  std::size_t command = 0;
  std::variant<joint_trajectory, gripper_action> what;
};

/// The two arms' capsule clearance along a motion (see `check_clearance`).
struct clearance_report {
  double min_link = std::numeric_limits<double>::infinity();  ///< smallest link–link gap [m]
  double min_hand = std::numeric_limits<double>::infinity();  ///< smallest hand–hand gap [m]
  std::size_t action = 0;  ///< where the smallest gap (of either kind) occurs
  std::size_t sample = 0;
  std::string where;       ///< e.g. "main link 6 – helper hand"
  template <class = void>
  [[nodiscard]] bool ok(double min_gap = 0.0) const noexcept {
    return min_link > min_gap && min_hand > min_gap;
  }
};

/// The planned motion of one plan step.
struct step_motion {
  std::vector<robot_command> commands;
  std::array<hand_path, 2> hands;             ///< [main, helper]
  std::array<joint_path_result, 2> paths;     ///< the whole hand path of each arm
  std::vector<motion_action> actions;         ///< in execution order
  clearance_report clearance;
  ik_status status = ik_status::success;  ///< of the joint paths
  double min_clearance = 0.0;             ///< the margin the motion was planned with [m]
  /// Names the arm, the command and the pose when a path could not be planned, or the links
  /// and the gap when the arms come closer than `min_clearance`; empty when ok().
  std::string failure;
  /// Both arms' joint paths exist (they may still come too close to each other).
  [[nodiscard]] bool planned() const noexcept { return status == ik_status::success; }
  /// Planned, and the arms keep `min_clearance` apart along the whole motion.
  [[nodiscard]] bool ok() const noexcept { return planned() && clearance.ok(min_clearance); }
};

// ---------------------------------------------------------------------------------------------
// Capsules and clearance

/// A capsule: the points within `radius` of the segment a–b.
struct capsule {
  Eigen::Vector3d a = Eigen::Vector3d::Zero(), b = Eigen::Vector3d::Zero();
  double radius = 0;
};

/// The smallest distance between the segments p0–p1 and q0–q1 (closest points of two segments,
/// clamped; exact, degenerate segments included).
template <class = void>
[[nodiscard]] inline double segment_distance(const Eigen::Vector3d& p0, const Eigen::Vector3d& p1,
                                             const Eigen::Vector3d& q0, const Eigen::Vector3d& q1) {
  const Eigen::Vector3d d1 = p1 - p0, d2 = q1 - q0, r = p0 - q0;
  const double a = d1.squaredNorm(), e = d2.squaredNorm(), f = d2.dot(r);
  double s = 0, t = 0;
  constexpr double eps = 1e-18;
  if (a <= eps && e <= eps) return r.norm();
  if (a <= eps) {
    t = std::clamp(f / e, 0.0, 1.0);
  } else {
    const double c = d1.dot(r);
    if (e <= eps) {
      s = std::clamp(-c / a, 0.0, 1.0);
    } else {
      const double b = d1.dot(d2), den = a * e - b * b;
      s = den > eps ? std::clamp((b * f - c * e) / den, 0.0, 1.0) : 0.0;
      t = (b * s + f) / e;
      if (t < 0) {
        t = 0;
        s = std::clamp(-c / a, 0.0, 1.0);
      } else if (t > 1) {
        t = 1;
        s = std::clamp((b - c) / a, 0.0, 1.0);
      }
    }
  }
  return ((p0 + s * d1) - (q0 + t * d2)).norm();
}

/// Radii of the capsule model of a PA10-7C (docs/manipulation.md): one capsule per link between
/// consecutive joint frame origins (7 links; coincident origins make a ball), and the hand from
/// the flange to the tool centre point.
struct capsule_model {
  std::array<double, 7> link_radius = {0.08, 0.07, 0.065, 0.06, 0.055, 0.05, 0.045};
  double hand_radius = 0.035;
};

/// The capsules of a PA10 at joints q: links 1..7, then the hand (index 7).
template <class = void>
[[nodiscard]] inline std::array<capsule, 8> arm_capsules(const pa10& arm, const Eigen::VectorXd& q,
                                                         const capsule_model& m = {}) {
  const std::vector<Eigen::Isometry3d> f = arm.chain().frames(q);
  std::array<capsule, 8> out;
  for (std::size_t i = 0; i < 7; ++i)
    out[i] = {f[i].translation(), f[i + 1].translation(), m.link_radius[i]};
  out[7] = {f[7].translation(), (f[7] * arm.chain().tool()).translation(), m.hand_radius};
  return out;
}

/// The clearance of the two arms of `cell` along `actions`, executed in order from the joints
/// `main_q`, `helper_q` (one arm moves at a time; the other stands where it is): at every sample
/// of every trajectory, the gap between every link capsule of one arm and every capsule of the
/// other, and between the hands. Cost: one forward kinematics per sample and, for the pairs
/// whose bounding spheres are closer than the smallest gap found so far, a segment distance.
/// With `stop_below`, the check stops at the first sample whose gap is smaller (the report then
/// holds that gap, an upper bound of the smallest): for searches that only compare.
template <class = void>
[[nodiscard]] inline clearance_report check_clearance(const workcell& cell,
                                                      const std::vector<motion_action>& actions,
                                                      Eigen::VectorXd main_q, Eigen::VectorXd helper_q,
                                                      const capsule_model& m = {},
                                                      double stop_below = -std::numeric_limits<double>::infinity()) {
  clearance_report rep;
  std::array<capsule, 8> cm = arm_capsules(cell.main.model, main_q, m);
  std::array<capsule, 8> ch = arm_capsules(cell.helper.model, helper_q, m);
  // Each capsule's bounding sphere (centre, radius): a pair whose spheres are farther apart than
  // the smallest gap found so far cannot lower it and is skipped (the minima stay exact).
  std::array<Eigen::Vector3d, 8> sm, sh;
  std::array<double, 8> rm{}, rh{};
  const auto spheres = [](const std::array<capsule, 8>& c, std::array<Eigen::Vector3d, 8>& ctr,
                          std::array<double, 8>& rad) {
    for (std::size_t i = 0; i < 8; ++i) {
      ctr[i] = 0.5 * (c[i].a + c[i].b);
      rad[i] = 0.5 * (c[i].b - c[i].a).norm() + c[i].radius;
    }
  };
  spheres(cm, sm, rm);
  spheres(ch, sh, rh);
  const auto measure = [&](std::size_t ai, std::size_t k) {
    for (std::size_t i = 0; i < 8; ++i)
      for (std::size_t j = 0; j < 8; ++j) {
        const bool hand = i == 7 && j == 7;
        double& slot = hand ? rep.min_hand : rep.min_link;
        const double bound = slot + rm[i] + rh[j];
        if ((sm[i] - sh[j]).squaredNorm() >= bound * bound) continue;
        const double g =
            segment_distance(cm[i].a, cm[i].b, ch[j].a, ch[j].b) - cm[i].radius - ch[j].radius;
        if (g < slot) {
          slot = g;
          if (g <= std::min(rep.min_hand, rep.min_link)) {
            rep.action = ai;
            rep.sample = k;
            const auto name = [](std::size_t x) {
              return x == 7 ? std::string("hand") : "link " + std::to_string(x + 1);
            };
            rep.where = "main " + name(i) + " - helper " + name(j);
          }
        }
      }
  };
  measure(0, 0);
  for (std::size_t ai = 0; ai < actions.size(); ++ai) {
    const auto* t = std::get_if<joint_trajectory>(&actions[ai].what);
    if (!t) continue;
    const bool main = actions[ai].arm == arm_id::main;
    for (std::size_t k = 0; k < t->q.size(); ++k) {
      if (main) {
        cm = arm_capsules(cell.main.model, t->q[k], m);
        spheres(cm, sm, rm);
      } else {
        ch = arm_capsules(cell.helper.model, t->q[k], m);
        spheres(ch, sh, rh);
      }
      measure(ai, k);
      if (std::min(rep.min_link, rep.min_hand) < stop_below) return rep;
    }
    if (!t->q.empty()) (main ? main_q : helper_q) = t->q.back();
  }
  return rep;
}

// ---------------------------------------------------------------------------------------------
// Planning

namespace detail {
// A joint-space straight line from a to b, sampled so that no joint moves more than `step`.
template <class = void>
inline joint_trajectory joint_line(const Eigen::VectorXd& a, const Eigen::VectorXd& b, double step) {
  joint_trajectory t;
  const double span = (b - a).cwiseAbs().maxCoeff();
  const int m = std::max(1, static_cast<int>(std::ceil(span / step)));
  for (int j = 0; j <= m; ++j) t.q.push_back(a + (b - a) * (static_cast<double>(j) / m));
  return t;
}
// The lowest point of the hand at joints q (see `motion_options::transit_floor`).
template <class = void>
inline double hand_low(const pa10& model, const Eigen::VectorXd& q, double hand_radius) {
  const Eigen::Isometry3d f = model.forward(q);
  const double c = f.linear()(2, 2);
  return f.translation().z() - hand_radius * std::sqrt(std::max(0.0, 1 - c * c));
}
// The lowest hand point along a joint-space line (its samples and their midpoints).
template <class = void>
inline double line_low(const pa10& model, const joint_trajectory& t, double hand_radius) {
  double lo = std::numeric_limits<double>::infinity();
  for (std::size_t k = 0; k < t.q.size(); ++k) {
    lo = std::min(lo, hand_low(model, t.q[k], hand_radius));
    if (k + 1 < t.q.size()) lo = std::min(lo, hand_low(model, (t.q[k] + t.q[k + 1]) / 2, hand_radius));
  }
  return lo;
}
// A joint-space move from `low` (an arm's configuration near the table) to `other` that keeps
// the hand above `opt.transit_floor` (or above its start, if lower). The straight joint line
// between two configurations of different arm angle leaves the hand's height: measured on the
// way home after an under-crossing, the hand dipped 9 cm below its start (through the table)
// whatever the retreat height up to 15 cm. When the line dips, the hand first rises straight up
// from `low` (5 cm steps, up to 40 cm; IK every centimetre seeded from the previous sample) and
// the line starts from there; the first rise whose line clears is taken, else the one whose
// line comes lowest the least.
template <class = void>
inline joint_trajectory clear_joint_move(const pa10& model, const Eigen::VectorXd& low,
                                         const Eigen::VectorXd& other, const motion_options& opt) {
  const double step = opt.path.max_joint_step;
  joint_trajectory line = joint_line(low, other, step);
  const double floor =
      std::min({opt.transit_floor, hand_low(model, low, opt.hand_radius), hand_low(model, other, opt.hand_radius)}) - 1e-4;
  double best_low = line_low(model, line, opt.hand_radius);
  if (best_low >= floor || low.size() != 7) return line;
  joint_trajectory best = line;
  const Eigen::Isometry3d p0 = model.forward(low);
  std::vector<Eigen::VectorXd> rise{low};
  for (int cm = 1; cm <= 40; ++cm) {
    Eigen::Isometry3d p = p0;
    p.translation().z() += 0.01 * cm;
    const srs_ik_result r = model.solve(p, rise.back());
    if (!r.ok() || (r.q - rise.back()).cwiseAbs().maxCoeff() > step) break;
    rise.push_back(r.q);
    if (cm % 5 != 0) continue;
    const joint_trajectory rest = joint_line(rise.back(), other, step);
    const double lo = line_low(model, rest, opt.hand_radius);
    if (lo > best_low) {
      best_low = lo;
      best.q = rise;
      best.q.insert(best.q.end(), rest.q.begin() + 1, rest.q.end());
    }
    if (lo >= floor) break;
  }
  return best;
}
// Samples [from, to] of `t`, re-timed from zero, waypoints dropped.
template <class = void>
inline joint_trajectory slice(const joint_trajectory& t, std::size_t from, std::size_t to) {
  joint_trajectory s;
  s.q.assign(t.q.begin() + static_cast<std::ptrdiff_t>(from),
             t.q.begin() + static_cast<std::ptrdiff_t>(to) + 1);
  return s;
}
}  // namespace detail

namespace detail {

// One arm's part of a motion: its hand poses, its joint path and the whole trajectory (the
// transit from the present joints, the path, the way home), waypoints shifted.
struct arm_motion {
  hand_path hands;
  joint_path_result path;
  joint_trajectory full;
};

template <class = void>
inline joint_trajectory full_trajectory(const workcell_arm<pa10>& arm, const Eigen::VectorXd& present,
                                        const joint_trajectory& path, const motion_options& opt) {
  joint_trajectory t = clear_joint_move(arm.model, path.q.front(), present, opt);
  std::reverse(t.q.begin(), t.q.end());
  const std::size_t shift = t.q.size() - 1;
  t.q.insert(t.q.end(), path.q.begin() + 1, path.q.end());
  for (const std::size_t w : path.waypoints) t.waypoints.push_back(w + shift);
  if (opt.return_home) {
    const joint_trajectory home = clear_joint_move(arm.model, path.q.back(), arm.home, opt);
    t.q.insert(t.q.end(), home.q.begin() + 1, home.q.end());
  }
  return t;
}

// Cuts both arms' whole trajectories into actions in command order: one trajectory per run of
// an arm's commands between gripper actions (and between the other arm's moves), so the arm
// never stops at a via point.
template <class = void>
inline std::vector<motion_action> cut_actions(const workcell& cell,
                                              const std::vector<robot_command>& commands,
                                              const std::array<const arm_motion*, 2>& arm,
                                              const motion_options& opt) {
  const std::array<arm_id, 2> arms{arm_id::main, arm_id::helper};
  std::vector<motion_action> actions;
  std::array<std::size_t, 2> at{0, 0};    // first sample of each arm's pending trajectory
  std::array<std::size_t, 2> upto{0, 0};  // last sample it reaches so far
  std::array<std::size_t, 2> pose{0, 0};  // next pose of each arm
  std::array<std::size_t, 2> first_cmd{0, 0};
  std::array<std::size_t, 2> last_cmd{0, 0};
  for (std::size_t ci = 0; ci < commands.size(); ++ci)
    last_cmd[arm_of(commands[ci]) == arm_id::main ? 0 : 1] = ci;
  const auto flush = [&](std::size_t a) {
    if (upto[a] <= at[a]) return;
    joint_trajectory s = slice(arm[a]->full, at[a], upto[a]);
    time_from_speeds(s, cell.arm(arms[a]).model.max_speeds(), opt.path);
    actions.push_back({arms[a], first_cmd[a], std::move(s)});
    at[a] = upto[a];
  };
  const auto piece = [&](std::size_t a, std::size_t last_pose, std::size_t ci) {
    flush(1 - a);
    if (upto[a] == at[a]) first_cmd[a] = ci;
    upto[a] = std::max(upto[a], arm[a]->full.waypoints[last_pose]);
    pose[a] = last_pose + 1;
  };
  for (std::size_t ci = 0; ci < commands.size(); ++ci) {
    const robot_command& c = commands[ci];
    const std::size_t a = arm_of(c) == arm_id::main ? 0 : 1;
    const hand_path& h = arm[a]->hands;
    const std::size_t first = pose[a];
    std::size_t last = first;
    while (last < h.command.size() && h.command[last] == ci) ++last;  // poses [first, last)
    if (std::holds_alternative<release_rope>(c)) {
      flush(0);
      flush(1);
      actions.push_back({arms[a], ci, gripper_action::open});
      if (last > first) piece(a, last - 1, ci);
    } else {
      if (last > first) piece(a, last - 1, ci);
      if (std::holds_alternative<grasp_rope>(c)) {
        flush(0);
        flush(1);
        actions.push_back({arms[a], ci, gripper_action::close});
      }
    }
    if (opt.return_home && ci == last_cmd[a]) {  // the way home joins the arm's last piece
      flush(1 - a);
      if (upto[a] == at[a]) first_cmd[a] = ci;
      upto[a] = arm[a]->full.q.size() - 1;
    }
  }
  flush(0);
  flush(1);
  return actions;
}

template <class = void>
inline double smallest_gap(const clearance_report& c) noexcept { return std::min(c.min_link, c.min_hand); }

template <class = void>
inline std::string clearance_failure(const clearance_report& c, double margin) {
  char buf[160];
  std::snprintf(buf, sizeof buf, "the arms come within %.3f m of each other (%s, action %zu, sample %zu), less than the %.3f m margin",
                smallest_gap(c), c.where.c_str(), c.action + 1, c.sample, margin);
  return buf;
}

}  // namespace detail

/// Plans both arms' motions for `commands` in `cell`, each arm starting from its present joints
/// (`main_q`, `helper_q`):
/// - each arm's hand poses (`hand_poses`) become one joint path (`plan_joint_path`: the branch,
///   arm angle and hand-yaw branch chosen once for the arm's whole path, the start nearest the
///   present joints), preceded by a joint-space move from the present joints to its first
///   sample (so every arm's motion is continuous from where it is) and, with `return_home`,
///   followed by a joint-space move back to the arm's home joints;
/// - the path is cut into actions in command order: one trajectory for each run of an arm's
///   commands between gripper actions (the arm does not stop at via points), the gripper
///   closing after grasp_rope's descent and opening before release_rope's retreat;
/// - trajectories are timed within the joint speeds (`opt.path.speed_scale`);
/// - the two arms' clearance is measured (`check_clearance`). When both arms move and come
///   closer than `opt.min_clearance`, the redundancy is chosen against the clearance: the
///   helper's other start candidates (`joint_path_search`: other branches and arm-angle
///   intervals, so another elbow), then the main arm's, each with the helper's, at most
///   `opt.clearance_search` of each; the first combination that keeps the margin is taken, else
///   the one with the largest gap, and `ok()` is false with `failure` naming the links.
/// An arm without commands stays where it is. When an arm's path cannot be planned, `status`
/// says why and `failure` names the arm, the command and the pose.
/// @throws invalid_command for malformed commands (`hand_poses`); invalid_kinematics for
///   malformed joints or options.
template <class = void>
[[nodiscard]] inline step_motion plan_motion(const workcell& cell, std::vector<robot_command> commands,
                                             const Eigen::VectorXd& main_q,
                                             const Eigen::VectorXd& helper_q,
                                             const motion_options& opt = {},
                                             const capsule_model& capsules = {}) {
  if (!std::isfinite(opt.min_clearance))
    detail::raise<invalid_kinematics>("min_clearance must be a finite number");
  step_motion out;
  out.commands = std::move(commands);
  out.min_clearance = opt.min_clearance;
  const std::array<arm_id, 2> arms{arm_id::main, arm_id::helper};
  const std::array<const Eigen::VectorXd*, 2> present{&main_q, &helper_q};
  std::array<detail::arm_motion, 2> am;
  std::array<joint_path_options, 2> po{opt.path, opt.path};
  for (std::size_t a = 0; a < 2; ++a) {
    cell.arm(arms[a]).model.chain().check_joints(*present[a]);
    am[a].hands = hand_poses(out.commands, arms[a], opt);
    if (am[a].hands.poses.empty()) continue;
    po[a].start = *present[a];
    am[a].path = plan_joint_path(cell.arm(arms[a]).model, am[a].hands.poses, po[a]);
    if (!am[a].path.ok()) {
      const std::size_t w = am[a].path.failed_waypoint;
      const Eigen::Vector3d p = am[a].hands.poses[w].translation();
      char buf[128];
      std::snprintf(buf, sizeof buf, "hand pose %zu at (%.3f, %.3f, %.3f) m, yaw %.1f deg", w + 1,
                    p.x(), p.y(), p.z(), am[a].hands.yaw[w] * 180 / std::numbers::pi);
      const std::size_t ci = am[a].hands.command[w];
      out.status = am[a].path.status;
      out.failure = to_string(arms[a]) + " arm: command " + std::to_string(ci + 1) + " (" +
                    to_string(out.commands[ci]) + "), " + buf + ": " +
                    std::string(to_string(am[a].path.status));
      out.hands = {std::move(am[0].hands), std::move(am[1].hands)};
      out.paths = {std::move(am[0].path), std::move(am[1].path)};
      return out;
    }
    am[a].full = detail::full_trajectory(cell.arm(arms[a]), *present[a], am[a].path.trajectory, opt);
  }
  const auto evaluate = [&](const detail::arm_motion& m, const detail::arm_motion& h,
                            std::vector<motion_action>& actions, double stop_below) {
    actions = detail::cut_actions(cell, out.commands, {&m, &h}, opt);
    return check_clearance(cell, actions, main_q, helper_q, capsules, stop_below);
  };
  out.clearance = evaluate(am[0], am[1], out.actions, -std::numeric_limits<double>::infinity());
  if (!out.clearance.ok(opt.min_clearance) && !am[0].hands.poses.empty() &&
      !am[1].hands.poses.empty() && opt.clearance_search > 0) {
    // The redundancy against the clearance: other start candidates of the helper, then of the
    // main arm with each of the helper's.
    const auto candidates = [&](std::size_t a) {
      std::vector<detail::arm_motion> c;
      joint_path_options o = po[a];
      o.algorithm = joint_path_algorithm::fast;
      o.branch = am[a].path.branch;  // other elbows, not other branches (docs/manipulation.md)
      o.starts_per_interval = 4;
      joint_path_search s(cell.arm(arms[a]).model, am[a].hands.poses, o);
      while (c.size() < opt.clearance_search) {
        std::optional<joint_path_result> r = s.next();
        if (!r) break;
        if (r->trajectory.q.front() == am[a].path.trajectory.q.front()) continue;  // the first
        detail::arm_motion x{am[a].hands, std::move(*r), {}};
        x.full = detail::full_trajectory(cell.arm(arms[a]), *present[a], x.path.trajectory, opt);
        c.push_back(std::move(x));
      }
      return c;
    };
    std::array<const detail::arm_motion*, 2> best{&am[0], &am[1]};
    double best_gap = detail::smallest_gap(out.clearance);
    std::vector<motion_action> actions;
    bool found = false;
    const std::vector<detail::arm_motion> helpers = candidates(1);
    const auto try_pair = [&](const detail::arm_motion& m, const detail::arm_motion& h) {
      const clearance_report c = evaluate(m, h, actions, best_gap);
      if (detail::smallest_gap(c) > best_gap) {
        best_gap = detail::smallest_gap(c);
        best = {&m, &h};
        out.clearance = c;
        out.actions = std::move(actions);
      }
      return c.ok(opt.min_clearance);
    };
    for (const detail::arm_motion& h : helpers)
      if ((found = try_pair(am[0], h))) break;
    std::vector<detail::arm_motion> mains;
    if (!found) {
      mains = candidates(0);
      for (const detail::arm_motion& m : mains) {
        if ((found = try_pair(m, am[1]))) break;
        for (const detail::arm_motion& h : helpers)
          if ((found = try_pair(m, h))) break;
        if (found) break;
      }
    }
    std::array<detail::arm_motion, 2> chosen{*best[0], *best[1]};
    am = std::move(chosen);
  }
  out.hands = {std::move(am[0].hands), std::move(am[1].hands)};
  out.paths = {std::move(am[0].path), std::move(am[1].path)};
  if (!out.clearance.ok(opt.min_clearance))
    out.failure = detail::clearance_failure(out.clearance, opt.min_clearance);
  return out;
}

/// The outcome of `execute_motion`.
struct execution_result {
  bool ok = true;
  std::size_t action = 0;  ///< the action that failed
  std::string message;     ///< names the arm, the command and what the backend said
};

/// Executes a planned motion on the two arms' backends, action by action, stopping at the first
/// trajectory that does not complete or grasp that holds nothing. A motion that is not `ok()` —
/// not planned, or whose arms come closer than its margin — is not started: the result says
/// why (`step_motion::failure`) and nothing moves.
template <RobotBackend MainB, RobotBackend HelperB>
execution_result execute_motion(const step_motion& m, MainB& main, HelperB& helper) {
  execution_result r;
  if (!m.ok())
    return {false, 0, "not executed: " + (m.failure.empty() ? std::string("the motion is not planned") : m.failure)};
  for (std::size_t i = 0; i < m.actions.size(); ++i) {
    const motion_action& a = m.actions[i];
    const std::string who = to_string(a.arm) + " arm, command " + std::to_string(a.command + 1) +
                            " (" + to_string(m.commands[a.command]) + "): ";
    if (const auto* t = std::get_if<joint_trajectory>(&a.what)) {
      const motion_result mr = a.arm == arm_id::main ? main.execute(*t) : helper.execute(*t);
      if (!mr.ok()) return {false, i, who + (mr.message.empty() ? "motion failed" : mr.message)};
    } else {
      const gripper_action g = std::get<gripper_action>(a.what);
      const gripper_result gr = a.arm == arm_id::main ? main.gripper(g) : helper.gripper(g);
      if (g == gripper_action::close && !gr.holding)
        return {false, i, who + "nothing grasped" + (gr.message.empty() ? "" : ": " + gr.message)};
    }
  }
  return r;
}

}  // namespace kpo
