// 40_pa10_ik: the PA10-7C kinematics policy (docs/kinematics.md#pa10-parameters) — forward
// kinematics, the closed-form inverse with its redundancy made explicit (branches, arm angle,
// feasible arm-angle intervals), the two selection policies, the symmetric rope grip, and the
// answers for poses the arm cannot take.
#include <cmath>
#include <cstdio>
#include <numbers>

#include "kpo/robot.hpp"

namespace {
constexpr double deg = std::numbers::pi / 180.0;

void print_q(const char* what, const Eigen::Matrix<double, 7, 1>& q) {
  std::printf("%-26s", what);
  for (int i = 0; i < 7; ++i) std::printf(" %8.3f", q(i) / deg);
  std::printf("  (deg)\n");
}
}  // namespace

int main() {
  // the parameters of docs/kinematics.md#pa10-parameters; kpo::pa10_parameters::simulator() for the
  // other set
  const kpo::pa10 arm;

  // Forward kinematics: the hand pose of a configuration.
  Eigen::Matrix<double, 7, 1> q;
  q << 10 * deg, 35 * deg, -20 * deg, 80 * deg, 15 * deg, 60 * deg, -30 * deg;
  const Eigen::Isometry3d pose = arm.forward(q);
  print_q("configuration", q);
  std::printf("hand at (%.4f, %.4f, %.4f) m\n", pose.translation().x(), pose.translation().y(),
              pose.translation().z());

  // The redundancy: one pose, a circle of arm angles ψ, up to 8 branches at each ψ.
  const kpo::srs_ik& ik = arm.analytic();
  const kpo::srs_branch own = ik.branch_of(q);
  std::printf("its branch: shoulder %+d elbow %+d wrist %+d, arm angle %.3f deg\n", own.shoulder,
              own.elbow, own.wrist, ik.arm_angle(q) / deg);
  for (int b = 0; b < 8; ++b) {
    const kpo::srs_branch br = kpo::srs_branch::from_index(b);
    std::printf("  branch (%+d %+d %+d): feasible arm angles", br.shoulder, br.elbow, br.wrist);
    const auto arcs = ik.feasible_arm_angles(pose, br);
    if (arcs.empty()) std::printf(" none");
    for (const auto& iv : arcs) std::printf(" [%.1f, %.1f]", iv.lower / deg, iv.upper / deg);
    std::printf("\n");
  }

  // Policy 1 — continue a seed (the previous configuration): same branch, nearest arm angle.
  Eigen::Matrix<double, 7, 1> seed;
  seed << 0, 30 * deg, 0, 70 * deg, 0, 50 * deg, 0;
  const kpo::srs_ik_result near = arm.solve(pose, seed);
  if (!near.ok()) return 1;
  print_q("nearest to the seed", near.q);
  // Policy 2 — no seed: the largest joint-limit margin (measured inside the branch, so also
  // away from the singularities).
  kpo::srs_ik_options mm;
  mm.policy = kpo::srs_policy::max_margin;
  const kpo::srs_ik_result best = arm.solve(pose, mm);
  if (!best.ok()) return 1;
  print_q("maximum margin", best.q);
  std::printf("margins: seed-continuing %.3f, maximum %.3f (0 = at a limit, 1 = mid-range)\n",
              near.margin, best.margin);
  for (const auto* r : {&near, &best}) {
    const Eigen::Isometry3d t = arm.forward(r->q);
    std::printf("  FK error %.1e m\n", (t.translation() - pose.translation()).norm());
  }

  // A rope grip is the same turned by 180° about the hand axis: θ7 and θ7 + π both do.
  const Eigen::Isometry3d grasp = kpo::hand_down_pose({0.55, -0.10, 0.02}, 170 * deg);
  Eigen::Matrix<double, 7, 1> prev;
  prev << -10 * deg, 60 * deg, 0, 90 * deg, 0, 30 * deg, -140 * deg;
  kpo::srs_ik_options sym;
  sym.symmetric_yaw = true;
  const kpo::srs_ik_result g1 = arm.solve(grasp, prev), g2 = arm.solve(grasp, prev, sym);
  if (!g1.ok() || !g2.ok()) return 1;
  std::printf("grasp at 170 deg: joint 7 = %.1f deg exact, %.1f deg with the symmetric grip%s\n",
              g1.q(6) / deg, g2.q(6) / deg, g2.yaw_flipped ? " (hand turned by 180)" : "");

  // Poses the arm cannot take are answers, not errors.
  const auto far = arm.solve(kpo::hand_down_pose({1.2, 0.0, 0.1}, 0.0));
  const auto stretched = arm.solve(arm.forward(Eigen::Matrix<double, 7, 1>::Zero()));
  std::printf("1.2 m away: %s; straight up: %s\n", kpo::to_string(far.status).data(),
              kpo::to_string(stretched.status).data());
  return far.status == kpo::ik_status::unreachable && stretched.status == kpo::ik_status::singular
             ? 0
             : 1;
}
