/// @file
/// The closed loop (docs/execution.md): a plan executed on a robot that sees the rope only
/// through its camera. Per step: observe (frame → K-data → P-data, oriented as the plan's
/// state), robot-level parameters on the observed K-data, commands, both arms' trajectories,
/// execute, observe again and check the result against the plan's next state; a step that
/// cannot be executed is retried with another grasp rule or hand-yaw branch, a mismatch starts
/// a bounded replanning search (execution/replan.hpp). Generic over the `ImageSource`, the two
/// arms' `RobotBackend`s and the `StepPlanner` that holds the workcell and its `Kinematics`.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <algorithm>
#include <array>
#include <cmath>
#include <concepts>
#include <cstddef>
#include <cstdio>
#include <deque>
#include <functional>
#include <limits>
#include <numbers>
#include <optional>
#include <string>
#include <type_traits>
#include <utility>
#include <variant>
#include <vector>

#include "kpo/core/error.hpp"
#include "kpo/execution/replan.hpp"
#include "kpo/execution/run_record.hpp"
#include "kpo/geometry/kdata_ops.hpp"
#include "kpo/geometry/kdata_to_pdata.hpp"
#include "kpo/manipulation/commands.hpp"
#include "kpo/manipulation/motion.hpp"
#include "kpo/manipulation/parameters.hpp"
#include "kpo/manipulation/step.hpp"
#include "kpo/manipulation/workcell.hpp"
#include "kpo/planning/plan.hpp"
#include "kpo/robot/backend.hpp"
#include "kpo/robot/concepts.hpp"
#include "kpo/vision/camera.hpp"
#include "kpo/vision/concepts.hpp"
#include "kpo/vision/frame.hpp"
#include "kpo/vision/pipeline.hpp"

namespace kpo {

// ---------------------------------------------------------------------------------------------
// Attempts, planners

/// How one attempt at a step is planned: the grasp rule (docs/manipulation.md: the thesis'
/// formula or the minimum-offset reading) and the hand-yaw branch (free: the joint-path planner
/// may turn the hand by π for the whole path; fixed: the commanded yaw, θ modulo π).
struct step_attempt {
  bool minimum_offset_grasp = false;
  bool fixed_yaw = false;
  template <class = void>
  [[nodiscard]] std::string text() const {
    return std::string(minimum_offset_grasp ? "minimum-offset grasp" : "thesis grasp") + ", " +
           (fixed_yaw ? "commanded yaw branch" : "free yaw branch");
  }
  friend bool operator==(const step_attempt&, const step_attempt&) = default;
};

/// The attempts of one step, in order: the thesis' grasp rule first, then the minimum-offset
/// rule, each with the free and then the commanded yaw branch.
template <class = void>
[[nodiscard]] inline std::vector<step_attempt> default_attempts() {
  return {{false, false}, {true, false}, {false, true}, {true, true}};
}

/// What the executor needs of the motion planning of a workcell: a Cross move of a plan on the
/// present rope, the undoing of a terminal's last crossing, and each arm's tool position for
/// the recorded path.
///
/// Requirements on a model `p` (const):
///  - `p.plan_step(pl, step, present, heights, main_q, helper_q, attempt)`: `step_plan` of plan
///    step `step` (1-based) on the present K-data with `frame_heights`, the arms at `main_q`,
///    `helper_q` (never throws for an unreachable point: `step_plan::ok()` is false and
///    `failure()` says why; throws `invalid_command` for a malformed step);
///  - `p.plan_undo(present, terminal, heights, main_q, helper_q, attempt)`: the same for the
///    inverse Cross move of `terminal` (withdrawing it from its last crossing);
///  - `p.tool_position(arm, q)`: the tool centre point in the table frame;
///  - `p.retreat(arm, q)`: a timed joint trajectory from `q` to the arm's rest joints (out of
///    the camera's view), or an empty one when the arm is there — the executor runs it, after
///    opening the gripper, when a motion stopped short of its end.
/// Model: `workcell_planner` (two PA10-7C arms through manipulation/step.hpp). Another arm
/// (another `Kinematics` model) plugs in through its own planner.
template <class P>
concept StepPlanner = requires(const P& p, const plan& pl, const kdata& k, const frame_heights& h,
                               const Eigen::VectorXd& q, const step_attempt& a, arm_id arm,
                               rope_terminal t) {
  { p.plan_step(pl, 1, k, h, q, q, a) } -> std::same_as<step_plan>;
  { p.plan_undo(k, t, h, q, q, a) } -> std::same_as<step_plan>;
  { p.tool_position(arm, q) } -> std::convertible_to<Eigen::Vector3d>;
  { p.retreat(arm, q) } -> std::same_as<joint_trajectory>;
};

/// Options of the undo (inverse Cross) motion: the terminal is grasped on its terminal segment
/// (by the attempt's grasp rule), lifted, carried across the strand it crosses to the mirror
/// image of the grasp point in that strand's line, `margin` farther, and released.
struct undo_options {
  double margin = 0.04;  ///< [m] beyond the mirror image
};

/// The `StepPlanner` of a workcell of two PA10-7C arms: `plan_step_motion` with the
/// attempt's grasp rule and yaw branch.
struct workcell_planner {
  kpo::workcell cell;
  step_options options;
  undo_options undo;
  /// The offsets of the grasp rules (the thesis' 5 cm; docs/manipulation.md) and of the
  /// destination rule: how far past C the grasp point is put down.
  double grasp_offset = 0.05;
  double destination_offset = 0.05;

  template <class = void>
  [[nodiscard]] step_options options_for(const step_attempt& a) const {
    step_options o = options;
    o.motion.path.symmetric_yaw = !a.fixed_yaw;
    return o;
  }

  template <class = void>
  [[nodiscard]] step_plan plan_step(const plan& pl, int step, const kdata& present,
                                    const frame_heights& h, const Eigen::VectorXd& main_q,
                                    const Eigen::VectorXd& helper_q, const step_attempt& a) const {
    const step_options o = options_for(a);
    const thesis_destination_rule dest{destination_offset};
    if (a.minimum_offset_grasp)
      return plan_step_motion(pl, step, present, h, cell, main_q, helper_q, o,
                              minimum_offset_grasp_rule{grasp_offset}, dest);
    return plan_step_motion(pl, step, present, h, cell, main_q, helper_q, o,
                            thesis_grasp_rule{grasp_offset}, dest);
  }

  template <class = void>
  [[nodiscard]] step_plan plan_undo(const kdata& present, rope_terminal t, const frame_heights& h,
                                    const Eigen::VectorXd& main_q, const Eigen::VectorXd& helper_q,
                                    const step_attempt& a) const {
    validate_kdata(present);
    const int n = passage_count(present);
    if (n < 1)
      detail::raise<invalid_command>("undo: the present rope has no crossing to withdraw from");
    const bool start = t == rope_terminal::start;
    const ksegment& ts = segment(present, start ? 1 : n + 1);
    const double len = segment_length(ts);
    const double tail = len;
    const double g = a.minimum_offset_grasp
                         ? minimum_offset_grasp_rule{grasp_offset}.grasp_arc(tail, len)
                         : thesis_grasp_rule{grasp_offset}.grasp_arc(tail, len);
    const double fg = std::clamp(start ? g / len : 1 - g / len, 0.0, 1.0);
    const Eigen::Vector2d gp = point_at_fraction(ts, fg);
    Eigen::Vector2d ug = direction_at_fraction(ts, fg);
    if (start) ug = -ug;
    // The crossing the terminal withdraws from and the direction of the strand it crosses.
    const int pass = start ? 1 : n;
    const kpoint& x = present.points[static_cast<std::size_t>(pass)];
    const Eigen::Vector2d u = passage_direction(present, x.partner).normalized();
    const Eigen::Vector2d nrm(-u.y(), u.x());
    const double side = (gp - x.table).dot(nrm);
    const Eigen::Vector2d d =
        gp - (2 * side + (side >= 0 ? undo.margin : -undo.margin)) * nrm;
    const bool over = present.points[static_cast<std::size_t>(pass)].kind == point_kind::upper;
    const double zg = h.height_at(gp);
    const double theta = std::atan2(ug.y(), ug.x());
    step_plan out;
    out.parameters.grasp = {{gp.x(), gp.y(), zg}, theta};
    out.parameters.destination = {{d.x(), d.y(), zg}, theta};
    out.parameters.cross = out.parameters.destination;
    out.parameters.grasp_arc = g;
    out.parameters.rope_length = rope_length(present);
    out.parameters.cross_move.terminal = t;
    out.parameters.cross_move.direction = over ? level::upper : level::lower;
    const double dz = over ? options.commands.lift : options.commands.under_lift;
    out.commands = {grasp_rope{arm_id::main, out.parameters.grasp},
                    lift_rope{arm_id::main, dz},
                    move_rope{arm_id::main, {{d.x(), d.y(), zg + dz}, theta}},
                    move_rope{arm_id::main, out.parameters.destination},
                    release_rope{arm_id::main}};
    const step_options o = options_for(a);
    out.reach = check_reach(cell, arm_id::main, command_points(out.commands, arm_id::main, o.motion.approach));
    if (!out.reach.ok()) return out;
    out.motion = plan_motion(cell, out.commands, main_q, helper_q, o.motion, o.capsules);
    return out;
  }

  template <class = void>
  [[nodiscard]] Eigen::Vector3d tool_position(arm_id arm, const Eigen::VectorXd& q) const {
    return cell.arm(arm).model.forward(q).translation();
  }

  template <class = void>
  [[nodiscard]] joint_trajectory retreat(arm_id arm, const Eigen::VectorXd& q) const {
    const Eigen::VectorXd& home = cell.arm(arm).home;
    if (home.size() != q.size() || (home - q).cwiseAbs().maxCoeff() < 1e-9) return {};
    // Not a bare joint line: from near the table it may dip through it (docs/manipulation.md).
    joint_trajectory t = detail::clear_joint_move(cell.arm(arm).model, q, home, options.motion);
    detail::time_from_speeds(t, cell.arm(arm).model.max_speeds(), options.motion.path);
    return t;
  }
};
static_assert(StepPlanner<workcell_planner>);

// ---------------------------------------------------------------------------------------------
// Visitor

/// Hooks the executor calls at each stage, in this order per attempt: `on_parameters`,
/// `on_commands`, `on_motion` (when a motion was planned), `on_executed` (when it ran), then the
/// observation after it (`on_frame`, `on_observed`), `on_step`; `on_decision` whenever the
/// loop decides something beyond following the plan; `on_observed` also for the first
/// observation; `on_finished` last. Every hook does nothing; derive and declare the ones you
/// want (a template parameter: hooks left alone cost nothing). Arguments live only for the
/// call.
struct executor_visitor {
  void on_frame(const frame_view&) {}                   ///< a frame as the camera gave it
  void on_observed(const observed_frame&) {}            ///< its K-data and P-data (or error)
  void on_parameters(const robot_parameters&) {}        ///< G, C, D on the observed rope
  void on_commands(const std::vector<robot_command>&) {}
  void on_motion(const step_motion&) {}                 ///< both arms' planned trajectories
  void on_executed(const execution_result&) {}          ///< what the backends answered
  void on_step(const executed_step&) {}                 ///< the attempt, checked
  void on_decision(const run_decision&) {}
  void on_finished(const run_record&) {}
};

/// A type whose hooks the executor can call: `executor_visitor` or a class derived from it.
template <class V>
concept ExecutorVisitor = std::derived_from<V, executor_visitor>;

// ---------------------------------------------------------------------------------------------
// Preflight: does the demonstration fit the workcell?

/// Limits of `check_plan_fits`.
struct fit_options {
  /// Two consecutive passages along the rope (crossing points) closer than this many rope
  /// diameters, on the robot's rope, make a loop the rope cannot form.
  double min_passage_spacing = 2.5;
};

/// Whether every state of plan `pl`, scaled to the robot's rope (length `rope_length`, radius
/// `rope_radius`), fits: its smallest bounding rectangle over all turns fits the work area
/// `area` and consecutive passages along the rope are at least `min_passage_spacing` diameters
/// apart (a tighter loop is a knot size the rope cannot make). The plan's object-level
/// parameters are relative, so a demonstration of another scale is executed scaled; these are
/// the sizes that scaling cannot fix. Returns why not, naming the state, or nullopt.
template <class = void>
[[nodiscard]] inline std::optional<std::string> check_plan_fits(const plan& pl, double rope_len,
                                                                double rope_radius,
                                                                const work_area& area,
                                                                const fit_options& opt = {}) {
  const double aw = area.x_max - area.x_min, ah = area.y_max - area.y_min;
  char buf[256];
  for (std::size_t i = 0; i < pl.states.size(); ++i) {
    const kdata& k = pl.states[i].k;
    if (k.points.size() < 2) continue;
    const double l = rope_length(k);
    if (!(l > 0)) continue;
    const double s = rope_len / l;
    std::vector<Eigen::Vector2d> pts;
    for (const ksegment& g : k.segments)
      for (const Eigen::Vector2d& p : g.chain) pts.push_back(p * s);
    double best_w = 0, best_h = 0, best_excess = std::numeric_limits<double>::infinity();
    for (int deg = 0; deg < 180; ++deg) {
      const double a = deg * std::numbers::pi / 180;
      const Eigen::Vector2d ux(std::cos(a), std::sin(a)), uy(-std::sin(a), std::cos(a));
      double x0 = 1e300, x1 = -1e300, y0 = 1e300, y1 = -1e300;
      for (const Eigen::Vector2d& p : pts) {
        x0 = std::min(x0, p.dot(ux)), x1 = std::max(x1, p.dot(ux));
        y0 = std::min(y0, p.dot(uy)), y1 = std::max(y1, p.dot(uy));
      }
      const double w = x1 - x0 + 2 * rope_radius, h = y1 - y0 + 2 * rope_radius;
      const double excess = std::max(w - aw, h - ah);
      if (excess < best_excess) best_excess = excess, best_w = w, best_h = h;
    }
    if (best_excess > 0) {
      std::snprintf(buf, sizeof buf,
                    "plan state %zu on the robot's %.2f m rope spans at least %.3f m x %.3f m; "
                    "the work area is %.3f m x %.3f m",
                    i, rope_len, best_w, best_h, aw, ah);
      return std::string(buf);
    }
    const double min_gap = opt.min_passage_spacing * 2 * rope_radius;
    const int n = static_cast<int>(k.points.size()) - 2;
    for (int sg = 2; sg <= n; ++sg) {  // inner segments join two passages
      const double len = segment_length(segment(k, sg)) * s;
      if (len < min_gap) {
        std::snprintf(buf, sizeof buf,
                      "plan state %zu: passages %d and %d lie %.1f mm apart along the robot's "
                      "%.2f m rope, less than %.1f rope diameters (%.1f mm): the knot is too "
                      "small for this rope",
                      i, sg - 1, sg, len * 1000, rope_len, opt.min_passage_spacing, min_gap * 1000);
        return std::string(buf);
      }
    }
  }
  return std::nullopt;
}

// ---------------------------------------------------------------------------------------------
// The executor

/// Options of `execute_plan`.
struct executor_options {
  /// The vision pipeline's options (a background frame of the empty table, thresholds …);
  /// `vision.start` is set by the executor.
  pipeline_options vision;
  /// The attempts of a step (`default_attempts()`); the first is used for every step, the
  /// others when a step cannot be planned or its grasp fails with the rope unchanged.
  std::vector<step_attempt> attempts = default_attempts();
  replan_options replan;
  fit_options fit;
  /// Executions (attempts that moved an arm) at most in one run.
  int max_executions = 24;
  /// Keep each observation's RGB image in the record.
  bool keep_images = true;
  /// The clock of the observations' times (e.g. the simulator's); none: NaN.
  std::function<double()> clock;
  /// The robot's rope and work area for `check_plan_fits`.
  double rope_length = 0.8;
  double rope_radius = 0.004;
  work_area area;
};

namespace detail {

// The trajectories of `m` per arm on one time axis through all actions (see executed_step).
template <class = void>
inline std::array<joint_trajectory, 2> joined_trajectories(const step_motion& m) {
  std::array<joint_trajectory, 2> out;
  double t0 = 0;
  for (const motion_action& a : m.actions) {
    const auto* t = std::get_if<joint_trajectory>(&a.what);
    if (!t || t->q.empty()) continue;
    joint_trajectory& o = out[a.arm == arm_id::main ? 0 : 1];
    for (std::size_t k = 0; k < t->q.size(); ++k) {
      o.time.push_back(t0 + t->time[k]);
      o.q.push_back(t->q[k]);
    }
    t0 += t->time.back();
  }
  return out;
}

template <class = void>
inline std::string knot_or_empty(const pdata& p) {
  if (!is_realisable(p)) return {};
  return knot_name_of(p);
}

}  // namespace detail

/// The closed loop over one camera, two arms and a planner (see the file comment and
/// docs/execution.md). The source, backends and planner must outlive it.
template <ImageSource S, RobotBackend MainB, RobotBackend HelperB, StepPlanner P>
class executor {
 public:
  executor(S& source, const camera& cam, MainB& main, HelperB& helper, const P& planner,
           executor_options options = {})
      : source_(&source), cam_(cam), main_(&main), helper_(&helper), planner_(&planner),
        opt_(std::move(options)) {}

  /// Executes `pl` and returns everything that happened. Success: the last observed state's
  /// over-closure is the plan's knot (the frame's reading, not the world's).
  /// @throws invalid_input for an inconsistent plan (`validate_plan`) or a plan without steps.
  template <class V = executor_visitor>
    requires ExecutorVisitor<std::remove_cvref_t<V>>
  run_record run(const plan& pl, V&& visitor = {}) {
    validate_plan(pl);
    rec_ = run_record{};
    rec_.cam = cam_;
    if (pl.steps.empty()) detail::raise<invalid_input>("execute_plan: the plan has no steps");
    rec_.outcome.target_knot = pl.knot && pl.knot->name ? *pl.knot->name : std::string();
    const auto decide = [&](std::size_t step, std::string text) {
      rec_.decisions.push_back({step, std::move(text)});
      visitor.on_decision(rec_.decisions.back());
    };
    bool complete = false;  // the plan (or a replanned sequence to the knot) was carried out
    const auto finish = [&](bool attempted, std::string msg) {
      rec_.outcome.attempted = attempted;
      rec_.outcome.message = std::move(msg);
      for (std::size_t i = rec_.frames.size(); i-- > 0;)
        if (rec_.frames[i].vision_error.empty()) {
          rec_.outcome.final_p = rec_.frames[i].p;
          rec_.outcome.final_knot = detail::knot_or_empty(rec_.frames[i].p);
          break;
        }
      rec_.outcome.success = attempted && complete && !rec_.outcome.target_knot.empty() &&
                             rec_.outcome.final_knot == rec_.outcome.target_knot;
      visitor.on_finished(rec_);
      return rec_;
    };
    if (rec_.outcome.target_knot.empty()) {
      decide(0, "refused: the plan's final state has no named over-closure knot");
      return finish(false, "the demonstrated knot is not determined by the knot table");
    }
    if (auto why = check_plan_fits(pl, opt_.rope_length, opt_.rope_radius, opt_.area, opt_.fit)) {
      decide(0, "refused before moving: " + *why);
      return finish(false, "the demonstration does not fit the workcell: " + *why);
    }
    const std::string& target = rec_.outcome.target_knot;

    observe(pl.states[0].p, visitor);
    if (!rec_.frames.back().vision_error.empty())
      return finish(true, "the first frame could not be read: " + rec_.frames.back().vision_error);

    std::size_t cur = 0;  // the plan state the rope is believed to be in
    std::deque<replan_move> pending;
    int executions = 0, replans = 0;
    bool skip_current = false;  // the current plan step cannot be executed: search past it
    std::size_t anchor = 0;     // the plan step the loop is at (1-based; for decisions)
    if (rec_.frames.back().p != pl.states[0].p) {
      decide(0, "the rope's initial state " + pdata_line(rec_.frames.back().p) +
                    " is not the plan's " + pdata_line(pl.states[0].p) + ": replanning");
      cur = std::numeric_limits<std::size_t>::max();
    }
    for (;;) {
      const observed_frame& now = rec_.frames.back();
      if (pending.empty() && cur == pl.steps.size() && now.vision_error.empty() &&
          detail::knot_or_empty(now.p) == target) {
        complete = true;
        return finish(true, "the observed over-closure is the demonstrated knot " + target);
      }
      constexpr std::size_t lost = std::numeric_limits<std::size_t>::max();
      if (cur != lost && cur < pl.steps.size()) anchor = cur + 1;
      const std::size_t step_no = anchor;
      if (pending.empty() && (cur == lost || cur >= pl.steps.size() || skip_current)) {
        if (!now.vision_error.empty())
          return finish(true, "the rope cannot be read: " + now.vision_error);
        if (replans >= opt_.replan.max_replans) {
          decide(step_no, "giving up: " + std::to_string(replans) + " replanning searches used");
          return finish(true, "replanning bound reached (" + std::to_string(replans) + " searches)");
        }
        ++replans;
        const std::size_t from = skip_current && cur != std::numeric_limits<std::size_t>::max() ? cur + 1 : 0;
        replan_result r;
        try {
          r = replan(now.p, pl, from, target, opt_.replan);
        } catch (const invalid_input& e) {
          decide(step_no, std::string("replanning impossible: ") + e.what());
          return finish(true, std::string("replanning impossible: ") + e.what());
        }
        decide(step_no, "replanning from " + pdata_line(now.p) + ": " + r.message);
        if (!r.found) return finish(true, "replanning found no way: " + r.message);
        pending.assign(r.moves.begin(), r.moves.end());
        skip_current = false;
        if (pending.empty()) cur = r.resume_at ? *r.resume_at : pl.steps.size();
        continue;
      }
      // The next move: a replanned one, or the plan's step cur+1.
      std::optional<replan_move> rm;
      if (!pending.empty()) rm = pending.front();
      const pdata expected = rm ? rm->expected : pl.states[cur + 1].p;
      bool advanced = false, changed = false;
      for (std::size_t ai = 0; ai < opt_.attempts.size(); ++ai) {
        if (executions >= opt_.max_executions) {
          decide(step_no, "giving up: " + std::to_string(executions) + " executions used");
          return finish(true, "execution bound reached");
        }
        const step_attempt& att = opt_.attempts[ai];
        executed_step es;
        es.plan_step = step_no;
        es.attempt = static_cast<int>(ai);
        es.replanned = rm.has_value();
        es.policy = att.text();
        es.expected = expected;
        es.frame_before = rec_.frames.size() - 1;
        es.frame_after = es.frame_before;
        const observed_frame& before = rec_.frames.back();  // valid until the next observe()
        step_plan sp;
        plan one;  // a replanned forward Cross move as a one-step plan
        try {
          const frame_heights h{last_view(), cam_, opt_.rope_radius, opt_.rope_radius};
          if (rm && rm->inverse) {
            es.move = rm->text();
            sp = planner_->plan_undo(before.k, rm->terminal(), h, main_->joints(), helper_->joints(), att);
            es.cross = sp.parameters.cross_move;
          } else if (rm) {
            es.move = rm->text();
            es.cross = searched_cross_parameters(rm->m, opt_.replan);
            one.states = {plan_state{before.k, before.p, 0}, plan_state{kdata{}, expected, 0}};
            one.steps = {plan_step{{identified_move{rm->m, false, false}}, es.cross}};
            sp = planner_->plan_step(one, 1, before.k, h, main_->joints(), helper_->joints(), att);
          } else {
            const plan_step& st = pl.steps[cur];
            const auto m = st.cross_move();
            es.move = m ? to_string(*m) : (st.moves.empty() ? std::string() : to_string(st.moves.front()));
            if (st.cross) es.cross = *st.cross;
            sp = planner_->plan_step(pl, static_cast<int>(cur + 1), before.k, h, main_->joints(),
                                     helper_->joints(), att);
          }
        } catch (const invalid_input& e) {
          es.status = step_outcome::not_executable;
          es.failure = e.what();
          rec_.steps.push_back(es);
          visitor.on_step(rec_.steps.back());
          decide(step_no, "step " + std::to_string(step_no) + " (" + es.move + ") cannot be planned with " +
                              att.text() + ": " + e.what());
          continue;
        }
        visitor.on_parameters(sp.parameters);
        visitor.on_commands(sp.commands);
        for (const robot_command& c : sp.commands) es.commands.push_back(to_string(c));
        if (!sp.ok()) {
          es.status = step_outcome::not_executable;
          es.failure = sp.failure();
          rec_.steps.push_back(es);
          visitor.on_step(rec_.steps.back());
          decide(step_no, "step " + std::to_string(step_no) + " (" + es.move + ") not executable with " +
                              att.text() + ": " + es.failure +
                              (ai + 1 < opt_.attempts.size() ? "; retrying with " + opt_.attempts[ai + 1].text()
                                                             : "; no attempt left"));
          continue;
        }
        visitor.on_motion(sp.motion);
        for (const Eigen::VectorXd& q : sp.motion.paths[0].trajectory.q)
          es.path.push_back(planner_->tool_position(arm_id::main, q));
        es.trajectories = detail::joined_trajectories(sp.motion);
        ++executions;
        const execution_result ex = execute_motion(sp.motion, *main_, *helper_);
        visitor.on_executed(ex);
        if (!ex.ok) retreat_arms();
        observe(expected, visitor);
        const observed_frame& after = rec_.frames.back();
        es.frame_after = after.index;
        if (after.vision_error.empty()) es.observed = after.p;
        if (!ex.ok) {
          es.status = step_outcome::failed;
          es.failure = ex.message;
        } else if (!after.vision_error.empty()) {
          es.status = step_outcome::vision_failed;
          es.failure = after.vision_error;
        } else if (after.p == expected) {
          es.status = step_outcome::matched;
          es.matched = true;
        } else {
          es.status = step_outcome::mismatched;
          es.failure = "observed " + pdata_line(after.p) + ", expected " + pdata_line(expected);
        }
        rec_.steps.push_back(es);
        visitor.on_step(rec_.steps.back());
        if (es.matched) {
          advanced = true;
          break;
        }
        // `before` referred into rec_.frames, which observe() has grown since: index it again.
        const bool unchanged = after.vision_error.empty() && after.p == rec_.frames[es.frame_before].p;
        if (es.status == step_outcome::failed && unchanged && ai + 1 < opt_.attempts.size()) {
          decide(step_no, "step " + std::to_string(step_no) + " failed (" + es.failure +
                              ") with the rope unchanged: retrying with " + opt_.attempts[ai + 1].text());
          continue;
        }
        changed = true;
        decide(step_no, "step " + std::to_string(step_no) + " " + to_string(es.status) + ": " + es.failure);
        break;
      }
      if (advanced) {
        if (rm) {
          pending.pop_front();
          if (rm->plan_state) cur = *rm->plan_state, pending.clear();
          else if (pending.empty())
            cur = pl.steps.size();  // the sequence reached the knot itself
        } else {
          ++cur;
        }
        continue;
      }
      pending.clear();
      if (!changed) {
        decide(step_no, "step " + std::to_string(step_no) + " cannot be executed with any attempt: "
                        "searching for another way");
        skip_current = true;
        continue;
      }
      cur = std::numeric_limits<std::size_t>::max();  // replan from what the camera sees
    }
  }

  /// The record of the last (or running) run.
  [[nodiscard]] const run_record& record() const noexcept { return rec_; }

 private:
  // After a motion that stopped short: both grippers open, both arms back to rest.
  template <class = void>
  void retreat_arms() {
    (void)main_->gripper(gripper_action::open);
    (void)helper_->gripper(gripper_action::open);
    if (const joint_trajectory t = planner_->retreat(arm_id::main, main_->joints()); !t.q.empty())
      (void)main_->execute(t);
    if (const joint_trajectory t = planner_->retreat(arm_id::helper, helper_->joints()); !t.q.empty())
      (void)helper_->execute(t);
  }

  template <class = void>
  [[nodiscard]] frame_view last_view() const {
    if (!last_) detail::raise<invalid_input>("executor: no frame observed yet");
    return last_->view();
  }

  // Observes the rope: the next frame, K-data oriented as `expected` if either orientation
  // reads it, else tracking the previous observation's ends.
  template <class V>
  void observe(const pdata& expected, V& visitor) {
    observed_frame ob;
    ob.index = rec_.frames.size();
    ob.time = opt_.clock ? opt_.clock() : std::numeric_limits<double>::quiet_NaN();
    std::optional<typename S::frame_type> f;
    std::string source_error;
    try {
      f = source_->next();
    } catch (const invalid_input& e) {
      source_error = std::string("the camera gave no frame: ") + e.what();
    }
    if (!source_error.empty()) {
      ob.vision_error = source_error;
    } else if (!f) {
      ob.vision_error = "the image source is exhausted";
    } else {
      last_ = std::move(f);
      const frame_view v = last_->view();
      visitor.on_frame(v);
      if (opt_.keep_images) {
        ob.rgb = image_u8(v.rgb.width(), v.rgb.height(), 3);
        for (int y = 0; y < v.rgb.height(); ++y)
          for (int x = 0; x < v.rgb.width(); ++x)
            for (int c = 0; c < 3; ++c) ob.rgb(x, y, c) = v.rgb(x, y, c);
      }
      try {
        pipeline_options vo = opt_.vision;
        if (prev_ends_) vo.start = prev_ends_->first;
        kdata k = extract_kdata(v, cam_, vo, ws_);
        pdata p = kdata_to_pdata(k);
        if (p != expected) {
          kdata r = reversed(k);
          pdata pr = kdata_to_pdata(r);
          bool flip = pr == expected;
          if (!flip && prev_ends_) {
            const Eigen::Vector2d a = k.points.front().table, b = k.points.back().table;
            const double keep = std::min((a - prev_ends_->first).norm(), (b - prev_ends_->second).norm());
            const double swap = std::min((b - prev_ends_->first).norm(), (a - prev_ends_->second).norm());
            flip = swap < keep;
          }
          if (flip) k = std::move(r), p = std::move(pr);
        }
        prev_ends_ = std::pair{k.points.front().table, k.points.back().table};
        ob.k = std::move(k);
        ob.p = std::move(p);
      } catch (const invalid_image& e) {
        ob.vision_error = e.what();
      } catch (const invalid_input& e) {
        ob.vision_error = e.what();
      }
    }
    rec_.frames.push_back(std::move(ob));
    visitor.on_observed(rec_.frames.back());
  }

  S* source_;
  camera cam_;
  MainB* main_;
  HelperB* helper_;
  const P* planner_;
  executor_options opt_;
  run_record rec_;
  std::optional<typename S::frame_type> last_;
  std::optional<std::pair<Eigen::Vector2d, Eigen::Vector2d>> prev_ends_;
  pipeline_workspace ws_;
};

/// Runs the closed loop once: `executor(source, cam, main, helper, planner, options).run(pl,
/// visitor)`.
template <ImageSource S, RobotBackend MainB, RobotBackend HelperB, StepPlanner P,
          class V = executor_visitor>
  requires ExecutorVisitor<std::remove_cvref_t<V>>
run_record execute_plan(const plan& pl, S& source, const camera& cam, MainB& main, HelperB& helper,
                        const P& planner, const executor_options& options = {}, V&& visitor = {}) {
  executor<S, MainB, HelperB, P> ex(source, cam, main, helper, planner, options);
  return ex.run(pl, std::forward<V>(visitor));
}

}  // namespace kpo
