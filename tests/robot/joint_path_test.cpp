// Joint paths along table-top hand paths (hand pointing down, yaw sweeping ±180°): continuous,
// one branch, within limits and speeds, and the hand turns exactly as commanded; the check
// catches reversals and branch switches; bad input is rejected.
#include <Eigen/Geometry>
#include <catch2/catch.hpp>
#include <algorithm>
#include <cmath>
#include <numbers>
#include <vector>

#include "kpo/robot.hpp"

namespace {

using vec7 = Eigen::Matrix<double, 7, 1>;
constexpr double pi = std::numbers::pi;
constexpr double deg = pi / 180.0;

// Hand-down poses along the segment a → b with the yaw going from y0 to y1 (rad), one pose
// every `n`-th of the way (so that consecutive poses differ by less than 180° of yaw).
std::vector<Eigen::Isometry3d> sweep(const Eigen::Vector3d& a, const Eigen::Vector3d& b, double y0,
                                     double y1, int n = 24) {
  std::vector<Eigen::Isometry3d> out;
  for (int i = 0; i <= n; ++i) {
    const double s = static_cast<double>(i) / n;
    out.push_back(kpo::hand_down_pose((1 - s) * a + s * b, (1 - s) * y0 + s * y1));
  }
  return out;
}

// A Cross move as the manipulation layer commands it (thesis §4.3–4.5, docs/manipulation.md): grasp
// on the table, lift 0.10 m, a cubic Bézier in the lifted plane from the grasp point to the cross
// point with the hand along the tangent, then on to the destination; the hand yaw follows the
// rope direction (the Bézier tangent).
std::vector<Eigen::Isometry3d> cross_move(const Eigen::Vector2d& g, double ang_g,
                                          const Eigen::Vector2d& c, double ang_c, double z) {
  const double d = (c - g).norm();
  const Eigen::Vector2d p1 = g + 0.5 * d * Eigen::Vector2d(std::cos(ang_g), std::sin(ang_g));
  const Eigen::Vector2d p2 = c - 0.5 * d * Eigen::Vector2d(std::cos(ang_c), std::sin(ang_c));
  std::vector<Eigen::Isometry3d> out;
  out.push_back(kpo::hand_down_pose({g.x(), g.y(), z}, ang_g));  // graspRope
  double prev_yaw = ang_g;
  for (int i = 0; i <= 20; ++i) {  // liftRope, then moveRope through the Bézier
    const double t = i / 20.0;
    const Eigen::Vector2d p = std::pow(1 - t, 3) * g + 3 * t * std::pow(1 - t, 2) * p1 +
                              3 * t * t * (1 - t) * p2 + std::pow(t, 3) * c;
    const Eigen::Vector2d dp =
        3 * std::pow(1 - t, 2) * (p1 - g) + 6 * t * (1 - t) * (p2 - p1) + 3 * t * t * (c - p2);
    double yaw = std::atan2(dp.y(), dp.x());
    yaw = prev_yaw + std::remainder(yaw - prev_yaw, 2 * pi);  // unwrapped rope direction
    prev_yaw = yaw;
    out.push_back(kpo::hand_down_pose({p.x(), p.y(), z + 0.10}, yaw));
  }
  const Eigen::Vector2d dest = c + 0.06 * Eigen::Vector2d(std::cos(ang_c), std::sin(ang_c));
  out.push_back(kpo::hand_down_pose({dest.x(), dest.y(), z + 0.10}, prev_yaw));
  out.push_back(kpo::hand_down_pose({dest.x(), dest.y(), z}, prev_yaw));  // put down
  return out;
}

void check_smooth(const kpo::pa10& arm, const std::vector<Eigen::Isometry3d>& poses,
                  const kpo::joint_path_options& opt = {}) {
  const kpo::joint_path_result r = kpo::plan_joint_path(arm, poses, opt);
  REQUIRE(r.ok());
  const kpo::joint_trajectory& tr = r.trajectory;
  REQUIRE(tr.waypoints.size() == poses.size());
  // every waypoint is reached (up to the symmetric grip's half turn about the hand axis)
  for (std::size_t i = 0; i < poses.size(); ++i) {
    const Eigen::Isometry3d t = arm.forward(tr.q[tr.waypoints[i]]);
    CHECK((t.translation() - poses[i].translation()).norm() < 1e-9);
    Eigen::Isometry3d want = poses[i];
    if (r.yaw_flipped) want = want * Eigen::AngleAxisd(pi, Eigen::Vector3d::UnitZ());
    CHECK(Eigen::AngleAxisd(want.linear().transpose() * t.linear()).angle() < 1e-9);
  }
  const kpo::joint_path_report rep = kpo::check_joint_path(arm, tr, poses);
  CHECK(rep.branch_switches.empty());
  CHECK(rep.max_joint_step <= opt.max_joint_step + 1e-12);
  CHECK(rep.within_limits);
  CHECK(rep.within_speeds);
  CHECK(rep.max_speed_ratio <= opt.speed_scale + 1e-9);
  CHECK(rep.max_rotation_error < 1e-6);  // the hand turns exactly as commanded, no reversal
  CHECK(std::abs(rep.hand_rotation - rep.commanded_rotation) < 1e-6);
  CHECK(r.min_margin > 0);
  for (std::size_t k = 1; k < tr.time.size(); ++k) CHECK(tr.time[k] >= tr.time[k - 1]);
}

}  // namespace

TEST_CASE("table-top yaw sweeps of ±180° give continuous joint paths", "[robot][property]") {
  const kpo::pa10 arm;
  const Eigen::Vector3d a(0.45, -0.25, 0.05), b(0.60, 0.25, 0.05);
  SECTION("+180°") {
    const auto poses = sweep(a, b, 0, pi);
    check_smooth(arm, poses);
    const auto rep = kpo::check_joint_path(arm, kpo::plan_joint_path(arm, poses).trajectory, poses);
    // +180° of yaw about the table normal is −180° about the hand's own (downward) z axis
    CHECK(std::abs(rep.hand_rotation + pi) < 1e-6);
  }
  SECTION("−180°") { check_smooth(arm, sweep(a, b, 0.5, 0.5 - pi)); }
  SECTION("−180° → +180°, a full turn") { check_smooth(arm, sweep(b, a, -pi, pi, 36)); }
  SECTION("across the arm, hand turning back and forth") {
    auto p = sweep({0.5, -0.3, 0.1}, {0.5, 0.3, 0.1}, 90 * deg, -90 * deg);
    const auto back = sweep({0.5, 0.3, 0.1}, {0.65, 0.0, 0.1}, -90 * deg, 60 * deg);
    p.insert(p.end(), back.begin() + 1, back.end());
    check_smooth(arm, p);
  }
  SECTION("slower and without the symmetric grip") {
    kpo::joint_path_options opt;
    opt.speed_scale = 0.5;
    opt.symmetric_yaw = false;
    const auto poses = sweep(a, b, 0, -pi);
    check_smooth(arm, poses, opt);
    CHECK_FALSE(kpo::plan_joint_path(arm, poses, opt).yaw_flipped);
  }
}

TEST_CASE("table-top Cross move paths give continuous joint paths", "[robot][property]") {
  const kpo::pa10 arm;
  struct cross_case {
    Eigen::Vector2d g;
    double ang_g;
    Eigen::Vector2d c;
    double ang_c;
  };
  const cross_case cases[] = {
      {{0.45, -0.20}, 150 * deg, {0.55, 0.15}, -120 * deg},
      {{0.60, 0.20}, -30 * deg, {0.40, -0.10}, 100 * deg},
      {{0.50, 0.00}, 90 * deg, {0.65, -0.05}, -90 * deg},
      {{0.52, 0.25}, 180 * deg, {0.70, -0.15}, 0 * deg},
  };
  for (const auto& c : cases) {
    CAPTURE(c.g.transpose(), c.ang_g, c.c.transpose(), c.ang_c);
    check_smooth(arm, cross_move(c.g, c.ang_g, c.c, c.ang_c, 0.02));
  }
  // with a hand (tool 0.12 m beyond the flange) and the arm mounted 0.1 m above the table
  kpo::pa10_parameters p;
  p.tool.translate(Eigen::Vector3d(0, 0, 0.12));
  p.base.translate(Eigen::Vector3d(0, 0, 0.10));
  const kpo::pa10 handed(p);
  check_smooth(handed, cross_move({0.45, -0.20}, 150 * deg, {0.55, 0.15}, -120 * deg, 0.0));
}

TEST_CASE("a start configuration picks the nearest good start", "[robot][example]") {
  const kpo::pa10 arm;
  const auto poses = sweep({0.45, -0.25, 0.05}, {0.60, 0.25, 0.05}, 0, 90 * deg);
  const kpo::joint_path_result free = kpo::plan_joint_path(arm, poses);
  REQUIRE(free.ok());
  // start from a configuration of another branch at the first pose: the planner stays there
  kpo::srs_ik_options o;
  o.policy = kpo::srs_policy::max_margin;
  o.branch = kpo::srs_branch{free.branch.shoulder, -free.branch.elbow, free.branch.wrist};
  const kpo::srs_ik_result other = arm.solve(poses[0], o);
  REQUIRE(other.ok());
  kpo::joint_path_options opt;
  opt.start = other.q;
  const kpo::joint_path_result near = kpo::plan_joint_path(arm, poses, opt);
  REQUIRE(near.ok());
  CHECK((near.trajectory.q[0] - other.q).norm() <= (free.trajectory.q[0] - other.q).norm());
  CHECK(near.min_margin >= 0.5 * free.min_margin - 1e-12);
}

TEST_CASE("the check reports a hand reversal and a branch switch", "[robot][example]") {
  const kpo::pa10 arm;
  vec7 qa;
  qa << 0.3, 0.8, 0.0, 1.2, 0.0, 1.0, 170 * deg;
  vec7 qb = qa;
  qb(6) = -170 * deg;  // same hand orientation ±20°, reached by turning the hand back 340°
  kpo::joint_trajectory tr;
  tr.q = {qa, qb};
  tr.time = {0.0, 1.0};
  const std::vector<Eigen::Isometry3d> poses{arm.forward(qa), arm.forward(qb)};
  const kpo::joint_path_report rep = kpo::check_joint_path(arm, tr, poses);
  CHECK(std::abs(rep.commanded_rotation - 20 * deg) < 1e-9);
  CHECK(std::abs(rep.hand_rotation + 340 * deg) < 1e-6);
  CHECK(std::abs(rep.max_rotation_error - 2 * pi) < 1e-6);
  CHECK(std::abs(rep.max_joint_step - 340 * deg) < 1e-9);
  CHECK(std::abs(rep.max_speed_ratio - 340 * deg / (2 * pi)) < 1e-9);
  CHECK(rep.within_speeds);
  CHECK(rep.branch_switches.empty());

  vec7 qc = qa;
  qc(1) = -0.8;  // shoulder branch flipped
  tr.q = {qa, qc};
  const kpo::joint_path_report rep2 = kpo::check_joint_path(arm, tr);
  REQUIRE(rep2.branch_switches.size() == 1);
  CHECK(rep2.branch_switches[0] == 0);
  CHECK_FALSE(rep2.within_speeds);  // 1.6 rad in 1 s on a 1 rad/s joint
  vec7 qd = qa;
  qd(1) = 1.7;  // beyond ±91°
  tr.q = {qa, qd};
  CHECK_FALSE(kpo::check_joint_path(arm, tr).within_limits);
}

TEST_CASE("joint paths: unreachable poses and bad input", "[robot][error]") {
  const kpo::pa10 arm;
  auto poses = sweep({0.5, 0.0, 0.05}, {1.2, 0.0, 0.05}, 0, 0);
  const kpo::joint_path_result r = kpo::plan_joint_path(arm, poses);
  CHECK_FALSE(r.ok());
  CHECK(r.failed_waypoint > 0);
  CHECK(r.failed_waypoint < poses.size());
  const auto far = sweep({1.3, 0.0, 0.05}, {1.2, 0.0, 0.05}, 0, 0, 2);
  CHECK(kpo::plan_joint_path(arm, far).status == kpo::ik_status::unreachable);

  CHECK_THROWS_AS(kpo::plan_joint_path(arm, std::vector<Eigen::Isometry3d>{}),
                  kpo::invalid_kinematics);
  poses[3].translation().y() = std::nan("");
  CHECK_THROWS_WITH(kpo::plan_joint_path(arm, poses), Catch::Matchers::Contains("pose 3"));
  poses[3].translation().y() = 0;
  kpo::joint_path_options opt;
  opt.speed_scale = 0;
  CHECK_THROWS_AS(kpo::plan_joint_path(arm, poses, opt), kpo::invalid_kinematics);
  kpo::joint_trajectory tr;
  tr.q = {vec7::Zero(), vec7::Zero()};
  tr.time = {1.0, 0.5};
  CHECK_THROWS_WITH(kpo::check_joint_path(arm, tr), Catch::Matchers::Contains("sample 1"));
  tr.time = {0.0};
  CHECK_THROWS_AS(kpo::check_joint_path(arm, tr), kpo::invalid_kinematics);
}

TEST_CASE("plan_joint_path over any Kinematics model: a numeric PA10 along a table-top sweep",
          "[robot][joint_path]") {
  // The PA10's DH chain without its closed form: dls_kinematics tracks the path sample by
  // sample from the start configuration.
  kpo::pa10_parameters p = kpo::pa10_parameters::spec();
  p.tool.translation() = Eigen::Vector3d(0, 0, 0.10);
  const kpo::pa10 closed(p);
  const kpo::dls_kinematics<kpo::serial_chain<7>> numeric(kpo::pa10_chain(p));
  const std::vector<Eigen::Isometry3d> poses =
      sweep({0.45, -0.2, 0.05}, {0.65, 0.2, 0.15}, 30 * deg, 120 * deg, 12);
  kpo::srs_ik_options mm;
  mm.policy = kpo::srs_policy::max_margin;
  const kpo::srs_ik_result s = closed.solve(poses[0], mm);
  REQUIRE(s.ok());
  kpo::joint_path_options opt;
  opt.start = Eigen::VectorXd(s.q);
  const kpo::joint_path_result r = kpo::plan_joint_path(numeric, poses, opt);
  REQUIRE(r.ok());
  const kpo::joint_trajectory& t = r.trajectory;
  REQUIRE(t.q.size() == t.time.size());
  CHECK(t.q[0].size() == 7);
  CHECK((t.q[0] - *opt.start).cwiseAbs().maxCoeff() < 1e-6);
  const kpo::trajectory_check c = kpo::check_trajectory(numeric, t, poses);
  CHECK(c.within_limits);
  CHECK(c.within_speeds);
  CHECK(c.max_joint_step <= opt.max_joint_step);
  CHECK(c.max_position_error < 1e-8);
  CHECK(c.max_rotation_error < 1e-8);
  // the same check through the closed-form model's forward kinematics
  CHECK(kpo::check_trajectory(closed, t, poses).max_position_error < 1e-8);
  // an unreachable pose stops the path at its waypoint
  std::vector<Eigen::Isometry3d> far = poses;
  far.push_back(kpo::hand_down_pose({1.6, 0, 0.1}, 0));
  const kpo::joint_path_result f = kpo::plan_joint_path(numeric, far, opt);
  CHECK(!f.ok());
  CHECK(f.failed_waypoint == far.size() - 1);
  // a start of the wrong size is named
  kpo::joint_path_options bad;
  bad.start = Eigen::VectorXd::Zero(6);
  CHECK_THROWS_WITH(kpo::plan_joint_path(numeric, poses, bad),
                    Catch::Contains("expected 7 joint values, got 6"));
}

TEST_CASE("check_trajectory names limit violations and speed excess", "[robot][joint_path]") {
  const kpo::pa10 arm;
  kpo::joint_trajectory t;
  t.q = {Eigen::VectorXd::Zero(7), Eigen::VectorXd::Zero(7)};
  t.q[1](3) = 2.6;  // joint 4 beyond 137°
  t.time = {0.0, 0.1};
  const kpo::trajectory_check c = kpo::check_trajectory(arm, t);
  CHECK(!c.within_limits);
  CHECK_THAT(c.limit_violation, Catch::StartsWith("sample 1: joint 4 = 2.6"));
  CHECK(!c.within_speeds);
  CHECK(c.max_speed_ratio == Approx(2.6 / 2.0 / 0.1));
  t.time = {0.0};
  CHECK_THROWS_WITH(kpo::check_trajectory(arm, t), Catch::Contains("2 samples but 1 times"));
}

TEST_CASE("the fast search and the reference give valid paths, and the fast one is far cheaper",
          "[robot][property]") {
  const kpo::pa10 arm;
  const auto poses = cross_move({0.45, -0.20}, 150 * deg, {0.55, 0.15}, -120 * deg, 0.02);
  kpo::joint_path_options ref;
  ref.algorithm = kpo::joint_path_algorithm::reference;
  check_smooth(arm, poses, ref);
  check_smooth(arm, poses);  // fast, the default
  const kpo::joint_path_result f = kpo::plan_joint_path(arm, poses);
  const kpo::joint_path_result r = kpo::plan_joint_path(arm, poses, ref);
  CHECK(f.exact_solves * 5 < r.exact_solves);
  CHECK(f.min_margin >= 0.5 * r.min_margin);
  // the interpolated samples lie on the Cartesian path: between consecutive waypoints the hand
  // stays within 0.5 mm of the straight segment
  for (std::size_t i = 1; i < poses.size(); ++i) {
    const Eigen::Vector3d a = poses[i - 1].translation(), b = poses[i].translation();
    for (std::size_t k = f.trajectory.waypoints[i - 1]; k <= f.trajectory.waypoints[i]; ++k) {
      const Eigen::Vector3d p = arm.forward(f.trajectory.q[k]).translation();
      const double s = (b - a).squaredNorm() > 0 ? std::clamp((p - a).dot(b - a) / (b - a).squaredNorm(), 0.0, 1.0) : 0.0;
      CHECK((a + s * (b - a) - p).norm() < 5e-4 + 1e-9);
    }
  }
  kpo::joint_path_options bad;
  bad.max_interpolated_run = 0;
  CHECK_THROWS_WITH(kpo::plan_joint_path(arm, poses, bad), Catch::Matchers::Contains("max_interpolated_run"));
}
