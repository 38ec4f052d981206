/// @file
/// The kinematics policy (docs/concepts/kinematics.md, docs/kinematics.md): the concepts an arm
/// model satisfies so that the manipulation layer can drive any arm, not only the PA10-7C.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <concepts>

#include "kpo/robot/ik_result.hpp"

namespace kpo {

/// A forward-kinematics model of an arm with `dof()` revolute joints.
///
/// Requirements on a model `k` of type `K` and a joint vector `q` (radians):
///  - `K::joint_vector`: an Eigen column vector of `dof()` doubles;
///  - `k.dof()`: the joint count;
///  - `k.forward(q)`: the tool frame in the reference frame (`Eigen::Isometry3d`);
///  - `k.jacobian(q)`: the 6×dof geometric Jacobian (linear velocity of the tool origin over
///    angular velocity, reference frame), convertible to `Eigen::Matrix<double, 6, Dynamic>`;
///  - `k.lower_limits()`, `k.upper_limits()`, `k.max_speeds()`: per-joint bounds.
/// `forward` and `jacobian` throw `kpo::invalid_kinematics` for a malformed `q`.
/// Models: `serial_chain<N>`, `pa10`.
template <class K>
concept ForwardKinematics = requires(const K& k, const typename K::joint_vector& q) {
  typename K::joint_vector;
  { k.dof() } -> std::convertible_to<int>;
  { k.forward(q) } -> std::convertible_to<Eigen::Isometry3d>;
  { k.jacobian(q) } -> std::convertible_to<Eigen::Matrix<double, 6, Eigen::Dynamic>>;
  { k.lower_limits() } -> std::convertible_to<typename K::joint_vector>;
  { k.upper_limits() } -> std::convertible_to<typename K::joint_vector>;
  { k.max_speeds() } -> std::convertible_to<typename K::joint_vector>;
};

/// A forward-kinematics model that also solves inverse kinematics from a seed.
///
/// `k.inverse(pose, seed)` returns `ik_result<K::joint_vector>`: on `ik_status::success`, `q`
/// lies within the joint limits and `k.forward(q)` equals `pose` to the model's tolerance; the
/// seed says which of several solutions is wanted (the nearest, or the one continuing the
/// seed's configuration — each model documents its policy). Unreachable poses are a status,
/// malformed input (NaN, wrong joint count) throws `kpo::invalid_kinematics`.
/// Models: `pa10` (closed form, docs/kinematics.md), `dls_kinematics<K>` (any `ForwardKinematics`).
template <class K>
concept Kinematics = ForwardKinematics<K> &&
    requires(const K& k, const Eigen::Isometry3d& pose, const typename K::joint_vector& seed) {
  { k.inverse(pose, seed) } -> std::same_as<ik_result<typename K::joint_vector>>;
};

}  // namespace kpo
