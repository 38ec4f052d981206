// Closed-form S-R-S inverse kinematics of the PA10-7C: round trips, every branch, feasible
// arm-angle intervals against brute force, the selection policies, the hand yaw branch, and
// the unreachable / singular / bad-input answers.
#include <Eigen/Geometry>
#include <catch2/catch.hpp>
#include <cmath>
#include <limits>
#include <numbers>
#include <random>
#include <string>

#include "kpo/robot.hpp"

// The call throws kpo::invalid_kinematics whose message contains `text`.
#define CHECK_THROWS_NAMING(expr, text)                       \
  do {                                                        \
    CHECK_THROWS_AS(expr, kpo::invalid_kinematics);           \
    CHECK_THROWS_WITH(expr, Catch::Matchers::Contains(text)); \
  } while (false)

namespace {

using vec7 = Eigen::Matrix<double, 7, 1>;
constexpr double pi = std::numbers::pi;
constexpr double deg = pi / 180.0;

vec7 bent_seed() {
  vec7 q;
  q << 0, 20 * deg, 0, 60 * deg, 0, 40 * deg, 0;
  return q;
}

vec7 random_config(const kpo::pa10& arm, std::mt19937& rng) {
  const vec7 lo = arm.lower_limits(), hi = arm.upper_limits();
  vec7 q;
  for (int i = 0; i < 7; ++i) q(i) = std::uniform_real_distribution<double>(lo(i), hi(i))(rng);
  return q;
}

// |sin θ2|, |sin θ4|, |sin θ6| all above `eps`: away from the singularities.
bool regular(const kpo::pa10& arm, const vec7& q, double eps = 1e-2) {
  const vec7 th = arm.chain().dh_angles(q);
  return std::abs(std::sin(th(1))) > eps && std::abs(std::sin(th(3))) > eps &&
         std::abs(std::sin(th(5))) > eps;
}

double position_error(const Eigen::Isometry3d& a, const Eigen::Isometry3d& b) {
  return (a.translation() - b.translation()).norm();
}
double rotation_error(const Eigen::Isometry3d& a, const Eigen::Isometry3d& b) {
  return Eigen::AngleAxisd(a.linear().transpose() * b.linear()).angle();
}

}  // namespace

TEST_CASE("analytic IK round trip on 10,000 random in-limit configurations", "[robot][property]") {
  const kpo::pa10 arm;
  std::mt19937 rng(20080501);
  const vec7 seed = bent_seed();
  int tested = 0, solved = 0, same_branch = 0;
  double worst_p = 0, worst_r = 0;
  while (tested < 10000) {
    const vec7 q = random_config(arm, rng);
    if (!regular(arm, q)) continue;
    ++tested;
    const Eigen::Isometry3d t = arm.forward(q);
    const kpo::srs_ik_result r = arm.solve(t, seed);
    if (!r.ok()) {
      CAPTURE(q.transpose(), kpo::to_string(r.status));
      FAIL("a reachable in-limit pose was not solved");
    }
    ++solved;
    REQUIRE(arm.chain().within_limits(r.q));
    const Eigen::Isometry3d t2 = arm.forward(r.q);
    worst_p = std::max(worst_p, position_error(t, t2));
    worst_r = std::max(worst_r, rotation_error(t, t2));
    if (r.branch == arm.analytic().branch_of(seed)) ++same_branch;
  }
  CHECK(solved == tested);
  CHECK(worst_p < 1e-9);
  CHECK(worst_r < 1e-9);
  // The nearest policy keeps the seed's branch whenever it has a feasible arm angle.
  CHECK(same_branch > 9900);
}

TEST_CASE("seeded with its own configuration, IK returns that configuration", "[robot][property]") {
  const kpo::pa10 arm;
  std::mt19937 rng(5);
  for (int n = 0; n < 2000; ++n) {
    const vec7 q = random_config(arm, rng);
    if (!regular(arm, q)) continue;
    const kpo::srs_ik_result r = arm.solve(arm.forward(q), q);
    REQUIRE(r.ok());
    CHECK((r.q - q).cwiseAbs().maxCoeff() < 1e-7);
    CHECK(r.branch == arm.analytic().branch_of(q));
    CHECK(std::abs(std::remainder(r.arm_angle - arm.analytic().arm_angle(q), 2 * pi)) < 1e-7);
  }
}

TEST_CASE("maximum-margin policy: solves every pose, beats or equals the nearest margin",
          "[robot][property]") {
  const kpo::pa10 arm;
  std::mt19937 rng(9);
  kpo::srs_ik_options mm;
  mm.policy = kpo::srs_policy::max_margin;
  for (int n = 0; n < 300; ++n) {
    const vec7 q = random_config(arm, rng);
    const Eigen::Isometry3d t = arm.forward(q);
    const kpo::srs_ik_result r = arm.solve(t, mm);
    REQUIRE(r.ok());
    CHECK(position_error(t, arm.forward(r.q)) < 1e-9);
    CHECK(rotation_error(t, arm.forward(r.q)) < 1e-9);
    CHECK(r.margin + 1e-6 >= arm.analytic().margin(q));
    CHECK(std::abs(r.margin - arm.analytic().margin(r.q)) < 1e-9);
    if (regular(arm, q)) CHECK_FALSE(r.near_singular);
  }
}

TEST_CASE("every branch at a given arm angle reaches the pose", "[robot][property]") {
  const kpo::pa10 arm;
  std::mt19937 rng(17);
  for (int n = 0; n < 200; ++n) {
    const vec7 q = random_config(arm, rng);
    if (!regular(arm, q, 0.05)) continue;
    const Eigen::Isometry3d t = arm.forward(q);
    const double psi = std::uniform_real_distribution<double>(-pi, pi)(rng);
    const auto sols = arm.analytic().solutions(t, psi);
    REQUIRE(sols.size() == 8);
    int found_own = 0;
    for (const auto& s : sols) {
      // FK holds whatever the limits (joint values beyond them are still exact solutions)
      CHECK(position_error(t, arm.forward(s.q)) < 1e-9);
      CHECK(rotation_error(t, arm.forward(s.q)) < 1e-9);
      CHECK(s.within_limits == arm.chain().within_limits(s.q, 1e-9));
      CHECK(arm.analytic().branch_of(s.q) == s.branch);
      const double dpsi = std::remainder(arm.analytic().arm_angle(s.q) - psi, 2 * pi);
      CHECK(std::abs(dpsi) < 1e-9);
    }
    // the configuration itself is among the solutions at its own arm angle
    for (const auto& s : arm.analytic().solutions(t, arm.analytic().arm_angle(q))) {
      const vec7 th = arm.chain().dh_angles(s.q), tq = arm.chain().dh_angles(q);
      bool same = true;
      for (int i = 0; i < 7; ++i)
        same = same && std::abs(std::remainder(th(i) - tq(i), 2 * pi)) < 1e-7;
      found_own += same ? 1 : 0;
    }
    CHECK(found_own == 1);
  }
}

TEST_CASE("feasible arm-angle intervals agree with brute-force sampling", "[robot][property]") {
  const kpo::pa10 arm;
  std::mt19937 rng(23);
  int checked = 0;
  for (int n = 0; n < 30; ++n) {
    const vec7 q = random_config(arm, rng);
    const Eigen::Isometry3d t = arm.forward(q);
    for (int b = 0; b < 8; ++b) {
      const kpo::srs_branch br = kpo::srs_branch::from_index(b);
      for (const bool yaw : {false, true}) {
        const auto arcs = arm.analytic().feasible_arm_angles(t, br, yaw);
        for (int k = 0; k < 128; ++k) {
          const double psi = -pi + (k + 0.5) * (2 * pi / 128);
          bool inside = false, near_edge = false;
          for (const auto& iv : arcs) {
            inside = inside || (iv.lower <= psi && psi <= iv.upper);
            near_edge =
                near_edge || std::abs(psi - iv.lower) < 1e-6 || std::abs(psi - iv.upper) < 1e-6;
          }
          if (near_edge) continue;
          kpo::srs_ik_options o;
          o.arm_angle = psi;
          o.branch = br;
          o.symmetric_yaw = yaw;
          const kpo::srs_ik_result r = arm.solve(t, o);
          // singular ψ of a branch (θ1, θ3 or θ5, θ7 undefined) are isolated points: skip them
          if (r.ok() && r.near_singular) continue;
          CAPTURE(n, b, yaw, psi);
          CHECK(r.ok() == inside);
          ++checked;
        }
      }
    }
    // the configuration's own arm angle is feasible in its own branch
    const auto own = arm.analytic().feasible_arm_angles(t, arm.analytic().branch_of(q));
    const double psi_q = arm.analytic().arm_angle(q);
    bool in = false;
    for (const auto& iv : own) in = in || (iv.lower - 1e-9 <= psi_q && psi_q <= iv.upper + 1e-9);
    CHECK(in);
  }
  CHECK(checked > 40000);
}

TEST_CASE("the nearest policy keeps the branch and takes the nearest arm angle",
          "[robot][property]") {
  const kpo::pa10 arm;
  std::mt19937 rng(31);
  kpo::srs_ik_options keep;
  keep.keep_branch = true;
  int compared = 0;
  for (int n = 0; n < 400 && compared < 40; ++n) {
    vec7 q = random_config(arm, rng);
    if (!regular(arm, q, 0.1) || arm.analytic().margin(q) < 0.1) continue;
    // a small Cartesian step from FK(q): a small joint step in the same branch …
    Eigen::Isometry3d t = arm.forward(q);
    t.pretranslate(Eigen::Vector3d(0.002, -0.001, 0.0015));
    t.rotate(Eigen::AngleAxisd(0.004, Eigen::Vector3d(1, 1, 0).normalized()));
    const kpo::srs_ik_result r = arm.solve(t, q, keep);
    REQUIRE(r.ok());
    CHECK(r.branch == arm.analytic().branch_of(q));
    CHECK((r.q - q).cwiseAbs().maxCoeff() < 0.3);
    // … and no arm angle of the branch gives joints nearer the seed (brute force over ψ)
    double best = std::numeric_limits<double>::infinity();
    for (int k = 0; k < 2000; ++k) {
      kpo::srs_ik_options o;
      o.arm_angle = -pi + k * (2 * pi / 2000);
      o.branch = r.branch;
      const kpo::srs_ik_result rk = arm.solve(t, q, o);
      if (rk.ok()) best = std::min(best, (rk.q - q).norm());
    }
    CHECK((r.q - q).norm() <= best + 1e-6);
    ++compared;
  }
  CHECK(compared == 40);
}

TEST_CASE("±255° joints: θ vs θ∓360° chosen for the seed", "[robot][example]") {
  const kpo::pa10 arm;
  vec7 q;
  q << 0.3, 0.6, -0.4, 1.2, 200 * deg, 0.8, -230 * deg;
  const Eigen::Isometry3d t = arm.forward(q);
  // seeded at the configuration: joint 5 stays at 200° (not −160°), joint 7 at −230° (not 130°)
  const kpo::srs_ik_result r = arm.solve(t, q);
  REQUIRE(r.ok());
  CHECK(std::abs(r.q(4) - 200 * deg) < 1e-7);
  CHECK(std::abs(r.q(6) + 230 * deg) < 1e-7);
  // seeded on the other representative, the other one is returned
  vec7 s = q;
  s(4) -= 2 * pi;
  s(6) += 2 * pi;
  const kpo::srs_ik_result r2 = arm.solve(t, s);
  REQUIRE(r2.ok());
  CHECK(std::abs(r2.q(4) - (200 * deg - 2 * pi)) < 1e-7);
  CHECK(std::abs(r2.q(6) - (-230 * deg + 2 * pi)) < 1e-7);
  // the maximum-margin policy prefers the representatives nearer the middle of the range
  kpo::srs_ik_options mm;
  mm.policy = kpo::srs_policy::max_margin;
  const kpo::srs_ik_result r3 = arm.solve(t, mm);
  REQUIRE(r3.ok());
  CHECK(std::abs(r3.q(4)) <= pi + 1e-9);
  CHECK(std::abs(r3.q(6)) <= pi + 1e-9);
}

TEST_CASE("symmetric rope grip: the hand yaw branch θ7 vs θ7 + π", "[robot][example]") {
  const kpo::pa10 arm;
  vec7 q;
  q << 0.2, 0.7, 0.1, 1.4, 0.1, 1.0, 100 * deg;
  const Eigen::Isometry3d t = arm.forward(q);
  // A seed whose joint 7 sits near θ7 + π: the symmetric grip takes the flipped hand.
  vec7 s = q;
  s(6) = 100 * deg - 170 * deg;
  kpo::srs_ik_options sym;
  sym.symmetric_yaw = true;
  const kpo::srs_ik_result r = arm.solve(t, s, sym);
  REQUIRE(r.ok());
  CHECK(r.yaw_flipped);
  // near −80° (= 100° − 180°); the arm angle may shift a little towards the seed's −70°
  CHECK(std::abs(r.q(6) - (100 * deg - 180 * deg)) < 15 * deg);
  const Eigen::Isometry3d tf = arm.forward(r.q);
  CHECK(position_error(t, tf) < 1e-9);
  // the flipped hand is the target turned by π about its own z axis
  const Eigen::Isometry3d turned = t * Eigen::AngleAxisd(pi, Eigen::Vector3d::UnitZ());
  CHECK(rotation_error(turned, tf) < 1e-9);
  // without the symmetric grip the exact rotation is kept
  const kpo::srs_ik_result r2 = arm.solve(t, s);
  REQUIRE(r2.ok());
  CHECK_FALSE(r2.yaw_flipped);
  CHECK(rotation_error(t, arm.forward(r2.q)) < 1e-9);
}

TEST_CASE("base and tool transforms are honoured", "[robot][property]") {
  kpo::pa10_parameters p;
  p.base.translate(Eigen::Vector3d(0.4, -0.2, 0.8));
  p.base.rotate(Eigen::AngleAxisd(pi, Eigen::Vector3d::UnitX()));  // mounted upside down
  p.tool.translate(Eigen::Vector3d(0, 0, 0.12));                   // fingertips
  const kpo::pa10 arm(p);
  std::mt19937 rng(41);
  for (int n = 0; n < 500; ++n) {
    const vec7 q = random_config(arm, rng);
    const Eigen::Isometry3d t = arm.forward(q);
    const kpo::srs_ik_result r = arm.solve(t, bent_seed());
    REQUIRE(r.ok());
    CHECK(position_error(t, arm.forward(r.q)) < 1e-9);
    CHECK(rotation_error(t, arm.forward(r.q)) < 1e-9);
  }
  // the simulator geometry too
  const kpo::pa10 sim(kpo::pa10_parameters::simulator());
  for (int n = 0; n < 500; ++n) {
    const vec7 q = random_config(sim, rng);
    const kpo::srs_ik_result r = sim.solve(sim.forward(q), bent_seed());
    REQUIRE(r.ok());
    CHECK(position_error(sim.forward(q), sim.forward(r.q)) < 1e-9);
  }
}

TEST_CASE("unreachable, out-of-limit and singular poses are reported", "[robot][example]") {
  const kpo::pa10 arm;
  // beyond reach: 1.2 m from the shoulder
  CHECK(arm.solve(kpo::hand_down_pose({1.2, 0, 0.3}, 0)).status == kpo::ik_status::unreachable);
  // too close: the wrist centre inside the 0.03 m hole around the shoulder
  Eigen::Isometry3d close = Eigen::Isometry3d::Identity();
  close.translation() = Eigen::Vector3d(0.01, 0, 0.317 + 0.07);
  CHECK(arm.solve(close).status == kpo::ik_status::unreachable);
  // reachable only with |θ4| > 137°: wrist 0.2 m from the shoulder
  Eigen::Isometry3d folded = Eigen::Isometry3d::Identity();
  folded.translation() = Eigen::Vector3d(0.2, 0, 0.317 + 0.07);
  const kpo::srs_ik_result rf = arm.solve(folded, bent_seed());
  CHECK(rf.status == kpo::ik_status::joint_limits);
  // the zero pose: arm stretched along joint 1's axis, θ1 + θ3 and θ5 + θ7 not determined
  const kpo::srs_ik_result rz = arm.solve(arm.forward(vec7::Zero()), bent_seed());
  CHECK(rz.status == kpo::ik_status::singular);
  CHECK_FALSE(rz.ok());
  // stretched but not vertical: solvable, flagged near-singular
  vec7 q = vec7::Zero();
  q(1) = 40 * deg;
  q(5) = 30 * deg;
  const kpo::srs_ik_result rs = arm.solve(arm.forward(q), bent_seed());
  REQUIRE(rs.ok());
  CHECK(rs.near_singular);
  CHECK(position_error(arm.forward(q), arm.forward(rs.q)) < 1e-9);
  // Kinematics::inverse reports the same statuses
  CHECK(arm.inverse(kpo::hand_down_pose({1.2, 0, 0.3}, 0), bent_seed()).status ==
        kpo::ik_status::unreachable);
  CHECK(kpo::to_string(kpo::ik_status::joint_limits) == "joint_limits");
}

TEST_CASE("bad IK input throws invalid_kinematics", "[robot][error]") {
  const kpo::pa10 arm;
  const Eigen::Isometry3d t = arm.forward(bent_seed());
  vec7 s = bent_seed();
  s(4) = std::nan("");
  CHECK_THROWS_NAMING(arm.solve(t, s), ("joint 5"));
  CHECK_THROWS_NAMING(arm.inverse(t, Eigen::VectorXd::Zero(8)), ("got 8"));
  Eigen::Isometry3d nan_pose = t;
  nan_pose.translation().x() = std::nan("");
  CHECK_THROWS_AS(arm.solve(nan_pose), kpo::invalid_kinematics);
  Eigen::Isometry3d skew = t;
  skew.linear() *= 1.01;
  CHECK_THROWS_NAMING(arm.solve(skew, bent_seed()), ("orthonormal"));
  kpo::srs_ik_options o;
  o.arm_angle = std::nan("");
  CHECK_THROWS_AS(arm.solve(t, o), kpo::invalid_kinematics);
  // a chain that is not S-R-S
  std::vector<kpo::dh_joint> rows = arm.chain().joints();
  rows[2].a = 0.1;
  CHECK_THROWS_NAMING(kpo::srs_ik(kpo::serial_chain<7>(rows)), ("joint 3"));
}

// Issue 14 (fuzzing): with defer_periodic_limits a seed of 1e11 rad for joint 5 or 7 gave a
// "success" whose FK missed the pose (θ + 2πk near the seed had lost its precision).
TEST_CASE("deferred periodic limits: huge seeds for joints 5 and 7 are rejected by name",
          "[robot][error]") {
  const kpo::pa10 arm;
  vec7 q;
  q << 0.2, 0.7, 0.1, 1.4, 0.1, 1.0, 0.5;
  const Eigen::Isometry3d t = arm.forward(q);
  kpo::srs_ik_options defer;
  defer.defer_periodic_limits = true;
  const double inf = std::numeric_limits<double>::infinity();
  for (const int j : {4, 6}) {
    const std::string name = "joint " + std::to_string(j + 1);
    for (const double big : {1e11, -1e11, 1e16, -1e16, 1e300, 2e6}) {
      vec7 s = q;
      s(j) = big;
      CHECK_THROWS_NAMING(arm.solve(t, s, defer), name + ": seed");
      CHECK_THROWS_WITH(arm.solve(t, s, defer), Catch::Contains("defer_periodic_limits"));
      // without deferring, the same seed gives an exact in-limit answer
      const kpo::srs_ik_result r = arm.solve(t, s);
      REQUIRE(r.ok());
      CHECK(arm.chain().within_limits(r.q, 1e-12));
      CHECK(position_error(t, arm.forward(r.q)) < 1e-9);
      CHECK(rotation_error(t, arm.forward(r.q)) < 1e-9);
    }
    for (const double bad : {inf, -inf, std::nan("")}) {
      vec7 s = q;
      s(j) = bad;
      CHECK_THROWS_NAMING(arm.solve(t, s, defer), name + " is not finite");
      CHECK_THROWS_NAMING(arm.solve(t, s), name + " is not finite");
    }
    // Up to the documented bound the value nearest the seed is taken, and is exact.
    for (const double far : {1e3, -1e5, kpo::srs_ik::max_deferred_seed - 4}) {
      vec7 s = q;
      s(j) = far;
      const kpo::srs_ik_result r = arm.solve(t, s, defer);
      REQUIRE(r.ok());
      CHECK(std::abs(r.q(j) - far) <= pi + 1e-6);
      CHECK(position_error(t, arm.forward(r.q)) < 1e-9);
      CHECK(rotation_error(t, arm.forward(r.q)) < 1e-9);
    }
  }
}

// A reported success always reaches the pose within the limits: random poses and seeds of
// every magnitude the solver accepts, deferred or not, with or without the symmetric grip.
TEST_CASE("every reported success reaches the pose, whatever the seed", "[robot][property]") {
  const kpo::pa10 arm;
  std::mt19937 rng(1414);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  std::uniform_int_distribution<int> decade(0, 6);
  int successes = 0;
  for (int k = 0; k < 300; ++k) {
    const vec7 q = random_config(arm, rng);
    const Eigen::Isometry3d t = arm.forward(q);
    vec7 s;
    for (int i = 0; i < 7; ++i) s(i) = unit(rng) * std::pow(10.0, decade(rng));
    kpo::srs_ik_options o;
    o.defer_periodic_limits = k % 2 == 0;
    o.symmetric_yaw = k % 3 == 0;
    const kpo::srs_ik_result r = arm.solve(t, s, o);
    if (!r.ok()) continue;
    ++successes;
    const Eigen::Isometry3d f = arm.forward(r.q);
    const Eigen::Isometry3d target =
        r.yaw_flipped ? Eigen::Isometry3d(t * Eigen::AngleAxisd(pi, Eigen::Vector3d::UnitZ())) : t;
    CHECK(position_error(target, f) < 1e-8);
    CHECK(rotation_error(target, f) < 1e-8);
    for (int i = 0; i < 7; ++i) {
      if (o.defer_periodic_limits && (i == 4 || i == 6)) continue;
      CHECK(r.q(i) >= arm.lower_limits()(i) - 1e-12);
      CHECK(r.q(i) <= arm.upper_limits()(i) + 1e-12);
    }
  }
  CHECK(successes > 250);
}
