/// @file
/// One plan step on the present rope, end to end: robot-level parameters, robot commands, the
/// reach check of every commanded point and both arms' joint trajectories
/// (docs/manipulation.md).
#pragma once

#include <Eigen/Core>
#include <limits>
#include <string>
#include <vector>

#include "kpo/manipulation/commands.hpp"
#include "kpo/manipulation/motion.hpp"
#include "kpo/manipulation/parameters.hpp"
#include "kpo/manipulation/workcell.hpp"
#include "kpo/planning/plan.hpp"

namespace kpo {

/// Options of `plan_step_motion`.
struct step_options {
  robot_parameter_options parameters;
  command_options commands;
  motion_options motion;
  capsule_model capsules;
  /// Under-crossings whose arms come closer than `min_clearance` [m] try the helper's grasp
  /// on the other side of C and 1.5 and 2 times farther (`plan_step_motion`).
  bool try_helper_grasps = true;
  double min_clearance = 0.0;
};

/// A plan step made executable.
struct step_plan {
  robot_parameters parameters;
  std::vector<robot_command> commands;
  reach_report reach;  ///< the first commanded point an arm cannot reach, if any
  step_motion motion;  ///< planned only when every point is reachable
  /// True when every point is reachable and both arms' trajectories were planned.
  [[nodiscard]] bool ok() const noexcept { return reach.ok() && motion.ok(); }
  /// Why not, naming the arm, the command and the point; empty when ok().
  [[nodiscard]] std::string failure() const { return !reach.ok() ? reach.message : motion.failure; }
};

/// Step `step` (1-based) of `p` on the present rope `present` with heights from `heights`, in
/// `cell`, the arms starting at `main_q` and `helper_q`: `cross_of_step`,
/// `robot_parameters_of` (grasp and destination rules `grasp`, `dest`), `cross_commands`,
/// `check_reach` for both arms over `command_points`, then `plan_motion`; for an under-crossing
/// whose arms would touch, the other helper grasps of `step_options::try_helper_grasps`.
/// @throws invalid_command for a step out of range, a step that is not a Cross move, a
///   degenerate path or malformed options; invalid_input for a malformed K-data.
template <HeightSource H, GraspRule GR = thesis_grasp_rule, DestinationRule DR = thesis_destination_rule>
[[nodiscard]] step_plan plan_step_motion(const plan& p, int step, const kdata& present,
                                         const H& heights, const workcell& cell,
                                         const Eigen::VectorXd& main_q,
                                         const Eigen::VectorXd& helper_q,
                                         const step_options& opt = {}, const GR& grasp = {},
                                         const DR& dest = {}) {
  step_plan out;
  out.parameters = robot_parameters_of(cross_of_step(p, step), present, heights, grasp, dest,
                                       opt.parameters);
  out.commands = cross_commands(out.parameters, present, heights, opt.commands);
  for (const arm_id a : {arm_id::main, arm_id::helper}) {
    const std::vector<named_point> pts = command_points(out.commands, a, opt.motion.approach);
    out.reach = check_reach(cell, a, pts);
    if (!out.reach.ok()) return out;
  }
  out.motion = plan_motion(cell, out.commands, main_q, helper_q, opt.motion, opt.capsules);
  if (out.parameters.cross_move.direction != level::lower || !opt.try_helper_grasps ||
      (out.motion.ok() && out.motion.clearance.ok(opt.min_clearance)))
    return out;
  // Under-crossing with the arms too close: the helper's grasp on the other side of C, and
  // farther away, keeping the first plan whose arms stay clear (or the clearest one).
  const auto gap = [](const step_motion& m) {
    return m.ok() ? std::min(m.clearance.min_link, m.clearance.min_hand)
                  : -std::numeric_limits<double>::infinity();
  };
  for (const double scale : {1.0, 1.5, 2.0})
    for (const int side : {1, -1}) {
      command_options co = opt.commands;
      co.helper_offset *= scale;
      co.helper_choice = side;
      std::vector<robot_command> cmds = cross_commands(out.parameters, present, heights, co);
      if (cmds == out.commands) continue;
      reach_report rr;
      for (const arm_id a : {arm_id::main, arm_id::helper}) {
        rr = check_reach(cell, a, command_points(cmds, a, opt.motion.approach));
        if (!rr.ok()) break;
      }
      if (!rr.ok()) continue;
      step_motion m = plan_motion(cell, cmds, main_q, helper_q, opt.motion, opt.capsules);
      if (gap(m) > gap(out.motion)) {
        out.commands = std::move(cmds);
        out.motion = std::move(m);
        if (out.motion.clearance.ok(opt.min_clearance)) return out;
      }
    }
  return out;
}

}  // namespace kpo
