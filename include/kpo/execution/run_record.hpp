/// @file
/// `run_record`: everything one run of the closed loop saw, planned, executed and decided
/// (docs/execution.md) — plain data, for a report, a log or a test. The executor
/// (execution/executor.hpp) fills it through `record_visitor`.
#pragma once

#include <Eigen/Core>
#include <array>
#include <cstddef>
#include <optional>
#include <string>
#include <vector>

#include "kpo/geometry/kdata.hpp"
#include "kpo/planning/object_parameters.hpp"
#include "kpo/robot/joint_path.hpp"
#include "kpo/topology/pdata.hpp"
#include "kpo/vision/camera.hpp"
#include "kpo/vision/image.hpp"

namespace kpo {

/// One observation of the rope by the loop's camera.
struct observed_frame {
  /// The observation's number in the run (0 = the first, before any step); equals its index
  /// in `run_record::frames`.
  std::size_t index = 0;
  /// Clock time of the observation [s] (the simulator's time for the MuJoCo world; the
  /// executor's `clock` option), NaN when the executor has no clock.
  double time = 0;
  /// The RGB image the vision pipeline read (3 channels, R first); empty when the executor's
  /// `keep_images` option is off.
  image_u8 rgb;
  /// The K-data the vision pipeline extracted, oriented like the plan's states (its start
  /// terminal is the one the plan calls start; docs/execution.md#orientation). Empty when
  /// the vision failed (`vision_error`).
  kdata k;
  /// The P-data of `k` (empty when the vision failed).
  pdata p;
  /// Why the vision pipeline could not read the frame (its `invalid_image` message), or empty.
  std::string vision_error;
};

/// How an executed step ended.
enum class step_outcome {
  matched,         ///< the observed P-data after the step is the expected one
  mismatched,      ///< the step ran, but the rope reached another state (see `observed`)
  not_executable,  ///< no motion could be planned (a point out of reach, no joint path)
  failed,          ///< the backends stopped the motion (collision, lost grasp, limit, …)
  vision_failed,   ///< the frame after the step could not be read
};

/// "matched", "mismatched", "not executable", "failed" or "vision failed".
template <class = void>
[[nodiscard]] inline std::string to_string(step_outcome s) {
  switch (s) {
    case step_outcome::matched: return "matched";
    case step_outcome::mismatched: return "mismatched";
    case step_outcome::not_executable: return "not executable";
    case step_outcome::failed: return "failed";
    case step_outcome::vision_failed: return "vision failed";
  }
  return "?";
}

/// One attempt at a Cross move on the present rope: a step of the plan, a retry of it, or a
/// move the replanning search chose.
struct executed_step {
  /// The plan step this attempt belongs to (1-based, as `plan_step_motion` counts); for a
  /// replanned move, the plan step whose failure started the replanning.
  std::size_t plan_step = 0;
  /// 0 for the plan's own move, k ≥ 1 for the k-th retry (another grasp rule or yaw branch).
  int attempt = 0;
  /// True for a move the replanning search chose (not in the plan).
  bool replanned = false;
  /// The topological move in text form (`to_string(move)`, e.g. `Ce s=1 terminal=under
  /// sign=-`).
  std::string move;
  /// Its object-level parameters (docs/planning.md#object-level-parameters).
  cross_parameters cross;
  /// The grasp policy and hand-yaw branch used, in words (e.g. "thesis grasp, free yaw").
  std::string policy;
  /// Index in `run_record::frames` of the observation the step was planned on, and of the
  /// one after it (equal to `frame_before` when nothing was observed after).
  std::size_t frame_before = 0;
  std::size_t frame_after = 0;
  /// The robot commands in text form (`to_string(robot_command)`), in order.
  std::vector<std::string> commands;
  /// The main arm's planned tool-centre-point path in the table frame [m] (the forward
  /// kinematics of its planned joint path, one point a sample); empty if none was planned.
  std::vector<Eigen::Vector3d> path;
  /// Each arm's planned joint trajectory for the step ([0] main, [1] helper): the step's
  /// trajectory actions of that arm joined in execution order on one time axis that starts at
  /// 0 and runs through every action of both arms (an arm's samples stop while the other
  /// moves; gripper actions take no time here). Empty for an arm without commands.
  std::array<joint_trajectory, 2> trajectories;
  /// The P-data the step should produce (the plan's next state, or the search's target).
  pdata expected;
  /// The P-data observed after the step (nullopt when nothing was observed or the vision
  /// failed).
  std::optional<pdata> observed;
  step_outcome status = step_outcome::matched;
  /// True iff `status == matched`.
  bool matched = false;
  /// What went wrong, naming the arm, command and point, or the contact; empty when matched.
  std::string failure;
};

/// One decision of the loop beyond following the plan: a retry, a replanning search and its
/// result, giving up. Logged in order.
struct run_decision {
  /// The plan step it belongs to (1-based; 0 = before the first step, e.g. refusing the
  /// plan).
  std::size_t plan_step = 0;
  /// What was decided and why, one line (e.g. "observed P-data differs from plan state 2:
  /// searching 3 moves deep").
  std::string text;
};

/// The outcome of a run: success means the last observed state's over-closure is the
/// demonstrated knot (docs/execution.md#success), judged from the camera's frame.
struct run_outcome {
  bool success = false;
  /// The P-data of the last readable observation.
  pdata final_p;
  /// The knot name of `final_p`'s over-closure (e.g. "3_1", "0_1" for the unknot), or empty
  /// when the table does not determine it or nothing could be read.
  std::string final_knot;
  /// The demonstrated knot's name (the plan's), or empty.
  std::string target_knot;
  /// Why the run ended, one line (e.g. "plan completed", "replanning exhausted 40 attempts").
  std::string message;
  /// False when the run refused the plan before moving (e.g. a demonstration larger than the
  /// workcell's rope can tie): nothing was executed.
  bool attempted = true;
};

/// Everything one run of the closed loop produced, in order.
struct run_record {
  /// The camera model of the observations (table frame ↔ pixels), for drawing paths over
  /// frames.
  std::optional<camera> cam;
  /// Every observation, in order (`frames[i].index == i`).
  std::vector<observed_frame> frames;
  /// Every executed (or attempted) step, in order.
  std::vector<executed_step> steps;
  /// Every retry, replanning and give-up decision, in order.
  std::vector<run_decision> decisions;
  run_outcome outcome;
};

}  // namespace kpo
