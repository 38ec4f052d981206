/// @file
/// A serial chain of revolute joints from a Denavit–Hartenberg table (standard or modified):
/// joint limits and speeds, forward kinematics and the geometric Jacobian.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cmath>
#include <limits>
#include <numbers>
#include <string>
#include <utility>
#include <vector>

#include "kpo/core/error.hpp"
#include "kpo/core/format.hpp"

namespace kpo {

/// Which Denavit–Hartenberg convention a table uses.
///  - `standard` (Denavit–Hartenberg 1955, Spong): joint i moves frame i−1 → i by
///    `A_i = Rz(θ_i)·Tz(d_i)·Tx(a_i)·Rx(α_i)`; joint i turns about z_{i−1}. The PA10-7C parameter
///    table (docs/kinematics.md#pa10-parameters) gives the PA10-7C in this form.
///  - `modified` (Craig 1986): `A_i = Rx(α_{i−1})·Tx(a_{i−1})·Rz(θ_i)·Tz(d_i)`; joint i turns
///    about z_i. Row i of a modified table holds (a_{i−1}, α_{i−1}, d_i, θ-offset_i).
enum class dh_convention : unsigned char { standard, modified };

/// One row of a DH table for a revolute joint, plus the joint's limits and speed.
///
/// The joint coordinate q (what a controller reads) maps onto the DH angle by
/// `θ = sign·q + offset`, so a model can match a controller whose zero or direction differs
/// from the DH convention. Limits and speeds are in joint coordinates.
struct dh_joint {
  double a = 0.0;                    ///< link length [m]
  double alpha = 0.0;                ///< link twist [rad]
  double d = 0.0;                    ///< link offset [m]
  double offset = 0.0;               ///< DH angle at q = 0 [rad]
  double sign = 1.0;                 ///< +1 or −1: direction of q relative to θ
  double lower = -std::numbers::pi;  ///< lower joint limit on q [rad]
  double upper = std::numbers::pi;   ///< upper joint limit on q [rad]
  double max_speed = std::numeric_limits<double>::infinity();  ///< |q̇| bound [rad/s]
  friend bool operator==(const dh_joint&, const dh_joint&) = default;
};

namespace detail {

/// Degrees with a few digits, for error messages ("137.5°").
template <class = void>
inline std::string degrees_text(double rad) {
  return format_number(rad * 180.0 / std::numbers::pi, 6) + "°";
}

/// Throws `invalid_kinematics` unless `t` is a finite rigid transform (orthonormal rotation,
/// det +1, last row 0 0 0 1) — a base or tool frame.
template <class = void>
inline void check_rigid(const Eigen::Isometry3d& t, const char* what) {
  const Eigen::Matrix4d& m = t.matrix();
  if (!m.allFinite()) raise<invalid_kinematics>(std::string(what) + " transform is not finite");
  const Eigen::Matrix3d r = m.topLeftCorner<3, 3>();
  if ((r * r.transpose() - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff() > 1e-9 ||
      r.determinant() < 0 || m.row(3) != Eigen::RowVector4d(0, 0, 0, 1))
    raise<invalid_kinematics>(std::string(what) + " transform is not a rigid motion");
}

}  // namespace detail

/// A serial chain of `dof()` revolute joints described by a DH table, with a base transform
/// (the chain's frame 0 in the caller's reference frame) and a tool transform (the tool frame
/// in the last joint's frame). Forward kinematics returns `base·A_1(q_1)·…·A_n(q_n)·tool`.
///
/// `N` is the joint count when it is known at compile time (the PA10-7C is `serial_chain<7>`,
/// whose joint vectors and Jacobians are fixed-size Eigen objects), or `Eigen::Dynamic`.
/// The class is a regular value; every query is `const` and thread-safe.
///
/// Inputs are taken as `Eigen::MatrixBase` so that any vector expression of the right length
/// works; a wrong length or a non-finite value throws `kpo::invalid_kinematics` naming the
/// joint (1-based, as on the robot).
template <int N = Eigen::Dynamic>
class serial_chain {
  static_assert(N == Eigen::Dynamic || N > 0, "a chain has at least one joint");

 public:
  /// Joint vector type (radians).
  using joint_vector = Eigen::Matrix<double, N, 1>;
  /// Geometric Jacobian type: rows 0–2 linear velocity of the tool origin, rows 3–5 angular
  /// velocity, both in the reference frame (the frame `base` is given in).
  using jacobian_matrix = Eigen::Matrix<double, 6, N>;

  /// Builds a chain from its DH rows (joint 1 first).
  /// @throws invalid_kinematics if the row count differs from `N`, a parameter is not finite,
  ///   a sign is not ±1, a limit pair is empty (lower > upper), a speed is not positive, or
  ///   base/tool is not a rigid transform; the message names the joint.
  explicit serial_chain(std::vector<dh_joint> joints,
                        dh_convention convention = dh_convention::standard,
                        const Eigen::Isometry3d& base = Eigen::Isometry3d::Identity(),
                        const Eigen::Isometry3d& tool = Eigen::Isometry3d::Identity())
      : joints_(std::move(joints)), convention_(convention), base_(base), tool_(tool) {
    if (joints_.empty()) detail::raise<invalid_kinematics>("a chain needs at least one joint");
    if (N != Eigen::Dynamic && static_cast<int>(joints_.size()) != N)
      detail::raise<invalid_kinematics>("expected " + std::to_string(N) + " DH rows, got " +
                                        std::to_string(joints_.size()));
    for (std::size_t i = 0; i < joints_.size(); ++i) {
      const dh_joint& j = joints_[i];
      const std::string name = "joint " + std::to_string(i + 1);
      if (!std::isfinite(j.a) || !std::isfinite(j.alpha) || !std::isfinite(j.d) ||
          !std::isfinite(j.offset) || std::isnan(j.lower) || std::isnan(j.upper))
        detail::raise<invalid_kinematics>(name + ": DH parameters and limits must be numbers");
      if (j.sign != 1.0 && j.sign != -1.0)
        detail::raise<invalid_kinematics>(name + ": sign must be +1 or -1");
      if (!(j.lower <= j.upper))
        detail::raise<invalid_kinematics>(name + ": lower limit " + detail::degrees_text(j.lower) +
                                          " exceeds upper limit " + detail::degrees_text(j.upper));
      if (!(j.max_speed > 0.0))
        detail::raise<invalid_kinematics>(name + ": maximum speed must be positive");
      links_.push_back({std::cos(j.alpha), std::sin(j.alpha), j.a, j.d, j.sign, j.offset});
    }
    detail::check_rigid(base_, "base");
    detail::check_rigid(tool_, "tool");
  }

  /// Number of joints.
  [[nodiscard]] int dof() const noexcept { return static_cast<int>(joints_.size()); }
  /// DH row and limits of joint `i` (0-based). Precondition: 0 ≤ i < dof().
  [[nodiscard]] const dh_joint& joint(int i) const { return joints_[static_cast<std::size_t>(i)]; }
  /// All DH rows, joint 1 first.
  [[nodiscard]] const std::vector<dh_joint>& joints() const noexcept { return joints_; }
  /// The DH convention of the table.
  [[nodiscard]] dh_convention convention() const noexcept { return convention_; }
  /// Frame 0 of the chain in the reference frame.
  [[nodiscard]] const Eigen::Isometry3d& base() const noexcept { return base_; }
  /// Tool frame in the frame of the last joint.
  [[nodiscard]] const Eigen::Isometry3d& tool() const noexcept { return tool_; }

  /// Lower joint limits (radians).
  [[nodiscard]] joint_vector lower_limits() const { return collect(&dh_joint::lower); }
  /// Upper joint limits (radians).
  [[nodiscard]] joint_vector upper_limits() const { return collect(&dh_joint::upper); }
  /// Maximum joint speeds (rad/s).
  [[nodiscard]] joint_vector max_speeds() const { return collect(&dh_joint::max_speed); }

  /// Checks that `q` has `dof()` finite entries.
  /// @throws invalid_kinematics "expected 7 joint values, got 6" or "joint 3 is not finite".
  template <class D>
  void check_joints(const Eigen::MatrixBase<D>& q) const {
    if (q.cols() != 1 || q.rows() != dof())
      detail::raise<invalid_kinematics>("expected " + std::to_string(dof()) +
                                        " joint values, got " + std::to_string(q.size()));
    for (Eigen::Index i = 0; i < q.rows(); ++i)
      if (!std::isfinite(q(i)))
        detail::raise<invalid_kinematics>("joint " + std::to_string(i + 1) + " is not finite");
  }

  /// True iff every joint of `q` lies in [lower − tol, upper + tol]. Precondition: `q` passes
  /// `check_joints`.
  template <class D>
  [[nodiscard]] bool within_limits(const Eigen::MatrixBase<D>& q, double tol = 0.0) const {
    for (int i = 0; i < dof(); ++i)
      if (!(q(i) >= joint(i).lower - tol && q(i) <= joint(i).upper + tol)) return false;
    return true;
  }

  /// Checks `check_joints` and the joint limits (with tolerance `tol`).
  /// @throws invalid_kinematics naming the first joint outside its limits, with its value.
  template <class D>
  void check_limits(const Eigen::MatrixBase<D>& q, double tol = 0.0) const {
    check_joints(q);
    for (int i = 0; i < dof(); ++i)
      if (!(q(i) >= joint(i).lower - tol && q(i) <= joint(i).upper + tol))
        detail::raise<invalid_kinematics>("joint " + std::to_string(i + 1) + " = " +
                                          detail::degrees_text(q(i)) + " is outside its limits [" +
                                          detail::degrees_text(joint(i).lower) + ", " +
                                          detail::degrees_text(joint(i).upper) + "]");
  }

  /// DH angles θ_i = sign_i·q_i + offset_i of a joint vector (no validation).
  template <class D>
  [[nodiscard]] joint_vector dh_angles(const Eigen::MatrixBase<D>& q) const {
    joint_vector t = make_vector();
    for (int i = 0; i < dof(); ++i) t(i) = links_[idx(i)].sign * q(i) + links_[idx(i)].offset;
    return t;
  }

  /// Forward kinematics: the tool frame in the reference frame. O(dof()).
  /// @throws invalid_kinematics on a wrong joint count or a non-finite joint.
  template <class D>
  [[nodiscard]] Eigen::Isometry3d forward(const Eigen::MatrixBase<D>& q) const {
    check_joints(q);
    return forward_unchecked(q, nullptr);
  }

  /// Forward kinematics and, in `jac`, the geometric Jacobian at the same time. O(dof()).
  /// @throws invalid_kinematics on a wrong joint count or a non-finite joint.
  template <class D>
  Eigen::Isometry3d forward(const Eigen::MatrixBase<D>& q, jacobian_matrix& jac) const {
    check_joints(q);
    return forward_unchecked(q, &jac);
  }

  /// Geometric Jacobian of the tool frame (see `jacobian_matrix`). O(dof()).
  /// @throws invalid_kinematics on a wrong joint count or a non-finite joint.
  template <class D>
  [[nodiscard]] jacobian_matrix jacobian(const Eigen::MatrixBase<D>& q) const {
    jacobian_matrix jac;
    (void)forward(q, jac);
    return jac;
  }

  /// Every link frame in the reference frame: element 0 is frame 0 (= base), element i the
  /// frame after joint i (without the tool), so `dof() + 1` frames. Used for drawing the arm
  /// and for elbow/wrist positions. @throws invalid_kinematics as `forward`.
  template <class D>
  [[nodiscard]] std::vector<Eigen::Isometry3d> frames(const Eigen::MatrixBase<D>& q) const {
    check_joints(q);
    std::vector<Eigen::Isometry3d> out;
    out.reserve(joints_.size() + 1);
    Eigen::Isometry3d t = base_;
    out.push_back(t);
    for (int i = 0; i < dof(); ++i) {
      t = t * link_transform(i, q(i));
      out.push_back(t);
    }
    return out;
  }

  /// The transform of link i (0-based) alone at joint value `qi` (A_{i+1} of the table).
  [[nodiscard]] Eigen::Isometry3d link_transform(int i, double qi) const {
    const link& l = links_[idx(i)];
    const double th = l.sign * qi + l.offset;
    const double ct = std::cos(th), st = std::sin(th);
    Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
    Eigen::Matrix3d r;
    if (convention_ == dh_convention::standard) {
      r << ct, -st * l.ca, st * l.sa, st, ct * l.ca, -ct * l.sa, 0.0, l.sa, l.ca;
      t.translation() << l.a * ct, l.a * st, l.d;
    } else {
      r << ct, -st, 0.0, st * l.ca, ct * l.ca, -l.sa, st * l.sa, ct * l.sa, l.ca;
      t.translation() << l.a, -l.sa * l.d, l.ca * l.d;
    }
    t.linear() = r;
    return t;
  }

 private:
  struct link {
    double ca, sa, a, d, sign, offset;
  };

  static std::size_t idx(int i) { return static_cast<std::size_t>(i); }

  joint_vector make_vector() const {
    if constexpr (N == Eigen::Dynamic)
      return joint_vector(dof());
    else
      return joint_vector();
  }

  joint_vector collect(double dh_joint::*field) const {
    joint_vector v = make_vector();
    for (int i = 0; i < dof(); ++i) v(i) = joints_[idx(i)].*field;
    return v;
  }

  // Accumulates rotation and position separately (cheaper than 4x4 products); records each
  // joint axis and origin when a Jacobian is wanted.
  template <class D>
  Eigen::Isometry3d forward_unchecked(const Eigen::MatrixBase<D>& q, jacobian_matrix* jac) const {
    Eigen::Matrix3d r = base_.linear();
    Eigen::Vector3d p = base_.translation();
    const int n = dof();
    if constexpr (N == Eigen::Dynamic) {
      if (jac) jac->resize(6, n);
    }
    for (int i = 0; i < n; ++i) {
      const link& l = links_[idx(i)];
      const double th = l.sign * q(i) + l.offset;
      const double ct = std::cos(th), st = std::sin(th);
      if (convention_ == dh_convention::standard) {
        if (jac) {  // joint i turns about z_{i-1}: the current frame, before A_i
          jac->template block<3, 1>(0, i) = r.col(2);
          jac->template block<3, 1>(3, i) = p;
        }
        p += r.col(0) * (l.a * ct) + r.col(1) * (l.a * st) + r.col(2) * l.d;
        const Eigen::Vector3d x = r.col(0) * ct + r.col(1) * st;
        const Eigen::Vector3d y = -r.col(0) * st + r.col(1) * ct;
        const Eigen::Vector3d z = r.col(2);
        r.col(0) = x;
        r.col(1) = y * l.ca + z * l.sa;
        r.col(2) = -y * l.sa + z * l.ca;
      } else {
        // Rx(alpha) Tx(a) first: the joint axis is the z axis after this twist.
        p += r.col(0) * l.a;
        const Eigen::Vector3d y0 = r.col(1), z0 = r.col(2);
        r.col(1) = y0 * l.ca + z0 * l.sa;
        r.col(2) = -y0 * l.sa + z0 * l.ca;
        if (jac) {
          jac->template block<3, 1>(0, i) = r.col(2);
          jac->template block<3, 1>(3, i) = p;
        }
        const Eigen::Vector3d x = r.col(0) * ct + r.col(1) * st;
        const Eigen::Vector3d y = -r.col(0) * st + r.col(1) * ct;
        r.col(0) = x;
        r.col(1) = y;
        p += r.col(2) * l.d;
      }
    }
    Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
    t.linear() = r * tool_.linear();
    t.translation() = p + r * tool_.translation();
    if (jac) {
      // Column i holds (axis, origin) so far; turn it into (axis × (p_e − origin), axis)·sign.
      const Eigen::Vector3d pe = t.translation();
      for (int i = 0; i < n; ++i) {
        const Eigen::Vector3d axis = jac->template block<3, 1>(0, i);
        const Eigen::Vector3d origin = jac->template block<3, 1>(3, i);
        const double s = links_[idx(i)].sign;
        jac->template block<3, 1>(0, i) = s * axis.cross(pe - origin);
        jac->template block<3, 1>(3, i) = s * axis;
      }
    }
    return t;
  }

  std::vector<dh_joint> joints_;
  std::vector<link> links_;
  dh_convention convention_;
  Eigen::Isometry3d base_;
  Eigen::Isometry3d tool_;
};

}  // namespace kpo
