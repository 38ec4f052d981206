/// @file
/// `recording_backend`: a `RobotBackend` that executes nothing and writes every trajectory and
/// gripper command as JSON lines, for a real controller to replay (format in
/// docs/manipulation.md):
///
/// ```
/// {"arm":"main","seq":0,"kind":"trajectory","samples":3}
/// {"arm":"main","seq":0,"t":0,"q":[0.1,0.2,0.3,0.4,0.5,0.6,0.7]}
/// {"arm":"main","seq":0,"t":0.012,"q":[...]}
/// {"arm":"main","seq":0,"t":0.025,"q":[...]}
/// {"arm":"main","seq":1,"kind":"gripper","action":"close"}
/// ```
/// One line per record: a trajectory header, then one line per sample (time [s] from the
/// trajectory's start, joints [rad]); a gripper line. `seq` numbers the arm's commands. Several
/// arms may share one stream: every line names its arm.
#pragma once

#include <Eigen/Core>
#include <cmath>
#include <cstdio>
#include <ostream>
#include <string>

#include "kpo/core/error.hpp"
#include "kpo/robot/backend.hpp"

namespace kpo {

/// Records what it is asked to do (see the file comment). Before writing a trajectory it checks
/// it as a controller would, and answers `rejected` — writing nothing — when sizes disagree, a
/// value is not finite, times do not start at 0 or decrease, or the first sample is not the
/// present joints (within `start_tolerance` rad). After a trajectory the present joints are its
/// last sample. The gripper is assumed to hold the rope whenever it is closed (a recorder
/// cannot see it; `gripper_result::message` says so).
class recording_backend {
 public:
  /// Writes to `out` (which must outlive the backend) as arm `arm`, starting at joints `q0`.
  /// @throws invalid_kinematics if `q0` is empty or not finite.
  template <class = void>
  recording_backend(std::ostream& out, std::string arm, Eigen::VectorXd q0,
                    double start_tolerance = 1e-6)
      : out_(&out), arm_(std::move(arm)), q_(std::move(q0)), tol_(start_tolerance) {
    if (q_.size() == 0 || !q_.allFinite())
      detail::raise<invalid_kinematics>("recording backend '" + arm_ +
                                        "': the start joints are empty or not finite");
  }

  [[nodiscard]] Eigen::VectorXd joints() const { return q_; }
  [[nodiscard]] const std::string& arm() const noexcept { return arm_; }
  [[nodiscard]] bool closed() const noexcept { return closed_; }

  template <class = void>
  motion_result execute(const joint_trajectory& t) {
    if (std::string why = check(t); !why.empty())
      return {motion_status::rejected, 0.0, "recording backend '" + arm_ + "': " + why};
    *out_ << "{\"arm\":\"" << arm_ << "\",\"seq\":" << seq_ << ",\"kind\":\"trajectory\",\"samples\":"
          << t.q.size() << "}\n";
    for (std::size_t k = 0; k < t.q.size(); ++k) {
      *out_ << "{\"arm\":\"" << arm_ << "\",\"seq\":" << seq_ << ",\"t\":" << num(t.time[k])
            << ",\"q\":[";
      for (Eigen::Index j = 0; j < t.q[k].size(); ++j) *out_ << (j ? "," : "") << num(t.q[k](j));
      *out_ << "]}\n";
    }
    ++seq_;
    q_ = t.q.back();
    return {motion_status::completed, t.time.back(), {}};
  }

  template <class = void>
  gripper_result gripper(gripper_action a) {
    closed_ = a == gripper_action::close;
    *out_ << "{\"arm\":\"" << arm_ << "\",\"seq\":" << seq_ << ",\"kind\":\"gripper\",\"action\":\""
          << (closed_ ? "close" : "open") << "\"}\n";
    ++seq_;
    return {closed_, closed_, closed_ ? "assumed holding: a recorder cannot see the rope" : ""};
  }

 private:
  template <class = void>
  static std::string num(double v) {
    char b[32];
    std::snprintf(b, sizeof b, "%.17g", v);
    return b;
  }
  template <class = void>
  std::string check(const joint_trajectory& t) const {
    if (t.q.empty()) return "empty trajectory";
    if (t.time.size() != t.q.size())
      return std::to_string(t.q.size()) + " samples but " + std::to_string(t.time.size()) + " times";
    for (std::size_t k = 0; k < t.q.size(); ++k) {
      if (t.q[k].size() != q_.size())
        return "sample " + std::to_string(k) + " has " + std::to_string(t.q[k].size()) +
               " joints, the arm " + std::to_string(q_.size());
      if (!t.q[k].allFinite() || !std::isfinite(t.time[k]))
        return "sample " + std::to_string(k) + " is not finite";
      if (k == 0 ? t.time[0] != 0.0 : !(t.time[k] >= t.time[k - 1]))
        return "time " + std::string(k == 0 ? "does not start at 0" : "decreases at sample " + std::to_string(k));
    }
    const double off = (t.q[0] - q_).cwiseAbs().maxCoeff();
    if (off > tol_)
      return "the trajectory starts " + std::to_string(off) + " rad away from the present joints";
    return {};
  }

  std::ostream* out_;
  std::string arm_;
  Eigen::VectorXd q_;
  double tol_;
  bool closed_ = false;
  std::size_t seq_ = 0;
};

static_assert(RobotBackend<recording_backend>);

}  // namespace kpo
