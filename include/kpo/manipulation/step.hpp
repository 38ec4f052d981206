/// @file
/// One plan step on the present rope, end to end: robot-level parameters, robot commands, the
/// reach check of every commanded point and both arms' joint trajectories, with the helper's
/// grasp of an under-crossing chosen so that the arms keep clear of each other
/// (docs/manipulation.md).
#pragma once

#include <Eigen/Core>
#include <algorithm>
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
  motion_options motion;  ///< `motion.min_clearance` is the arms' margin
  capsule_model capsules;
  /// Under-crossings whose arms come closer than `motion.min_clearance` try other helper
  /// grasps (`plan_step_motion`).
  bool try_helper_grasps = true;
  /// The helper grasps tried: every `helper_step` [m] of arc along the crossed segment from
  /// `commands.helper_offset` on, on either side of C (within `commands.helper_margin`).
  double helper_step = 0.025;
  /// The arch of a helper grasp farther from C than `commands.helper_offset` rises at least
  /// this much per metre of its distance from C, so that the lifted strand still stands above
  /// the table at C.
  double arch_slope = 0.5;
  double max_arch = 0.20;  ///< [m]
  /// At most this many helper grasps are planned in full (after the cheap static test).
  std::size_t max_helper_grasps = 4;
};

/// Whether a plan step is executable, and if not, why.
enum class step_status : unsigned char {
  ok,              ///< reachable, planned, the arms clear of each other
  unreachable,     ///< a commanded point is out of an arm's reach (`step_plan::reach`)
  no_joint_path,   ///< the points are reachable but no continuous in-limit path exists
  arms_too_close,  ///< every helper grasp tried brings the arms closer than the margin
};

/// "ok", "unreachable", "no joint path", "arms too close".
[[nodiscard]] inline const char* to_string(step_status s) noexcept {
  switch (s) {
    case step_status::ok:
      return "ok";
    case step_status::unreachable:
      return "unreachable";
    case step_status::no_joint_path:
      return "no joint path";
    default:
      return "arms too close";
  }
}

/// A plan step made executable.
struct step_plan {
  robot_parameters parameters;
  std::vector<robot_command> commands;
  reach_report reach;  ///< the first commanded point an arm cannot reach, if any
  step_motion motion;  ///< the motion planned (the clearest one tried, when none keeps clear)
  step_status status = step_status::ok;
  /// True when every point is reachable, both arms' trajectories were planned and the arms keep
  /// the margin apart.
  [[nodiscard]] bool ok() const noexcept { return status == step_status::ok; }
  /// Why not, naming the arm, the command and the point, or the links and the gap; empty when
  /// ok().
  [[nodiscard]] std::string failure() const {
    switch (status) {
      case step_status::ok:
        return {};
      case step_status::unreachable:
        return reach.message;
      case step_status::arms_too_close:
        return std::string("under-crossing: ") + motion.failure;
      default:
        return motion.failure;
    }
  }
};

namespace detail {

// The main arm's hand positions along its poses, at most `step` apart.
inline std::vector<Eigen::Vector3d> hand_trace(const hand_path& h, double step) {
  std::vector<Eigen::Vector3d> out;
  for (std::size_t i = 0; i < h.poses.size(); ++i) {
    const Eigen::Vector3d b = h.poses[i].translation();
    if (i > 0) {
      const Eigen::Vector3d a = h.poses[i - 1].translation();
      const int n = std::max(1, static_cast<int>(std::ceil((b - a).norm() / step)));
      for (int k = 1; k < n; ++k) out.push_back(a + (b - a) * (static_cast<double>(k) / n));
    }
    out.push_back(b);
  }
  return out;
}

}  // namespace detail

/// Step `step` (1-based) of `p` on the present rope `present` with heights from `heights`, in
/// `cell`, the arms starting at `main_q` and `helper_q`: `cross_of_step`,
/// `robot_parameters_of` (grasp and destination rules `grasp`, `dest`), `cross_commands`, then
/// `plan_motion`; when it cannot plan, `check_reach` of both arms over `command_points` names
/// the point out of reach (`step_status::unreachable`), else the path failure
/// (`no_joint_path`).
///
/// Under-crossings: the helper's grasp H is chosen against the two arms' clearance
/// (docs/manipulation.md#under-crossings). The rule's own H is planned first; when the arms come
/// closer than `motion.min_clearance`, H is tried every `helper_step` of arc along the crossed
/// segment on either side of C (the arch rising with the distance from C, `arch_slope`), each
/// first screened statically — the helper holding the arch, joints nearest its present ones,
/// against every third sample of the main arm's path — and the passing ones planned, nearest C
/// first (at most `max_helper_grasps`); then the nearest with `plan_motion`'s elbow search.
/// When none keeps the margin, `status` is `arms_too_close` and `motion` is the clearest one
/// tried, never to be executed (`execute_motion` refuses it).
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
  const auto finish = [&](step_motion m) {
    out.motion = std::move(m);
    if (out.motion.planned()) {
      // every commanded point is a hand pose of the planned paths, unless retreat ≠ approach
      if (opt.motion.retreat != opt.motion.approach)
        for (const arm_id a : {arm_id::main, arm_id::helper})
          if (out.reach.ok())
            out.reach = check_reach(cell, a, command_points(out.commands, a, opt.motion.approach));
      out.status = !out.reach.ok()       ? step_status::unreachable
                   : out.motion.ok()     ? step_status::ok
                                         : step_status::arms_too_close;
      return out;
    }
    for (const arm_id a : {arm_id::main, arm_id::helper}) {
      out.reach = check_reach(cell, a, command_points(out.commands, a, opt.motion.approach));
      if (!out.reach.ok()) break;
    }
    out.status = out.reach.ok() ? step_status::no_joint_path : step_status::unreachable;
    return out;
  };
  const bool under = out.parameters.cross_move.direction == level::lower;
  motion_options quick = opt.motion;  // first without the elbow search (docs/manipulation.md)
  if (under && opt.try_helper_grasps) quick.clearance_search = 0;
  step_motion first = plan_motion(cell, out.commands, main_q, helper_q, quick, opt.capsules);
  if (!under || !opt.try_helper_grasps || !first.planned() || first.ok())
    return finish(std::move(first));

  // Under-crossing with the arms too close: other helper grasps along the crossed segment,
  // screened statically (the helper holding the arch, its joints nearest its present ones,
  // against the main arm's path), then planned in full, nearest C first.
  const joint_trajectory& mt = first.paths[0].trajectory;
  std::vector<std::array<capsule, 8>> main_caps;
  for (std::size_t k = 0; k < mt.q.size(); k += 3)
    main_caps.push_back(arm_capsules(cell.main.model, mt.q[k], opt.capsules));
  main_caps.push_back(arm_capsules(cell.main.model, mt.q.back(), opt.capsules));
  const auto static_gap = [&](const Eigen::VectorXd& qh, double stop_below) {
    const std::array<capsule, 8> ch = arm_capsules(cell.helper.model, qh, opt.capsules);
    double g = std::numeric_limits<double>::infinity();
    for (const auto& cm : main_caps)
      for (std::size_t i = 0; i < 8; ++i)
        for (std::size_t j = 0; j < 8; ++j) {
          const double lb = (0.5 * (cm[i].a + cm[i].b - ch[j].a - ch[j].b)).norm() -
                            0.5 * ((cm[i].b - cm[i].a).norm() + (ch[j].b - ch[j].a).norm()) -
                            cm[i].radius - ch[j].radius;
          if (lb >= g) continue;
          g = std::min(g, segment_distance(cm[i].a, cm[i].b, ch[j].a, ch[j].b) - cm[i].radius -
                              ch[j].radius);
          if (g < stop_below) return g;
        }
    return g;
  };
  const Eigen::Vector2d c = out.parameters.cross.position.head<2>();
  const double seg_len = segment_length(segment(present, out.parameters.cross_move.segment));
  struct candidate {
    std::vector<robot_command> commands;
    double from_c = 0;
    double gap = 0;
  };
  std::vector<candidate> cands;
  if (!(opt.helper_step > 0) || !std::isfinite(opt.helper_step))
    detail::raise<invalid_command>("step options: helper_step must be positive");
  for (double off = opt.commands.helper_offset; off <= seg_len; off += opt.helper_step)
    for (const int side : {1, -1}) {
      command_options co = opt.commands;
      co.helper_offset = off;
      co.helper_choice = side;
      const rope_point h = helper_grasp_point(out.parameters, present, heights, co);
      const double from_c = (h.position.head<2>() - c).norm();
      co.arch = std::clamp(opt.arch_slope * from_c, opt.commands.arch,
                           std::max(opt.commands.arch, opt.max_arch));
      bool seen = false;
      for (const candidate& x : cands)
        seen = seen || std::get<grasp_rope>(x.commands.front()).at == h;
      if (seen || h == std::get<grasp_rope>(out.commands.front()).at) continue;
      const Eigen::Isometry3d hold =
          hand_down_pose(h.position + Eigen::Vector3d(0, 0, co.arch), h.theta);
      srs_ik_options io;
      io.symmetric_yaw = true;
      const srs_ik_result r = cell.helper.model.solve(hold, helper_q, io);
      if (!r.ok()) continue;
      const double g = static_gap(r.q, opt.motion.min_clearance);
      cands.push_back({cross_commands(out.parameters, present, heights, co), from_c, g});
    }
  // only the ones that pass, nearest C first
  std::erase_if(cands, [&](const candidate& x) { return x.gap < opt.motion.min_clearance; });
  std::stable_sort(cands.begin(), cands.end(),
                   [](const candidate& a, const candidate& b) { return a.from_c < b.from_c; });
  const auto gap = [](const step_motion& m) {
    return m.planned() ? std::min(m.clearance.min_link, m.clearance.min_hand)
                       : -std::numeric_limits<double>::infinity();
  };
  // The helper grasps that pass (nearest C first), then the nearest of them (or the rule's own)
  // with the elbow search of `plan_motion`.
  const auto attempt = [&](std::vector<robot_command>& cmds, const motion_options& mo) {
    step_motion m = plan_motion(cell, cmds, main_q, helper_q, mo, opt.capsules);
    if (gap(m) > gap(first)) {
      out.commands = cmds;
      first = std::move(m);
    }
    return first.ok();
  };
  const std::size_t n = std::min(cands.size(), opt.max_helper_grasps);
  for (std::size_t i = 0; i < n; ++i)
    if (attempt(cands[i].commands, quick)) return finish(std::move(first));
  if (opt.motion.clearance_search > 0) {
    std::vector<robot_command> own = cross_commands(out.parameters, present, heights, opt.commands);
    if (attempt(n > 0 ? cands[0].commands : own, opt.motion)) return finish(std::move(first));
  }
  return finish(std::move(first));
}

}  // namespace kpo
