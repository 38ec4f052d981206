/// @file
/// The robot-backend policy: what the manipulation layer needs of one arm's controller, at
/// joint level, so that a real controller, a simulated arm or a recorder plugs in alike.
/// See docs/manipulation.md.
#pragma once

#include <Eigen/Core>
#include <concepts>
#include <string>

#include "kpo/robot/trajectory.hpp"

namespace kpo {

/// How the execution of a joint trajectory ended.
enum class motion_status {
  completed,    ///< every sample reached on time
  joint_limit,  ///< a joint would leave its limits (the motion stopped before it)
  collision,    ///< the arm touched the table, the other arm or itself
  lost_grasp,   ///< the gripper was holding the rope and no longer is
  rejected,     ///< the trajectory was malformed or does not start at the present joints
  fault,        ///< the controller failed for another reason (see the message)
};

/// The status of a blocking motion: never a silent partial move.
struct motion_result {
  motion_status status = motion_status::completed;
  double time = 0;      ///< trajectory time [s] reached when the motion ended
  std::string message;  ///< what happened, naming the joint or the contact; empty when completed
  [[nodiscard]] bool ok() const noexcept { return status == motion_status::completed; }
};

/// A gripper command.
enum class gripper_action { open, close };

/// The gripper's state after a command.
struct gripper_result {
  bool closed = false;   ///< the fingers are closed
  bool holding = false;  ///< the closed fingers hold the rope
  std::string message;   ///< e.g. why nothing was grasped
};

/// One arm's controller (joint level).
///
/// Requirements on a model `b` of type `B`:
///  - `std::as_const(b).joints()`: the present joint vector [rad], convertible to
///    `Eigen::VectorXd`;
///  - `b.execute(traj)`: runs the timed `joint_trajectory` (blocking) from the present joints
///    and returns a `motion_result`; a trajectory whose first sample is not the present joints
///    is `rejected`;
///  - `b.gripper(action)`: opens or closes the gripper (blocking), returns a `gripper_result`.
/// Models: `recording_backend` (JSON lines for a real controller), the simulated arms of the
/// MuJoCo world, `robot_backend_archetype` (the minimal model, for tests of generic code).
template <class B>
concept RobotBackend = requires(B& b, const B& cb, const joint_trajectory& t, gripper_action g) {
  { cb.joints() } -> std::convertible_to<Eigen::VectorXd>;
  { b.execute(t) } -> std::same_as<motion_result>;
  { b.gripper(g) } -> std::same_as<gripper_result>;
};

/// The minimal `RobotBackend`: it holds a joint vector, "executes" by jumping to a
/// trajectory's last sample and grips nothing. For compile-time checks of generic code.
struct robot_backend_archetype {
  Eigen::VectorXd q = Eigen::VectorXd::Zero(7);
  [[nodiscard]] Eigen::VectorXd joints() const { return q; }
  motion_result execute(const joint_trajectory& t) {
    if (!t.q.empty()) q = t.q.back();
    return {};
  }
  gripper_result gripper(gripper_action a) { return {a == gripper_action::close, false, {}}; }
};
static_assert(RobotBackend<robot_backend_archetype>);

}  // namespace kpo
