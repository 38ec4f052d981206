// An under-crossing planned by the library and executed by the simulated arms
// (docs/manipulation.md#under-crossings): the helper lifts the crossed strand and carries it
// aside, the main arm drags the terminal at table level through C to D and goes home, the
// helper lays the strand back over C. Read from the simulator's centre line, the rope then has
// exactly one new crossing, the terminal under the strand, and the rope stayed whole.
// Regression: execution was refused at the main arm's release — its open fingers touched the
// table on the way home, a joint line that dipped 9 cm (docs/manipulation.md#the-way-home).
#include <catch2/catch.hpp>

#include "kpo/geometry/centreline.hpp"
#include "kpo/manipulation.hpp"
#include "kpo/sim/mujoco/arm.hpp"
#include "kpo/sim/mujoco/world.hpp"
#include "kpo/topology.hpp"
#include "support.hpp"

using namespace kpo;
using namespace kpo::test_mj;

TEST_CASE("mujoco under-crossing: the library's lift-and-swing-aside choreography passes the "
          "terminal under the strand",
          "[mujoco]") {
  const workcell cell = default_workcell();
  mujoco_world w;
  w.place_rope(c_shape());
  w.advance(0.5);
  const std::vector<Eigen::Vector3d> before = w.centreline();
  const kdata present = w.rope_kdata();
  REQUIRE(passage_count(present) == 0);
  // The start terminal (at (0.42, 0.10)) across the C's lower strand at x ≈ 0.61, heading −y.
  cross_parameters c;
  c.terminal = rope_terminal::start;
  c.segment = 1;
  c.position = 0.85;
  c.direction = level::lower;
  c.argument = 90;
  c.length = 0.3;
  plan pl;
  pl.states.resize(2);
  pl.steps.push_back({{}, c});
  const centreline_heights heights{before};
  step_options so;
  so.motion.transit_floor = 0.02;  // the way home keeps the hand above the table
  const step_plan sp = plan_step_motion(pl, 1, present, heights, cell, w.joints(arm_id::main),
                                        w.joints(arm_id::helper), so);
  INFO(sp.failure());
  REQUIRE(sp.ok());
  CHECK(std::min(sp.motion.clearance.min_link, sp.motion.clearance.min_hand) >= 0.02);
  mujoco_arm main(w, arm_id::main), helper(w, arm_id::helper);
  const execution_result r = execute_motion(sp.motion, main, helper);
  INFO(r.message);
  REQUIRE(r.ok);
  w.advance(0.5);
  const std::vector<Eigen::Vector3d> after = w.centreline();
  const pdata p = kdata_to_pdata(kdata_from_centreline(after));
  CAPTURE(p.to_string());
  REQUIRE(p.crossings() == 1);
  // The terminal's passage (the first met from the start tip) is the lower one.
  const auto xs = find_self_crossings(after);
  REQUIRE(xs.size() == 1);
  CHECK(xs[0].first_chord < after.size() / 4);
  CHECK(xs[0].first_z < xs[0].second_z);
  const rope_integrity& ri = w.run_integrity();
  CAPTURE(ri.min_gap_radii, ri.length_error, ri.overflow);
  CHECK(ri.ok());
}

// Regression: the cause of the refusal above. The main arm's configuration at the under-crossing's
// release (as planned from upright joints) and the workcell's home differ in arm angle; the
// straight joint line between them dipped the hand 9 cm (a rise of 15 cm first still left the
// fingers 3 mm in the table). The way home keeps the hand above the floor now.
TEST_CASE("mujoco under-crossing: the way home from the release keeps the hand above the table",
          "[mujoco]") {
  const workcell cell = default_workcell();
  const auto& arm = cell.arm(arm_id::main);
  Eigen::VectorXd q(7);
  q << -0.556, 0.922, 0.422, 1.627, -0.526, 0.707, -1.445;  // 5 cm above D, hand down
  motion_options opt;
  opt.transit_floor = 0.02;
  REQUIRE(detail::hand_low(arm.model, q, opt.hand_radius) > 0.04);
  const joint_trajectory bare = detail::joint_line(q, arm.home, opt.path.max_joint_step);
  CHECK(detail::line_low(arm.model, bare, opt.hand_radius) < 0);  // through the table
  const joint_trajectory home = detail::clear_joint_move(arm.model, q, arm.home, opt);
  CHECK(home.q.front() == q);
  CHECK((home.q.back() - arm.home).cwiseAbs().maxCoeff() < 1e-12);
  CHECK(detail::line_low(arm.model, home, opt.hand_radius) >= opt.transit_floor - 1e-4);
  for (std::size_t k = 0; k + 1 < home.q.size(); ++k)
    CHECK((home.q[k + 1] - home.q[k]).cwiseAbs().maxCoeff() <= opt.path.max_joint_step + 1e-9);
}
