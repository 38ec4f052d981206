/// @file
/// One plan step on the present rope, end to end: robot-level parameters, robot commands, the
/// reach check of every commanded point and both arms' joint trajectories, with the helper's
/// grasp of an under-crossing chosen so that the arms keep clear of each other
/// (docs/manipulation.md).
#pragma once

#include <Eigen/Core>
#include <algorithm>
#include <limits>
#include <memory>
#include <optional>
#include <string>
#include <vector>
#include <cstdio>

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
  /// Under-crossings whose arms come closer than `motion.min_clearance` with the rule's park
  /// point try the others (`plan_step_motion`).
  bool try_park_points = true;
  /// The park points tried: every direction of `strand_park_angles` at each of these distances
  /// from H [m].
  std::vector<double> aside_distances = {0.14, 0.18, 0.22, 0.26};
  /// At most this many park points are planned in full (after the cheap static test).
  std::size_t max_park_points = 4;
};

/// Whether a plan step is executable, and if not, why.
enum class step_status : unsigned char {
  ok,              ///< reachable, planned, the arms clear of each other
  unreachable,     ///< a commanded point is out of an arm's reach (`step_plan::reach`)
  no_joint_path,   ///< the points are reachable but no continuous in-limit path exists
  arms_too_close,  ///< every helper grasp tried brings the arms closer than the margin
};

/// "ok", "unreachable", "no joint path", "arms too close".
template <class = void>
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
  template <class = void>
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
template <class = void>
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
/// Under-crossings (lift and swing aside, docs/manipulation.md#under-crossings): the park point
/// of the lifted strand is chosen against the two arms' clearance. The rule's own
/// (`strand_park_point`) is planned first; when the arms come closer than `motion.min_clearance`,
/// every direction of `strand_park_angles` at every `aside_distances` is screened — the lifted
/// strand `path_clearance` clear of the terminal's trace in top view, then statically: the
/// helper holding the strand there, joints nearest its present ones, against every third sample
/// of the main arm's path — and the passing ones planned, the largest static gap first (at most
/// `max_park_points`); then the first with `plan_motion`'s elbow search.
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
  if (under && opt.try_park_points) quick.clearance_search = 0;
  std::array<std::shared_ptr<const detail::arm_track>, 2> tracks;
  if (!under || !opt.try_park_points)
    return finish(detail::plan_motion_with(cell, out.commands, main_q, helper_q, quick, opt.capsules, tracks));

  // Under-crossing: the main arm's motion does not depend on the park point. Plan it alone
  // (once: every later plan of the step reuses its track), then screen the park points — the
  // lifted strand clear of the hand's trace and of the rope ahead of it in top view, P clear of
  // the hand trace, the helper able to hold the strand there (joints nearest its present ones),
  // statically clear of every third sample of the main arm's whole motion — and plan the
  // passing ones in full: the rule's own first, then the nearest to H, the largest static gap
  // first among equals.
  std::vector<robot_command> main_only;
  for (const robot_command& c : out.commands)
    if (arm_of(c) == arm_id::main) main_only.push_back(c);
  const step_motion lone =
      detail::plan_motion_with(cell, main_only, main_q, helper_q, quick, opt.capsules, tracks, true);
  if (!lone.planned())
    return finish(detail::plan_motion_with(cell, out.commands, main_q, helper_q, quick, opt.capsules, tracks));
  const std::shared_ptr<const detail::arm_track> main_track = tracks[0];
  struct main_sample {
    const detail::posed_arm* pose;
    const Eigen::VectorXd* q;
  };
  std::vector<main_sample> main_caps;
  {
    const detail::arm_motion m{lone.hands[0], main_track};
    const detail::arm_motion h{lone.hands[1], std::make_shared<detail::arm_track>()};
    detail::pose_cache& pc = main_track->poses_of(cell.main.model, opt.capsules);
    for (const detail::action_piece& piece : detail::cut_pieces(main_only, {&m, &h}, quick)) {
      if (piece.gripper) continue;
      for (std::size_t k = piece.from; k <= piece.to; k += 3) main_caps.push_back({&pc.at(k), &pc.joints(k)});
      main_caps.push_back({&pc.at(piece.to), &pc.joints(piece.to)});
    }
  }
  const std::array<double, 7> main_reach = detail::joint_reach(cell.main.model);
  // The smallest gap between the helper standing at qh and the main arm at the samples of
  // `main_caps`, and the first gap found below the margin if there is one. A sample is skipped
  // when no capsule of the main arm moved far enough since the last one measured to bring a
  // pair below the smallest gap so far (`detail::measure_clearance`); the gaps found are those
  // of measuring every sample.
  const auto static_gap = [&](const Eigen::VectorXd& qh) {
    constexpr double look_ahead = 0.15, slack = 1e-9;
    const std::array<capsule, 8> ch = arm_capsules(cell.helper.model, qh, opt.capsules);
    double g = std::numeric_limits<double>::infinity();
    const main_sample* ref = nullptr;
    double low = 0;  // every gap at `ref` is at least this
    for (const main_sample& s : main_caps) {
      if (ref) {
        double dq = 0;
        for (Eigen::Index j = 0; j < 7; ++j)
          dq += std::abs((*s.q)(j) - (*ref->q)(j)) * main_reach[static_cast<std::size_t>(j)];
        if (low - dq > g + slack) continue;
        double d = 0;
        for (std::size_t i = 0; i < 8; ++i)
          d = std::max({d, (s.pose->c[i].a - ref->pose->c[i].a).norm(), (s.pose->c[i].b - ref->pose->c[i].b).norm()});
        if (low - d > g + slack) continue;
      }
      const std::array<capsule, 8>& cm = s.pose->c;
      ref = &s;
      low = g + look_ahead;
      for (std::size_t i = 0; i < 8; ++i)
        for (std::size_t j = 0; j < 8; ++j) {
          const double lb = (0.5 * (cm[i].a + cm[i].b - ch[j].a - ch[j].b)).norm() -
                            0.5 * ((cm[i].b - cm[i].a).norm() + (ch[j].b - ch[j].a).norm()) -
                            cm[i].radius - ch[j].radius;
          if (lb >= g) {
            if (lb < low) low = std::min(low, segment_distance(cm[i].a, cm[i].b, ch[j].a, ch[j].b) -
                                                  cm[i].radius - ch[j].radius);
            continue;
          }
          const double gp =
              segment_distance(cm[i].a, cm[i].b, ch[j].a, ch[j].b) - cm[i].radius - ch[j].radius;
          g = std::min(g, gp);
          low = std::min(low, gp);
          if (g < opt.motion.min_clearance) return g;
        }
    }
    return g;
  };
  struct candidate {
    command_options commands;  // the commands are made when the candidate is planned
    double aside = 0;
    double gap = 0;
    bool rule = false;
  };
  std::vector<candidate> cands;
  std::optional<candidate> fallback;
  const rope_point h = helper_grasp_point(out.parameters, present, heights, opt.commands);
  const auto screen = [&](const command_options& co, const strand_park& park, bool rule) {
    if (!park.clear(co) || park.column_clearance < co.column_clearance) return;
    const Eigen::Isometry3d hold = hand_down_pose(
        Eigen::Vector3d(park.point.x(), park.point.y(), h.position.z() + co.strand_lift), h.theta);
    srs_ik_options io;
    io.symmetric_yaw = true;
    const srs_ik_result ik = cell.helper.model.solve(hold, helper_q, io);
    const double g = static_gap(ik.q);
    command_options fixed = co;
    fixed.aside_angle = park.angle;
    candidate x{fixed, co.aside, g, rule};
    if (g < opt.motion.min_clearance) {
      if (g > (fallback ? fallback->gap : -std::numeric_limits<double>::infinity()))
        fallback = x;  // the clearest reachable one, to report
      return;
    }
    cands.push_back(std::move(x));
  };
  screen(opt.commands, strand_park_point(out.parameters, present, h, opt.commands), true);
  for (const double r : opt.aside_distances) {
    if (!(r > 0) || !std::isfinite(r))
      detail::raise<invalid_command>("step options: an aside distance is not > 0");
    for (const double ang : strand_park_angles()) {
      command_options co = opt.commands;
      co.aside = r;
      screen(co, strand_park_at(out.parameters, present, h, ang, co), false);
    }
  }
  std::stable_sort(cands.begin(), cands.end(), [](const candidate& x, const candidate& y) {
    if (x.rule != y.rule) return x.rule;
    if (x.aside != y.aside) return x.aside < y.aside;
    return x.gap > y.gap;
  });
  const auto gap = [](const step_motion& m) {
    return m.planned() ? std::min(m.clearance.min_link, m.clearance.min_hand)
                       : -std::numeric_limits<double>::infinity();
  };
  step_motion best;
  best.status = ik_status::unreachable;
  bool any = false;
  // The first plan's helper track, commands and clearance: the elbow search starts from them.
  std::shared_ptr<const detail::arm_track> first_helper;
  std::vector<robot_command> first_cmds;
  clearance_report first_clearance;
  const auto attempt = [&](const std::vector<robot_command>& cmds, const motion_options& mo) {
    std::array<std::shared_ptr<const detail::arm_track>, 2> tr{main_track, first_helper};
    detail::motion_hints hints;
    const bool again = any && cmds == first_cmds;
    if (again && mo.clearance_search > 0 && first_helper) hints.known = &first_clearance;
    if (any && best.planned()) {  // only a motion clearer than the best so far matters
      hints.worse_than = gap(best);
      hints.closest = &best.clearance;
    }
    step_motion m = detail::plan_motion_with(cell, cmds, main_q, helper_q, mo, opt.capsules, tr, false, hints);
    if (!any) {
      first_helper = tr[1];
      first_cmds = cmds;
      first_clearance = m.clearance;
    }
    if (!any || gap(m) > gap(best)) {
      out.commands = cmds;
      best = std::move(m);
      any = true;
    }
    return best.ok();
  };
  const auto commands_of = [&](const candidate& c) {
    return cross_commands(out.parameters, present, heights, c.commands);
  };
  const std::size_t n = std::min(cands.size(), opt.max_park_points);
  for (std::size_t i = 0; i < n; ++i)
    if (attempt(commands_of(cands[i]), quick)) return finish(std::move(best));
  // None passed the screen: the clearest reachable one (else the rule's own), to report;
  // none kept the margin in full: the first with the elbow search of `plan_motion`.
  if (n == 0) attempt(fallback ? commands_of(*fallback) : out.commands, quick);
  if (opt.motion.clearance_search > 0 && !best.ok())
    attempt(n > 0 ? first_cmds : std::vector<robot_command>(out.commands), opt.motion);
  return finish(std::move(best));
}

}  // namespace kpo
