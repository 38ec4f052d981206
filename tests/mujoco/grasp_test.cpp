#include <catch2/catch.hpp>
#include <cstdio>

#include "kpo/geometry/centreline.hpp"
#include "kpo/sim/mujoco/arm.hpp"
#include "kpo/sim/mujoco/world.hpp"
#include "support.hpp"

using namespace kpo;
using namespace kpo::test_mj;

TEST_CASE("mujoco grasp: a gripper closed over empty table grasps nothing", "[mujoco]") {
  // Whether a rope point lies between the fingers does not depend on the link count: a coarse
  // 16-link rope, straight along y = 0, and the hand starting above the empty spot.
  const arm_id a = arm_id::main;
  mujoco_world_config c;
  c.rope.links = 16;
  start_above(c, a, {0.5, 0.2, 0.004}, 0.0);
  mujoco_world w(c);
  mujoco_arm arm(w, a);
  const gripper_result none = pick(w, a, {0.5, 0.2, 0.004}, 0.0);
  CHECK(none.closed);
  CHECK_FALSE(none.holding);
  CHECK_THAT(none.message, Catch::Contains("no rope"));
  CHECK(w.grasped_link(a) < 0);
  // Lifting moves no rope.
  const auto before = w.centreline();
  run(w, a, line_path(w, a, {{0.5, 0.2, 0.1}}, 0.0));
  const auto after = w.centreline();
  for (std::size_t i = 0; i < before.size(); ++i) CHECK((after[i] - before[i]).norm() < 1e-3);
  // Over the rope but 3 cm too high: nothing either.
  CHECK(arm.gripper(gripper_action::open).closed == false);
  CHECK_FALSE(pick(w, a, {0.5, 0.0, 0.034}, 0.0).holding);
  arm.gripper(gripper_action::open);
  // On the rope: held.
  run(w, a, line_path(w, a, {{0.5, 0.0, 0.004}}, 0.0, 0.1));
  const gripper_result held = arm.gripper(gripper_action::close);
  CHECK(held.holding);
  CHECK(w.grasped_link(a) >= 0);
  arm.gripper(gripper_action::open);
  CHECK(w.grasped_link(a) < 0);
}

TEST_CASE("mujoco grasp: lift, move and release an end moves only what physics allows",
          "[mujoco]") {
  mujoco_world w = c_world();
  const arm_id a = arm_id::main;
  const auto start = w.centreline();
  const auto [g, yaw] = rope_at(w, 0.02);
  REQUIRE(pick(w, a, g, yaw).holding);
  run(w, a, line_path(w, a, {g + Eigen::Vector3d(0, 0, 0.10)}, yaw));
  check_follows_hand(w, a);
  const Eigen::Vector3d to = g + Eigen::Vector3d(-0.04, 0.08, 0.10);
  run(w, a, line_path(w, a, {to}, yaw));
  check_follows_hand(w, a);
  run(w, a, line_path(w, a, {Eigen::Vector3d(to.x(), to.y(), g.z())}, yaw, 0.1));
  check_follows_hand(w, a);
  w.gripper(a, gripper_action::open);
  run(w, a, line_path(w, a, {Eigen::Vector3d(to.x(), to.y(), 0.1)}, yaw));
  w.advance(0.5);
  const auto end = w.centreline();
  // The grasped point went where the hand put it; the far half of the rope stayed.
  CHECK((along(end, 0.02).first.head<2>() - to.head<2>()).norm() < 0.01);
  const std::size_t far = end.size() * 3 / 4;
  for (std::size_t i = far; i < end.size(); ++i) CHECK((end[i] - start[i]).norm() < 0.005);
  CHECK(find_self_crossings(end).empty());
  CHECK(w.run_integrity().ok());
}

// The end dragged over the rope at lift height (one new crossing, the dragged part on top) is
// the first half of "mujoco camera: an end dragged over the rope ..." (camera_test.cpp), which
// goes on to read the crossing through the camera: one drag for both properties.

TEST_CASE(
    "mujoco grasp: an end dragged low under a segment held up by the helper crosses "
    "under it",
    "[mujoco]") {
  const double s_h = 0.28 + std::numbers::pi * 0.10 + 0.10;  // (0.60, -0.10) on the C
  mujoco_world w = c_world(s_h);
  const arm_id m = arm_id::main, h = arm_id::helper;
  // The helper lifts the lower strand 6 cm beside where the end will pass.
  const auto [hg, hyaw] = rope_at(w, s_h);
  REQUIRE(pick(w, h, hg, hyaw).holding);
  run(w, h, line_path(w, h, {hg + Eigen::Vector3d(0, 0, 0.06)}, hyaw, 0.1));
  const auto [g, yaw] = rope_at(w, 0.02);
  REQUIRE(pick(w, m, g, yaw).holding);
  const Eigen::Vector3d d(0.52, -0.22, g.z());
  run(w, m,
      line_path(w, m, {g + Eigen::Vector3d(0, 0, 0.006), d + Eigen::Vector3d(0, 0, 0.006), d},
                yaw));
  w.gripper(m, gripper_action::open);
  run(w, m, line_path(w, m, {d + Eigen::Vector3d(0, 0, 0.10)}, yaw));
  run(w, h, line_path(w, h, {hg}, hyaw, 0.05));
  w.gripper(h, gripper_action::open);
  run(w, h, line_path(w, h, {hg + Eigen::Vector3d(0, 0, 0.10)}, hyaw));
  w.advance(0.5);
  const auto p = w.centreline();
  const auto xs = find_self_crossings(p);
  REQUIRE(xs.size() == 1);
  CHECK(xs[0].first_chord < p.size() / 4);  // within the start terminal's quarter
  CHECK(xs[0].first_z < xs[0].second_z);
  CHECK(w.run_integrity().ok());
}
