// The closed loop in the MuJoCo world (docs/execution.md): a demonstrated overhand knot tied by
// the two simulated PA10s seeing the rope only through the top camera; a grasp released early
// and recovered by replanning; a demonstration whose knot is too small for the rope refused.
#include <catch2/catch.hpp>
#include <cstdio>
#include <cstdlib>
#include <optional>
#include <string>
#include <vector>

#include "kpo/execution.hpp"
#include "kpo/geometry/centreline.hpp"
#include "kpo/geometry/kdata_to_pdata.hpp"
#include "kpo/planning/plan_from_frames.hpp"
#include "kpo/sim/knot_demonstrations.hpp"
#include "kpo/sim/mujoco/arm.hpp"
#include "kpo/sim/mujoco/camera.hpp"
#include "kpo/sim/mujoco/rope_in_state.hpp"
#include "kpo/sim/mujoco/world.hpp"
#include "kpo/testing/closed_loop_setup.hpp"

using namespace kpo;

namespace {

// The plan of a demonstration (it must plan).
plan plan_of(const demonstration& d) {
  std::optional<plan> p = plan_of_demonstration(d);
  REQUIRE(p);
  return *p;
}

// Prints a run for the test log.
void print(const run_record& r) {
  for (const executed_step& s : r.steps)
    std::printf("step %zu attempt %d %s [%s]: %s %s\n", s.plan_step, s.attempt, s.move.c_str(),
                s.policy.c_str(), to_string(s.status).c_str(), s.failure.c_str());
  for (const run_decision& d : r.decisions) std::printf("decision (step %zu): %s\n", d.plan_step, d.text.c_str());
  std::printf("outcome: %s, final knot '%s' (target '%s'): %s\n", r.outcome.success ? "success" : "failure",
              r.outcome.final_knot.c_str(), r.outcome.target_knot.c_str(), r.outcome.message.c_str());
}

// A backend that lets go of the rope partway through its `slip_at`-th trajectory (counting
// from 1): it runs the first `fraction` of the samples, opens the gripper, then runs the rest.
struct slipping_arm {
  mujoco_arm arm;
  int slip_at = 2;
  double fraction = 0.5;
  int count = 0;
  bool slipped = false;
  [[nodiscard]] Eigen::VectorXd joints() const { return arm.joints(); }
  motion_result execute(const joint_trajectory& t) {
    ++count;
    if (count != slip_at || t.q.size() < 4) return arm.execute(t);
    const std::size_t cut = static_cast<std::size_t>(static_cast<double>(t.q.size()) * fraction);
    joint_trajectory a, b;
    for (std::size_t k = 0; k <= cut; ++k) a.time.push_back(t.time[k]), a.q.push_back(t.q[k]);
    for (std::size_t k = cut; k < t.q.size(); ++k)
      b.time.push_back(t.time[k] - t.time[cut]), b.q.push_back(t.q[k]);
    motion_result r = arm.execute(a);
    if (!r.ok()) return r;
    (void)arm.gripper(gripper_action::open);
    slipped = true;
    return arm.execute(b);
  }
  gripper_result gripper(gripper_action g) { return arm.gripper(g); }
};
static_assert(RobotBackend<slipping_arm>);

}  // namespace

TEST_CASE("closed loop: the robot ties the demonstrated overhand knot seen through its camera", "[mujoco]") {
  const workcell cell = upright_workcell();
  const mujoco_world_config cfg = closed_loop_world_config(cell);
  const demonstration demo = overhand_demonstration();
  const plan pl = plan_of(demo);
  REQUIRE(pl.knot->name == std::optional<std::string>("3_1"));
  mujoco_world world(cfg);
  world.place_rope(place_rope_layout(cfg, demo.states[0].centreline, 7));
  world.advance(1.0);
  mujoco_top_camera cam(world);
  const kpo::frame bg = cam.background(1);
  mujoco_arm main(world, arm_id::main), helper(world, arm_id::helper);
  const workcell_planner planner = closed_loop_planner(cell);
  executor_options opt;
  opt.vision.background = bg.view();
  opt.clock = [&] { return world.time(); };
  opt.max_executions = 3;  // a bounded CI cost: at most three motions
  opt.replan.max_replans = 2;
  const run_record r = execute_plan(pl, cam, cam.camera_model(), main, helper, planner, opt);
  print(r);
  std::printf("simulated %.1f s\n", world.time());
  // What holds whatever the rope did (docs/execution.md#mujoco-results): the loop judged from
  // the camera, and the camera's reading is the simulator's own.
  REQUIRE_FALSE(r.frames.empty());
  REQUIRE(r.outcome.attempted);
  CHECK(r.outcome.target_knot == "3_1");
  const pdata truth = world.rope_pdata();
  if (r.frames.back().vision_error.empty()) {
    CHECK((r.frames.back().p == truth || r.frames.back().p == truth.reversed()));
  }
  const auto k = over_closure_knot(truth);
  REQUIRE(k);
  CHECK(r.outcome.success == (r.outcome.final_knot == "3_1"));
  CHECK(r.outcome.success == (k->name == std::optional<std::string>("3_1")));
  for (const executed_step& s : r.steps) {
    CHECK(s.matched == (s.status == step_outcome::matched));
    if (s.status == step_outcome::failed || s.status == step_outcome::not_executable) CHECK_FALSE(s.failure.empty());
  }
  if (!r.outcome.success) WARN("the overhand was not tied: " + r.outcome.message);
}

TEST_CASE("closed loop: a grasp released early is seen and recovered by replanning", "[mujoco]") {
  const workcell cell = upright_workcell();
  const mujoco_world_config cfg = closed_loop_world_config(cell);
  const demonstration demo = overhand_demonstration();
  plan pl = plan_of(demo);
  // The first step only (a loop of the end over the rope): its last state is the goal.
  pl.steps.resize(1);
  pl.states.resize(2);
  pl.knot = over_closure_knot(pl.states.back().p);
  mujoco_world world(cfg);
  world.place_rope(place_rope_layout(cfg, demo.states[0].centreline, 7));
  world.advance(1.0);
  mujoco_top_camera cam(world);
  const kpo::frame bg = cam.background(1);
  // The main arm lets go just after the lift starts, in its first carrying motion (its second
  // trajectory: the first is the descent onto the grasp).
  slipping_arm main{mujoco_arm(world, arm_id::main)};
  main.fraction = 0.05;
  mujoco_arm helper(world, arm_id::helper);
  const workcell_planner planner = closed_loop_planner(cell);
  executor_options opt;
  opt.vision.background = bg.view();
  opt.clock = [&] { return world.time(); };
  opt.max_executions = 2;
  opt.replan.max_replans = 1;
  const run_record r = execute_plan(pl, cam, cam.camera_model(), main, helper, planner, opt);
  print(r);
  REQUIRE(main.slipped);
  REQUIRE(r.steps.size() >= 2);
  // The slip: the motion ran to its end (the backend reported nothing), but the camera saw the
  // rope still without its loop.
  CHECK(r.steps[0].status == step_outcome::mismatched);
  CHECK(r.steps[0].observed == std::optional<pdata>(pl.states[0].p));
  // The replanning search found the observed state in the plan, and the step was run again.
  REQUIRE(r.decisions.size() >= 2);
  CHECK_THAT(r.decisions[1].text, Catch::Contains("replanning from no crossing: found no move needed reaching plan state 0"));
  CHECK(r.steps[1].plan_step == 1);
  CHECK(r.steps[1].frame_before == r.steps[0].frame_after);
  // ... and completed it: the camera saw the loop (with the over-crossing scaled to the rope,
  // docs/closed-loop.md#over-crossing).
  CHECK(r.outcome.success);
  CHECK(r.steps.back().status == step_outcome::matched);
}

TEST_CASE("closed loop: a knot too small for the robot's rope is reported, not attempted", "[mujoco]") {
  // The overhand demonstrated at the end of a rope three times as long: a 6.6 m straight run
  // before the start terminal's part. Scaled to the robot's 0.8 m rope its loops shrink below
  // what an 8 mm rope can make.
  const demonstration demo = overhand_demonstration();
  std::vector<kdata> ks;
  for (const demonstration_state& s : demo.states) {
    const Eigen::Vector3d a = s.centreline[0], b = s.centreline[1];
    const Eigen::Vector3d u = (a - b).normalized();
    std::vector<Eigen::Vector3d> c;
    for (int i = 3300; i >= 1; --i) c.push_back(a + u * (0.002 * i));
    c.insert(c.end(), s.centreline.begin(), s.centreline.end());
    ks.push_back(kdata_from_centreline(c));
  }
  const planning_result planned = plan_from_kdata(ks);
  REQUIRE(planned.ok());
  REQUIRE(planned.plan.knot->name == std::optional<std::string>("3_1"));
  const workcell cell = upright_workcell();
  const mujoco_world_config cfg = closed_loop_world_config(cell);
  mujoco_world world(cfg);
  world.place_rope(place_rope_layout(cfg, demo.states[0].centreline, 7));
  world.advance(0.5);
  const double t0 = world.time();
  const Eigen::VectorXd q0 = world.joints(arm_id::main);
  mujoco_top_camera cam(world);
  mujoco_arm main(world, arm_id::main), helper(world, arm_id::helper);
  const workcell_planner planner = closed_loop_planner(cell);
  const run_record r = execute_plan(planned.plan, cam, cam.camera_model(), main, helper, planner);
  print(r);
  CHECK_FALSE(r.outcome.attempted);
  CHECK_FALSE(r.outcome.success);
  CHECK(r.steps.empty());
  CHECK(r.frames.empty());
  REQUIRE(r.decisions.size() == 1);
  CHECK_THAT(r.decisions[0].text, Catch::Contains("too small for this rope"));
  CHECK(world.time() == t0);  // nothing moved
  CHECK(world.joints(arm_id::main) == q0);
}
