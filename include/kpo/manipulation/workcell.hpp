/// @file
/// The workcell of the manipulation phase (docs/manipulation.md): two arms with their base and
/// tool poses in the table frame, the work area where the rope lies, the rope, and the check
/// that an arm reaches a list of named points hand-down.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "kpo/core/error.hpp"
#include "kpo/robot/concepts.hpp"
#include "kpo/robot/joint_path.hpp"
#include "kpo/robot/pa10.hpp"

namespace kpo {

/// Which arm of the workcell: the `main` arm moves the terminal; the `helper` arm holds the
/// crossed segment up for an under-crossing.
enum class arm_id : unsigned char { main, helper };

/// "main" or "helper".
template <class = void>
[[nodiscard]] inline std::string to_string(arm_id a) { return a == arm_id::main ? "main" : "helper"; }

/// Parses "main" / "helper". @throws invalid_command naming the text.
template <class = void>
[[nodiscard]] inline arm_id arm_from_string(const std::string& s) {
  if (s == "main") return arm_id::main;
  if (s == "helper") return arm_id::helper;
  detail::raise<invalid_command>("arm '" + s + "' is neither 'main' nor 'helper'");
}

/// The rectangle of the table where the rope lies (table frame, metres). The default is the
/// default workcell's: every point of it, edges and corners included, is reached hand-down by
/// both arms from the table to 0.20 m above it (docs/manipulation.md#the-workcell).
struct work_area {
  double x_min = 0.36, x_max = 0.84, y_min = -0.34, y_max = 0.34;
  template <class = void>
  [[nodiscard]] bool contains(const Eigen::Vector2d& p, double tol = 0.0) const noexcept {
    return p.x() >= x_min - tol && p.x() <= x_max + tol && p.y() >= y_min - tol &&
           p.y() <= y_max + tol;
  }
  template <class = void>
  [[nodiscard]] Eigen::Vector2d centre() const noexcept {
    return {0.5 * (x_min + x_max), 0.5 * (y_min + y_max)};
  }
  friend bool operator==(const work_area&, const work_area&) = default;
};

/// One arm of a workcell: its kinematics model `K` (mapping joints to the tool centre point in
/// the table frame: the base and tool poses are part of the model), the same base and tool poses
/// as data (for a simulator or a drawing), and the joints it rests at (`home`).
template <Kinematics K>
struct workcell_arm {
  K model;
  Eigen::Isometry3d base = Eigen::Isometry3d::Identity();  ///< robot base in the table frame
  Eigen::Isometry3d tool = Eigen::Isometry3d::Identity();  ///< TCP in the flange frame
  Eigen::VectorXd home;                                    ///< resting joints [rad]
};

/// A workcell: the main and helper arms, the work area, the rope (length and radius, metres).
template <Kinematics K>
struct basic_workcell {
  workcell_arm<K> main;
  workcell_arm<K> helper;
  work_area area;
  double rope_length = 0.8;
  double rope_radius = 0.004;
  /// The arm named `a`.
  template <class = void>
  [[nodiscard]] const workcell_arm<K>& arm(arm_id a) const noexcept {
    return a == arm_id::main ? main : helper;
  }
};

/// The workcell of PA10-7C arms.
using workcell = basic_workcell<pa10>;

/// A PA10-7C arm standing at `base` with tool `tool`, resting hand-down `rest_height` metres
/// above `rest_point` (the maximum-margin solution).
/// @throws invalid_kinematics if the rest pose is out of reach.
template <class = void>
[[nodiscard]] inline workcell_arm<pa10> make_pa10_arm(const Eigen::Isometry3d& base,
                                                      const Eigen::Isometry3d& tool,
                                                      const Eigen::Vector2d& rest_point,
                                                      double rest_height,
                                                      pa10_parameters params = pa10_parameters::spec()) {
  params.base = base;
  params.tool = tool;
  workcell_arm<pa10> a{pa10(params), base, tool, {}};
  srs_ik_options o;
  o.policy = srs_policy::max_margin;
  o.symmetric_yaw = true;
  const Eigen::Vector3d facing = base.linear().col(0);
  const srs_ik_result r = a.model.solve(
      hand_down_pose({rest_point.x(), rest_point.y(), rest_height}, std::atan2(facing.y(), facing.x())),
      o);
  if (!r.ok())
    detail::raise<invalid_kinematics>("workcell arm: the rest pose " + std::to_string(rest_height) +
                                      " m above (" + std::to_string(rest_point.x()) + ", " +
                                      std::to_string(rest_point.y()) + ") is " +
                                      std::string(to_string(r.status)));
  a.home = r.q;
  return a;
}

/// The default workcell (docs/manipulation.md): the main PA10-7C at (0, 0, 0) facing +x, the
/// helper at (1.2, 0, 0) facing −x, both with the parallel gripper whose fingertip centre lies
/// 0.10 m beyond the flange (tool = Tz(0.10)), resting hand-down 0.35 m above the table at
/// 0.30 m in front of their bases (clear of each other and of the work area's middle); the work
/// area x ∈ [0.36, 0.84], y ∈ [−0.34, 0.34]; the 0.8 m rope of 8 mm.
template <class = void>
[[nodiscard]] inline workcell default_workcell() {
  Eigen::Isometry3d tool = Eigen::Isometry3d::Identity();
  tool.translation() = Eigen::Vector3d(0, 0, 0.10);
  Eigen::Isometry3d main_base = Eigen::Isometry3d::Identity();
  Eigen::Isometry3d helper_base = Eigen::Isometry3d::Identity();
  helper_base.translation() = Eigen::Vector3d(1.2, 0, 0);
  helper_base.linear() = Eigen::AngleAxisd(std::numbers::pi, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  return workcell{make_pa10_arm(main_base, tool, {0.30, 0.0}, 0.35),
                  make_pa10_arm(helper_base, tool, {0.90, 0.0}, 0.35), work_area{}, 0.8, 0.004};
}

/// A point an arm must reach, with its name for messages ("grasp G", "via 2", …): position in
/// the table frame and rope direction θ [rad]; the hand reaches it hand-down with its x axis
/// along θ or θ + π.
struct named_point {
  std::string name;
  Eigen::Vector3d position = Eigen::Vector3d::Zero();
  double theta = 0;
};

/// The answer of `check_reach`: empty `failed` when every point is reachable.
struct reach_report {
  std::optional<std::size_t> failed;  ///< index of the first point out of reach
  std::string message;                ///< names the arm, the point and why
  [[nodiscard]] bool ok() const noexcept { return !failed.has_value(); }
};

namespace detail {
// The PA10: some branch has a feasible arm angle there (the home joints' branch first), and the
// closed form at the middle of its interval confirms it; else the status of the pose.
template <class = void>
inline bool reaches(const pa10& k, const Eigen::Isometry3d& pose, const Eigen::VectorXd& home,
                    ik_status& why) {
  const srs_ik& ik = k.analytic();
  const int first = home.size() == 7 ? ik.branch_of(home).index() : 0;
  for (int i = 0; i < 8; ++i) {
    const srs_branch br = srs_branch::from_index((first + i) % 8);
    for (const arm_angle_interval& iv : ik.feasible_arm_angles(pose, br, true)) {
      srs_ik_options o;
      o.branch = br;
      o.symmetric_yaw = true;
      o.arm_angle = 0.5 * (iv.lower + iv.upper);
      if (k.solve(pose, o).ok()) {
        why = ik_status::success;
        return true;
      }
    }
  }
  srs_ik_options o;
  o.arm_angle = 0.0;
  why = k.solve(pose, o).status;
  if (why == ik_status::success) why = ik_status::joint_limits;
  return false;
}
template <Kinematics K>
bool reaches(const K& k, const Eigen::Isometry3d& pose, const Eigen::VectorXd& seed,
             ik_status& why) {
  const auto r = k.inverse(pose, typename K::joint_vector(seed));
  why = r.status;
  if (r.ok()) return true;
  Eigen::Isometry3d flipped = pose;
  flipped.linear() = pose.linear() * Eigen::AngleAxisd(std::numbers::pi, Eigen::Vector3d::UnitZ());
  const auto r2 = k.inverse(flipped, typename K::joint_vector(seed));
  return r2.ok();
}
}  // namespace detail

/// Checks that arm `a` of `cell` reaches every point hand-down (tool z towards the table, tool x
/// along θ or θ + π): for the PA10 by the closed form over all branches, for another model by
/// `inverse` seeded with the arm's home joints. The first failing point is named in the message,
/// e.g. "helper arm cannot reach cross C at (0.850, 0.340, 0.004) m: unreachable".
template <Kinematics K>
[[nodiscard]] reach_report check_reach(const basic_workcell<K>& cell, arm_id a,
                                       std::span<const named_point> points) {
  const workcell_arm<K>& arm = cell.arm(a);
  reach_report rep;
  for (std::size_t i = 0; i < points.size(); ++i) {
    const named_point& p = points[i];
    ik_status why = ik_status::success;
    if (p.position.allFinite() && std::isfinite(p.theta) &&
        detail::reaches(arm.model, hand_down_pose(p.position, p.theta), arm.home, why))
      continue;
    char buf[96];
    std::snprintf(buf, sizeof buf, " at (%.3f, %.3f, %.3f) m: ", p.position.x(), p.position.y(),
                  p.position.z());
    rep.failed = i;
    rep.message = to_string(a) + " arm cannot reach " + p.name + buf +
                  std::string(p.position.allFinite() ? to_string(why) : "not finite");
    return rep;
  }
  return rep;
}

}  // namespace kpo
