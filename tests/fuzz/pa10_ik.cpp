// Fuzzes the PA10-7C's closed-form inverse kinematics (`pa10::solve`: `kpo pa10 ik`) on
// arbitrary doubles. Malformed input must be an invalid_kinematics; a reported success must
// reach the pose (1e-6 m, 1e-6 rad) with every joint within its limits (joints 5 and 7 up to
// whole turns when `defer_periodic_limits` asks for that).
#include <Eigen/Geometry>
#include <cmath>
#include <numbers>

#include "fuzz_support.hpp"
#include "kpo/robot.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const kpo::pa10 arm;
  kpo::fuzz::byte_reader in(data, size);
  const int mode = in.byte();
  kpo::srs_ik_options opt;
  opt.keep_branch = (mode & 4) != 0;
  opt.symmetric_yaw = (mode & 8) != 0;
  opt.defer_periodic_limits = (mode & 16) != 0;
  if ((mode & 32) != 0) opt.policy = kpo::srs_policy::max_margin;
  if ((mode & 64) != 0) opt.arm_angle = in.in_range(-4.0, 4.0);
  const kpo::pa10::joint_vector lo = arm.lower_limits(), hi = arm.upper_limits();
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
  kpo::pa10::joint_vector seed;
  switch (mode & 3) {
    case 0:  // raw doubles everywhere (NaN, inf, huge, denormal)
      for (int r = 0; r < 3; ++r)
        for (int c = 0; c < 4; ++c) pose.matrix()(r, c) = in.raw_double();
      for (int i = 0; i < 7; ++i) seed(i) = in.raw_double();
      break;
    case 1:    // a reachable pose (forward of joints within the limits), a raw seed
    case 2: {  // ... and a seed near those joints
      kpo::pa10::joint_vector q;
      for (int i = 0; i < 7; ++i) q(i) = in.in_range(lo(i), hi(i));
      pose = arm.forward(q);
      for (int i = 0; i < 7; ++i)
        seed(i) = (mode & 3) == 1 ? in.raw_double() : q(i) + in.in_range(-0.5, 0.5);
      break;
    }
    default: {  // a random rigid pose in and around the workspace, a seed within the limits
      const Eigen::Quaterniond rot(in.in_range(-1, 1), in.in_range(-1, 1), in.in_range(-1, 1),
                                   in.in_range(-1, 1));
      if (rot.norm() < 1e-3) return 0;
      pose.linear() = rot.normalized().toRotationMatrix();
      pose.translation() =
          Eigen::Vector3d(in.in_range(-1.5, 1.5), in.in_range(-1.5, 1.5), in.in_range(-1.0, 2.0));
      for (int i = 0; i < 7; ++i) seed(i) = in.in_range(lo(i), hi(i));
    }
  }
  kpo::srs_ik_result r;
  try {
    r = arm.solve(pose, seed, opt);
  } catch (const kpo::invalid_kinematics&) {
    return 0;
  }
  if (!r.ok()) return 0;
  KPO_FUZZ_CHECK(r.q.allFinite(), "finite joints");
  const Eigen::Isometry3d got = arm.forward(r.q);
  Eigen::Matrix3d target = pose.linear();
  if (r.yaw_flipped)
    target = target * Eigen::AngleAxisd(std::numbers::pi, Eigen::Vector3d::UnitZ());
  const double dp = (got.translation() - pose.translation()).norm();
  const double dr = Eigen::AngleAxisd(got.linear().transpose() * target).angle();
  if (!(dp <= 1e-6 && dr <= 1e-6)) {
    std::fprintf(stderr, "position error %g m, rotation error %g rad\n", dp, dr);
    KPO_FUZZ_CHECK(false, "a reported success reaches the pose");
  }
  for (int i = 0; i < 7; ++i) {
    double v = r.q(i);
    if (opt.defer_periodic_limits && (i == 4 || i == 6)) {
      // Whole turns may be added afterwards: some shift by 2πk must land within the limits.
      const double turn = 2.0 * std::numbers::pi;
      v = v - turn * std::floor((v - lo(i)) / turn);
    }
    KPO_FUZZ_CHECK(v >= lo(i) - 1e-9 && v <= hi(i) + 1e-9,
                   "a reported success is within the limits");
  }
  return 0;
}
