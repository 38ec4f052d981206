/// @file
/// Settings of the MuJoCo world (docs/simulation.md): the rope, the two PA10-7C arms with their
/// grippers, the table and the solver, with the defaults and where their figures come from.
#pragma once

#include <Eigen/Geometry>
#include <algorithm>
#include <cctype>
#include <cmath>
#include <string>

#include "kpo/core/error.hpp"
#include "kpo/manipulation/workcell.hpp"
#include "kpo/robot/pa10.hpp"

namespace kpo {

/// The rope: a chain of `links` capsules joined by ball joints, rooted at its middle link.
/// Defaults: an 8 mm braided polyester rope, 0.8 m long (docs/simulation.md, "Rope").
struct mujoco_rope_config {
  double length = 0.8;      ///< [m]
  double diameter = 0.008;  ///< [m]
  /// Capsules: 64 (12.5 mm, about 1.5 diameters) is the coarsest chain that follows the
  /// crossings of the bundled knots; 32 refuses them (docs/simulation.md, "Rope").
  int links = 64;
  double mass = 0.032;      ///< whole rope [kg]: 40 g/m
  /// Bending stiffness EI [N·m²]; a ball joint gets the rotational spring EI / link length.
  double bending_stiffness = 2.0e-4;
  /// Rotational damping of a ball joint per unit link length [N·m·s/rad · m]: joint damping is
  /// `bending_damping / link length`, like the spring.
  double bending_damping = 4.0e-6;
  /// Rotor inertia added to each ball joint [kg·m²] (MuJoCo's armature): keeps the period of
  /// a short link swinging on its bending spring several time steps long (without it a grasped
  /// 64-link rope blows up, docs/simulation.md); negligible against the inertia of the rope
  /// beyond a joint except at the tips.
  double armature = 1.0e-7;
  double friction = 0.6;  ///< sliding friction with the table and with itself
  /// [s] time constant with which the bending springs' rest shape follows the present shape
  /// (a rope takes a set: fibre friction makes real ropes keep a bend); 0 = purely elastic.
  double set_time = 1.0;
  /// [m] starting height of a dropped rope's centreline above lying (z = radius + drop).
  double drop_height = 0.002;
  [[nodiscard]] double radius() const noexcept { return diameter / 2; }
  [[nodiscard]] double link_length() const noexcept { return length / links; }
};

/// A parallel two-finger gripper on the flange: palm, two fingers sliding along the tool y
/// axis. The tool centre point (the fingertips' centre) is the arm's `tool` frame.
struct mujoco_gripper_config {
  double open_width = 0.04;         ///< [m] gap between the open fingers
  double finger_length = 0.05;      ///< [m] fingers hang from the palm down to the TCP
  double finger_width = 0.02;       ///< [m] along the tool x axis (along the rope)
  double finger_thickness = 0.008;  ///< [m] along the closing axis
  double below_tcp = 0.002;         ///< [m] the fingertips reach this far beyond the TCP
  double stroke_time = 0.2;         ///< [s] to open or close
};

/// One arm: its kinematics (DH table, limits, speeds, base pose and tool frame; the base is
/// the arm's pose in the table frame) and its gripper.
struct mujoco_arm_config {
  std::string name = "main";
  pa10_parameters kinematics = pa10_parameters::spec();
  mujoco_gripper_config gripper;
  /// Radii [m] of the collision capsules of links 1, 3, 5 and 7 (the links with length).
  double radius_base = 0.08, radius_upper = 0.065, radius_fore = 0.055, radius_wrist = 0.045;
  /// Joint values at the start (radians); the arm stands upright at zero.
  pa10::joint_vector initial = pa10::joint_vector::Zero();
};

/// The world: table plane z = 0 (the table frame), the rope, the arms, solver settings. The
/// defaults are those of `default_workcell()` (docs/manipulation.md): the same base poses, tool,
/// work area and rope; `from(cell)` builds the world of any workcell.
struct mujoco_world_config {
  mujoco_rope_config rope;
  work_area area;  ///< where the rope lies (random ropes are laid out in it)
  mujoco_arm_config main = default_arm("main", Eigen::Vector3d(0, 0, 0), 0.0);
  mujoco_arm_config helper =
      default_arm("helper", Eigen::Vector3d(1.2, 0, 0), 3.14159265358979323846);
  bool with_arms = true;             ///< false: the rope alone on the table
  double timestep = 0.004;           ///< [s] (measured: docs/simulation.md, "Solver")
  int solver_iterations = 30;        ///< solver iterations per step
  std::string solver = "Newton";     ///< MuJoCo solver: Newton, CG or PGS
  std::string integrator = "Euler";  ///< MuJoCo integrator: Euler, implicit or RK4
  std::string cone = "pyramidal";    ///< friction cone: pyramidal or elliptic
  /// Start each step's solver from the last step's accelerations (MuJoCo's warm start). Off:
  /// measured 1.2x faster with a grasped rope and both arms moving, no change with the rope
  /// alone (docs/simulation.md, "Speed"); every mujoco test passes either way.
  bool warmstart = false;
  /// Contact softness (MuJoCo solref time constant [s]); at least twice the time step.
  double contact_timeconst = 0.008;
  double table_friction = 0.6;    ///< table surface (MuJoCo takes the larger of two geoms')
  double weld_timeconst = 0.008;  ///< softness of a grasp weld [s]
  /// Grasp: a rope point counts as held when, in the tool frame, it lies between the open
  /// fingers (|y| ≤ open_width/2), within the fingers' width plus the rope radius along x, and
  /// within the finger length plus the rope radius along z.
  double lost_grasp_distance = 0.01;  ///< [m] weld error beyond which the grasp is lost
  double collision_depth = 0.001;     ///< [m] penetration that counts as a collision

  /// The world of the workcell `cell`: the arms' kinematics (the PA10 parameters of their
  /// models, whose base and tool are the cell's), starting at their `home` joints, named "main"
  /// and "helper"; the cell's work area; its rope's length and diameter, with as many links as
  /// keep the default link length (12.5 mm) and the default mass per length. Everything else
  /// keeps its default.
  [[nodiscard]] static mujoco_world_config from(const workcell& cell) {
    mujoco_world_config c;
    c.area = cell.area;
    c.rope.length = cell.rope_length;
    c.rope.diameter = 2 * cell.rope_radius;
    const mujoco_rope_config def;
    if (std::isfinite(cell.rope_length) && cell.rope_length > 0) {
      c.rope.links =
          std::max(3, static_cast<int>(std::lround(cell.rope_length / def.link_length())));
      c.rope.mass = def.mass / def.length * cell.rope_length;
    }
    const auto arm = [](mujoco_arm_config& a, const workcell_arm<pa10>& w) {
      a.kinematics = w.model.parameters();
      a.kinematics.base = w.base;
      a.kinematics.tool = w.tool;
      if (w.home.size() == 7) a.initial = w.home;
    };
    arm(c.main, cell.main);
    arm(c.helper, cell.helper);
    return c;
  }

  /// An arm of the default workcell: tool = Tz(0.10), base at `at` turned by `yaw` about z.
  [[nodiscard]] static mujoco_arm_config default_arm(const std::string& name,
                                                     const Eigen::Vector3d& at, double yaw) {
    mujoco_arm_config a;
    a.name = name;
    Eigen::Isometry3d base = Eigen::Isometry3d::Identity();
    base.translation() = at;
    base.linear() = Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix();
    a.kinematics.base = base;
    a.kinematics.tool = Eigen::Isometry3d(Eigen::Translation3d(0, 0, 0.10));
    return a;
  }
};

namespace detail::mj {
[[noreturn]] inline void bad(const std::string& field, const std::string& why) {
  raise<invalid_input>("mujoco_world_config." + field + ": " + why);
}
inline bool pos(double v) { return std::isfinite(v) && v > 0; }
}  // namespace detail::mj

/// Checks a world configuration. @throws invalid_input naming the field
/// ("mujoco_world_config.rope.links: …").
inline void validate(const mujoco_world_config& c) {
  using detail::mj::bad;
  using detail::mj::pos;
  const mujoco_rope_config& r = c.rope;
  if (!pos(r.length))
    bad("rope.length", "must be a positive length, got " + std::to_string(r.length));
  if (!pos(r.diameter)) bad("rope.diameter", "must be positive, got " + std::to_string(r.diameter));
  if (r.links < 3 || r.links > 1000)
    bad("rope.links", "must be in 3..1000, got " + std::to_string(r.links));
  if (pos(r.length) && r.link_length() < r.diameter)
    bad("rope.links", "links shorter than the rope diameter (" + std::to_string(r.link_length()) +
                          " m) collide with their neighbours' neighbours");
  if (!pos(r.mass)) bad("rope.mass", "must be positive");
  if (!(std::isfinite(r.bending_stiffness) && r.bending_stiffness >= 0))
    bad("rope.bending_stiffness", "must be >= 0");
  if (!(std::isfinite(r.bending_damping) && r.bending_damping >= 0))
    bad("rope.bending_damping", "must be >= 0");
  if (!(std::isfinite(r.friction) && r.friction >= 0)) bad("rope.friction", "must be >= 0");
  if (!(std::isfinite(r.armature) && r.armature >= 0)) bad("rope.armature", "must be >= 0");
  if (!(std::isfinite(r.set_time) && r.set_time >= 0)) bad("rope.set_time", "must be >= 0");
  if (!(std::isfinite(r.drop_height) && r.drop_height >= 0))
    bad("rope.drop_height", "must be >= 0");
  if (!pos(c.timestep) || c.timestep > 0.01) bad("timestep", "must be in (0, 0.01] s");
  if (c.solver_iterations < 1) bad("solver_iterations", "must be at least 1");
  if (c.solver != "Newton" && c.solver != "CG" && c.solver != "PGS")
    bad("solver", "must be Newton, CG or PGS, got '" + c.solver + "'");
  if (c.integrator != "Euler" && c.integrator != "implicit" && c.integrator != "RK4")
    bad("integrator", "must be Euler, implicit or RK4, got '" + c.integrator + "'");
  if (c.cone != "pyramidal" && c.cone != "elliptic")
    bad("cone", "must be pyramidal or elliptic, got '" + c.cone + "'");
  if (!(c.contact_timeconst >= 2 * c.timestep))
    bad("contact_timeconst", "must be at least twice the time step");
  if (!(c.weld_timeconst >= 2 * c.timestep))
    bad("weld_timeconst", "must be at least twice the time step");
  if (!(std::isfinite(c.area.x_min) && std::isfinite(c.area.x_max) && std::isfinite(c.area.y_min) &&
        std::isfinite(c.area.y_max) && c.area.x_max - c.area.x_min > 2 * r.diameter &&
        c.area.y_max - c.area.y_min > 2 * r.diameter))
    bad("area", "the work area must be finite and wider than the rope");
  if (!(std::isfinite(c.table_friction) && c.table_friction >= 0))
    bad("table_friction", "must be >= 0");
  if (!pos(c.lost_grasp_distance)) bad("lost_grasp_distance", "must be positive");
  if (!pos(c.collision_depth)) bad("collision_depth", "must be positive");
  for (const mujoco_arm_config* a : {&c.main, &c.helper}) {
    const std::string w = a == &c.main ? "main" : "helper";
    const mujoco_gripper_config& g = a->gripper;
    if (!pos(g.open_width) || !pos(g.finger_length) || !pos(g.finger_width) ||
        !pos(g.finger_thickness) || !(g.below_tcp >= 0) || !pos(g.stroke_time))
      bad(w + ".gripper", "finger sizes, opening and stroke time must be positive");
    if (!(g.open_width > r.diameter))
      bad(w + ".gripper.open_width", "must exceed the rope diameter");
    if (!pos(a->radius_base) || !pos(a->radius_upper) || !pos(a->radius_fore) ||
        !pos(a->radius_wrist))
      bad(w + ".radius_*", "link radii must be positive");
    if (!a->initial.allFinite()) bad(w + ".initial", "joint values must be finite");
    (void)pa10_chain(a->kinematics);  // throws invalid_kinematics naming the joint
  }
  for (const mujoco_arm_config* a : {&c.main, &c.helper}) {
    // The names prefix MJCF names ("<name>_link1", "grasp_<name>_0") and tell the arms' geoms
    // apart by prefix: letters, digits and '-' only, so no name is another's prefix + '_'.
    const std::string w = a == &c.main ? "main" : "helper";
    const std::string& nm = a->name;
    const bool safe = !nm.empty() && nm.size() <= 32 &&
                      std::isalpha(static_cast<unsigned char>(nm[0])) &&
                      std::all_of(nm.begin(), nm.end(), [](char ch) {
                        return std::isalnum(static_cast<unsigned char>(ch)) || ch == '-';
                      });
    if (!safe)
      bad(w + ".name", "'" + nm +
                           "' is not a safe MJCF name (a letter, then up to 31 letters, digits "
                           "or '-')");
    if (nm == "rope") bad(w + ".name", "'rope' is the rope's name");
  }
  if (c.main.name == c.helper.name) bad("helper.name", "the arms need distinct names");
}

}  // namespace kpo
