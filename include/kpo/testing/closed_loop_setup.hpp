/// @file
/// The set-up the closed-loop tests, the success-rate benchmark and `kpo demo` share
/// (docs/closed-loop.md): the default workcell with both arms resting upright, its simulated
/// world's configuration with a 64-link rope, the plan of a demonstration, and the workcell
/// planner with the over-crossing settings scaled to the workcell's 0.8 m rope.
#pragma once

#include <Eigen/Core>
#include <algorithm>
#include <optional>
#include <vector>

#include "kpo/execution/executor.hpp"
#include "kpo/manipulation/workcell.hpp"
#include "kpo/planning/plan_from_frames.hpp"
#include "kpo/sim/demonstration.hpp"
#include "kpo/sim/mujoco/config.hpp"

namespace kpo {

/// The default workcell with both arms resting upright (all joints zero): out of the top
/// camera's view, as the loop needs (docs/execution.md).
[[nodiscard]] inline workcell upright_workcell() {
  workcell c = default_workcell();
  c.main.home = Eigen::VectorXd::Zero(7);
  c.helper.home = Eigen::VectorXd::Zero(7);
  return c;
}

/// The simulated world of `cell` with the rope in at least 64 links (knots need links of
/// about 1.5 rope diameters, docs/simulation.md).
[[nodiscard]] inline mujoco_world_config closed_loop_world_config(const workcell& cell) {
  mujoco_world_config c = mujoco_world_config::from(cell);
  c.rope.links = std::max(c.rope.links, 64);
  return c;
}

/// The plan of a demonstration from its states' exact K-data, or nullopt when a step is not
/// explained by a move.
[[nodiscard]] inline std::optional<plan> plan_of_demonstration(const demonstration& d) {
  std::vector<kdata> ks;
  for (const demonstration_state& s : d.states) ks.push_back(s.k);
  planning_result r = plan_from_kdata(ks);
  if (!r.ok()) return std::nullopt;
  return r.plan;
}

/// The planner of the closed-loop runs: the joints at 20 % of their maximum speeds and the
/// over-crossing scaled to the 0.8 m rope (docs/closed-loop.md#over-crossing): a 3 cm lift
/// instead of the thesis' 10 cm (so that the rope trailing the gripper lies along its path),
/// the grasp point put down 1.5 cm past C instead of 5 cm (so that the loop is not dragged off
/// the crossed strand), and Bézier handles of 1.5 |C − G| (so that the path swings around a
/// nearby tip instead of crossing its strand twice).
[[nodiscard]] inline workcell_planner closed_loop_planner(const workcell& cell) {
  workcell_planner p{cell, {}, {}};
  p.options.motion.path.speed_scale = 0.2;
  p.options.commands.lift = 0.03;
  p.options.parameters.path.handle = 1.5;
  p.destination_offset = 0.015;
  return p;
}

}  // namespace kpo
