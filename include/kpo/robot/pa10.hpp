/// @file
/// The Mitsubishi PA10-7C arm (docs/kinematics.md#pa10-parameters): its DH model with the
/// parameters (docs/kinematics.md#pa10-parameters) by default, a second parameter set for the
/// geometry of common simulator models, and the default kinematics policy of kpo (closed-form S-R-S
/// inverse kinematics).
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <array>
#include <numbers>
#include <vector>

#include "kpo/robot/ik_result.hpp"
#include "kpo/robot/serial_chain.hpp"
#include "kpo/robot/srs_ik.hpp"

namespace kpo {

/// Parameters of a PA10-7C model. Lengths in metres, angles in radians, speeds in rad/s.
///
/// The DH table is that of docs/kinematics.md#pa10-parameters: `A_i =
/// Rz(θ_i)·Tz(d_i)·Tx(a_i)·Rx(α_i)` with d = (shoulder_height, 0, upper_arm, 0, forearm, 0, wrist),
/// a = 0, α = (−90, 90, −90, 90, −90, 90, 0)°. `sign` and `offset` map the controller's joint
/// values onto the DH angles (θ_i = sign_i·q_i + offset_i) so that the model can match a controller
/// whose zero or direction differs; limits and speeds are in controller values.
struct pa10_parameters {
  double shoulder_height = 0.317;  ///< d1: base to shoulder [m]
  double upper_arm = 0.450;        ///< d3: shoulder to elbow [m]
  double forearm = 0.480;          ///< d5: elbow to wrist [m]
  double wrist = 0.070;            ///< d7: wrist centre to flange [m]
  std::array<double, 7> lower = deg({-177, -91, -174, -137, -255, -165, -255});
  std::array<double, 7> upper = deg({177, 91, 174, 137, 255, 165, 255});
  std::array<double, 7> max_speed = {
      1.0, 1.0, 2.0, 2.0, 2 * std::numbers::pi, 2 * std::numbers::pi, 2 * std::numbers::pi};
  std::array<double, 7> sign = {1, 1, 1, 1, 1, 1, 1};
  std::array<double, 7> offset = {0, 0, 0, 0, 0, 0, 0};
  Eigen::Isometry3d base = Eigen::Isometry3d::Identity();  ///< robot base in the reference frame
  Eigen::Isometry3d tool = Eigen::Isometry3d::Identity();  ///< tool (hand) frame in the flange

  /// The PA10-7C parameter table (docs/kinematics.md#pa10-parameters): d = (0.317, 0, 0.450, 0,
  /// 0.480, 0, 0.070) m, limits ±(177, 91, 174, 137, 255, 165, 255)°, speeds (1, 1, 2, 2, 2π, 2π,
  /// 2π) rad/s.
  [[nodiscard]] static pa10_parameters spec() { return {}; }

  /// The 0.315 / 0.45 / 0.50 / 0.08 m geometry found in common simulator model files of the
  /// PA10-7C (same joint layout, limits and speeds as `spec()`).
  [[nodiscard]] static pa10_parameters simulator() {
    pa10_parameters p;
    p.shoulder_height = 0.315;
    p.upper_arm = 0.45;
    p.forearm = 0.50;
    p.wrist = 0.08;
    return p;
  }

  /// Degrees to radians, element-wise.
  [[nodiscard]] static constexpr std::array<double, 7> deg(std::array<double, 7> d) noexcept {
    for (double& x : d) x *= std::numbers::pi / 180.0;
    return d;
  }
};

/// The DH chain of a PA10-7C model.
/// @throws invalid_kinematics for unusable parameters (non-positive arm lengths, a sign that
///   is not ±1, an empty limit range; names the joint).
template <class = void>
[[nodiscard]] inline serial_chain<7> pa10_chain(
    const pa10_parameters& p = pa10_parameters::spec()) {
  constexpr double h = std::numbers::pi / 2;
  const double d[7] = {p.shoulder_height, 0.0, p.upper_arm, 0.0, p.forearm, 0.0, p.wrist};
  const double alpha[7] = {-h, h, -h, h, -h, h, 0.0};
  std::vector<dh_joint> rows;
  for (std::size_t i = 0; i < 7; ++i)
    rows.push_back(
        {0.0, alpha[i], d[i], p.offset[i], p.sign[i], p.lower[i], p.upper[i], p.max_speed[i]});
  return serial_chain<7>(std::move(rows), dh_convention::standard, p.base, p.tool);
}

/// The PA10-7C as a `Kinematics` model: forward kinematics and Jacobian from its DH chain, and
/// closed-form inverse kinematics (`srs_ik`) whose `inverse(pose, seed)` continues the seed
/// (the nearest policy: seed's branch and arm angle when feasible). For other choices — the
/// maximum-margin solution, a kept branch, a symmetric rope grip, a given arm angle — call
/// `solve` with `srs_ik_options`. Regular value; all queries are const and thread-safe.
class pa10 {
 public:
  using joint_vector = Eigen::Matrix<double, 7, 1>;
  using jacobian_matrix = Eigen::Matrix<double, 6, 7>;

  /// @throws invalid_kinematics for unusable parameters (see `pa10_chain`).
  template <class = void>
  explicit pa10(const pa10_parameters& p = pa10_parameters::spec())
      : params_(p), ik_(pa10_chain(p)) {}

  /// 7.
  [[nodiscard]] static constexpr int dof() noexcept { return 7; }
  /// The parameters this model was built from.
  [[nodiscard]] const pa10_parameters& parameters() const noexcept { return params_; }
  /// The DH chain.
  [[nodiscard]] const serial_chain<7>& chain() const noexcept { return ik_.chain(); }
  /// The closed-form solver (branches, feasible arm angles, arm angle of a configuration).
  [[nodiscard]] const srs_ik& analytic() const noexcept { return ik_; }

  /// Tool frame in the reference frame. @throws invalid_kinematics for a malformed `q`.
  template <class D>
  [[nodiscard]] Eigen::Isometry3d forward(const Eigen::MatrixBase<D>& q) const {
    return chain().forward(q);
  }
  /// Geometric Jacobian (see `serial_chain::jacobian_matrix`).
  /// @throws invalid_kinematics for a malformed `q`.
  template <class D>
  [[nodiscard]] jacobian_matrix jacobian(const Eigen::MatrixBase<D>& q) const {
    return chain().jacobian(q);
  }
  /// Joint limits and speeds.
  template <class = void>
  [[nodiscard]] joint_vector lower_limits() const { return chain().lower_limits(); }
  template <class = void>
  [[nodiscard]] joint_vector upper_limits() const { return chain().upper_limits(); }
  template <class = void>
  [[nodiscard]] joint_vector max_speeds() const { return chain().max_speeds(); }

  /// Inverse kinematics continuing `seed` (`srs_policy::nearest`). O(1), no iteration.
  /// @throws invalid_kinematics for a malformed seed or pose.
  template <class D>
  [[nodiscard]] ik_result<joint_vector> inverse(const Eigen::Isometry3d& pose,
                                                const Eigen::MatrixBase<D>& seed) const {
    const srs_ik_result r = ik_.solve(pose, seed);
    return {r.status, r.q, 0};
  }

  /// Closed-form solve with explicit options (see `srs_ik::solve`).
  template <class D>
  [[nodiscard]] srs_ik_result solve(const Eigen::Isometry3d& pose, const Eigen::MatrixBase<D>& seed,
                                    const srs_ik_options& opt = {}) const {
    return ik_.solve(pose, seed, opt);
  }
  /// Closed-form solve without a seed (maximum margin unless an arm angle is given).
  template <class = void>
  [[nodiscard]] srs_ik_result solve(const Eigen::Isometry3d& pose,
                                    const srs_ik_options& opt = {}) const {
    return ik_.solve(pose, opt);
  }

 private:
  pa10_parameters params_;
  srs_ik ik_;
};

}  // namespace kpo
