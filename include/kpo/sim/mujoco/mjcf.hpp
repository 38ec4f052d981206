/// @file
/// The MJCF text of the MuJoCo world (docs/simulation.md): table, rope capsule chain rooted at
/// its middle link, the PA10-7C arms built from their DH tables, grippers, inactive grasp welds.
#pragma once

#include <Eigen/Geometry>
#include <cstdio>
#include <sstream>
#include <string>

#include "kpo/robot/pa10.hpp"
#include "kpo/sim/mujoco/config.hpp"

namespace kpo {

namespace detail::mj {

inline std::string num(double v) {
  char b[40];
  std::snprintf(b, sizeof b, "%.17g", v);
  return b;
}
inline std::string vec(const Eigen::Vector3d& v) {
  return num(v.x()) + " " + num(v.y()) + " " + num(v.z());
}
inline std::string quat(const Eigen::Quaterniond& q) {
  return num(q.w()) + " " + num(q.x()) + " " + num(q.y()) + " " + num(q.z());
}
inline std::string pose(const Eigen::Isometry3d& t) {
  return "pos=\"" + vec(t.translation()) + "\" quat=\"" +
         quat(Eigen::Quaterniond(t.linear()).normalized()) + "\"";
}

// Collision groups (contype / conaffinity bits): the table (1) meets everything; an arm meets
// the table and the other arm but not itself (2 and 4); the rope (8) meets the table and
// itself. The arms do not touch the rope: the only arm-rope coupling is the grasp weld.
inline constexpr int table_bit = 1, main_bit = 2, helper_bit = 4, rope_bit = 8;

inline void arm_mjcf(std::ostringstream& os, const mujoco_arm_config& a, int own, int other) {
  const serial_chain<7> ch = pa10_chain(a.kinematics);
  const std::string n = a.name;
  const std::string col = " contype=\"" + std::to_string(own) + "\" conaffinity=\"" +
                          std::to_string(table_bit | other) + "\"";
  const double radius[7] = {a.radius_base, 0, a.radius_upper, 0, a.radius_fore, 0, a.radius_wrist};
  os << "  <body name=\"" << n << "_base\" " << pose(a.kinematics.base) << ">\n";
  Eigen::Isometry3d parent_to_joint = Eigen::Isometry3d::Identity();  // frame i-1 in the parent
  for (int i = 0; i < 7; ++i) {
    const dh_joint& j = ch.joint(i);
    const Eigen::Isometry3d body =
        parent_to_joint * Eigen::AngleAxisd(j.offset, Eigen::Vector3d::UnitZ());
    os << std::string(static_cast<std::size_t>(4 + 2 * i), ' ') << "<body name=\"" << n << "_link"
       << i + 1 << "\" " << pose(body) << ">\n";
    os << "      <joint name=\"" << n << "_j" << i + 1 << "\" type=\"hinge\" axis=\"0 0 "
       << num(j.sign) << "\" range=\"" << num(j.lower) << " " << num(j.upper)
       << "\" limited=\"true\"/>\n";
    os << "      <inertial pos=\"0 0 0\" mass=\"2\" diaginertia=\"0.02 0.02 0.02\"/>\n";
    const Eigen::Vector3d end(j.a, 0, j.d);  // next frame's origin before Rz(theta)
    if (radius[i] > 0 && end.norm() > 0) {
      // Link 1 starts above the table so that the column standing on it is no contact.
      const Eigen::Vector3d start =
          i == 0 ? Eigen::Vector3d(0, 0, radius[i] + 0.01) : Eigen::Vector3d::Zero();
      os << "      <geom name=\"" << n << "_link" << i + 1 << "\" type=\"capsule\" size=\""
         << num(radius[i]) << "\" fromto=\"" << vec(start) << " " << vec(end) << "\"" << col
         << " rgba=\"0.85 0.85 0.8 1\"/>\n";
    }
    parent_to_joint =
        Eigen::Translation3d(end) * Eigen::AngleAxisd(j.alpha, Eigen::Vector3d::UnitX());
  }
  // The hand: flange * tool; palm above the fingers, two fingers sliding along tool y.
  const mujoco_gripper_config& g = a.gripper;
  const Eigen::Isometry3d hand = parent_to_joint * a.kinematics.tool;
  const double tool_len = a.kinematics.tool.translation().norm();
  const double palm_top = -tool_len, palm_bottom = -g.finger_length;
  os << "      <body name=\"" << n << "_hand\" " << pose(hand) << ">\n";
  os << "        <inertial pos=\"0 0 0\" mass=\"0.5\" diaginertia=\"0.002 0.002 0.002\"/>\n";
  if (palm_bottom > palm_top)
    os << "        <geom name=\"" << n << "_palm\" type=\"box\" size=\"" << num(g.finger_width)
       << " " << num(g.open_width / 2 + g.finger_thickness) << " "
       << num((palm_bottom - palm_top) / 2) << "\" pos=\"0 0 " << num((palm_top + palm_bottom) / 2)
       << "\"" << col << " rgba=\"0.3 0.3 0.35 1\"/>\n";
  os << "        <site name=\"" << n << "_tcp\" size=\"0.004\"/>\n";
  for (int f = 0; f < 2; ++f) {
    const double side = f == 0 ? 1.0 : -1.0;
    os << "        <body name=\"" << n << "_finger" << f << "\" pos=\"0 0 0\">\n";
    os << "          <joint name=\"" << n << "_f" << f << "\" type=\"slide\" axis=\"0 " << num(side)
       << " 0\" range=\"0 " << num(g.open_width / 2) << "\" limited=\"true\"/>\n";
    os << "          <inertial pos=\"0 0 0\" mass=\"0.05\" diaginertia=\"1e-5 1e-5 1e-5\"/>\n";
    const double zc = (palm_bottom + g.below_tcp) / 2, hz = (g.below_tcp - palm_bottom) / 2;
    os << "          <geom name=\"" << n << "_finger" << f << "\" type=\"box\" size=\""
       << num(g.finger_width / 2) << " " << num(g.finger_thickness / 2) << " " << num(hz)
       << "\" pos=\"0 " << num(side * g.finger_thickness / 2) << " " << num(zc) << "\"" << col
       << " rgba=\"0.2 0.2 0.25 1\"/>\n";
    os << "        </body>\n";
  }
  os << "      </body>\n";
  for (int i = 6; i >= 0; --i)
    os << std::string(static_cast<std::size_t>(4 + 2 * i), ' ') << "</body>\n";
  os << "  </body>\n";
}

}  // namespace detail::mj

/// The MJCF text of the world `c` (see docs/simulation.md for the layout and names):
/// bodies `rope_<k>` (k = 0 … links−1 from the start terminal; the middle one carries the
/// free joint, the others ball joints towards it), `<arm>_link1…7`, `<arm>_hand` (the TCP
/// frame), joints `<arm>_j1…7`, `<arm>_f0/f1`, welds `grasp_<arm>_<k>` (inactive).
/// The rope is straight along +x in the model; `mujoco_world::place_rope` bends it.
/// @throws invalid_input for a bad configuration (see `validate`).
[[nodiscard]] inline std::string world_mjcf(const mujoco_world_config& c) {
  using namespace detail::mj;
  validate(c);
  const mujoco_rope_config& r = c.rope;
  const int n = r.links, root = n / 2;
  const double l = r.link_length(), rad = r.radius();
  const double k_spring = r.bending_stiffness / l, b_damp = r.bending_damping / l;
  std::ostringstream os;
  os << "<mujoco model=\"kpo_world\">\n";
  os << "  <compiler angle=\"radian\" autolimits=\"true\"/>\n";
  os << "  <option timestep=\"" << num(c.timestep) << "\" solver=\"" << c.solver
     << "\" iterations=\"" << c.solver_iterations << "\" integrator=\"" << c.integrator
     << "\" cone=\"" << c.cone << "\">\n";
  os << "    <flag warmstart=\"" << (c.warmstart ? "enable" : "disable") << "\"/>\n";
  os << "  </option>\n";
  // Room for 6 contacts per link (2 with the table, the rest with other links) and 4
  // constraint rows per contact (pyramidal cone, condim 3), plus the welds and arm contacts.
  const int ncon = 6 * n + 100;
  os << "  <size nconmax=\"" << ncon << "\" njmax=\"" << 4 * ncon + 14 * 6 << "\"/>\n";
  os << "  <default>\n";
  os << "    <geom solref=\"" << num(c.contact_timeconst) << " 1\"/>\n";
  os << "  </default>\n";
  os << "  <worldbody>\n";
  os << "  <geom name=\"table\" type=\"plane\" size=\"2 2 0.01\" friction=\""
     << num(c.table_friction) << " 0.005 0.0001\" contype=\"" << table_bit << "\" conaffinity=\""
     << (table_bit | main_bit | helper_bit | rope_bit) << "\" rgba=\"0.47 0.5 0.55 1\"/>\n";
  const std::string rope_geom =
      "type=\"capsule\" size=\"" + num(rad) + "\" mass=\"" + num(r.mass / n) + "\" friction=\"" +
      num(r.friction) + " 0.005 0.0001\" contype=\"" + std::to_string(rope_bit) +
      "\" conaffinity=\"" + std::to_string(rope_bit | table_bit) + "\" rgba=\"0.8 0.27 0.18 1\"";
  const std::string ball =
      "type=\"ball\" stiffness=\"" + num(k_spring) + "\" damping=\"" + num(b_damp) +
      "\" armature=\"" + num(r.armature) + "\"";
  // Root link: centred at its body origin, along +x.
  os << "  <body name=\"rope_" << root << "\" pos=\"0 0 " << num(rad + 0.1) << "\">\n";
  os << "    <freejoint name=\"rope_root\"/>\n";
  os << "    <geom name=\"rope_" << root << "\" " << rope_geom << " fromto=\"" << num(-l / 2)
     << " 0 0 " << num(l / 2) << " 0 0\"/>\n";
  // Forward half (root+1 … n-1): each body's origin is its joint with the previous link.
  int depth = 0;
  for (int k = root + 1; k < n; ++k, ++depth) {
    const double x = k == root + 1 ? l / 2 : l;
    os << "    <body name=\"rope_" << k << "\" pos=\"" << num(x) << " 0 0\">\n";
    os << "      <joint name=\"rope_b" << k << "\" " << ball << "/>\n";
    os << "      <geom name=\"rope_" << k << "\" " << rope_geom << " fromto=\"0 0 0 " << num(l)
       << " 0 0\"/>\n";
  }
  for (int k = 0; k < depth; ++k) os << "    </body>\n";
  // Backward half (root-1 … 0): body x axis points towards the start terminal.
  depth = 0;
  for (int k = root - 1; k >= 0; --k, ++depth) {
    if (k == root - 1)
      os << "    <body name=\"rope_" << k << "\" pos=\"" << num(-l / 2)
         << " 0 0\" quat=\"0 0 0 1\">\n";
    else
      os << "    <body name=\"rope_" << k << "\" pos=\"" << num(l) << " 0 0\">\n";
    os << "      <joint name=\"rope_b" << k << "\" " << ball << "/>\n";
    os << "      <geom name=\"rope_" << k << "\" " << rope_geom << " fromto=\"0 0 0 " << num(l)
       << " 0 0\"/>\n";
  }
  for (int k = 0; k < depth; ++k) os << "    </body>\n";
  os << "  </body>\n";
  if (c.with_arms) {
    arm_mjcf(os, c.main, main_bit, helper_bit);
    arm_mjcf(os, c.helper, helper_bit, main_bit);
  }
  os << "  </worldbody>\n";
  if (c.with_arms) {
    os << "  <equality>\n";
    for (const mujoco_arm_config* a : {&c.main, &c.helper})
      for (int k = 0; k < n; ++k)
        os << "    <weld name=\"grasp_" << a->name << "_" << k << "\" body1=\"" << a->name
           << "_hand\" body2=\"rope_" << k << "\" active=\"false\" solref=\""
           << num(c.weld_timeconst) << " 1\"/>\n";
    os << "  </equality>\n";
  }
  os << "</mujoco>\n";
  return os.str();
}

}  // namespace kpo
