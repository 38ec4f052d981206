// The whole PA10 pipeline from the library's parts (docs/execution.md): a demonstration's
// frames → the planner → the workcell of two PA10-7C arms → the MuJoCo world as the camera and
// the arms' controllers → the closed-loop executor. To run it on your own robot, replace the
// world's camera by your ImageSource and the mujoco_arms by your RobotBackends; keep the rest.
//
// Usage: example_50_pa10_pipeline [steps] — executes the first `steps` steps of the plan
// (default: 1, with at most two motions, to keep the test cheap; 3 runs the whole overhand).
#include <cstdio>
#include <cstdlib>
#include <vector>

#include "kpo/execution.hpp"
#include "kpo/planning/plan_from_frames.hpp"
#include "kpo/sim/knot_demonstrations.hpp"
#include "kpo/sim/mujoco/arm.hpp"
#include "kpo/sim/mujoco/camera.hpp"
#include "kpo/sim/mujoco/rope_in_state.hpp"
#include "kpo/sim/mujoco/world.hpp"
#include "kpo/sim/rope_renderer.hpp"

int main(int argc, char** argv) {
  using namespace kpo;
  // 1. A demonstration's frames: the bundled overhand, rendered as its camera saw it.
  const demonstration demo = overhand_demonstration();
  const demonstration_options dopt = bundled_demonstration_options();
  render_config rc;
  rc.width = dopt.width;
  rc.height = dopt.height;
  const rope_renderer renderer(dopt.cam, rc);
  std::vector<kpo::frame> frames;
  for (const demonstration_state& s : demo.states)
    frames.push_back(renderer.render(rope_centreline{s.centreline, {}, demo.rope_radius, 0}, 1).image);
  std::vector<frame_view> views;
  for (const kpo::frame& f : frames) views.push_back(f.view());

  // 2. The planner: frames → K-data → P-data → moves with object-level parameters.
  planning_result planned = plan_from_frames(views, dopt.cam);
  if (!planned.ok()) return std::puts("the demonstration has an unexplained step"), 1;
  plan pl = planned.plan;
  const std::size_t steps = argc > 1 ? std::strtoul(argv[1], nullptr, 10) : 1;
  if (steps < pl.steps.size()) {  // a prefix of the plan: its own last state is the goal
    pl.steps.resize(steps);
    pl.states.resize(steps + 1);
    pl.knot = over_closure_knot(pl.states.back().p);
  }
  std::printf("plan: %zu steps, knot %s\n", pl.steps.size(), pl.knot->name->c_str());

  // 3. The workcell: two PA10-7C arms resting upright, out of the camera's view.
  workcell cell = default_workcell();
  cell.main.home = Eigen::VectorXd::Zero(7);
  cell.helper.home = Eigen::VectorXd::Zero(7);
  workcell_planner planner{cell, {}, {}};
  planner.options.motion.path.speed_scale = 0.2;  // gentle moves: the rope is soft

  // 4. The MuJoCo world: the same workcell, the rope laid out like the demonstration's start.
  mujoco_world_config wc = mujoco_world_config::from(cell);
  wc.rope.links = 64;  // knots need links of about 1.5 rope diameters
  mujoco_world world(wc);
  world.place_rope(place_rope_layout(wc, demo.states[0].centreline, 7));
  world.advance(1.0);
  mujoco_top_camera camera(world);  // ImageSource
  const kpo::frame background = camera.background(1);
  mujoco_arm main(world, arm_id::main), helper(world, arm_id::helper);  // RobotBackends

  // 5. The executor: observe, plan the step on what the camera sees, execute, check, replan.
  executor_options opt;
  opt.vision.background = background.view();
  opt.clock = [&] { return world.time(); };
  if (argc < 2) opt.max_executions = 2;  // the test's run: two motions at most
  const run_record r = execute_plan(pl, camera, camera.camera_model(), main, helper, planner, opt);

  for (const executed_step& s : r.steps)
    std::printf("step %zu (%s, %s): %s %s\n", s.plan_step, s.move.c_str(), s.policy.c_str(),
                to_string(s.status).c_str(), s.failure.c_str());
  for (const run_decision& d : r.decisions) std::printf("decision: %s\n", d.text.c_str());
  std::printf("%s: seen %s, wanted %s (%s); %.1f s simulated\n",
              r.outcome.success ? "success" : "failure", r.outcome.final_knot.c_str(),
              r.outcome.target_knot.c_str(), r.outcome.message.c_str(), world.time());
  // Exit status: 0 when the run ended as the record says it did (the example demonstrates the
  // pipeline; the tie's success is measured by tests/mujoco/closed_loop_test.cpp and the
  // benchmark).
  return r.frames.empty() && r.outcome.attempted ? 1 : 0;
}
