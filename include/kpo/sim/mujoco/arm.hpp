/// @file
/// `mujoco_arm`: one arm of a `mujoco_world` as a model of `RobotBackend`
/// (robot/backend.hpp), for the manipulation layer's executor.
#pragma once

#include <Eigen/Core>

#include "kpo/robot/backend.hpp"
#include "kpo/robot/joint_path.hpp"
#include "kpo/sim/mujoco/world.hpp"

namespace kpo {

/// A handle on arm `id` of a world (which must outlive it). Executing on one arm advances
/// the whole world; the other arm holds its joints meanwhile. Cheap to copy.
class mujoco_arm {
 public:
  /// @throws invalid_input if the world has no arms.
  mujoco_arm(mujoco_world& world, arm_id id) : world_(&world), id_(id) { (void)world.joints(id); }

  /// The present joint values [rad].
  [[nodiscard]] Eigen::VectorXd joints() const { return world_->joints(id_); }
  /// Runs a timed joint trajectory (see `mujoco_world::execute` for the statuses).
  motion_result execute(const joint_trajectory& t) { return world_->execute(id_, t); }
  /// The same for any trajectory type with `time[k]`, `q[k](j)` and `q[k].size()`.
  template <class Traj>
  motion_result execute(const Traj& t) {
    return world_->execute(id_, t);
  }
  /// Opens or closes the gripper; closing grasps the rope only if it lies between the fingers.
  gripper_result gripper(gripper_action a) { return world_->gripper(id_, a); }

  [[nodiscard]] arm_id id() const noexcept { return id_; }
  [[nodiscard]] mujoco_world& world() const noexcept { return *world_; }

 private:
  mujoco_world* world_;
  arm_id id_;
};

static_assert(RobotBackend<mujoco_arm>);

}  // namespace kpo
