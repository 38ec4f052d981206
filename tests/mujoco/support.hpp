// Helpers of the MuJoCo tests: hand-down poses and Cartesian straight-line moves through the
// PA10's closed-form inverse kinematics (the manipulation layer's planner is not used here, so
// that these tests check the world alone).
#pragma once

#include <Eigen/Geometry>
#include <algorithm>
#include <catch2/catch.hpp>
#include <cmath>
#include <numbers>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "kpo/robot/joint_path.hpp"
#include "kpo/sim/mujoco/world.hpp"

namespace kpo::test_mj {

// Hand down (tool z towards the table), tool x along `yaw`.
inline Eigen::Isometry3d hand_down(const Eigen::Vector3d& p, double yaw) {
  Eigen::Matrix3d r;
  const Eigen::Vector3d x(std::cos(yaw), std::sin(yaw), 0), z(0, 0, -1);
  r.col(0) = x;
  r.col(1) = z.cross(x);
  r.col(2) = z;
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  t.linear() = r;
  t.translation() = p;
  return t;
}

// A timed joint trajectory from the arm's present joints through the hand positions `via`
// (straight lines, 5 mm IK steps, hand-down at `yaw`), at most `speed` m/s and within joint
// speeds. Throws std::runtime_error naming the pose the IK cannot reach.
inline joint_trajectory line_path(const mujoco_world& w, arm_id a,
                                  const std::vector<Eigen::Vector3d>& via, double yaw,
                                  double speed = 0.15) {
  const pa10& kin = w.kinematics(a);
  joint_trajectory t;
  pa10::joint_vector q = w.joints(a);
  t.time.push_back(0);
  t.q.push_back(q);
  Eigen::Vector3d from = w.tool_pose(a).translation();
  const auto vmax = kin.max_speeds();
  for (const Eigen::Vector3d& to : via) {
    const double len = (to - from).norm();
    const int n = std::max(1, static_cast<int>(std::ceil(len / 0.005)));
    for (int i = 1; i <= n; ++i) {
      const Eigen::Vector3d p = from + (to - from) * (static_cast<double>(i) / n);
      const srs_ik_result r = kin.solve(hand_down(p, yaw), q);
      if (!r.ok())
        throw std::runtime_error("IK fails at (" + std::to_string(p.x()) + ", " +
                                 std::to_string(p.y()) + ", " + std::to_string(p.z()) + ")");
      double dt = len / n / speed;
      for (int j = 0; j < 7; ++j) dt = std::max(dt, 1.25 * std::abs(r.q(j) - q(j)) / vmax(j));
      dt = std::max(dt, 1e-3);
      t.time.push_back(t.time.back() + dt);
      t.q.push_back(r.q);
      q = r.q;
    }
    from = to;
  }
  return t;
}

}  // namespace kpo::test_mj

namespace kpo::test_mj {

// A joint-space move of arm `a` to `q` in `duration` seconds (or slower, within joint speeds).
inline joint_trajectory joint_move(const mujoco_world& w, arm_id a, const pa10::joint_vector& q,
                                   double duration = 1.0) {
  const pa10::joint_vector q0 = w.joints(a);
  const auto vmax = w.kinematics(a).max_speeds();
  for (int j = 0; j < 7; ++j)
    duration = std::max(duration, 1.25 * std::abs(q(j) - q0(j)) / vmax(j));
  joint_trajectory t;
  const int n = 20;
  for (int i = 0; i <= n; ++i) {
    const double u = static_cast<double>(i) / n, s = u * u * (3 - 2 * u);
    t.time.push_back(duration * u);
    t.q.push_back(q0 + s * (q - q0));
  }
  // Smoothstep peaks at 1.5x the mean speed: stretch the time to stay within the limits.
  for (double& x : t.time) x *= 1.5;
  return t;
}

// The hand-down configuration above `p` (maximum joint margin), for getting ready.
inline pa10::joint_vector ready(const mujoco_world& w, arm_id a, const Eigen::Vector3d& p,
                                double yaw) {
  const srs_ik_result r = w.kinematics(a).solve(hand_down(p, yaw));
  if (!r.ok()) throw std::runtime_error("no ready pose above the point");
  return r.q;
}

// Starts arm `a` of the world configuration `c` hand-down `above` metres over `p` (tool x
// along `yaw`), so that a case whose property is not the approach from upright skips it: the
// approach is seconds of simulated time with the whole rope (the world's own tests of arm
// motion are the FK, limit and table cases of world_test.cpp).
inline void start_above(mujoco_world_config& c, arm_id a, const Eigen::Vector3d& p, double yaw,
                        double above = 0.05) {
  mujoco_arm_config& arm = a == arm_id::main ? c.main : c.helper;
  const srs_ik_result r =
      pa10(arm.kinematics).solve(hand_down(p + Eigen::Vector3d(0, 0, above), yaw));
  if (!r.ok()) throw std::runtime_error("no hand-down pose above the point");
  arm.initial = r.q;
}

// A point at arc length `s` along the polyline `p`, and the unit direction there.
inline std::pair<Eigen::Vector3d, Eigen::Vector3d> along(const std::vector<Eigen::Vector3d>& p,
                                                         double s) {
  for (std::size_t i = 0; i + 1 < p.size(); ++i) {
    const double l = (p[i + 1] - p[i]).norm();
    if (s <= l || i + 2 == p.size()) {
      const Eigen::Vector3d d = (p[i + 1] - p[i]) / l;
      return {p[i] + std::min(s, l) * d, d};
    }
    s -= l;
  }
  return {p.back(), Eigen::Vector3d::UnitX()};
}

// Total length of a polyline.
inline double length(const std::vector<Eigen::Vector3d>& p) {
  double l = 0;
  for (std::size_t i = 0; i + 1 < p.size(); ++i) l += (p[i + 1] - p[i]).norm();
  return l;
}

// A C-shaped rope (no crossing): from (x0, 0.10) along +x, a half circle of radius 0.10 about
// (0.70, 0), back along y = -0.10; total `len`, at height `z`.
inline std::vector<Eigen::Vector3d> c_shape(double len = 0.8, double z = 0.006) {
  std::vector<Eigen::Vector3d> p;
  const double r = 0.10, arc = std::numbers::pi * r, top = 0.28, bottom = len - top - arc;
  for (int i = 0; i <= 56; ++i) p.emplace_back(0.70 - top + top * i / 56.0, r, z);
  for (int i = 1; i <= 60; ++i) {
    const double t = std::numbers::pi / 2 - std::numbers::pi * i / 60.0;
    p.emplace_back(0.70 + r * std::cos(t), r * std::sin(t), z);
  }
  for (int i = 1; i <= 40; ++i) p.emplace_back(0.70 - bottom * i / 40.0, -r, z);
  return p;
}

// The default world with the C-shaped rope dropped and settled (0.5 s), the main arm starting
// 5 cm above the rope's start end (arc length 2 cm, the point the grasp cases pick) and, if
// `s_helper` >= 0, the helper 5 cm above the rope at that arc length.
inline mujoco_world c_world(double s_helper = -1) {
  mujoco_world_config c;
  const std::vector<Eigen::Vector3d> shape = c_shape();
  const auto above = [&](arm_id a, double s) {
    const auto [p, d] = along(shape, s);
    start_above(c, a, {p.x(), p.y(), c.rope.radius()}, std::atan2(d.y(), d.x()));
  };
  above(arm_id::main, 0.02);
  if (s_helper >= 0) above(arm_id::helper, s_helper);
  mujoco_world w(c);
  w.place_rope(shape);
  w.advance(0.5);
  return w;
}

// Runs a motion and requires it to complete (printing why not).
inline void run(mujoco_world& w, arm_id a, const joint_trajectory& t) {
  const motion_result r = w.execute(a, t);
  INFO(r.message);
  REQUIRE(r.ok());
}

// Ready above `p` (+5 cm), down onto it (10 cm/s), close; returns the gripper's answer.
// A hand already pointing down goes there in straight lines (up first if it is low).
inline gripper_result pick(mujoco_world& w, arm_id a, const Eigen::Vector3d& p, double yaw) {
  const Eigen::Isometry3d t = w.tool_pose(a);
  const Eigen::Vector3d above = p + Eigen::Vector3d(0, 0, 0.05);
  if (t.linear().col(2).z() < -0.99) {
    const Eigen::Vector3d up(t.translation().x(), t.translation().y(),
                             std::max(t.translation().z(), above.z()));
    run(w, a, line_path(w, a, {up, above}, yaw));
  } else {
    run(w, a, joint_move(w, a, ready(w, a, p + Eigen::Vector3d(0, 0, 0.25), yaw)));
    run(w, a, line_path(w, a, {above}, yaw));
  }
  run(w, a, line_path(w, a, {p}, yaw, 0.1));
  return w.gripper(a, gripper_action::close);
}

// The rope point at arc length s and its heading (yaw of the tangent).
inline std::pair<Eigen::Vector3d, double> rope_at(const mujoco_world& w, double s) {
  const auto [p, d] = along(w.centreline(), s);
  return {p, std::atan2(d.y(), d.x())};
}

// The grasped point is where the hand's forward kinematics puts it.
inline void check_follows_hand(const mujoco_world& w, arm_id a) {
  const Eigen::Isometry3d fk = w.kinematics(a).forward(w.joints(a));
  CHECK((w.grasped_point(a) - fk * w.grasp_offset(a)).norm() < 0.002);
}

}  // namespace kpo::test_mj
