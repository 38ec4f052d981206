/// @file
/// Cartesian hand path → PA10 joint trajectory that respects joint limits and speeds and never
/// switches solution branch mid-path, and the check that reports what a trajectory does to the
/// hand (total rotation, branch switches, limits, speeds). The thesis' failures (§5.4: hand–arm
/// collision and a reversal of the hand's rotation) came from choosing among the redundant
/// arm's solutions pose by pose; here the choice is made once per path, looking ahead.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <concepts>
#include <limits>
#include <numbers>
#include <optional>
#include <span>
#include <string>
#include <utility>
#include <vector>

#include "kpo/core/error.hpp"
#include "kpo/robot/concepts.hpp"
#include "kpo/robot/ik_result.hpp"
#include "kpo/robot/pa10.hpp"
#include "kpo/robot/srs_ik.hpp"
#include "kpo/robot/trajectory.hpp"

namespace kpo {

/// The hand pose for a table-top grasp (thesis §4.1.2 `graspRope(x, y, z, θ)`): tool z axis
/// pointing down (−z of the reference frame), tool x axis along the rope direction `yaw`
/// [rad] in the table plane; `Rz(yaw)·Rx(π)`.
template <class = void>
[[nodiscard]] inline Eigen::Isometry3d hand_down_pose(const Eigen::Vector3d& position, double yaw) {
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  t.linear() = (Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()) *
                Eigen::AngleAxisd(std::numbers::pi, Eigen::Vector3d::UnitX()))
                   .toRotationMatrix();
  t.translation() = position;
  return t;
}

/// The search of the PA10 overload of `plan_joint_path` (docs/manipulation.md#joint-path-search).
enum class joint_path_algorithm : unsigned char {
  /// Start candidates from the first pose's feasible arm-angle intervals, tried in order
  /// (nearest the start first) with an early exit; each tracked coarse to fine (exact solves
  /// at nodes, joint-space interpolation checked by forward kinematics in between).
  fast,
  /// Every branch's maximum-margin start and every other interval's middle, each tracked by
  /// an exact solve at every sample; the best by margin (kept for comparison: benchmarks).
  reference,
};

/// Options of `plan_joint_path`.
struct joint_path_options {
  double max_position_step = 0.005;                           ///< Cartesian sample spacing [m]
  double max_rotation_step = 2.0 * std::numbers::pi / 180.0;  ///< sample spacing [rad]
  /// A larger change of any joint between two samples counts as a discontinuity (a branch or
  /// representative jump, or a pass too close to a singularity) and rejects the candidate.
  double max_joint_step = 5.0 * std::numbers::pi / 180.0;
  /// The hand grips the rope alike at θ and θ + π (docs/kinematics.md#solution-choice): the planner
  /// may turn the hand by π about its approach axis for the whole path if that keeps it within the
  /// limits.
  bool symmetric_yaw = true;
  double speed_scale = 1.0;      ///< fraction of the joints' maximum speeds used, in (0, 1]
  double min_sample_time = 0.0;  ///< lower bound of the time between samples [s]
  /// The arm's current configuration: among start configurations of similar margin
  /// (≥ half the best), the one nearest to it is taken.
  std::optional<Eigen::VectorXd> start;
  /// How the PA10 overload of `plan_joint_path` searches (docs/manipulation.md#joint-path-search).
  joint_path_algorithm algorithm = joint_path_algorithm::fast;
  /// `fast` only: a run of samples between two exactly solved ones is filled by joint-space
  /// interpolation when forward kinematics of every filled sample lies within this distance
  /// [m] and `interpolation_rotation_tolerance` [rad] of its Cartesian sample (0: solve every
  /// sample exactly, as `reference` does).
  double interpolation_tolerance = 5e-4;
  double interpolation_rotation_tolerance = 5e-3;
  /// `fast` only: the longest run of samples filled by interpolation.
  std::size_t max_interpolated_run = 16;
  /// `fast` only: start candidates only in this branch (e.g. the present joints', so that no
  /// transit passes a singularity).
  std::optional<srs_branch> branch;
  /// `fast` only: start candidates per feasible arm-angle interval, at (k + ½)/n of it.
  std::size_t starts_per_interval = 1;
};

/// The answer of `plan_joint_path`.
struct joint_path_result {
  /// `success`, or why no continuous in-limit trajectory exists from any start: `unreachable`
  /// / `singular` (a pose), `joint_limits` (limits or continuity).
  ik_status status = ik_status::joint_limits;
  std::size_t failed_waypoint = 0;  ///< first input pose the best candidate could not reach
  joint_trajectory trajectory;
  srs_branch branch{};       ///< the branch held along the whole path
  bool yaw_flipped = false;  ///< the hand is turned by π relative to the poses
  double min_margin = 0.0;   ///< smallest `srs_ik::margin` along the trajectory
  std::size_t exact_solves = 0;  ///< closed-form solves the search spent (all candidates)
  std::size_t candidates = 0;    ///< start candidates tracked
  [[nodiscard]] bool ok() const noexcept { return status == ik_status::success; }
};

/// What a joint trajectory does, measured by forward kinematics of the executed (linearly
/// interpolated) joint motion.
struct joint_path_report {
  double hand_rotation = 0.0;         ///< signed rotation of the hand about its z axis [rad]
  double hand_rotation_travel = 0.0;  ///< total |rotation| about the hand z axis [rad]
  /// With poses: the rotation they command between consecutive poses (shortest rotations),
  /// and the largest difference between commanded and executed rotation over any segment
  /// between consecutive poses (a reversal of the hand shows up as ≈ 2π).
  double commanded_rotation = 0.0;
  double max_rotation_error = 0.0;
  std::vector<std::size_t> branch_switches;  ///< samples k with branch(q_k) ≠ branch(q_k+1)
  double max_joint_step = 0.0;               ///< largest |Δq_i| between samples [rad]
  std::size_t max_step_sample = 0;           ///< where it occurs (sample k → k+1)
  bool within_limits = true;
  double max_speed_ratio = 0.0;  ///< max over steps and joints of |Δq_i|/Δt / max speed
  bool within_speeds = true;     ///< max_speed_ratio ≤ 1 (+1e-9)
};

namespace detail {

// Rotation of `r` about its own z axis (swing–twist decomposition), in (−π, π].
template <class = void>
inline double twist_about_z(const Eigen::Matrix3d& r) {
  const Eigen::Quaterniond q(r);
  double a = 2.0 * std::atan2(q.z(), q.w());
  if (a > std::numbers::pi) a -= 2 * std::numbers::pi;
  if (a <= -std::numbers::pi) a += 2 * std::numbers::pi;
  return a;
}

template <class = void>
inline void check_rigid_pose(const Eigen::Isometry3d& t, std::size_t i) {
  const Eigen::Matrix3d r = t.linear();
  if (!t.matrix().allFinite() ||
      (r * r.transpose() - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff() > 1e-6 ||
      r.determinant() < 0)
    raise<invalid_kinematics>("path pose " + std::to_string(i) +
                              " is not a finite rigid transform");
}

// The path through `poses` sampled at the options' spacing (linear position, slerp rotation),
// and the sample index of every pose.
template <class = void>
inline std::pair<std::vector<Eigen::Isometry3d>, std::vector<std::size_t>> sample_path(
    std::span<const Eigen::Isometry3d> poses, const joint_path_options& opt) {
  std::vector<Eigen::Isometry3d> samples{poses[0]};
  std::vector<std::size_t> waypoint_sample{0};
  for (std::size_t i = 1; i < poses.size(); ++i) {
    const Eigen::Isometry3d& a = poses[i - 1];
    const Eigen::Isometry3d& b = poses[i];
    const Eigen::Quaterniond qa(a.linear()), qb(b.linear());
    const double dist = (b.translation() - a.translation()).norm();
    const double ang = qa.angularDistance(qb);
    const int m = std::max(1, static_cast<int>(std::ceil(std::max(dist / opt.max_position_step,
                                                                  ang / opt.max_rotation_step))));
    for (int j = 1; j <= m; ++j) {
      const double s = static_cast<double>(j) / m;
      Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
      t.linear() = qa.slerp(s, qb).toRotationMatrix();
      t.translation() = (1 - s) * a.translation() + s * b.translation();
      samples.push_back(t);
    }
    waypoint_sample.push_back(samples.size() - 1);
  }
  return {std::move(samples), std::move(waypoint_sample)};
}

// Times from the speeds: each sample step lasts max_i |Δq_i| / (speed_scale·max_speed_i).
template <class = void>
inline void time_from_speeds(joint_trajectory& tr, const Eigen::VectorXd& vmax,
                             const joint_path_options& opt) {
  tr.time.assign(tr.q.size(), 0.0);
  for (std::size_t k = 1; k < tr.q.size(); ++k) {
    const double dt =
        ((tr.q[k] - tr.q[k - 1]).cwiseAbs().cwiseQuotient(opt.speed_scale * vmax)).maxCoeff();
    tr.time[k] = tr.time[k - 1] + std::max(dt, opt.min_sample_time);
  }
}

inline void check_path_options(const joint_path_options& opt) {
  if (!(opt.max_position_step > 0) || !(opt.max_rotation_step > 0) || !(opt.max_joint_step > 0))
    raise<invalid_kinematics>("joint path steps must be positive");
  if (!(opt.speed_scale > 0 && opt.speed_scale <= 1))
    raise<invalid_kinematics>("speed_scale must be in (0, 1]");
  if (!(opt.min_sample_time >= 0) || !std::isfinite(opt.min_sample_time))
    raise<invalid_kinematics>("min_sample_time must be a non-negative number");
  if (!(opt.interpolation_tolerance >= 0) || !(opt.interpolation_rotation_tolerance >= 0) ||
      !std::isfinite(opt.interpolation_tolerance) ||
      !std::isfinite(opt.interpolation_rotation_tolerance))
    raise<invalid_kinematics>("interpolation tolerances must be non-negative numbers");
  if (opt.max_interpolated_run == 0)
    raise<invalid_kinematics>("max_interpolated_run must be at least 1");
}

// Shifts the joints that turn a full turn or more by whole turns (half turns for joint 7 with a
// symmetric yaw) so that their whole excursion along `qs` fits the limits, centred; false when
// it cannot fit.
template <class = void>
inline bool fit_full_turn_joints(std::vector<Eigen::Matrix<double, 7, 1>>& qs,
                                 const Eigen::Matrix<double, 7, 1>& lo,
                                 const Eigen::Matrix<double, 7, 1>& hi, bool symmetric_yaw) {
  for (int i = 0; i < 7; ++i) {
    if (hi(i) - lo(i) < 2 * std::numbers::pi) continue;
    const double per = (i == 6 && symmetric_yaw) ? std::numbers::pi : 2 * std::numbers::pi;
    double mn = qs[0](i), mx = qs[0](i);
    for (const auto& q : qs) {
      mn = std::min(mn, q(i));
      mx = std::max(mx, q(i));
    }
    const double kmin = std::ceil((lo(i) - mn) / per), kmax = std::floor((hi(i) - mx) / per);
    if (kmin > kmax) return false;
    const double kc =
        std::clamp(std::nearbyint((0.5 * (lo(i) + hi(i)) - 0.5 * (mn + mx)) / per), kmin, kmax);
    for (auto& q : qs) q(i) = std::clamp(q(i) + kc * per, lo(i), hi(i));
  }
  return true;
}

}  // namespace detail

/// Plans a joint trajectory through `poses` (the hand poses of the robot commands, in order)
/// for the PA10 model `arm`: the `reference` algorithm (`joint_path_algorithm`), kept beside
/// the fast one (`joint_path_search`) to measure it against.
///
/// The path is sampled (linear position, slerp rotation) at `max_position_step` /
/// `max_rotation_step`. Start candidates are every branch's maximum-margin solution of the
/// first pose and the middle of each of its other feasible arm-angle intervals; each candidate
/// is tracked along the samples with the nearest policy in its own branch (`keep_branch`), so
/// the arm angle follows continuously and slides along a feasible-interval boundary when a
/// limit comes near. Joints that turn a full turn or more (PA10 joints 5 and 7) are tracked
/// unwrapped and shifted afterwards by whole turns — by half turns for joint 7 when the grip
/// is symmetric, which is the hand yaw branch — so that their whole excursion fits the limits
/// with the largest margin: that choice is made once, looking ahead, and the hand never has to
/// turn back. The candidate with the largest smallest margin wins (see `start`). Times follow
/// from the speeds: each sample step lasts max_i |Δq_i| / (speed_scale·max_speed_i).
///
/// Cost: O(candidates · samples) closed-form solves (≈ 20 · path length / 5 mm · 2 µs).
/// @throws invalid_kinematics for an empty path, a non-rigid pose (names its index) or
///   unusable options.
template <class = void>
[[nodiscard]] inline joint_path_result plan_joint_path_reference(
    const pa10& arm, std::span<const Eigen::Isometry3d> poses, const joint_path_options& opt = {}) {
  using vec7 = Eigen::Matrix<double, 7, 1>;
  if (poses.empty()) detail::raise<invalid_kinematics>("joint path needs at least one pose");
  detail::check_path_options(opt);
  if (opt.start) arm.chain().check_joints(*opt.start);
  for (std::size_t i = 0; i < poses.size(); ++i) detail::check_rigid_pose(poses[i], i);
  const auto samples_and_waypoints = detail::sample_path(poses, opt);
  const std::vector<Eigen::Isometry3d>& samples = samples_and_waypoints.first;
  const std::vector<std::size_t>& waypoint_sample = samples_and_waypoints.second;

  const std::size_t ns = samples.size();
  const srs_ik& ik = arm.analytic();
  const vec7 lo = arm.lower_limits(), hi = arm.upper_limits(), vmax = arm.max_speeds();

  joint_path_result out;
  // Start candidates.
  std::vector<vec7> starts;
  for (int b = 0; b < 8; ++b) {
    srs_ik_options so;
    so.policy = srs_policy::max_margin;
    so.branch = srs_branch::from_index(b);
    so.symmetric_yaw = opt.symmetric_yaw;
    const srs_ik_result r = ik.solve(samples[0], so);
    if (r.status == ik_status::unreachable || r.status == ik_status::singular) {
      out.status = r.status;
      return out;
    }
    if (!r.ok() || !(r.branch == srs_branch::from_index(b))) continue;
    starts.push_back(r.q);
    for (const arm_angle_interval& iv :
         ik.feasible_arm_angles(samples[0], r.branch, opt.symmetric_yaw)) {
      if (iv.lower <= r.arm_angle && r.arm_angle <= iv.upper) continue;
      so.arm_angle = 0.5 * (iv.lower + iv.upper);
      const srs_ik_result r2 = ik.solve(samples[0], so);
      if (r2.ok()) starts.push_back(r2.q);
    }
  }

  // Track each candidate; keep the best.
  std::size_t furthest = 0;
  bool have = false;
  std::vector<std::pair<double, joint_path_result>> done;
  srs_ik_options track;
  track.policy = srs_policy::nearest;
  track.keep_branch = true;
  track.symmetric_yaw = opt.symmetric_yaw;
  track.defer_periodic_limits = true;
  std::size_t solves = 0;
  for (const vec7& q0 : starts) {
    std::vector<vec7> qs{q0};
    qs.reserve(ns);
    std::size_t k = 1;
    for (; k < ns; ++k) {
      ++solves;
      const srs_ik_result r = ik.solve(samples[k], qs.back(), track);
      if (!r.ok() || (r.q - qs.back()).cwiseAbs().maxCoeff() > opt.max_joint_step) break;
      qs.push_back(r.q);
    }
    if (k < ns) {
      std::size_t wp = 0;
      while (wp + 1 < waypoint_sample.size() && waypoint_sample[wp] < k) ++wp;
      furthest = std::max(furthest, wp);
      continue;
    }
    if (!detail::fit_full_turn_joints(qs, lo, hi, opt.symmetric_yaw)) {
      furthest = std::max(furthest, waypoint_sample.size() - 1);
      continue;
    }
    joint_path_result res;
    res.status = ik_status::success;
    res.branch = ik.branch_of(qs[0]);
    // yaw flipped relative to the poses: compare the first sample's hand x axis
    const Eigen::Matrix3d r0 = arm.forward(qs[0]).linear();
    res.yaw_flipped = r0.col(0).dot(samples[0].linear().col(0)) < 0;
    double m = 1.0;
    for (const vec7& q : qs) m = std::min(m, ik.margin(q));
    res.min_margin = m;
    res.trajectory.q.assign(qs.begin(), qs.end());
    done.emplace_back(m, std::move(res));
    have = true;
  }
  if (!have) {
    out.status = ik_status::joint_limits;
    out.failed_waypoint = std::min(furthest, poses.size() - 1);
    if (starts.empty()) out.failed_waypoint = 0;
    out.exact_solves = solves;
    out.candidates = starts.size();
    return out;
  }
  // Best margin; with a start configuration, the nearest among those with ≥ half of it.
  double best_m = -1;
  for (const auto& d : done) best_m = std::max(best_m, d.first);
  std::size_t pick = 0;
  double pick_key = -std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < done.size(); ++i) {
    double key = done[i].first;
    if (opt.start) {
      if (done[i].first < 0.5 * best_m) continue;
      key = -(done[i].second.trajectory.q[0] - *opt.start).norm();
    }
    if (key > pick_key) {
      pick_key = key;
      pick = i;
    }
  }
  out = std::move(done[pick].second);
  out.trajectory.waypoints = waypoint_sample;
  out.exact_solves = solves;
  out.candidates = starts.size();
  detail::time_from_speeds(out.trajectory, vmax, opt);
  return out;
}

/// The fast search of a PA10 joint path through `poses` (`joint_path_algorithm::fast`,
/// docs/manipulation.md#joint-path-search), one start candidate at a time, for callers that choose
/// among the valid paths themselves (the two-arm clearance of docs/manipulation.md) as well as
/// for `plan_joint_path`.
///
/// - **Start candidates**: the solution of the first pose nearest `opt.start` (the nearest
///   policy), then the middle of every feasible arm-angle interval of every branch; with a start
///   they are ordered by joint distance to it, without one by margin (largest first).
/// - **Tracking** a candidate (`next`): exact closed-form solves (nearest policy, own branch,
///   as the reference) at nodes at most `max_interpolated_run` samples apart and at every
///   waypoint; the samples between two nodes are their joint-space interpolation, accepted when
///   no joint moves more than `max_joint_step` per sample and forward kinematics of every
///   interpolated sample lies within the interpolation tolerances of its Cartesian sample;
///   otherwise the run is halved, down to single samples, where the reference's rule applies
///   (one exact solve per sample, a larger step rejects the candidate). Runs grow again after
///   every accepted one. The full-turn joints are then shifted as by the reference.
/// Every returned path is a valid one: continuous, within limits, through every pose exactly,
/// every sample within the tolerances of the Cartesian path.
class joint_path_search {
 public:
  using vec7 = Eigen::Matrix<double, 7, 1>;

  /// @throws invalid_kinematics for an empty path, a non-rigid pose (names its index),
  ///   unusable options or a malformed start.
  template <class = void>
  joint_path_search(const pa10& arm, std::span<const Eigen::Isometry3d> poses,
                    const joint_path_options& opt = {})
      : arm_(&arm), opt_(opt) {
    if (poses.empty()) detail::raise<invalid_kinematics>("joint path needs at least one pose");
    detail::check_path_options(opt);
    if (opt.start) arm.chain().check_joints(*opt.start);
    for (std::size_t i = 0; i < poses.size(); ++i) detail::check_rigid_pose(poses[i], i);
    auto sw = detail::sample_path(poses, opt);
    samples_ = std::move(sw.first);
    waypoints_ = std::move(sw.second);
    make_starts();
  }

  /// The start candidates not yet tracked.
  [[nodiscard]] std::size_t remaining() const noexcept { return starts_.size() - next_; }
  /// The largest margin of any start candidate: no path from them has a larger smallest margin.
  [[nodiscard]] double margin_bound() const noexcept { return margin_bound_; }
  /// The smallest margin of the untracked candidates' starts, an upper bound of their paths'
  /// (−∞ when none is left).
  [[nodiscard]] double next_margin_bound() const noexcept {
    return next_ < starts_.size() ? starts_[next_].margin
                                  : -std::numeric_limits<double>::infinity();
  }
  /// Closed-form solves so far.
  [[nodiscard]] std::size_t exact_solves() const noexcept { return solves_; }
  [[nodiscard]] std::size_t tracked() const noexcept { return next_; }

  /// The next start candidate's path, if it reaches every pose within the limits (`status`
  /// success, timed, waypoints set); else a failure result naming the furthest waypoint any
  /// candidate reached. nullopt when every candidate has been tried.
  template <class = void>
  [[nodiscard]] std::optional<joint_path_result> next() {
    while (next_ < starts_.size()) {
      const vec7 q0 = starts_[next_++].q;
      const std::size_t k = track(q0);
      if (k < samples_.size()) {
        std::size_t wp = 0;
        while (wp + 1 < waypoints_.size() && waypoints_[wp] < k) ++wp;
        furthest_ = std::max(furthest_, wp);
        continue;
      }
      if (!detail::fit_full_turn_joints(qs_, arm_->lower_limits(), arm_->upper_limits(),
                                        opt_.symmetric_yaw)) {
        furthest_ = std::max(furthest_, waypoints_.size() - 1);
        continue;
      }
      joint_path_result res;
      res.status = ik_status::success;
      const srs_ik& ik = arm_->analytic();
      res.branch = ik.branch_of(qs_[0]);
      res.yaw_flipped =
          arm_->forward(qs_[0]).linear().col(0).dot(samples_[0].linear().col(0)) < 0;
      double m = 1.0;
      for (const vec7& q : qs_) m = std::min(m, ik.margin(q));
      res.min_margin = m;
      res.trajectory.q.assign(qs_.begin(), qs_.end());
      res.trajectory.waypoints = waypoints_;
      detail::time_from_speeds(res.trajectory, arm_->max_speeds(), opt_);
      res.exact_solves = solves_;
      res.candidates = next_;
      return res;
    }
    return std::nullopt;
  }

  /// The answer when no candidate gave a path: `unreachable` / `singular` for the first pose,
  /// else `joint_limits` with the furthest waypoint reached.
  template <class = void>
  [[nodiscard]] joint_path_result failure() const {
    joint_path_result out;
    out.status = first_status_ != ik_status::success ? first_status_ : ik_status::joint_limits;
    out.failed_waypoint = starts_.empty() ? 0 : std::min(furthest_, waypoints_.size() - 1);
    out.exact_solves = solves_;
    out.candidates = next_;
    return out;
  }

 private:
  struct start {
    vec7 q;
    double margin = 0;
    double key = 0;
  };

  template <class = void>
  void make_starts() {
    const srs_ik& ik = arm_->analytic();
    const Eigen::Isometry3d& first = samples_[0];
    if (opt_.start) start_branch_ = ik.branch_of(*opt_.start);
    if (opt_.start) {
      srs_ik_options o;
      o.symmetric_yaw = opt_.symmetric_yaw;
      o.branch = opt_.branch;
      const srs_ik_result r = ik.solve(first, *opt_.start, o);
      ++solves_;
      if (r.status == ik_status::unreachable || r.status == ik_status::singular) {
        first_status_ = r.status;
        return;
      }
      if (r.ok()) add(r.q);
    }
    const std::size_t per = std::max<std::size_t>(1, opt_.starts_per_interval);
    for (int b = 0; b < 8; ++b) {
      const srs_branch br = srs_branch::from_index(b);
      if (opt_.branch && !(*opt_.branch == br)) continue;
      for (const arm_angle_interval& iv : ik.feasible_arm_angles(first, br, opt_.symmetric_yaw))
        for (std::size_t k = 0; k < per; ++k) {
          srs_ik_options o;
          o.branch = br;
          o.arm_angle = iv.lower + (iv.upper - iv.lower) * (static_cast<double>(k) + 0.5) /
                                       static_cast<double>(per);
          o.symmetric_yaw = opt_.symmetric_yaw;
          const srs_ik_result r = ik.solve(first, o);
          ++solves_;
          if (r.ok()) add(r.q);
        }
    }
    if (starts_.empty() && !opt_.start) {  // unreachable or singular, or only limits?
      srs_ik_options o;
      o.arm_angle = 0.0;
      first_status_ = ik.solve(first, o).status;
      if (first_status_ == ik_status::success || first_status_ == ik_status::joint_limits)
        first_status_ = ik_status::success;
    }
    for (const start& s : starts_) margin_bound_ = std::max(margin_bound_, s.margin);
    std::stable_sort(starts_.begin(), starts_.end(),
                     [](const start& a, const start& b) { return a.key < b.key; });
  }

  template <class = void>
  void add(const vec7& q) {
    for (const start& s : starts_)
      if ((s.q - q).cwiseAbs().maxCoeff() < 1e-6) return;
    const double m = arm_->analytic().margin(q);
    // with a start: its own branch first (no transit through a singularity), then nearest
    const double other = opt_.start && !(arm_->analytic().branch_of(q) == start_branch_) ? 1e3 : 0.0;
    starts_.push_back({q, m, opt_.start ? other + (q - *opt_.start).norm() : -m});
  }

  // Does FK of q agree with sample k within the tolerances (with the symmetric grip's half turn)?
  template <class = void>
  bool agrees(const vec7& q, std::size_t k) const {
    const Eigen::Isometry3d f = arm_->forward(q);
    const Eigen::Isometry3d& s = samples_[k];
    const double tp = opt_.interpolation_tolerance;
    if ((f.translation() - s.translation()).squaredNorm() > tp * tp) return false;
    const double d0 = f.linear().col(0).dot(s.linear().col(0));
    const double d1 = f.linear().col(1).dot(s.linear().col(1));
    const double d2 = f.linear().col(2).dot(s.linear().col(2));
    double tr = d0 + d1 + d2;
    if (opt_.symmetric_yaw) tr = std::max(tr, d2 - d0 - d1);
    return tr >= min_trace_;
  }

  // Tracks the samples from q0 into qs_; the first sample not reached (samples_.size() when all).
  template <class = void>
  std::size_t track(const vec7& q0) {
    const srs_ik& ik = arm_->analytic();
    srs_ik_options o;
    o.policy = srs_policy::nearest;
    o.keep_branch = true;
    o.symmetric_yaw = opt_.symmetric_yaw;
    o.defer_periodic_limits = true;
    const std::size_t ns = samples_.size();
    qs_.resize(ns);
    qs_[0] = q0;
    const bool interpolate = opt_.interpolation_tolerance > 0 && opt_.interpolation_rotation_tolerance > 0;
    min_trace_ = 1 + 2 * std::cos(opt_.interpolation_rotation_tolerance);
    std::size_t run = interpolate ? std::min<std::size_t>(8, opt_.max_interpolated_run) : 1;
    std::size_t i = 0, w = 1;
    while (i + 1 < ns) {
      while (waypoints_[w] <= i) ++w;
      std::size_t j = std::min(i + run, waypoints_[w]);
      for (;;) {
        const srs_ik_result r = ik.solve(samples_[j], qs_[i], o);
        ++solves_;
        const std::size_t n = j - i;
        bool good = r.ok() && (r.q - qs_[i]).cwiseAbs().maxCoeff() <=
                                  static_cast<double>(n) * opt_.max_joint_step;
        if (good && n > 1) {
          const vec7 dq = r.q - qs_[i];
          const auto at = [&](std::size_t k) {
            return vec7(qs_[i] + dq * (static_cast<double>(k - i) / static_cast<double>(n)));
          };
          const std::size_t mid = i + n / 2;
          good = agrees(at(mid), mid);
          for (std::size_t k = i + 1; good && k < j; ++k)
            if (k != mid) good = agrees(at(k), k);
          if (good)
            for (std::size_t k = i + 1; k < j; ++k) qs_[k] = at(k);
        }
        if (good) {
          qs_[j] = r.q;
          i = j;
          if (interpolate) run = std::min(2 * run, opt_.max_interpolated_run);
          break;
        }
        if (n == 1) return j;
        run = n / 2;
        j = i + run;
      }
    }
    return ns;
  }

  const pa10* arm_;
  joint_path_options opt_;
  std::vector<Eigen::Isometry3d> samples_;
  std::vector<std::size_t> waypoints_;
  std::vector<start> starts_;
  std::vector<vec7> qs_;
  std::size_t next_ = 0, solves_ = 0, furthest_ = 0;
  double margin_bound_ = 0.0;
  double min_trace_ = 3.0;
  ik_status first_status_ = ik_status::success;
  srs_branch start_branch_{};
};

/// Plans a joint trajectory through `poses` (the hand poses of the robot commands, in order)
/// for the PA10 model `arm`, by `opt.algorithm`.
///
/// `fast` (default; `joint_path_search`): the candidates are tracked in order and the first
/// path that is good enough is taken — with `opt.start`, the first (nearest the start) whose
/// smallest margin is at least half the largest margin of any start candidate (a bound of every
/// path's); without, the first whose margin is at least every untracked candidate's start
/// margin (the largest). When none qualifies, the reference's rule over the paths found.
/// `reference`: `plan_joint_path_reference`.
///
/// Both: the branch, arm angle and hand-yaw branch are held along the whole path; joints that
/// turn a full turn or more (PA10 joints 5 and 7) are tracked unwrapped and shifted by whole
/// turns — half turns for joint 7 with a symmetric grip — so that their excursion fits the
/// limits; times follow from the speeds.
///
/// Cost (fast): a few exact solves per 10 cm of path and one forward kinematics per sample for
/// the first candidate, typically the only one tracked (docs/manipulation.md#speed).
/// @throws invalid_kinematics for an empty path, a non-rigid pose (names its index) or
///   unusable options.
template <class = void>
[[nodiscard]] inline joint_path_result plan_joint_path(const pa10& arm,
                                                       std::span<const Eigen::Isometry3d> poses,
                                                       const joint_path_options& opt = {}) {
  if (opt.algorithm == joint_path_algorithm::reference)
    return plan_joint_path_reference(arm, poses, opt);
  joint_path_search search(arm, poses, opt);
  std::vector<joint_path_result> found;
  while (auto r = search.next()) {
    const double m = r->min_margin;
    if (opt.start ? m >= 0.5 * search.margin_bound() : m >= search.next_margin_bound()) {
      if (!opt.start)  // the best so far may be an earlier one
        for (joint_path_result& f : found)
          if (f.min_margin > r->min_margin) std::swap(f, *r);
      r->exact_solves = search.exact_solves();
      return std::move(*r);
    }
    found.push_back(std::move(*r));
  }
  if (found.empty()) return search.failure();
  double best_m = -1;
  for (const auto& f : found) best_m = std::max(best_m, f.min_margin);
  std::size_t pick = 0;
  double pick_key = -std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < found.size(); ++i) {
    double key = found[i].min_margin;
    if (opt.start) {
      if (found[i].min_margin < 0.5 * best_m) continue;
      key = -(found[i].trajectory.q[0] - *opt.start).norm();
    }
    if (key > pick_key) {
      pick_key = key;
      pick = i;
    }
  }
  joint_path_result out = std::move(found[pick]);
  out.exact_solves = search.exact_solves();
  out.candidates = search.tracked();
  return out;
}

/// Measures a joint trajectory of `arm`: the hand's rotation about its z axis along the
/// executed motion (joint-space linear interpolation between samples, sub-sampled every
/// ≤ 2° of joint motion), branch switches, the largest joint step, limits and speeds. With
/// `poses` (one per entry of `trajectory.waypoints`, or one per sample when `waypoints` is
/// empty) it also reports the commanded rotation and the largest per-segment difference.
/// Cost: O(total joint travel / 2°) forward kinematics.
/// @throws invalid_kinematics if the trajectory's sizes disagree, times decrease, or a joint
///   vector is malformed.
template <class = void>
[[nodiscard]] inline joint_path_report check_joint_path(
    const pa10& arm, const joint_trajectory& trajectory,
    std::span<const Eigen::Isometry3d> poses = {}) {
  using vec7 = Eigen::Matrix<double, 7, 1>;
  const auto& q = trajectory.q;
  const auto& t = trajectory.time;
  if (!t.empty() && t.size() != q.size())
    detail::raise<invalid_kinematics>("trajectory has " + std::to_string(q.size()) +
                                      " samples but " + std::to_string(t.size()) + " times");
  for (std::size_t k = 0; k < q.size(); ++k) arm.chain().check_joints(q[k]);
  for (std::size_t k = 1; k < t.size(); ++k)
    if (!(t[k] >= t[k - 1]))
      detail::raise<invalid_kinematics>("trajectory time decreases at sample " + std::to_string(k));
  std::vector<std::size_t> wp = trajectory.waypoints;
  if (wp.empty())
    for (std::size_t k = 0; k < q.size(); ++k) wp.push_back(k);
  if (!poses.empty() && poses.size() != wp.size())
    detail::raise<invalid_kinematics>("expected " + std::to_string(wp.size()) + " poses, got " +
                                      std::to_string(poses.size()));
  for (const std::size_t w : wp)
    if (w >= q.size()) detail::raise<invalid_kinematics>("waypoint index beyond the trajectory");

  joint_path_report rep;
  const vec7 vmax = arm.max_speeds();
  std::vector<double> executed(q.size(), 0.0);  // cumulative hand rotation at each sample
  for (std::size_t k = 0; k < q.size(); ++k) {
    if (!arm.chain().within_limits(q[k], 1e-9)) rep.within_limits = false;
    if (k + 1 == q.size()) break;
    const vec7 dq = q[k + 1] - q[k];
    const double step = dq.cwiseAbs().maxCoeff();
    if (step > rep.max_joint_step) {
      rep.max_joint_step = step;
      rep.max_step_sample = k;
    }
    if (!(arm.analytic().branch_of(q[k]) == arm.analytic().branch_of(q[k + 1])))
      rep.branch_switches.push_back(k);
    if (!t.empty()) {
      const double dt = t[k + 1] - t[k];
      const double ratio = dt > 0 ? dq.cwiseAbs().cwiseQuotient(vmax).maxCoeff() / dt
                                  : (step > 0 ? std::numeric_limits<double>::infinity() : 0.0);
      rep.max_speed_ratio = std::max(rep.max_speed_ratio, ratio);
    }
    const int m = std::max(1, static_cast<int>(std::ceil(step / (2.0 * std::numbers::pi / 180))));
    Eigen::Matrix3d prev = arm.forward(q[k]).linear();
    double rot = 0.0;
    for (int j = 1; j <= m; ++j) {
      const Eigen::Matrix3d cur = arm.forward(q[k] + dq * (static_cast<double>(j) / m)).linear();
      const double a = detail::twist_about_z(prev.transpose() * cur);
      rot += a;
      rep.hand_rotation_travel += std::abs(a);
      prev = cur;
    }
    executed[k + 1] = executed[k] + rot;
  }
  rep.hand_rotation = q.empty() ? 0.0 : executed.back();
  rep.within_speeds = rep.max_speed_ratio <= 1.0 + 1e-9;
  if (!poses.empty()) {
    for (std::size_t i = 1; i < poses.size(); ++i) {
      const double c = detail::twist_about_z(poses[i - 1].linear().transpose() * poses[i].linear());
      rep.commanded_rotation += c;
      const double e = executed[wp[i]] - executed[wp[i - 1]];
      rep.max_rotation_error = std::max(rep.max_rotation_error, std::abs(e - c));
    }
  }
  return rep;
}

/// Plans a joint trajectory through `poses` for any `Kinematics` model `arm` (the PA10 has the
/// closed-form overload above, which looks ahead over branches and arm angles; this one has
/// only what the concept offers). The path is sampled as for the PA10; the first sample is
/// solved from `opt.start` (or the middle of the joint limits), every later one from the
/// previous solution (`arm.inverse(pose, seed)`, which continues the seed), and a step larger
/// than `max_joint_step` rejects the path. Times follow from the speeds as for the PA10;
/// `branch` and `yaw_flipped` are left at their defaults, `min_margin` is the smallest distance
/// of a joint to its limits over the limit range.
/// @throws invalid_kinematics as the PA10 overload.
template <Kinematics K>
  requires(!std::same_as<K, pa10>)
[[nodiscard]] joint_path_result plan_joint_path(const K& arm,
                                                std::span<const Eigen::Isometry3d> poses,
                                                const joint_path_options& opt = {}) {
  using jv = typename K::joint_vector;
  if (poses.empty()) detail::raise<invalid_kinematics>("joint path needs at least one pose");
  detail::check_path_options(opt);
  for (std::size_t i = 0; i < poses.size(); ++i) detail::check_rigid_pose(poses[i], i);
  const jv lo = arm.lower_limits(), hi = arm.upper_limits(), vmax = arm.max_speeds();
  const auto n = static_cast<Eigen::Index>(arm.dof());
  jv seed = 0.5 * (lo + hi);
  if (opt.start) {
    if (opt.start->size() != n)
      detail::raise<invalid_kinematics>("expected " + std::to_string(n) + " joint values, got " +
                                        std::to_string(opt.start->size()));
    seed = *opt.start;
  }
  const auto [samples, waypoint_sample] = detail::sample_path(poses, opt);
  joint_path_result out;
  std::vector<Eigen::VectorXd> qs;
  qs.reserve(samples.size());
  for (std::size_t k = 0; k < samples.size(); ++k) {
    const ik_result<jv> r = arm.inverse(samples[k], k == 0 ? seed : jv(qs.back()));
    const bool jump = r.ok() && k > 0 &&
                      (Eigen::VectorXd(r.q) - qs.back()).cwiseAbs().maxCoeff() > opt.max_joint_step;
    if (!r.ok() || jump) {
      out.status = r.ok() ? ik_status::joint_limits : r.status;
      std::size_t wp = 0;
      while (wp + 1 < waypoint_sample.size() && waypoint_sample[wp] < k) ++wp;
      out.failed_waypoint = wp;
      return out;
    }
    qs.emplace_back(r.q);
  }
  double m = 1.0;
  for (const Eigen::VectorXd& q : qs)
    for (Eigen::Index j = 0; j < n; ++j)
      if (hi(j) > lo(j)) m = std::min(m, 2 * std::min(q(j) - lo(j), hi(j) - q(j)) / (hi(j) - lo(j)));
  out.status = ik_status::success;
  out.min_margin = m;
  out.trajectory.q = std::move(qs);
  out.trajectory.waypoints = waypoint_sample;
  detail::time_from_speeds(out.trajectory, Eigen::VectorXd(vmax), opt);
  return out;
}

/// What a trajectory of any `ForwardKinematics` model does at its samples: limits, speeds, the
/// largest joint step, and, with `poses` (one per waypoint), how far forward kinematics at the
/// waypoint samples is from the commanded poses.
struct trajectory_check {
  bool within_limits = true;     ///< every sample within the limits (+1e-9)
  double max_speed_ratio = 0.0;  ///< max over steps and joints of |Δq_j|/Δt / max speed_j
  bool within_speeds = true;     ///< max_speed_ratio ≤ 1 (+1e-9)
  double max_joint_step = 0.0;   ///< largest |Δq_j| between samples [rad]
  double max_position_error = 0.0;  ///< at the waypoints [m]
  double max_rotation_error = 0.0;  ///< at the waypoints [rad]
  std::size_t worst_waypoint = 0;   ///< where the position error is largest
  /// Names the first sample outside the limits ("sample 12: joint 4 ...") or is empty.
  std::string limit_violation;
};

/// Checks `trajectory` against `arm` (see `trajectory_check`). With `symmetric_yaw` a hand
/// turned by π about its z axis counts as the commanded pose (the two grips of a rope,
/// docs/manipulation.md). Cost: one forward kinematics per waypoint.
/// @throws invalid_kinematics if sizes disagree, times decrease or a sample is malformed.
template <ForwardKinematics K>
[[nodiscard]] trajectory_check check_trajectory(const K& arm, const joint_trajectory& trajectory,
                                                std::span<const Eigen::Isometry3d> poses = {},
                                                bool symmetric_yaw = false) {
  const auto& q = trajectory.q;
  const auto& t = trajectory.time;
  if (t.size() != q.size())
    detail::raise<invalid_kinematics>("trajectory has " + std::to_string(q.size()) +
                                      " samples but " + std::to_string(t.size()) + " times");
  if (!poses.empty() && poses.size() != trajectory.waypoints.size())
    detail::raise<invalid_kinematics>("expected " + std::to_string(trajectory.waypoints.size()) +
                                      " poses, got " + std::to_string(poses.size()));
  const auto n = static_cast<Eigen::Index>(arm.dof());
  const Eigen::VectorXd lo = arm.lower_limits(), hi = arm.upper_limits(), vmax = arm.max_speeds();
  trajectory_check c;
  for (std::size_t k = 0; k < q.size(); ++k) {
    if (q[k].size() != n || !q[k].allFinite())
      detail::raise<invalid_kinematics>("trajectory sample " + std::to_string(k) + " has " +
                                        std::to_string(q[k].size()) +
                                        " joint values or a non-finite one (expected " +
                                        std::to_string(n) + ")");
    for (Eigen::Index j = 0; j < n; ++j)
      if (q[k](j) < lo(j) - 1e-9 || q[k](j) > hi(j) + 1e-9) {
        if (c.within_limits)
          c.limit_violation = "sample " + std::to_string(k) + ": joint " + std::to_string(j + 1) +
                              " = " + std::to_string(q[k](j)) + " rad outside [" +
                              std::to_string(lo(j)) + ", " + std::to_string(hi(j)) + "]";
        c.within_limits = false;
      }
    if (k == 0) continue;
    const double dt = t[k] - t[k - 1];
    if (!(dt >= 0))
      detail::raise<invalid_kinematics>("trajectory time decreases at sample " + std::to_string(k));
    const Eigen::VectorXd dq = (q[k] - q[k - 1]).cwiseAbs();
    c.max_joint_step = std::max(c.max_joint_step, dq.maxCoeff());
    const double r = dq.cwiseQuotient(vmax).maxCoeff();
    c.max_speed_ratio =
        std::max(c.max_speed_ratio, dt > 0 ? r / dt : (r > 0 ? std::numeric_limits<double>::infinity() : 0.0));
  }
  c.within_speeds = c.max_speed_ratio <= 1.0 + 1e-9;
  for (std::size_t i = 0; i < poses.size(); ++i) {
    const std::size_t w = trajectory.waypoints[i];
    if (w >= q.size()) detail::raise<invalid_kinematics>("waypoint index beyond the trajectory");
    const Eigen::Isometry3d f = arm.forward(typename K::joint_vector(q[w]));
    const double e = (f.translation() - poses[i].translation()).norm();
    double a = Eigen::AngleAxisd(f.linear().transpose() * poses[i].linear()).angle();
    if (symmetric_yaw) {
      const Eigen::Matrix3d flipped =
          poses[i].linear() * Eigen::AngleAxisd(std::numbers::pi, Eigen::Vector3d::UnitZ());
      a = std::min(a, Eigen::AngleAxisd(f.linear().transpose() * flipped).angle());
    }
    if (e > c.max_position_error) {
      c.max_position_error = e;
      c.worst_waypoint = i;
    }
    c.max_rotation_error = std::max(c.max_rotation_error, a);
  }
  return c;
}

}  // namespace kpo
