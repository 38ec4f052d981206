/// @file
/// `mujoco_world`: the simulated workcell on MuJoCo (docs/simulation.md): a rope of capsules on
/// the table, two kinematically driven PA10-7C arms with parallel grippers, grasps as welds,
/// the rope's centreline and K-data out, and the integrity checks.
/// Needs the `kpo::mujoco` target (MuJoCo 2.2).
#pragma once

#include <mujoco/mujoco.h>

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <algorithm>
#include <array>
#include <cmath>
#include <cstring>
#include <limits>
#include <memory>
#include <numbers>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "kpo/core/error.hpp"
#include "kpo/geometry/centreline.hpp"
#include "kpo/geometry/kdata.hpp"
#include "kpo/geometry/kdata_to_pdata.hpp"
#include "kpo/manipulation/workcell.hpp"
#include "kpo/robot/backend.hpp"
#include "kpo/robot/pa10.hpp"
#include "kpo/sim/mujoco/config.hpp"
#include "kpo/sim/mujoco/mjcf.hpp"
#include "kpo/sim/mujoco/polyline.hpp"

namespace kpo {

/// The rope's integrity at one instant, or the worst over a run (docs/simulation.md).
struct rope_integrity {
  double length = 0;        ///< centreline length [m]
  double length_error = 0;  ///< |length − nominal| / nominal
  /// Smallest distance between the axes of two links that are not neighbours (|i − j| ≥ 2),
  /// in rope radii; below 1.6 the capsules overlap by more than 20 % (tunnelling).
  double min_gap_radii = std::numeric_limits<double>::infinity();
  int gap_link_a = -1, gap_link_b = -1;  ///< the two links of the smallest gap
  /// MuJoCo ran out of room for contacts or constraint rows (some were dropped).
  bool overflow = false;
  [[nodiscard]] bool ok(double length_tol = 0.01, double min_gap = 1.6) const noexcept {
    return !overflow && length_error <= length_tol && min_gap_radii >= min_gap;
  }
};

namespace detail::mj {

struct model_deleter {
  void operator()(mjModel* m) const noexcept { mj_deleteModel(m); }
};
struct data_deleter {
  void operator()(mjData* d) const noexcept { mj_deleteData(d); }
};

// A frame whose x axis is `x` and whose y axis is horizontal (z as close to up as possible).
inline Eigen::Matrix3d frame_along(const Eigen::Vector3d& x) {
  Eigen::Vector3d y = Eigen::Vector3d::UnitZ().cross(x);
  if (y.norm() < 1e-9) y = x.cross(Eigen::Vector3d::UnitX());
  y.normalize();
  Eigen::Matrix3d r;
  r.col(0) = x;
  r.col(1) = y;
  r.col(2) = x.cross(y);
  return r;
}

}  // namespace detail::mj

/// The simulated workcell. Owns a MuJoCo model and its data; not copyable (movable).
///
/// The arms are kinematic: before every physics step each arm's joints are set to its
/// commanded trajectory (joint values and velocities), as a stiff industrial position
/// controller tracks them; the rope moves only by gravity, contacts and grasp welds
/// (docs/simulation.md, "Arms"). All positions are in the table frame (z up, metres).
class mujoco_world {
 public:
  /// Builds the world with the rope straight along +x at the work area's centre, lying.
  /// @throws invalid_input for a bad configuration (names the field), or if MuJoCo rejects the
  /// generated model (its message).
  explicit mujoco_world(const mujoco_world_config& cfg = {}) : cfg_(cfg) {
    const std::string xml = world_mjcf(cfg_);
    mjVFS vfs;
    mj_defaultVFS(&vfs);
    const char* file = "kpo_world.xml";
    if (mj_makeEmptyFileVFS(&vfs, file, static_cast<int>(xml.size())) != 0)
      detail::raise<invalid_input>("mujoco_world: cannot make the in-memory model file");
    const int fi = mj_findFileVFS(&vfs, file);
    std::memcpy(vfs.filedata[fi], xml.data(), xml.size());
    char err[1000] = {0};
    model_.reset(mj_loadXML(file, &vfs, err, sizeof err));
    mj_deleteVFS(&vfs);
    if (!model_) detail::raise<invalid_input>(std::string("mujoco_world: MuJoCo: ") + err);
    data_.reset(mj_makeData(model_.get()));
    const int n = cfg_.rope.links;
    for (int k = 0; k < n; ++k) {
      const std::string b = "rope_" + std::to_string(k);
      rope_body_.push_back(mj_name2id(model_.get(), mjOBJ_BODY, b.c_str()));
    }
    owner_.assign(static_cast<std::size_t>(model_->ngeom), -1);
    for (int g = 0; g < model_->ngeom; ++g) {
      const int b = model_->geom_bodyid[g];
      if (g == mj_name2id(model_.get(), mjOBJ_GEOM, "table")) owner_[idx(g)] = table_owner;
      for (int k = 0; k < n; ++k)
        if (b == rope_body_[idx(k)]) owner_[idx(g)] = rope_owner;
    }
    if (cfg_.with_arms) {
      for (int a = 0; a < 2; ++a) setup_arm(a, a == 0 ? cfg_.main : cfg_.helper);
      for (int g = 0; g < model_->ngeom; ++g) {
        const char* nm = mj_id2name(model_.get(), mjOBJ_GEOM, g);
        if (!nm) continue;
        const std::string s(nm);
        for (int a = 0; a < 2; ++a)
          if (s.rfind(arms_[idx(a)].cfg.name + "_", 0) == 0) owner_[idx(g)] = a;
      }
    }
    std::vector<Eigen::Vector3d> straight;
    const double l = cfg_.rope.length;
    const double z = cfg_.rope.radius();
    const Eigen::Vector2d mid = cfg_.area.centre();
    straight.emplace_back(mid.x() - l / 2, mid.y(), z);
    straight.emplace_back(mid.x() + l / 2, mid.y(), z);
    place_rope(straight);
  }

  mujoco_world(const mujoco_world&) = delete;
  mujoco_world& operator=(const mujoco_world&) = delete;
  mujoco_world(mujoco_world&&) noexcept = default;
  mujoco_world& operator=(mujoco_world&&) noexcept = default;

  [[nodiscard]] const mujoco_world_config& config() const noexcept { return cfg_; }
  /// The MuJoCo model and data (for inspection; changing them is at the caller's risk).
  [[nodiscard]] const mjModel* model() const noexcept { return model_.get(); }
  [[nodiscard]] const mjData* data() const noexcept { return data_.get(); }
  /// Simulated time since construction [s].
  [[nodiscard]] double time() const noexcept { return data_->time; }
  [[nodiscard]] bool has_arms() const noexcept { return cfg_.with_arms; }

  /// Puts the rope along the polyline `pts` (table frame; from the start terminal), at rest:
  /// the polyline is resampled at equal arc length into the chain's links. Any grasp is
  /// released. Heights below the rope radius are raised to it (the rope cannot be inside the
  /// table).
  /// @throws invalid_input if `pts` has fewer than 2 points, a point is not finite, two
  /// consecutive points coincide, or its length differs from the rope's by more than 2 %.
  void place_rope(std::span<const Eigen::Vector3d> pts) {
    if (pts.size() < 2)
      detail::raise<invalid_input>("place_rope: " + std::to_string(pts.size()) +
                                   " point(s), expected at least 2");
    double len = 0;
    for (std::size_t i = 0; i < pts.size(); ++i) {
      if (!pts[i].allFinite())
        detail::raise<invalid_input>("place_rope: point " + std::to_string(i) + " is not finite");
      if (i > 0) {
        const double d = (pts[i] - pts[i - 1]).norm();
        if (!(d > 0))
          detail::raise<invalid_input>("place_rope: points " + std::to_string(i - 1) + " and " +
                                       std::to_string(i) + " coincide");
        len += d;
      }
    }
    if (std::abs(len - cfg_.rope.length) > 0.02 * cfg_.rope.length)
      detail::raise<invalid_input>("place_rope: the polyline is " + std::to_string(len) +
                                   " m long, the rope " + std::to_string(cfg_.rope.length) + " m");
    for (int a = 0; a < arm_count(); ++a) release_weld(a);
    const int n = cfg_.rope.links, root = n / 2;
    std::vector<Eigen::Vector3d> p = detail::mj::resample(pts, n);
    for (auto& q : p) q.z() = std::max(q.z(), cfg_.rope.radius());
    std::vector<Eigen::Matrix3d> rot(idx(n));
    for (int k = 0; k < n; ++k) {
      Eigen::Vector3d x = k >= root ? p[idx(k + 1)] - p[idx(k)] : p[idx(k)] - p[idx(k + 1)];
      rot[idx(k)] = detail::mj::frame_along(x.normalized());
    }
    mjModel* m = model_.get();
    mjData* d = data_.get();
    const double l = cfg_.rope.link_length();
    {
      const int j = m->body_jntadr[rope_body_[idx(root)]];
      mjtNum* q = d->qpos + m->jnt_qposadr[j];
      const Eigen::Vector3d x = rot[idx(root)].col(0);
      const Eigen::Vector3d c = p[idx(root)] + 0.5 * l * x;
      const Eigen::Quaterniond qr(rot[idx(root)]);
      q[0] = c.x(), q[1] = c.y(), q[2] = c.z();
      q[3] = qr.w(), q[4] = qr.x(), q[5] = qr.y(), q[6] = qr.z();
    }
    const Eigen::Matrix3d flip =
        Eigen::AngleAxisd(std::numbers::pi, Eigen::Vector3d::UnitZ()).toRotationMatrix();
    for (int k = 0; k < n; ++k) {
      if (k == root) continue;
      const int parent = k > root ? k - 1 : k + 1;
      const Eigen::Matrix3d def = k == root - 1 ? flip : Eigen::Matrix3d::Identity();
      const Eigen::Quaterniond qr((rot[idx(parent)] * def).transpose() * rot[idx(k)]);
      const int j = m->body_jntadr[rope_body_[idx(k)]];
      mjtNum* q = d->qpos + m->jnt_qposadr[j];
      q[0] = qr.w(), q[1] = qr.x(), q[2] = qr.y(), q[3] = qr.z();
    }
    for (int i = 0; i < m->nv; ++i) d->qvel[i] = 0;
    // The placed shape is the rope's set (rest) shape.
    for (int k = 0; k < n; ++k) {
      if (k == root) continue;
      const int a = m->jnt_qposadr[m->body_jntadr[rope_body_[idx(k)]]];
      for (int i = 0; i < 4; ++i) m->qpos_spring[a + i] = d->qpos[a + i];
    }
    write_arms();
    mj_forward(m, d);
    run_ = {};
  }

  /// The rope's centreline: `links + 1` points from the start terminal, table frame.
  [[nodiscard]] std::vector<Eigen::Vector3d> centreline() const {
    const int n = cfg_.rope.links, root = n / 2;
    const double l = cfg_.rope.link_length();
    std::vector<Eigen::Vector3d> p(idx(n + 1));
    for (int k = 0; k < n; ++k) {
      const int b = rope_body_[idx(k)];
      const Eigen::Vector3d o(data_->xpos[3 * b], data_->xpos[3 * b + 1], data_->xpos[3 * b + 2]);
      const mjtNum* r = data_->xmat + 9 * b;
      const Eigen::Vector3d x(r[0], r[3], r[6]);
      if (k == root) {
        p[idx(k)] = o - 0.5 * l * x;
        p[idx(k + 1)] = o + 0.5 * l * x;
      } else if (k > root) {
        p[idx(k + 1)] = o + l * x;
      } else {
        p[idx(k)] = o + l * x;
      }
    }
    return p;
  }

  /// Exact K-data of the present centreline (pixels = table metres).
  /// @throws invalid_input as `kdata_from_centreline` (e.g. two strands at the same height).
  [[nodiscard]] kdata rope_kdata() const { return kdata_from_centreline(centreline()); }
  /// Exact P-data of the present centreline.
  [[nodiscard]] pdata rope_pdata() const { return kdata_to_pdata(rope_kdata()); }

  /// Advances the simulation by `seconds` with the arms holding their joints.
  void advance(double seconds) {
    const long steps = std::lround(seconds / cfg_.timestep);
    for (long i = 0; i < steps; ++i) step();
  }

  /// One physics step (the arms follow their commands). Contacts of an arm with the table or
  /// the other arm are recorded (see `collision`).
  void step() {
    write_arms();
    mj_step(model_.get(), data_.get());
    if (++steps_ % integrity_every == 0) {
      note_integrity();
      take_set(integrity_every * cfg_.timestep);
    }
    if (cfg_.with_arms && !collision_) collision_ = find_collision();
  }

  /// The rope's integrity now.
  [[nodiscard]] rope_integrity integrity() const {
    const std::vector<Eigen::Vector3d> p = centreline();
    rope_integrity r;
    for (std::size_t i = 0; i + 1 < p.size(); ++i) r.length += (p[i + 1] - p[i]).norm();
    r.length_error = std::abs(r.length - cfg_.rope.length) / cfg_.rope.length;
    const double rad = cfg_.rope.radius();
    const std::size_t n = p.size() - 1;
    for (std::size_t i = 0; i < n; ++i)
      for (std::size_t j = i + 2; j < n; ++j) {
        const double g = segment_distance(p[i], p[i + 1], p[j], p[j + 1]) / rad;
        if (g < r.min_gap_radii) {
          r.min_gap_radii = g;
          r.gap_link_a = static_cast<int>(i);
          r.gap_link_b = static_cast<int>(j);
        }
      }
    return r;
  }
  /// The worst integrity seen since the rope was last placed (checked every few steps).
  [[nodiscard]] const rope_integrity& run_integrity() const noexcept { return run_; }

  // --- arms --------------------------------------------------------------------------------

  /// The kinematic model (DH, limits, base, tool) of an arm, as given in the configuration.
  [[nodiscard]] const pa10& kinematics(arm_id a) const { return arm(a).kin; }
  /// The present joint values [rad].
  [[nodiscard]] Eigen::VectorXd joints(arm_id a) const { return arm(a).q; }
  /// The tool (TCP) frame as MuJoCo has it (equals `kinematics(a).forward(joints(a))`).
  [[nodiscard]] Eigen::Isometry3d tool_pose(arm_id a) const { return body_pose(arm(a).hand); }
  /// Whether the arm's gripper holds the rope, and the link it holds (−1: none).
  [[nodiscard]] int grasped_link(arm_id a) const { return arm(a).grasped; }
  /// The rope point that was under the fingertips when the grasp was made, where it is now
  /// (table frame). Precondition: `grasped_link(a) >= 0`.
  [[nodiscard]] Eigen::Vector3d grasped_point(arm_id a) const {
    const arm_state& s = arm(a);
    KPO_ASSERT(s.grasped >= 0, "grasped_point without a grasp");
    return body_pose(rope_body_[idx(s.grasped)]) * s.point_in_link;
  }
  /// Where the grasped point sits in the tool frame (fixed while held).
  [[nodiscard]] Eigen::Vector3d grasp_offset(arm_id a) const { return arm(a).point_in_tool; }

  /// Executes a timed joint trajectory on arm `a` (blocking, simulated): linear interpolation
  /// between samples, the other arm holding still. Checks, in this order: the trajectory is
  /// well formed and starts at the present joints (`rejected`); every sample within the joint
  /// limits and every segment within the joint speeds (`joint_limit`, the motion stops at the
  /// last good sample); during the motion, a contact of an arm with the table or the other arm
  /// (`collision`) or a grasp weld stretched beyond `lost_grasp_distance` (`lost_grasp`).
  /// `Traj` needs `time[k]`, `q[k](j)` and `q[k].size()` (e.g. `joint_trajectory`).
  template <class Traj>
  motion_result execute(arm_id a, const Traj& traj) {
    arm_state& s = arm(a);
    const std::string who = s.cfg.name + " arm: ";
    const std::size_t n = traj.time.size();
    auto fail = [&](motion_status st, double t, std::string msg) {
      return motion_result{st, t, who + msg};
    };
    if (n == 0 || traj.q.size() != n)
      return fail(motion_status::rejected, 0,
                  "trajectory has " + std::to_string(n) + " times and " +
                      std::to_string(traj.q.size()) + " samples");
    for (std::size_t k = 0; k < n; ++k) {
      if (static_cast<long>(traj.q[k].size()) != 7)
        return fail(motion_status::rejected, 0,
                    "sample " + std::to_string(k) + " has " + std::to_string(traj.q[k].size()) +
                        " joint values, expected 7");
      for (int j = 0; j < 7; ++j)
        if (!std::isfinite(traj.q[k](j)))
          return fail(
              motion_status::rejected, 0,
              "sample " + std::to_string(k) + " joint " + std::to_string(j + 1) + " is not finite");
      if (!std::isfinite(traj.time[k]) ||
          (k == 0 ? traj.time[k] != 0.0 : !(traj.time[k] > traj.time[k - 1])))
        return fail(motion_status::rejected, 0,
                    "time " + std::to_string(k) + " must be " +
                        (k == 0 ? std::string("0") : "after the previous sample"));
    }
    for (int j = 0; j < 7; ++j)
      if (std::abs(traj.q[0](j) - s.q(j)) > 1e-6)
        return fail(motion_status::rejected, 0,
                    "trajectory starts at joint " + std::to_string(j + 1) + " = " +
                        std::to_string(traj.q[0](j)) + " rad, the arm is at " +
                        std::to_string(s.q(j)) + " rad");
    // The last sample the arm may reach.
    std::size_t last = n - 1;
    std::optional<motion_result> limit;
    const auto lo = s.kin.lower_limits(), hi = s.kin.upper_limits(), vmax = s.kin.max_speeds();
    for (std::size_t k = 0; k < n && !limit; ++k)
      for (int j = 0; j < 7 && !limit; ++j) {
        const double q = traj.q[k](j);
        if (q < lo(j) - 1e-9 || q > hi(j) + 1e-9)
          limit = fail(motion_status::joint_limit, k ? traj.time[k - 1] : 0.0,
                       "sample " + std::to_string(k) + ": joint " + std::to_string(j + 1) + " = " +
                           std::to_string(q) + " rad is outside [" + std::to_string(lo(j)) + ", " +
                           std::to_string(hi(j)) + "]");
        else if (k > 0) {
          const double v = std::abs(q - traj.q[k - 1](j)) / (traj.time[k] - traj.time[k - 1]);
          if (v > vmax(j) * (1 + 1e-6))
            limit = fail(motion_status::joint_limit, traj.time[k - 1],
                         "samples " + std::to_string(k - 1) + "-" + std::to_string(k) + ": joint " +
                             std::to_string(j + 1) + " speed " + std::to_string(v) +
                             " rad/s exceeds " + std::to_string(vmax(j)) + " rad/s");
        }
        if (limit) last = k == 0 ? 0 : k - 1;
      }
    collision_.reset();
    const double dt = cfg_.timestep;
    std::size_t seg = 0;
    const double t_end = traj.time[last];
    double t = 0;
    while (t < t_end - 1e-12) {
      const double tn = std::min(t + dt, t_end);
      while (seg + 1 < last && traj.time[seg + 1] < tn) ++seg;
      const double t0 = traj.time[seg], t1 = traj.time[std::min(seg + 1, last)];
      const double u = t1 > t0 ? std::clamp((tn - t0) / (t1 - t0), 0.0, 1.0) : 1.0;
      for (int j = 0; j < 7; ++j) {
        const double q0 = traj.q[seg](j), q1 = traj.q[std::min(seg + 1, last)](j);
        s.q(j) = q0 + u * (q1 - q0);
        s.qd(j) = t1 > t0 ? (q1 - q0) / (t1 - t0) : 0.0;
      }
      step();
      t = tn;
      if (collision_) {
        s.qd.setZero();
        return fail(motion_status::collision, t, *collision_);
      }
      if (s.grasped >= 0 && weld_error(idx(a)) > cfg_.lost_grasp_distance) {
        const double e = weld_error(idx(a));
        release_weld(static_cast<int>(a));
        s.qd.setZero();
        return fail(motion_status::lost_grasp, t,
                    "the grasp of rope link " + std::to_string(s.grasped_before) + " slipped by " +
                        std::to_string(e * 1000) + " mm");
      }
    }
    for (int j = 0; j < 7; ++j) s.q(j) = traj.q[last](j);
    s.qd.setZero();
    write_arms();
    mj_forward(model_.get(), data_.get());
    if (limit) return *limit;
    return {motion_status::completed, t_end, {}};
  }

  /// Opens or closes arm `a`'s gripper (blocking, `stroke_time`). Closing makes a grasp only
  /// when a rope point lies between the closed fingers (see `mujoco_world_config`); the answer
  /// says which link is held or why nothing is. Opening releases any grasp first.
  gripper_result gripper(arm_id a, gripper_action act) {
    arm_state& s = arm(a);
    const mujoco_gripper_config& g = s.cfg.gripper;
    const double closed = 0.8 * cfg_.rope.radius(), open = g.open_width / 2;
    if (act == gripper_action::open) release_weld(static_cast<int>(a));
    const double target = act == gripper_action::close ? closed : open;
    const double speed = (open - closed) / g.stroke_time;
    while (std::abs(s.finger - target) > 1e-12) {
      const double stepd = speed * cfg_.timestep;
      const double next = s.finger + std::clamp(target - s.finger, -stepd, stepd);
      s.finger_vel = (next - s.finger) / cfg_.timestep;
      s.finger = next;
      step();
    }
    s.finger_vel = 0;
    write_arms();
    mj_forward(model_.get(), data_.get());
    gripper_result r;
    r.closed = act == gripper_action::close;
    if (act == gripper_action::open) return r;
    if (s.grasped >= 0) {
      r.holding = true;
      return r;
    }
    // The nearest rope point to the TCP, in the tool frame.
    const Eigen::Isometry3d tool = tool_pose(a);
    const std::vector<Eigen::Vector3d> p = centreline();
    const double rad = cfg_.rope.radius();
    double best = std::numeric_limits<double>::infinity();
    int best_k = -1;
    Eigen::Vector3d best_pt = Eigen::Vector3d::Zero();
    double nearest = best;
    for (std::size_t k = 0; k + 1 < p.size(); ++k) {
      const Eigen::Vector3d d = p[k + 1] - p[k];
      const double t = std::clamp(d.dot(tool.translation() - p[k]) / d.squaredNorm(), 0.0, 1.0);
      const Eigen::Vector3d c = p[k] + t * d;
      const Eigen::Vector3d lc = tool.inverse() * c;
      const double dist = (c - tool.translation()).norm();
      nearest = std::min(nearest, dist);
      const bool between = std::abs(lc.y()) <= open &&
                           std::abs(lc.x()) <= g.finger_width / 2 + rad &&
                           lc.z() <= g.below_tcp + rad && lc.z() >= -g.finger_length + rad;
      if (between && dist < best) {
        best = dist;
        best_k = static_cast<int>(k);
        best_pt = c;
      }
    }
    if (best_k < 0) {
      r.message = s.cfg.name + " gripper: no rope between the fingers (nearest rope point " +
                  std::to_string(nearest * 1000) + " mm from the fingertip centre)";
      return r;
    }
    make_weld(static_cast<int>(a), best_k, best_pt);
    r.holding = true;
    r.message = s.cfg.name + " gripper holds rope link " + std::to_string(best_k);
    return r;
  }

  /// The last collision seen during `step` (an arm with the table or the other arm), if any.
  [[nodiscard]] const std::optional<std::string>& collision() const noexcept { return collision_; }

 private:
  static constexpr int table_owner = 10, rope_owner = 11;
  static constexpr long integrity_every = 5;

  static std::size_t idx(int i) { return static_cast<std::size_t>(i); }
  static std::size_t idx(arm_id a) { return static_cast<std::size_t>(a); }

  struct arm_state {
    mujoco_arm_config cfg;
    pa10 kin;
    std::array<int, 7> qadr{}, vadr{};
    std::array<int, 2> fqadr{}, fvadr{};
    int hand = -1, weld0 = -1;
    pa10::joint_vector q = pa10::joint_vector::Zero(), qd = pa10::joint_vector::Zero();
    double finger = 0, finger_vel = 0;
    int grasped = -1, grasped_before = -1;
    Eigen::Vector3d point_in_link = Eigen::Vector3d::Zero(),
                    point_in_tool = Eigen::Vector3d::Zero();
  };

  [[nodiscard]] int arm_count() const noexcept { return cfg_.with_arms ? 2 : 0; }
  arm_state& arm(arm_id a) {
    if (!cfg_.with_arms) detail::raise<invalid_input>("mujoco_world: the world has no arms");
    return arms_[idx(a)];
  }
  const arm_state& arm(arm_id a) const {
    if (!cfg_.with_arms) detail::raise<invalid_input>("mujoco_world: the world has no arms");
    return arms_[idx(a)];
  }

  void setup_arm(int a, const mujoco_arm_config& c) {
    arm_state& s = arms_[idx(a)];
    s.cfg = c;
    s.kin = pa10(c.kinematics);
    const mjModel* m = model_.get();
    for (int j = 0; j < 7; ++j) {
      const std::string nm = c.name + "_j" + std::to_string(j + 1);
      const int id = mj_name2id(m, mjOBJ_JOINT, nm.c_str());
      s.qadr[idx(j)] = m->jnt_qposadr[id];
      s.vadr[idx(j)] = m->jnt_dofadr[id];
    }
    for (int f = 0; f < 2; ++f) {
      const std::string nm = c.name + "_f" + std::to_string(f);
      const int id = mj_name2id(m, mjOBJ_JOINT, nm.c_str());
      s.fqadr[idx(f)] = m->jnt_qposadr[id];
      s.fvadr[idx(f)] = m->jnt_dofadr[id];
    }
    s.hand = mj_name2id(m, mjOBJ_BODY, (c.name + "_hand").c_str());
    s.weld0 = mj_name2id(m, mjOBJ_EQUALITY, ("grasp_" + c.name + "_0").c_str());
    s.kin.chain().check_limits(c.initial);
    s.q = c.initial;
    s.finger = c.gripper.open_width / 2;
  }

  void write_arms() {
    mjData* d = data_.get();
    for (int a = 0; a < arm_count(); ++a) {
      const arm_state& s = arms_[idx(a)];
      for (int j = 0; j < 7; ++j) {
        d->qpos[s.qadr[idx(j)]] = s.q(j);
        d->qvel[s.vadr[idx(j)]] = s.qd(j);
      }
      for (int f = 0; f < 2; ++f) {
        d->qpos[s.fqadr[idx(f)]] = s.finger;
        d->qvel[s.fvadr[idx(f)]] = s.finger_vel;
      }
    }
  }

  [[nodiscard]] Eigen::Isometry3d body_pose(int b) const {
    Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
    const mjtNum* r = data_->xmat + 9 * b;
    t.linear() << r[0], r[1], r[2], r[3], r[4], r[5], r[6], r[7], r[8];
    t.translation() << data_->xpos[3 * b], data_->xpos[3 * b + 1], data_->xpos[3 * b + 2];
    return t;
  }

  void make_weld(int a, int k, const Eigen::Vector3d& point) {
    arm_state& s = arms_[idx(a)];
    const Eigen::Isometry3d h = body_pose(s.hand), r = body_pose(rope_body_[idx(k)]);
    const Eigen::Isometry3d rel = h.inverse() * r;  // rope link in the hand frame
    const int e = s.weld0 + k;
    mjtNum* ed = model_->eq_data + mjNEQDATA * e;
    // Weld data (MuJoCo 2.2): anchor (3), body2's position and orientation in body1 (3 + 4),
    // torque scale (1).
    ed[0] = ed[1] = ed[2] = 0;
    ed[3] = rel.translation().x(), ed[4] = rel.translation().y(), ed[5] = rel.translation().z();
    const Eigen::Quaterniond q(rel.linear());
    ed[6] = q.w(), ed[7] = q.x(), ed[8] = q.y(), ed[9] = q.z();
    model_->eq_active[e] = 1;
    s.grasped = s.grasped_before = k;
    s.point_in_link = r.inverse() * point;
    s.point_in_tool = h.inverse() * point;
  }

  void release_weld(int a) {
    arm_state& s = arms_[idx(a)];
    if (s.grasped >= 0) model_->eq_active[s.weld0 + s.grasped] = 0;
    s.grasped = -1;
  }

  [[nodiscard]] double weld_error(std::size_t a) const {
    const arm_state& s = arms_[a];
    const Eigen::Isometry3d h = body_pose(s.hand), r = body_pose(rope_body_[idx(s.grasped)]);
    const mjtNum* ed = model_->eq_data + mjNEQDATA * (s.weld0 + s.grasped);
    const Eigen::Vector3d want(ed[3], ed[4], ed[5]);
    return ((h.inverse() * r).translation() - want).norm();
  }

  [[nodiscard]] std::optional<std::string> find_collision() const {
    const mjModel* m = model_.get();
    const mjData* d = data_.get();
    for (int i = 0; i < d->ncon; ++i) {
      const mjContact& c = d->contact[i];
      if (c.dist > -cfg_.collision_depth) continue;
      const int o1 = owner_[idx(c.geom1)], o2 = owner_[idx(c.geom2)];
      const bool arm1 = o1 == 0 || o1 == 1, arm2 = o2 == 0 || o2 == 1;
      if (!arm1 && !arm2) continue;
      const bool hit =
          (arm1 && arm2 && o1 != o2) || (arm1 && o2 == table_owner) || (arm2 && o1 == table_owner);
      if (!hit) continue;
      const char* n1 = mj_id2name(m, mjOBJ_GEOM, c.geom1);
      const char* n2 = mj_id2name(m, mjOBJ_GEOM, c.geom2);
      return std::string(n1 ? n1 : "?") + " touches " + (n2 ? n2 : "?") + " at (" +
             std::to_string(c.pos[0]) + ", " + std::to_string(c.pos[1]) + ", " +
             std::to_string(c.pos[2]) + "), " + std::to_string(-c.dist * 1000) + " mm deep";
    }
    return std::nullopt;
  }

  // The bending springs' rest orientations move towards the present ones (first order, time
  // constant rope.set_time), by slerp.
  void take_set(double dt) {
    if (cfg_.rope.set_time <= 0) return;
    const double u = 1 - std::exp(-dt / cfg_.rope.set_time);
    mjModel* m = model_.get();
    const int n = cfg_.rope.links, root = n / 2;
    for (int k = 0; k < n; ++k) {
      if (k == root) continue;
      const int a = m->jnt_qposadr[m->body_jntadr[rope_body_[idx(k)]]];
      mjtNum* s = m->qpos_spring + a;
      const mjtNum* q = data_->qpos + a;
      const Eigen::Quaterniond qs(s[0], s[1], s[2], s[3]), qq(q[0], q[1], q[2], q[3]);
      const Eigen::Quaterniond r = qs.slerp(u, qq).normalized();
      s[0] = r.w(), s[1] = r.x(), s[2] = r.y(), s[3] = r.z();
    }
  }

  void note_integrity() {
    const rope_integrity r = integrity();
    run_.overflow = run_.overflow || data_->warning[mjWARN_CONTACTFULL].number > 0 ||
                    data_->warning[mjWARN_CNSTRFULL].number > 0;
    run_.length = r.length;
    run_.length_error = std::max(run_.length_error, r.length_error);
    if (r.min_gap_radii < run_.min_gap_radii) {
      run_.min_gap_radii = r.min_gap_radii;
      run_.gap_link_a = r.gap_link_a;
      run_.gap_link_b = r.gap_link_b;
    }
  }

  mujoco_world_config cfg_;
  std::unique_ptr<mjModel, detail::mj::model_deleter> model_;
  std::unique_ptr<mjData, detail::mj::data_deleter> data_;
  std::vector<int> rope_body_;
  std::vector<int> owner_;  // per geom: arm 0/1, table_owner, rope_owner, -1
  std::array<arm_state, 2> arms_;
  std::optional<std::string> collision_;
  rope_integrity run_;
  long steps_ = 0;
};

}  // namespace kpo
