// The how-tos of docs/concepts/kinematics.md and docs/concepts/robot-backend.md, compiled and
// run: a user's own arm model (a planar two-link arm with its closed-form inverse) and a user's
// own joint-level backend (one that checks every trajectory before "moving", as a safety layer
// in front of a real controller would), each plugged into kpo's generic code.
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <catch2/catch.hpp>
#include <algorithm>
#include <cmath>
#include <numbers>
#include <string>
#include <vector>

#include "kpo/core/error.hpp"
#include "kpo/robot/backend.hpp"
#include "kpo/robot/concepts.hpp"
#include "kpo/robot/numeric_ik.hpp"

namespace {

// --- a Kinematics model (docs/concepts/kinematics.md#writing-your-own) ---------------------
// Two revolute joints about the table's z axis, links l1 and l2 in the table plane; the tool
// frame sits at the end of link 2, its x axis along the link.
class planar_2r {
 public:
  using joint_vector = Eigen::Vector2d;

  planar_2r(double l1, double l2) : l1_(l1), l2_(l2) {
    if (!(l1 > 0) || !(l2 > 0))
      kpo::detail::raise<kpo::invalid_kinematics>("planar_2r: link lengths must be positive");
  }

  [[nodiscard]] int dof() const { return 2; }
  [[nodiscard]] joint_vector lower_limits() const { return {-2.8, -2.8}; }
  [[nodiscard]] joint_vector upper_limits() const { return {2.8, 2.8}; }
  [[nodiscard]] joint_vector max_speeds() const { return {1.5, 2.0}; }

  [[nodiscard]] Eigen::Isometry3d forward(const joint_vector& q) const {
    check(q);
    Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
    t.translation() << l1_ * std::cos(q[0]) + l2_ * std::cos(q[0] + q[1]),
        l1_ * std::sin(q[0]) + l2_ * std::sin(q[0] + q[1]), 0.0;
    t.linear() = Eigen::AngleAxisd(q[0] + q[1], Eigen::Vector3d::UnitZ()).toRotationMatrix();
    return t;
  }

  // Geometric Jacobian: rows 0-2 linear velocity of the tool origin, rows 3-5 angular velocity.
  [[nodiscard]] Eigen::Matrix<double, 6, 2> jacobian(const joint_vector& q) const {
    check(q);
    const double s1 = std::sin(q[0]), c1 = std::cos(q[0]);
    const double s12 = std::sin(q[0] + q[1]), c12 = std::cos(q[0] + q[1]);
    Eigen::Matrix<double, 6, 2> j = Eigen::Matrix<double, 6, 2>::Zero();
    j(0, 0) = -l1_ * s1 - l2_ * s12;
    j(1, 0) = l1_ * c1 + l2_ * c12;
    j(0, 1) = -l2_ * s12;
    j(1, 1) = l2_ * c12;
    j(5, 0) = j(5, 1) = 1.0;
    return j;
  }

  // Closed form: both elbow solutions of the position are tried; the one whose yaw (q1 + q2)
  // matches the pose and lies within the limits is returned (the nearer the seed if both do).
  // A pose off the plane, or whose orientation the position does not allow, is unreachable;
  // solutions only outside the limits give joint_limits.
  [[nodiscard]] kpo::ik_result<joint_vector> inverse(const Eigen::Isometry3d& pose,
                                                     const joint_vector& seed) const {
    check(seed);
    if (!pose.matrix().allFinite())
      kpo::detail::raise<kpo::invalid_kinematics>("planar_2r: the pose is not finite");
    kpo::ik_result<joint_vector> r;
    const Eigen::Vector3d p = pose.translation();
    const double c2 = (p.x() * p.x() + p.y() * p.y() - l1_ * l1_ - l2_ * l2_) / (2 * l1_ * l2_);
    const Eigen::Vector3d z = pose.linear().col(2);
    if (std::abs(p.z()) > 1e-9 || std::abs(c2) > 1.0 + 1e-12 || z.z() < 1.0 - 1e-9) {
      r.status = kpo::ik_status::unreachable;
      return r;
    }
    const double yaw = std::atan2(pose.linear()(1, 0), pose.linear()(0, 0));
    bool any = false, in_limits = false;
    for (const double sign : {1.0, -1.0}) {
      const double q2 = sign * std::acos(std::clamp(c2, -1.0, 1.0));
      const double q1 = std::atan2(p.y(), p.x()) -
                        std::atan2(l2_ * std::sin(q2), l1_ + l2_ * std::cos(q2));
      const joint_vector q(wrap(q1), q2);
      if (std::abs(wrap(q[0] + q[1] - yaw)) > 1e-9) continue;  // orientation not reachable
      any = true;
      if ((q.array() < lower_limits().array()).any() ||
          (q.array() > upper_limits().array()).any())
        continue;
      if (!in_limits || (q - seed).norm() < (r.q - seed).norm()) r.q = q;
      in_limits = true;
    }
    r.status = in_limits ? kpo::ik_status::success
               : any     ? kpo::ik_status::joint_limits
                         : kpo::ik_status::unreachable;
    return r;
  }

 private:
  static double wrap(double a) { return std::remainder(a, 2 * std::numbers::pi); }
  static void check(const joint_vector& q) {
    for (int i = 0; i < 2; ++i)
      if (!std::isfinite(q[i]))
        kpo::detail::raise<kpo::invalid_kinematics>("planar_2r: joint " +
                                                    std::to_string(i + 1) + " is not finite");
  }
  double l1_, l2_;
};
static_assert(kpo::ForwardKinematics<planar_2r>);
static_assert(kpo::Kinematics<planar_2r>);
static_assert(kpo::Kinematics<kpo::dls_kinematics<planar_2r>>);

// --- generic code over the policy, as kpo's manipulation layer is ---------------------------
template <kpo::Kinematics K>
bool reaches(const K& arm, const typename K::joint_vector& q,
             const typename K::joint_vector& seed) {
  const Eigen::Isometry3d goal = arm.forward(q);
  const auto r = arm.inverse(goal, seed);
  return r.ok() && arm.forward(r.q).isApprox(goal, 1e-9);
}

// --- a RobotBackend model (docs/concepts/robot-backend.md#writing-your-own) ------------------
// In front of a real controller: refuses a trajectory that does not start at the present joints
// or whose times do not increase, stops at the first sample outside the limits (reporting how
// far it got), and records what it executed.
class checking_backend {
 public:
  checking_backend(Eigen::VectorXd q, Eigen::VectorXd lower, Eigen::VectorXd upper)
      : q_(std::move(q)), lower_(std::move(lower)), upper_(std::move(upper)) {}

  [[nodiscard]] Eigen::VectorXd joints() const { return q_; }

  kpo::motion_result execute(const kpo::joint_trajectory& t) {
    if (t.q.empty() || t.q.size() != t.time.size())
      return {kpo::motion_status::rejected, 0, "empty trajectory or time/sample count mismatch"};
    if ((t.q.front() - q_).cwiseAbs().maxCoeff() > 1e-9)
      return {kpo::motion_status::rejected, 0, "does not start at the present joints"};
    for (std::size_t i = 0; i < t.q.size(); ++i) {
      if (i > 0 && !(t.time[i] > t.time[i - 1]))
        return {kpo::motion_status::rejected, 0,
                "sample " + std::to_string(i) + ": time does not increase"};
      for (int j = 0; j < 7; ++j)
        if (t.q[i][j] < lower_[j] || t.q[i][j] > upper_[j])
          return {kpo::motion_status::joint_limit, i > 0 ? t.time[i - 1] : 0.0,
                  "sample " + std::to_string(i) + ": joint " + std::to_string(j + 1) +
                      " leaves its limits"};
      q_ = t.q[i];  // a real backend sends the sample here and waits for it
      executed_.push_back(q_);
    }
    return {kpo::motion_status::completed, t.time.back(), {}};
  }

  kpo::gripper_result gripper(kpo::gripper_action a) {
    closed_ = a == kpo::gripper_action::close;
    return {closed_, false, closed_ ? "closed on nothing (no rope sensor)" : ""};
  }

  [[nodiscard]] const std::vector<Eigen::VectorXd>& executed() const { return executed_; }

 private:
  Eigen::VectorXd q_, lower_, upper_;
  std::vector<Eigen::VectorXd> executed_;
  bool closed_ = false;
};
static_assert(kpo::RobotBackend<checking_backend>);

template <kpo::RobotBackend B>
kpo::motion_result move_and_grip(B& backend, const kpo::joint_trajectory& t) {
  const kpo::motion_result m = backend.execute(t);
  if (m.ok()) (void)backend.gripper(kpo::gripper_action::close);
  return m;
}

kpo::joint_trajectory straight(const Eigen::Matrix<double, 7, 1>& a,
                               const Eigen::Matrix<double, 7, 1>& b, int samples) {
  kpo::joint_trajectory t;
  for (int i = 0; i < samples; ++i) {
    const double s = static_cast<double>(i) / (samples - 1);
    t.time.push_back(0.1 * i);
    t.q.push_back(a + s * (b - a));
  }
  return t;
}

}  // namespace

TEST_CASE("kinematics how-to: a planar arm's Jacobian matches finite differences",
          "[robot][concepts][property]") {
  const planar_2r arm(0.4, 0.3);
  const auto q = GENERATE(Eigen::Vector2d(0.0, 0.0), Eigen::Vector2d(0.3, -1.2),
                          Eigen::Vector2d(-2.0, 2.5), Eigen::Vector2d(1.0, 0.001));
  CAPTURE(q.transpose());
  const Eigen::Matrix<double, 6, 2> j = arm.jacobian(q);
  for (int k = 0; k < 2; ++k) {
    const double h = 1e-6;
    Eigen::Vector2d qp = q, qm = q;
    qp[k] += h;
    qm[k] -= h;
    const Eigen::Vector3d dp =
        (arm.forward(qp).translation() - arm.forward(qm).translation()) / (2 * h);
    CHECK((dp - j.col(k).head<3>()).norm() < 1e-7);
    CHECK(j.col(k).tail<3>().isApprox(Eigen::Vector3d::UnitZ()));
  }
}

TEST_CASE("kinematics how-to: closed form and damped least squares both invert the model",
          "[robot][concepts][property]") {
  const planar_2r arm(0.4, 0.3);
  const kpo::dls_kinematics<planar_2r> numeric(arm);
  const auto q = GENERATE(Eigen::Vector2d(0.5, 1.0), Eigen::Vector2d(-1.0, -0.7),
                          Eigen::Vector2d(2.0, 0.4), Eigen::Vector2d(0.1, -2.5));
  CAPTURE(q.transpose());
  CHECK(reaches(arm, q, q));
  CHECK(reaches(numeric, q, q + Eigen::Vector2d(0.05, -0.05)));
  // The tool's yaw is q1 + q2, so a full pose fixes the elbow: the closed form gives back q
  // itself (wrapped), whatever the seed.
  const auto far_seed = arm.inverse(arm.forward(q), Eigen::Vector2d(-q[0], -q[1]));
  REQUIRE(far_seed.ok());
  CHECK((far_seed.q - q).norm() < 1e-9);
}

TEST_CASE("kinematics how-to: unreachable poses are a status, NaN is an error",
          "[robot][concepts][example]") {
  const planar_2r arm(0.4, 0.3);
  Eigen::Isometry3d far = Eigen::Isometry3d::Identity();
  far.translation() << 0.8, 0.0, 0.0;
  CHECK(arm.inverse(far, Eigen::Vector2d::Zero()).status == kpo::ik_status::unreachable);
  Eigen::Isometry3d lifted = arm.forward(Eigen::Vector2d(0.2, 0.3));
  lifted.translation().z() = 0.1;
  CHECK(arm.inverse(lifted, Eigen::Vector2d::Zero()).status == kpo::ik_status::unreachable);
  // Folded back: inside the limits it is solved; beyond joint 2's limit (both elbows need
  // |q2| = 2.9 > 2.8) it is in the workspace but only outside the limits.
  CHECK(arm.inverse(arm.forward(Eigen::Vector2d(0.0, 2.75)), Eigen::Vector2d::Zero()).ok());
  CHECK(arm.inverse(arm.forward(Eigen::Vector2d(0.0, 2.9)), Eigen::Vector2d::Zero()).status ==
        kpo::ik_status::joint_limits);
  CHECK_THROWS_AS(arm.forward(Eigen::Vector2d(std::nan(""), 0.0)), kpo::invalid_kinematics);
  CHECK_THROWS_WITH(arm.jacobian(Eigen::Vector2d(0.0, std::nan(""))), Catch::Contains("joint 2"));
}

TEST_CASE("robot backend how-to: a checking backend executes, refuses and stops as documented",
          "[robot][concepts][example]") {
  using vec7 = Eigen::Matrix<double, 7, 1>;
  const vec7 limit = vec7::Constant(2.0);
  checking_backend b(Eigen::VectorXd::Zero(7), -limit, limit);
  const vec7 target = (vec7() << 0.5, -0.3, 0.2, 1.0, 0.0, -0.4, 0.1).finished();

  const kpo::motion_result ok = move_and_grip(b, straight(vec7::Zero(), target, 11));
  CHECK(ok.ok());
  CHECK(ok.time == Approx(1.0));
  CHECK((b.joints() - target).norm() < 1e-12);
  CHECK(b.executed().size() == 11);

  // Not starting at the present joints: rejected, nothing moves.
  const kpo::motion_result bad = b.execute(straight(vec7::Zero(), target, 5));
  CHECK(bad.status == kpo::motion_status::rejected);
  CHECK((b.joints() - target).norm() < 1e-12);

  // Through a limit: stops at the last sample inside and says which joint.
  vec7 beyond = target;
  beyond[3] = 3.0;
  const kpo::motion_result stop = b.execute(straight(target, beyond, 11));
  CHECK(stop.status == kpo::motion_status::joint_limit);
  CHECK_THAT(stop.message, Catch::Contains("joint 4"));
  CHECK(b.joints()[3] <= 2.0);
  CHECK(b.joints()[3] > 1.8);
  CHECK(stop.time == Approx(0.5));
}
