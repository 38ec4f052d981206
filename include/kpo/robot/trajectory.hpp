/// @file
/// `joint_trajectory`, the value a robot backend executes, on its own so that the backend
/// policy (`robot/backend.hpp`) and the types that carry trajectories need not include the
/// joint-path planner (`robot/joint_path.hpp`, the PA10 and its inverse kinematics).
/// docs/compile-cost.md.
#pragma once

#include <Eigen/Core>
#include <cstddef>
#include <vector>

namespace kpo {

/// A joint trajectory of an arm with any number of joints: joints at increasing times, moving
/// linearly in joint space between samples (`q[k](j)` is joint j at sample k, `q[k].size()` the
/// joint count). `waypoints[i]` is the sample index of input pose i.
struct joint_trajectory {
  std::vector<double> time;        ///< [s], time[0] = 0
  std::vector<Eigen::VectorXd> q;  ///< [rad]
  std::vector<std::size_t> waypoints;
};

}  // namespace kpo
