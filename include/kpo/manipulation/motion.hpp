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
#include <memory>
#include <numbers>
#include <cstdio>
#include <optional>
#include <string>
#include <tuple>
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

namespace detail {
// The capsules of a PA10 at joints q (links 1..7, then the hand), without the joint check and
// without allocating: the same products as `serial_chain::frames`, so the same numbers.
template <class = void>
inline void fill_capsules(const pa10& arm, const Eigen::VectorXd& q, const capsule_model& m,
                          std::array<capsule, 8>& out) {
  const serial_chain<7>& ch = arm.chain();
  Eigen::Isometry3d t = ch.base();
  for (int i = 0; i < 7; ++i) {
    const Eigen::Vector3d a = t.translation();
    t = t * ch.link_transform(i, q(i));
    out[static_cast<std::size_t>(i)] = {a, t.translation(), m.link_radius[static_cast<std::size_t>(i)]};
  }
  out[7] = {t.translation(), (t * ch.tool()).translation(), m.hand_radius};
}
}  // namespace detail

/// The capsules of a PA10 at joints q: links 1..7, then the hand (index 7).
/// @throws invalid_kinematics for a malformed joint vector.
template <class = void>
[[nodiscard]] inline std::array<capsule, 8> arm_capsules(const pa10& arm, const Eigen::VectorXd& q,
                                                         const capsule_model& m = {}) {
  arm.chain().check_joints(q);
  std::array<capsule, 8> out;
  detail::fill_capsules(arm, q, m, out);
  return out;
}

namespace detail {

// An arm's capsules at one sample and each capsule's bounding sphere (centre, radius).
struct posed_arm {
  std::array<capsule, 8> c;
  std::array<Eigen::Vector3d, 8> centre;
  std::array<double, 8> radius{};
};

template <class = void>
inline void pose_arm(const pa10& arm, const Eigen::VectorXd& q, const capsule_model& m, posed_arm& out) {
  fill_capsules(arm, q, m, out.c);
  for (std::size_t i = 0; i < 8; ++i) {
    out.centre[i] = 0.5 * (out.c[i].a + out.c[i].b);
    out.radius[i] = 0.5 * (out.c[i].b - out.c[i].a).norm() + out.c[i].radius;
  }
}

// How far a point of the arm beyond joint j can move per radian of joint j: the lengths of the
// links after it and of the tool, summed (the distance from joint j's axis to any such point is
// at most that). So no capsule end point moves more than Σ_j |Δq_j|·reach[j] between two joint
// vectors (along the joint-space line between them, hence also between its ends).
template <class = void>
inline std::array<double, 7> joint_reach(const pa10& arm) {
  const serial_chain<7>& ch = arm.chain();
  std::array<double, 7> r{};
  double s = ch.tool().translation().norm();
  for (int i = 6; i >= 0; --i) {
    const dh_joint& j = ch.joint(i);
    s += std::hypot(j.a, j.d);
    r[static_cast<std::size_t>(i)] = s * (1 + 1e-12);
  }
  return r;
}

// One arm's joint samples with their posed capsules, computed on first use.
class pose_cache {
 public:
  pose_cache(const pa10& arm, const std::vector<Eigen::VectorXd>& q, const capsule_model& m)
      : arm_(&arm), q_(&q), m_(m), pose_(q.size()), have_(q.size(), 0) {}
  [[nodiscard]] const Eigen::VectorXd& joints(std::size_t k) const { return (*q_)[k]; }
  [[nodiscard]] const posed_arm& at(std::size_t k) {
    if (!have_[k]) {
      pose_arm(*arm_, (*q_)[k], m_, pose_[k]);
      have_[k] = 1;
    }
    return pose_[k];
  }
  [[nodiscard]] bool fits(const pa10& arm, const capsule_model& m) const noexcept {
    return &arm == arm_ && m.link_radius == m_.link_radius && m.hand_radius == m_.hand_radius;
  }

 private:
  const pa10* arm_;
  const std::vector<Eigen::VectorXd>* q_;
  capsule_model m_;
  std::vector<posed_arm> pose_;
  std::vector<unsigned char> have_;
};

// Samples [from, to] of one arm's `cache`, which make action `action`; the other arm stands.
struct clearance_run {
  bool main = true;
  std::size_t action = 0;
  pose_cache* cache = nullptr;
  std::size_t from = 0, to = 0;
};

// The clearance measurement of `check_clearance` over `runs`, from the poses `main0`,
// `helper0`. Exactly the report of the sample-by-sample measurement (the same pairs decide the
// same minima, in the same order), with two bounds that skip work which cannot lower a minimum:
// - at a sample that is measured, every pair whose spheres lie within the smallest gap so far
//   plus `look_ahead` gets its exact gap, the others count as that bound: L_link, L_hand are
//   lower bounds of every link and hand gap at that sample (the reference);
// - a later sample of the same run moves no capsule end point farther than D from the
//   reference, so none of its gaps is below L − D (a segment distance is 1-Lipschitz in its
//   end points). D is first bounded from the joints alone (`joint_reach`, no forward
//   kinematics), then from the end points; the sample is skipped when L − D stays above the
//   minima by `slack` (which covers rounding), and measured (the new reference) otherwise.
constexpr double clearance_look_ahead = 0.05, clearance_slack = 1e-9;

// The largest displacement of a capsule end point between two poses, squared.
template <class = void>
inline double max_shift2(const posed_arm& p, const posed_arm& q) {
  double d = (p.c[0].a - q.c[0].a).squaredNorm();
  for (std::size_t i = 0; i < 8; ++i) d = std::max(d, (p.c[i].b - q.c[i].b).squaredNorm());
  return d;
}

// Σ_j |Δq_j|·reach[j]: no end point moved farther between the joint vectors a and b.
template <class = void>
inline double joint_shift(const Eigen::VectorXd& a, const Eigen::VectorXd& b, const std::array<double, 7>& reach) {
  double d = 0;
  for (std::size_t j = 0; j < 7; ++j)
    d += std::abs(a(static_cast<Eigen::Index>(j)) - b(static_cast<Eigen::Index>(j))) * reach[j];
  return d;
}

template <class = void>
[[nodiscard]] inline clearance_report measure_clearance_in_order(const std::array<double, 7>& reach_main,
                                                        const std::array<double, 7>& reach_helper,
                                                        const posed_arm& main0, const posed_arm& helper0,
                                                        const std::vector<clearance_run>& runs,
                                                        double stop_below) {
  clearance_report rep;
  const posed_arm* pm = &main0;
  const posed_arm* ph = &helper0;
  double l_link = 0, l_hand = 0;
  const auto measure = [&](std::size_t ai, std::size_t k) {
    const double cap_link = rep.min_link + clearance_look_ahead, cap_hand = rep.min_hand + clearance_look_ahead;
    l_link = cap_link;
    l_hand = cap_hand;
    for (std::size_t i = 0; i < 8; ++i)
      for (std::size_t j = 0; j < 8; ++j) {
        const bool hand = i == 7 && j == 7;
        double& slot = hand ? rep.min_hand : rep.min_link;
        double& low = hand ? l_hand : l_link;
        const double d2 = (pm->centre[i] - ph->centre[j]).squaredNorm();
        const double reach = (hand ? cap_hand : cap_link) + pm->radius[i] + ph->radius[j];
        if (d2 >= reach * reach) continue;  // the gap is at least the cap
        const double g = segment_distance(pm->c[i].a, pm->c[i].b, ph->c[j].a, ph->c[j].b) -
                         pm->c[i].radius - ph->c[j].radius;
        low = std::min(low, g);
        // the sample-by-sample rule: a pair whose spheres are farther apart than the smallest
        // gap so far cannot lower it and is not measured
        const double bound = slot + pm->radius[i] + ph->radius[j];
        if (d2 >= bound * bound) continue;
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
  // the largest shift that keeps every gap above the minima
  const auto room = [&] {
    return std::min(l_link - rep.min_link, l_hand - rep.min_hand) - clearance_slack;
  };
  measure(0, 0);
  for (const clearance_run& r : runs) {
    const std::array<double, 7>& reach = r.main ? reach_main : reach_helper;
    const posed_arm*& moving = r.main ? pm : ph;
    std::size_t ref = r.from;
    moving = &r.cache->at(ref);
    measure(r.action, 0);
    if (std::min(rep.min_link, rep.min_hand) < stop_below) return rep;
    double free = room();
    for (std::size_t k = r.from + 1; k <= r.to; ++k) {
      if (free > 0) {
        if (joint_shift(r.cache->joints(k), r.cache->joints(ref), reach) < free) continue;
        if (max_shift2(r.cache->at(k), r.cache->at(ref)) < free * free) continue;
      }
      ref = k;
      moving = &r.cache->at(k);
      measure(r.action, k - r.from);
      if (std::min(rep.min_link, rep.min_hand) < stop_below) return rep;
      free = room();
    }
    moving = &r.cache->at(r.to);
  }
  return rep;
}

// The standing arm's pose during each run (the other arm's last pose before it).
template <class = void>
inline std::vector<const posed_arm*> standing_poses(const posed_arm& main0, const posed_arm& helper0,
                                                    const std::vector<clearance_run>& runs) {
  std::vector<const posed_arm*> other(runs.size());
  const posed_arm* pm = &main0;
  const posed_arm* ph = &helper0;
  for (std::size_t i = 0; i < runs.size(); ++i) {
    other[i] = runs[i].main ? ph : pm;
    (runs[i].main ? pm : ph) = &runs[i].cache->at(runs[i].to);
  }
  return other;
}

// The report of `measure_clearance_in_order` without a stop, in two passes that need not
// measure the samples in order:
// 1. the two minima: every 8th sample of each run first (so that the minima so far are near
//    the final ones), then every sample in order, skipped by the bounds of
//    `measure_clearance_in_order` against the minima so far — each minimum is the smallest gap
//    of its kind over every pair the in-order measurement considers (it skips only pairs that
//    cannot lower its minimum);
// 2. where: the first sample and pair, in the in-order measurement's order, whose gap is the
//    smallest of both minima (the later of the two kinds' first ones when both minima are
//    equal) — there the in-order measurement made its last update of the place.
template <class = void>
[[nodiscard]] inline clearance_report smallest_clearance(const std::array<double, 7>& reach_main,
                                                         const std::array<double, 7>& reach_helper,
                                                         const posed_arm& main0, const posed_arm& helper0,
                                                         const std::vector<clearance_run>& runs) {
  const std::vector<const posed_arm*> other = standing_poses(main0, helper0, runs);
  double min_link = std::numeric_limits<double>::infinity(), min_hand = min_link;
  double l_link = 0, l_hand = 0;
  // Lowers the minima by the pose pair's gaps; l_link, l_hand bound its gaps from below.
  const auto measure = [&](const posed_arm& pm, const posed_arm& ph) {
    const double cap_link = min_link + clearance_look_ahead, cap_hand = min_hand + clearance_look_ahead;
    l_link = cap_link;
    l_hand = cap_hand;
    for (std::size_t i = 0; i < 8; ++i)
      for (std::size_t j = 0; j < 8; ++j) {
        const bool hand = i == 7 && j == 7;
        const double d2 = (pm.centre[i] - ph.centre[j]).squaredNorm();
        const double reach = (hand ? cap_hand : cap_link) + pm.radius[i] + ph.radius[j];
        if (d2 >= reach * reach) continue;
        const double g =
            segment_distance(pm.c[i].a, pm.c[i].b, ph.c[j].a, ph.c[j].b) - pm.c[i].radius - ph.c[j].radius;
        double& low = hand ? l_hand : l_link;
        double& slot = hand ? min_hand : min_link;
        low = std::min(low, g);
        slot = std::min(slot, g);
      }
  };
  const auto pair_at = [&](const clearance_run& r, std::size_t ri, std::size_t k)
      -> std::pair<const posed_arm*, const posed_arm*> {
    const posed_arm* p = &r.cache->at(k);
    return r.main ? std::pair{p, other[ri]} : std::pair{other[ri], p};
  };
  // Every sample of the runs in order, skipping those whose gaps stay above what `room` allows
  // after the last one measured; `visit` measures one and returns true to stop.
  const auto sweep = [&](const auto& room, const auto& visit) {
    for (std::size_t ri = 0; ri < runs.size(); ++ri) {
      const clearance_run& r = runs[ri];
      const std::array<double, 7>& reach = r.main ? reach_main : reach_helper;
      std::size_t ref = r.from;
      if (visit(ri, ref)) return;
      double free = room();
      for (std::size_t k = r.from + 1; k <= r.to; ++k) {
        if (free > 0) {
          if (joint_shift(r.cache->joints(k), r.cache->joints(ref), reach) < free) continue;
          if (max_shift2(r.cache->at(k), r.cache->at(ref)) < free * free) continue;
        }
        ref = k;
        if (visit(ri, k)) return;
        free = room();
      }
    }
  };
  // 1. the minima
  measure(main0, helper0);
  for (std::size_t ri = 0; ri < runs.size(); ++ri)
    for (std::size_t k = runs[ri].from;; k += 8) {
      k = std::min(k, runs[ri].to);
      const auto [pm, ph] = pair_at(runs[ri], ri, k);
      measure(*pm, *ph);
      if (k == runs[ri].to) break;
    }
  sweep([&] { return std::min(l_link - min_link, l_hand - min_hand) - clearance_slack; },
        [&](std::size_t ri, std::size_t k) {
          const auto [pm, ph] = pair_at(runs[ri], ri, k);
          measure(*pm, *ph);
          return false;
        });
  clearance_report rep;
  rep.min_link = min_link;
  rep.min_hand = min_hand;
  const double m = std::min(min_link, min_hand);
  if (!std::isfinite(m)) return rep;
  // 2. where: the first pair of kind `hand` at gap m, in order
  struct place {
    bool found = false;
    std::size_t action = 0, sample = 0, i = 0, j = 0;
    std::size_t run = 0, k = 0;  // the order: run + 1 (0: the present poses), sample
  };
  const auto first_at = [&](bool want_hand) {
    place p;
    double low = 0;
    // the pose pair's first pair of the wanted kind at gap m, if any; `low` bounds its gaps
    const auto look = [&](const posed_arm& pm, const posed_arm& ph, std::size_t action,
                          std::size_t sample, std::size_t run, std::size_t k) {
      low = m + clearance_look_ahead;
      for (std::size_t i = 0; i < 8; ++i)
        for (std::size_t j = 0; j < 8; ++j) {
          const bool hand = i == 7 && j == 7;
          if (hand != want_hand) continue;
          const double d2 = (pm.centre[i] - ph.centre[j]).squaredNorm();
          const double reach = m + clearance_look_ahead + pm.radius[i] + ph.radius[j];
          if (d2 >= reach * reach) continue;
          const double g =
              segment_distance(pm.c[i].a, pm.c[i].b, ph.c[j].a, ph.c[j].b) - pm.c[i].radius - ph.c[j].radius;
          low = std::min(low, g);
          if (g == m) {
            p = {true, action, sample, i, j, run, k};
            return true;
          }
        }
      return false;
    };
    if (look(main0, helper0, 0, 0, 0, 0)) return p;
    sweep([&] { return low - m - clearance_slack; },
          [&](std::size_t ri, std::size_t k) {
            const auto [pm, ph] = pair_at(runs[ri], ri, k);
            return look(*pm, *ph, runs[ri].action, k - runs[ri].from, ri + 1, k);
          });
    return p;
  };
  place at;
  if (min_link == min_hand) {
    const place a = first_at(false), b = first_at(true);
    const auto key = [](const place& x) { return std::tuple{x.run, x.k, x.i * 8 + x.j}; };
    at = !a.found ? b : !b.found ? a : (key(a) > key(b) ? a : b);
  } else {
    at = first_at(min_hand < min_link);
  }
  if (at.found) {
    rep.action = at.action;
    rep.sample = at.sample;
    const auto name = [](std::size_t x) {
      return x == 7 ? std::string("hand") : "link " + std::to_string(x + 1);
    };
    rep.where = "main " + name(at.i) + " - helper " + name(at.j);
  }
  return rep;
}

// The report of measuring every pair at every sample (`check_clearance`): in order with a stop,
// else in two passes.
template <class = void>
[[nodiscard]] inline clearance_report measure_clearance(const std::array<double, 7>& reach_main,
                                                        const std::array<double, 7>& reach_helper,
                                                        const posed_arm& main0, const posed_arm& helper0,
                                                        const std::vector<clearance_run>& runs,
                                                        double stop_below) {
  if (stop_below > -std::numeric_limits<double>::infinity())
    return measure_clearance_in_order(reach_main, reach_helper, main0, helper0, runs, stop_below);
  return smallest_clearance(reach_main, reach_helper, main0, helper0, runs);
}

// Whether some sample of `runs` (from the poses `main0`, `helper0`) brings the arms closer than
// `t`: some gap below `t`, as the sample-by-sample measurement would find it, by the bounds of
// `measure_clearance` against `t`. The sample `hint` (a run and a sample of it, where another
// motion came closest) is measured first.
template <class = void>
[[nodiscard]] inline bool comes_below(const std::array<double, 7>& reach_main,
                                      const std::array<double, 7>& reach_helper,
                                      const posed_arm& main0, const posed_arm& helper0,
                                      const std::vector<clearance_run>& runs, double t,
                                      std::size_t hint_run, std::size_t hint_sample) {
  const double cap = t + clearance_look_ahead;
  double low = 0;
  // Does the pose pair come below t? Else `low` bounds its gaps from below.
  const auto below = [&](const posed_arm& pm, const posed_arm& ph) {
    low = cap;
    for (std::size_t i = 0; i < 8; ++i)
      for (std::size_t j = 0; j < 8; ++j) {
        const double d2 = (pm.centre[i] - ph.centre[j]).squaredNorm();
        const double reach = cap + pm.radius[i] + ph.radius[j];
        if (d2 >= reach * reach) continue;
        const double g = segment_distance(pm.c[i].a, pm.c[i].b, ph.c[j].a, ph.c[j].b) -
                         pm.c[i].radius - ph.c[j].radius;
        if (g < t) return true;
        low = std::min(low, g);
      }
    return false;
  };
  if (below(main0, helper0)) return true;
  const std::vector<const posed_arm*> other = standing_poses(main0, helper0, runs);
  if (hint_run < runs.size()) {
    const clearance_run& r = runs[hint_run];
    const std::size_t k = r.from + std::min(hint_sample, r.to - r.from);
    const posed_arm& p = r.cache->at(k);
    if (r.main ? below(p, *other[hint_run]) : below(*other[hint_run], p)) return true;
  }
  for (std::size_t ri = 0; ri < runs.size(); ++ri) {
    const clearance_run& r = runs[ri];
    const std::array<double, 7>& reach = r.main ? reach_main : reach_helper;
    const posed_arm& o = *other[ri];
    const auto at = [&](std::size_t k) {
      const posed_arm& p = r.cache->at(k);
      return r.main ? below(p, o) : below(o, p);
    };
    std::size_t ref = r.from;
    if (at(ref)) return true;
    double free = low - t - clearance_slack;
    for (std::size_t k = r.from + 1; k <= r.to; ++k) {
      if (free > 0) {
        if (joint_shift(r.cache->joints(k), r.cache->joints(ref), reach) < free) continue;
        if (max_shift2(r.cache->at(k), r.cache->at(ref)) < free * free) continue;
      }
      ref = k;
      if (at(k)) return true;
      free = low - t - clearance_slack;
    }
  }
  return false;
}

}  // namespace detail

/// The clearance of the two arms of `cell` along `actions`, executed in order from the joints
/// `main_q`, `helper_q` (one arm moves at a time; the other stands where it is): at every sample
/// of every trajectory, the gap between every link capsule of one arm and every capsule of the
/// other, and between the hands; the smallest of each and where the smallest occurs (its first
/// sample). Cost: a joint-space bound per sample, and forward kinematics and the segment
/// distances of the pairs whose bounding spheres come near only where the gap could fall below
/// the smallest so far (`detail::measure_clearance`; the minima are those of measuring every
/// pair at every sample). With `stop_below`, the check stops at the first sample whose gap is
/// smaller (the report then holds that gap, an upper bound of the smallest): for searches that
/// only compare.
/// @throws invalid_kinematics for a malformed joint vector.
template <class = void>
[[nodiscard]] inline clearance_report check_clearance(const workcell& cell,
                                                      const std::vector<motion_action>& actions,
                                                      const Eigen::VectorXd& main_q, const Eigen::VectorXd& helper_q,
                                                      const capsule_model& m = {},
                                                      double stop_below = -std::numeric_limits<double>::infinity()) {
  cell.main.model.chain().check_joints(main_q);
  cell.helper.model.chain().check_joints(helper_q);
  std::vector<detail::pose_cache> caches;
  caches.reserve(actions.size());
  std::vector<detail::clearance_run> runs;
  for (std::size_t ai = 0; ai < actions.size(); ++ai) {
    const auto* t = std::get_if<joint_trajectory>(&actions[ai].what);
    if (!t || t->q.empty()) continue;
    const bool main = actions[ai].arm == arm_id::main;
    const pa10& arm = main ? cell.main.model : cell.helper.model;
    for (const Eigen::VectorXd& q : t->q) arm.chain().check_joints(q);
    caches.emplace_back(arm, t->q, m);
    runs.push_back({main, ai, &caches.back(), 0, t->q.size() - 1});
  }
  detail::posed_arm pm, ph;
  detail::pose_arm(cell.main.model, main_q, m, pm);
  detail::pose_arm(cell.helper.model, helper_q, m, ph);
  return detail::measure_clearance(detail::joint_reach(cell.main.model),
                                   detail::joint_reach(cell.helper.model), pm, ph, runs, stop_below);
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
  // The check off (the default, −∞): the bare line, without the forward kinematics of every
  // sample that measuring it would cost each step.
  if (!(opt.transit_floor > -std::numeric_limits<double>::infinity())) return line;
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

// One arm's joint path for a list of hand poses and the whole trajectory (the transit from the
// present joints, the path, the way home, waypoints shifted), with its capsules computed on
// demand: what does not depend on the other arm, so a search may plan it once and share it.
struct arm_track {
  std::vector<Eigen::Isometry3d> poses;  // the hand poses it was planned for
  Eigen::VectorXd present;               // from these joints
  joint_path_options options;            // with these options
  bool return_home = true;
  bool reusable = true;  // false: another start candidate than plan_joint_path's
  joint_path_result path;
  joint_trajectory full;
  mutable std::optional<pose_cache> cache;
  [[nodiscard]] pose_cache& poses_of(const pa10& arm, const capsule_model& m) const {
    if (!cache || !cache->fits(arm, m)) cache.emplace(arm, full.q, m);
    return *cache;
  }
};

// One arm's part of a motion: its hand poses (indexed into this motion's commands) and its track.
struct arm_motion {
  hand_path hands;
  std::shared_ptr<const arm_track> track;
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

template <class = void>
inline std::shared_ptr<const arm_track> make_track(const workcell_arm<pa10>& arm,
                                                   const std::vector<Eigen::Isometry3d>& poses,
                                                   const Eigen::VectorXd& present, joint_path_result path,
                                                   const motion_options& opt, bool reusable = true) {
  auto t = std::make_shared<arm_track>();
  t->reusable = reusable;
  t->poses = poses;
  t->present = present;
  t->options = opt.path;
  t->return_home = opt.return_home;
  t->path = std::move(path);
  if (t->path.ok()) t->full = full_trajectory(arm, present, t->path.trajectory, opt);
  return t;
}

// One action of a motion before it is made: a gripper action, or samples [from, to] of the
// arm's whole trajectory.
struct action_piece {
  std::size_t arm = 0;  // 0 main, 1 helper
  std::size_t command = 0;
  bool gripper = false;
  gripper_action g = gripper_action::open;
  std::size_t from = 0, to = 0;
};

// Cuts both arms' whole trajectories into actions in command order: one trajectory per run of
// an arm's commands between gripper actions (and between the other arm's moves), so the arm
// never stops at a via point.
template <class = void>
inline std::vector<action_piece> cut_pieces(const std::vector<robot_command>& commands,
                                            const std::array<const arm_motion*, 2>& arm,
                                            const motion_options& opt) {
  std::vector<action_piece> pieces;
  std::array<std::size_t, 2> at{0, 0};    // first sample of each arm's pending trajectory
  std::array<std::size_t, 2> upto{0, 0};  // last sample it reaches so far
  std::array<std::size_t, 2> pose{0, 0};  // next pose of each arm
  std::array<std::size_t, 2> first_cmd{0, 0};
  std::array<std::size_t, 2> last_cmd{0, 0};
  for (std::size_t ci = 0; ci < commands.size(); ++ci)
    last_cmd[arm_of(commands[ci]) == arm_id::main ? 0 : 1] = ci;
  const auto flush = [&](std::size_t a) {
    if (upto[a] <= at[a]) return;
    pieces.push_back({a, first_cmd[a], false, gripper_action::open, at[a], upto[a]});
    at[a] = upto[a];
  };
  const auto piece = [&](std::size_t a, std::size_t last_pose, std::size_t ci) {
    flush(1 - a);
    if (upto[a] == at[a]) first_cmd[a] = ci;
    upto[a] = std::max(upto[a], arm[a]->track->full.waypoints[last_pose]);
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
      pieces.push_back({a, ci, true, gripper_action::open, 0, 0});
      if (last > first) piece(a, last - 1, ci);
    } else {
      if (last > first) piece(a, last - 1, ci);
      if (std::holds_alternative<grasp_rope>(c)) {
        flush(0);
        flush(1);
        pieces.push_back({a, ci, true, gripper_action::close, 0, 0});
      }
    }
    if (opt.return_home && ci == last_cmd[a]) {  // the way home joins the arm's last piece
      flush(1 - a);
      if (upto[a] == at[a]) first_cmd[a] = ci;
      upto[a] = arm[a]->track->full.q.size() - 1;
    }
  }
  flush(0);
  flush(1);
  return pieces;
}

// The actions of the pieces: trajectories sliced from the whole ones and timed.
template <class = void>
inline std::vector<motion_action> make_actions(const workcell& cell, const std::vector<action_piece>& pieces,
                                               const std::array<const arm_motion*, 2>& arm,
                                               const motion_options& opt) {
  const std::array<arm_id, 2> arms{arm_id::main, arm_id::helper};
  std::vector<motion_action> actions;
  actions.reserve(pieces.size());
  for (const action_piece& p : pieces) {
    if (p.gripper) {
      actions.push_back({arms[p.arm], p.command, p.g});
      continue;
    }
    joint_trajectory s = slice(arm[p.arm]->track->full, p.from, p.to);
    time_from_speeds(s, cell.arm(arms[p.arm]).model.max_speeds(), opt.path);
    actions.push_back({arms[p.arm], p.command, std::move(s)});
  }
  return actions;
}

// The clearance runs of the pieces' trajectories.
template <class = void>
inline std::vector<clearance_run> runs_of(const workcell& cell, const std::vector<action_piece>& pieces,
                                          const std::array<const arm_motion*, 2>& arm,
                                          const capsule_model& m) {
  std::vector<clearance_run> runs;
  runs.reserve(pieces.size());
  for (std::size_t i = 0; i < pieces.size(); ++i) {
    const action_piece& p = pieces[i];
    if (p.gripper) continue;
    const pa10& model = p.arm == 0 ? cell.main.model : cell.helper.model;
    runs.push_back({p.arm == 0, i, &arm[p.arm]->track->poses_of(model, m), p.from, p.to});
  }
  return runs;
}

// The clearance of the actions the pieces make, from the arms' present joints (`check_clearance`).
template <class = void>
inline clearance_report clearance_of(const workcell& cell, const std::vector<action_piece>& pieces,
                                     const std::array<const arm_motion*, 2>& arm,
                                     const posed_arm& main0, const posed_arm& helper0,
                                     const std::array<std::array<double, 7>, 2>& reach,
                                     const capsule_model& m, double stop_below) {
  return measure_clearance(reach[0], reach[1], main0, helper0, runs_of(cell, pieces, arm, m), stop_below);
}

// Whether those actions bring the arms closer than `t` (`comes_below`), looking first where
// the report `hint` of another motion of the same commands found its smallest gap.
template <class = void>
inline bool clearance_below(const workcell& cell, const std::vector<action_piece>& pieces,
                            const std::array<const arm_motion*, 2>& arm, const posed_arm& main0,
                            const posed_arm& helper0, const std::array<std::array<double, 7>, 2>& reach,
                            const capsule_model& m, double t, const clearance_report& hint) {
  const std::vector<clearance_run> runs = runs_of(cell, pieces, arm, m);
  std::size_t hr = runs.size();
  for (std::size_t i = 0; i < runs.size(); ++i)
    if (runs[i].action == hint.action) hr = i;
  return comes_below(reach[0], reach[1], main0, helper0, runs, t, hr, hint.sample);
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

// What a search that calls `plan_motion_with` repeatedly knows.
struct motion_hints {
  // The clearance of these commands' first paths, measured by an earlier call on the same tracks.
  const clearance_report* known = nullptr;
  // Without the elbow search: a motion whose arms come closer than this is of no interest; its
  // report then only says so (a gap below it, not the smallest). Looked for first where
  // `closest` (another motion's report) came closest.
  double worse_than = -std::numeric_limits<double>::infinity();
  const clearance_report* closest = nullptr;
};

// Whether `t` was planned for exactly these poses from these joints with these options (so it
// can be reused).
template <class = void>
inline bool track_fits(const arm_track& t, const std::vector<Eigen::Isometry3d>& poses,
                       const Eigen::VectorXd& present, const motion_options& opt) {
  const joint_path_options &a = t.options, &b = opt.path;
  if (!(a.max_position_step == b.max_position_step && a.max_rotation_step == b.max_rotation_step &&
        a.max_joint_step == b.max_joint_step && a.symmetric_yaw == b.symmetric_yaw &&
        a.speed_scale == b.speed_scale && a.min_sample_time == b.min_sample_time &&
        a.algorithm == b.algorithm && a.interpolation_tolerance == b.interpolation_tolerance &&
        a.interpolation_rotation_tolerance == b.interpolation_rotation_tolerance &&
        a.max_interpolated_run == b.max_interpolated_run && a.branch == b.branch &&
        a.starts_per_interval == b.starts_per_interval && t.return_home == opt.return_home &&
        t.reusable))
    return false;
  if (t.poses.size() != poses.size() || t.present.size() != present.size() || t.present != present)
    return false;
  for (std::size_t i = 0; i < poses.size(); ++i)
    if (!(t.poses[i].matrix() == poses[i].matrix())) return false;
  return true;
}

// `plan_motion`, reusing the tracks in `tracks` that were planned for the same hand poses from
// the same joints with the same options, and leaving there the tracks of the motion returned
// (for a later call). With `paths_only`, stops after the joint paths (no actions, no clearance).
// `hints` (`motion_hints`) save measurements a search has made or does not need.
template <class = void>
[[nodiscard]] inline step_motion plan_motion_with(const workcell& cell, std::vector<robot_command> commands,
                                                  const Eigen::VectorXd& main_q,
                                                  const Eigen::VectorXd& helper_q,
                                                  const motion_options& opt, const capsule_model& capsules,
                                                  std::array<std::shared_ptr<const arm_track>, 2>& tracks,
                                                  bool paths_only = false, const motion_hints& hints = {}) {
  if (!std::isfinite(opt.min_clearance))
    raise<invalid_kinematics>("min_clearance must be a finite number");
  step_motion out;
  out.commands = std::move(commands);
  out.min_clearance = opt.min_clearance;
  const std::array<arm_id, 2> arms{arm_id::main, arm_id::helper};
  const std::array<const Eigen::VectorXd*, 2> present{&main_q, &helper_q};
  std::array<arm_motion, 2> am;
  std::array<joint_path_options, 2> po{opt.path, opt.path};
  for (std::size_t a = 0; a < 2; ++a) {
    cell.arm(arms[a]).model.chain().check_joints(*present[a]);
    am[a].hands = hand_poses(out.commands, arms[a], opt);
    if (am[a].hands.poses.empty()) {
      am[a].track = std::make_shared<arm_track>();
      continue;
    }
    po[a].start = *present[a];
    if (tracks[a] && track_fits(*tracks[a], am[a].hands.poses, *present[a], opt)) {
      am[a].track = tracks[a];
    } else {
      am[a].track = make_track(cell.arm(arms[a]), am[a].hands.poses, *present[a],
                               plan_joint_path(cell.arm(arms[a]).model, am[a].hands.poses, po[a]), opt);
      tracks[a] = am[a].track;
    }
    const joint_path_result& path = am[a].track->path;
    if (!path.ok()) {
      const std::size_t w = path.failed_waypoint;
      const Eigen::Vector3d p = am[a].hands.poses[w].translation();
      char buf[128];
      std::snprintf(buf, sizeof buf, "hand pose %zu at (%.3f, %.3f, %.3f) m, yaw %.1f deg", w + 1,
                    p.x(), p.y(), p.z(), am[a].hands.yaw[w] * 180 / std::numbers::pi);
      const std::size_t ci = am[a].hands.command[w];
      out.status = path.status;
      out.failure = to_string(arms[a]) + " arm: command " + std::to_string(ci + 1) + " (" +
                    to_string(out.commands[ci]) + "), " + buf + ": " +
                    std::string(to_string(path.status));
      out.hands = {std::move(am[0].hands), std::move(am[1].hands)};
      out.paths = {am[0].track ? am[0].track->path : joint_path_result{},
                   am[1].track ? am[1].track->path : joint_path_result{}};
      return out;
    }
  }
  if (paths_only) {
    out.hands = {std::move(am[0].hands), std::move(am[1].hands)};
    out.paths = {am[0].track->path, am[1].track->path};
    return out;
  }
  posed_arm main0, helper0;
  pose_arm(cell.main.model, main_q, capsules, main0);
  pose_arm(cell.helper.model, helper_q, capsules, helper0);
  const std::array<std::array<double, 7>, 2> reach{joint_reach(cell.main.model), joint_reach(cell.helper.model)};
  const auto evaluate = [&](const arm_motion& m, const arm_motion& h, std::vector<action_piece>& pieces,
                            double stop_below) {
    pieces = cut_pieces(out.commands, {&m, &h}, opt);
    return clearance_of(cell, pieces, {&m, &h}, main0, helper0, reach, capsules, stop_below);
  };
  std::vector<action_piece> pieces = cut_pieces(out.commands, {&am[0], &am[1]}, opt);
  if (hints.known) {
    out.clearance = *hints.known;
  } else if (opt.clearance_search == 0 && std::isfinite(hints.worse_than) &&
             clearance_below(cell, pieces, {&am[0], &am[1]}, main0, helper0, reach, capsules,
                             hints.worse_than, hints.closest ? *hints.closest : clearance_report{})) {
    out.clearance.min_link = out.clearance.min_hand =
        std::nextafter(hints.worse_than, -std::numeric_limits<double>::infinity());
    out.clearance.where = "not measured: closer than the gap of interest";
  } else {
    out.clearance = evaluate(am[0], am[1], pieces, -std::numeric_limits<double>::infinity());
  }
  std::array<const arm_motion*, 2> best{&am[0], &am[1]};
  std::vector<action_piece> best_pieces = pieces;
  std::vector<arm_motion> helpers, mains;
  if (!out.clearance.ok(opt.min_clearance) && !am[0].hands.poses.empty() &&
      !am[1].hands.poses.empty() && opt.clearance_search > 0) {
    // The redundancy against the clearance: other start candidates of the helper, then of the
    // main arm with each of the helper's. The candidates are tracked as they are needed.
    struct source {
      std::optional<joint_path_search> search;
      bool done = false;
    };
    std::array<source, 2> src;
    const auto next_candidate = [&](std::size_t a, std::vector<arm_motion>& into) {
      if (into.size() >= opt.clearance_search || src[a].done) return false;
      if (!src[a].search) {
        joint_path_options o = po[a];
        o.algorithm = joint_path_algorithm::fast;
        o.branch = am[a].track->path.branch;  // other elbows, not other branches (docs/manipulation.md)
        o.starts_per_interval = 4;
        src[a].search.emplace(cell.arm(arms[a]).model, am[a].hands.poses, o);
      }
      for (;;) {
        std::optional<joint_path_result> r = src[a].search->next();
        if (!r) {
          src[a].done = true;
          return false;
        }
        if (r->trajectory.q.front() == am[a].track->path.trajectory.q.front()) continue;  // the first
        into.push_back({am[a].hands, make_track(cell.arm(arms[a]), am[a].hands.poses, *present[a],
                                                std::move(*r), opt, false)});
        return true;
      }
    };
    helpers.reserve(opt.clearance_search);
    mains.reserve(opt.clearance_search);
    double best_gap = smallest_gap(out.clearance);
    const auto try_pair = [&](const arm_motion& m, const arm_motion& h) {
      // most pairs come closer than the best so far somewhere: found by the cheap test, first
      // where the best came closest; the others are measured in full
      pieces = cut_pieces(out.commands, {&m, &h}, opt);
      if (clearance_below(cell, pieces, {&m, &h}, main0, helper0, reach, capsules, best_gap, out.clearance))
        return false;
      const clearance_report c = evaluate(m, h, pieces, -std::numeric_limits<double>::infinity());
      if (smallest_gap(c) > best_gap) {
        best_gap = smallest_gap(c);
        best = {&m, &h};
        out.clearance = c;
        best_pieces = pieces;
      }
      return c.ok(opt.min_clearance);
    };
    bool found = false;
    while (!found && next_candidate(1, helpers)) found = try_pair(am[0], helpers.back());
    while (!found && next_candidate(0, mains)) {
      const arm_motion& m = mains.back();
      if ((found = try_pair(m, am[1]))) break;
      for (const arm_motion& h : helpers)
        if ((found = try_pair(m, h))) break;
    }
  }
  out.actions = make_actions(cell, best_pieces, best, opt);
  tracks = {best[0]->track, best[1]->track};
  out.paths = {best[0]->track->path, best[1]->track->path};
  out.hands = {best[0]->hands, best[1]->hands};
  if (!out.clearance.ok(opt.min_clearance))
    out.failure = clearance_failure(out.clearance, opt.min_clearance);
  return out;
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
  std::array<std::shared_ptr<const detail::arm_track>, 2> tracks;
  return detail::plan_motion_with(cell, std::move(commands), main_q, helper_q, opt, capsules, tracks);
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
