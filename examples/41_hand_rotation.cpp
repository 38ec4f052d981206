// 41_hand_rotation: why the choice among the PA10's solutions matters (thesis §5.4,
// docs/kinematics.md#solution-choice). One table-top Cross move — grasp, lift, a Bézier to the
// cross point with the hand along the rope, put down — executed three ways:
//   pose by pose  every command pose solved on its own (maximum margin), joints interpolated;
//   greedy        every command pose solved from the previous one (nearest), no lookahead;
//   deliberate    kpo::plan_joint_path: one branch, the hand yaw branch and the joint-7 turn
//                 chosen once for the whole path.
// It prints what kpo::check_joint_path reports and writes hand_rotation.svg: the hand's
// rotation about the table normal and joint 7 along the path (docs/img/hand_rotation.svg).
// It also writes workcell.svg, the default workcell from above with the work area's reach
// measured on a 1 cm grid (docs/img/workcell.svg, docs/manipulation.md).
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <numbers>
#include <sstream>
#include <string>
#include <vector>

#include "kpo/manipulation.hpp"
#include "kpo/robot.hpp"

namespace {

using vec7 = Eigen::Matrix<double, 7, 1>;
constexpr double pi = std::numbers::pi;
constexpr double deg = pi / 180.0;

// The robot commands of a Cross move (thesis §4.3–4.5) with the library's path and commands:
// graspRope at G with the hand along the rope, liftRope by 0.10 m, moveRope through the thesis'
// Bézier (P1 = G + dis/2·dir_G, P2 = C − dis/2·dir_C, kpo::thesis_bezier) at t = 0.1 … 0.9 with
// the hand along the tangent, the cross point, 6 cm on along θ_C, down, releaseRope. The hand
// poses are kpo::hand_poses: hand down, yaw θ mod π unwrapped, approach and retreat 5 cm.
std::vector<Eigen::Isometry3d> cross_move(const Eigen::Vector2d& g, double ang_g,
                                          const Eigen::Vector2d& c, double ang_c, double z) {
  using kpo::arm_id;
  const kpo::cubic_bezier path = kpo::thesis_bezier(g, ang_g, c, ang_c);
  kpo::via_point_options vo;
  vo.fixed = {0.1, 0.2, 0.3, 0.4, 0.5, 0.6, 0.7, 0.8, 0.9};
  vo.turn_threshold = pi;  // the fixed parameters only
  const double lift = z + 0.10;
  std::vector<kpo::robot_command> cmds{kpo::grasp_rope{arm_id::main, {{g.x(), g.y(), z}, ang_g}},
                                       kpo::lift_rope{arm_id::main, 0.10}};
  for (const kpo::via_point& v : kpo::via_points(path, vo))
    cmds.push_back(kpo::move_rope{arm_id::main, {{v.position.x(), v.position.y(), lift}, v.theta}});
  const Eigen::Vector2d dest = c + 0.06 * kpo::unit_at(ang_c);
  cmds.push_back(kpo::move_rope{arm_id::main, {{c.x(), c.y(), lift}, ang_c}});
  cmds.push_back(kpo::move_rope{arm_id::main, {{dest.x(), dest.y(), lift}, ang_c}});
  cmds.push_back(kpo::move_rope{arm_id::main, {{dest.x(), dest.y(), z}, ang_c}});
  cmds.push_back(kpo::release_rope{arm_id::main});
  for (const kpo::robot_command& x : cmds) std::printf("  %s\n", kpo::to_string(x).c_str());
  return kpo::hand_poses(cmds, arm_id::main).poses;
}

struct point {
  double s, yaw, q7;  // path progress 0..1, hand yaw about the table normal [deg], joint 7 [deg]
};

// The executed motion of a trajectory, sampled every ≤ 1° of joint motion; the hand yaw is
// accumulated from the rotation about the (downward) hand axis, so it is unwrapped.
std::vector<point> executed(const kpo::pa10& arm, const kpo::joint_trajectory& tr, double yaw0) {
  const std::size_t nw = tr.waypoints.size();
  std::vector<double> s(tr.q.size(), 0.0);
  for (std::size_t i = 0; i + 1 < nw; ++i)
    for (std::size_t k = tr.waypoints[i]; k <= tr.waypoints[i + 1]; ++k)
      s[k] = (static_cast<double>(i) +
              static_cast<double>(k - tr.waypoints[i]) /
                  static_cast<double>(tr.waypoints[i + 1] - tr.waypoints[i])) /
             static_cast<double>(nw - 1);
  std::vector<point> out{{0.0, yaw0 / deg, tr.q[0](6) / deg}};
  double yaw = yaw0;
  Eigen::Matrix3d prev = arm.forward(tr.q[0]).linear();
  for (std::size_t k = 0; k + 1 < tr.q.size(); ++k) {
    const vec7 dq = tr.q[k + 1] - tr.q[k];
    const int m = std::max(1, static_cast<int>(std::ceil(dq.cwiseAbs().maxCoeff() / deg)));
    for (int j = 1; j <= m; ++j) {
      const double f = static_cast<double>(j) / m;
      const vec7 q = tr.q[k] + f * dq;
      const Eigen::Matrix3d cur = arm.forward(q).linear();
      const Eigen::Quaterniond d(prev.transpose() * cur);
      yaw -= 2 * std::atan2(d.z(), d.w());  // about the hand's z axis, which points down
      prev = cur;
      out.push_back({s[k] + f * (s[k + 1] - s[k]), yaw / deg, q(6) / deg});
    }
  }
  return out;
}

std::string polyline(const std::vector<point>& pts, bool joint7, double x0, double y0, double w,
                     double h, double lo, double hi, const char* style) {
  std::ostringstream os;
  os << "<polyline fill=\"none\" " << style << " points=\"";
  for (const point& p : pts) {
    const double v = joint7 ? p.q7 : p.yaw;
    os << x0 + p.s * w << ',' << y0 + h * (hi - v) / (hi - lo) << ' ';
  }
  os << "\"/>\n";
  return os.str();
}

}  // namespace

int main() {
  const kpo::pa10 arm;
  const double ang_g = 150 * deg;
  const std::vector<Eigen::Isometry3d> poses =
      cross_move({0.45, -0.20}, ang_g, {0.55, 0.15}, -120 * deg, 0.02);
  const std::size_t n = poses.size();

  // deliberate
  const kpo::joint_path_result plan = kpo::plan_joint_path(arm, poses);
  if (!plan.ok()) return 1;
  // pose by pose and greedy
  kpo::joint_trajectory each, greedy;
  kpo::srs_ik_options mm;
  mm.policy = kpo::srs_policy::max_margin;
  for (std::size_t i = 0; i < n; ++i) {
    const kpo::srs_ik_result r = arm.solve(poses[i], mm);
    const kpo::srs_ik_result g = i == 0 ? r : arm.solve(poses[i], greedy.q.back());
    if (!r.ok() || !g.ok()) return 1;
    each.q.push_back(r.q);
    greedy.q.push_back(g.q);
    each.waypoints.push_back(i);
    greedy.waypoints.push_back(i);
  }

  struct run {
    const char* name;
    const kpo::joint_trajectory* tr;
    const char* style;
  };
  const run runs[] = {
      {"pose by pose", &each, "stroke=\"#e08a00\" stroke-width=\"2\""},
      {"greedy", &greedy, "stroke=\"#c8102e\" stroke-width=\"2\""},
      {"deliberate", &plan.trajectory, "stroke=\"#1f5fbf\" stroke-width=\"2.5\""},
  };
  bool deliberate_ok = false;
  std::vector<std::vector<point>> series;
  for (const run& r : runs) {
    const kpo::joint_path_report rep = kpo::check_joint_path(arm, *r.tr, poses);
    std::printf(
        "%-13s hand turned %7.1f deg (commanded %6.1f), worst segment off by %6.1f deg, "
        "%zu branch switches, largest joint step %5.1f deg\n",
        r.name, -rep.hand_rotation / deg, -rep.commanded_rotation / deg,
        rep.max_rotation_error / deg, rep.branch_switches.size(), rep.max_joint_step / deg);
    if (r.tr == &plan.trajectory)
      deliberate_ok = rep.max_rotation_error < 1e-6 && rep.branch_switches.empty() &&
                      rep.within_limits && rep.within_speeds;
    series.push_back(executed(arm, *r.tr, std::remainder(ang_g, pi)));
  }
  std::printf("deliberate: branch (%+d %+d %+d), hand %s, smallest margin %.2f, %.1f s\n",
              plan.branch.shoulder, plan.branch.elbow, plan.branch.wrist,
              plan.yaw_flipped ? "turned by 180 deg (symmetric grip)" : "as commanded",
              plan.min_margin, plan.trajectory.time.back());

  // commanded yaw at the waypoints (linear in between: the planner slerps)
  std::vector<point> cmd{{0.0, std::remainder(ang_g, pi) / deg, 0.0}};
  double yaw = std::remainder(ang_g, pi);
  for (std::size_t i = 1; i < n; ++i) {
    const Eigen::Quaterniond d(poses[i - 1].linear().transpose() * poses[i].linear());
    yaw -= 2 * std::atan2(d.z(), d.w());
    cmd.push_back({static_cast<double>(i) / static_cast<double>(n - 1), yaw / deg, 0.0});
  }

  // SVG: top panel hand yaw, bottom panel joint 7 with its limits.
  const double W = 760, x0 = 70, pw = 660, ph = 210, y1 = 50, y2 = 330;
  double ylo = 1e9, yhi = -1e9;
  for (const auto& s : series)
    for (const point& p : s) {
      ylo = std::min(ylo, p.yaw);
      yhi = std::max(yhi, p.yaw);
    }
  ylo = 90 * std::floor(ylo / 90 - 0.2);
  yhi = 90 * std::ceil(yhi / 90 + 0.2);
  std::ostringstream svg;
  svg << "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" << W
      << "\" height=\"600\" font-family=\"sans-serif\" font-size=\"12\">\n"
      << "<rect width=\"100%\" height=\"100%\" fill=\"white\"/>\n"
      << "<text x=\"" << x0
      << "\" y=\"22\" font-size=\"15\">PA10 hand along a table-top Cross "
         "move: the choice among the arm's solutions</text>\n";
  auto frame = [&](double y0, double lo, double hi, double step, const char* label) {
    svg << "<rect x=\"" << x0 << "\" y=\"" << y0 << "\" width=\"" << pw << "\" height=\"" << ph
        << "\" fill=\"none\" stroke=\"#888\"/>\n";
    for (double v = lo; v <= hi + 1e-9; v += step) {
      const double y = y0 + ph * (hi - v) / (hi - lo);
      svg << "<line x1=\"" << x0 << "\" x2=\"" << x0 + pw << "\" y1=\"" << y << "\" y2=\"" << y
          << "\" stroke=\"#eee\"/>\n<text x=\"" << x0 - 6 << "\" y=\"" << y + 4
          << "\" text-anchor=\"end\">" << v << "</text>\n";
    }
    for (int k = 0; k <= 10; ++k)
      svg << "<text x=\"" << x0 + pw * k / 10.0 << "\" y=\"" << y0 + ph + 15
          << "\" text-anchor=\"middle\">" << k / 10.0 << "</text>\n";
    svg << "<text x=\"16\" y=\"" << y0 + ph / 2 << "\" transform=\"rotate(-90 16 " << y0 + ph / 2
        << ")\" text-anchor=\"middle\">" << label << "</text>\n";
  };
  frame(y1, ylo, yhi, 90, "hand yaw about the table normal [deg]");
  svg << polyline(cmd, false, x0, y1, pw, ph, ylo, yhi,
                  "stroke=\"#555\" stroke-width=\"5\" stroke-opacity=\"0.35\"");
  for (std::size_t i = 0; i < series.size(); ++i)
    svg << polyline(series[i], false, x0, y1, pw, ph, ylo, yhi, runs[i].style);
  frame(y2, -270, 270, 90, "joint 7 [deg]");
  for (const double lim : {-255.0, 255.0}) {
    const double y = y2 + ph * (270 - lim) / 540;
    svg << "<line x1=\"" << x0 << "\" x2=\"" << x0 + pw << "\" y1=\"" << y << "\" y2=\"" << y
        << "\" stroke=\"#000\" stroke-dasharray=\"6 4\"/>\n";
  }
  for (std::size_t i = 0; i < series.size(); ++i)
    svg << polyline(series[i], true, x0, y2, pw, ph, -270, 270, runs[i].style);
  svg << "<text x=\"" << x0 + pw / 2 << "\" y=\"" << y2 + ph + 32
      << "\" text-anchor=\"middle\">path progress (hand poses: approach, grasp, lift, 9 Bezier "
         "via points, C, move on, put down, retreat)</text>\n";
  const char* names[] = {"commanded", "pose by pose (max margin)", "greedy (nearest, no lookahead)",
                         "deliberate (plan_joint_path)"};
  const char* styles[] = {"stroke=\"#555\" stroke-width=\"5\" stroke-opacity=\"0.35\"",
                          runs[0].style, runs[1].style, runs[2].style};
  for (int i = 0; i < 4; ++i) {
    const double x = x0 + 10 + 165 * i, y = 580;
    svg << "<line x1=\"" << x << "\" x2=\"" << x + 24 << "\" y1=\"" << y - 4 << "\" y2=\"" << y - 4
        << "\" " << styles[i] << "/>\n<text x=\"" << x + 30 << "\" y=\"" << y << "\">" << names[i]
        << "</text>\n";
  }
  svg << "<text x=\"" << x0 + pw - 4 << "\" y=\"" << y2 + 14
      << "\" text-anchor=\"end\">limits ±255°</text>\n</svg>\n";
  std::ofstream("hand_rotation.svg") << svg.str();
  std::printf("wrote hand_rotation.svg\n");

  const kpo::workcell cell = kpo::default_workcell();
  const kpo::work_area_reach reach = kpo::measure_work_area_reach(cell, 0.01);
  std::ofstream("workcell.svg") << kpo::workcell_svg(cell, reach);
  std::printf("work area reach hand-down (1 cm grid, table and lift height, 4 yaws): main %zu, "
              "helper %zu, both %zu of %zu cells%s%s\nwrote workcell.svg\n",
              reach.main_cells, reach.helper_cells, reach.both_cells, reach.cells(),
              reach.first_failure.empty() ? "" : "; first miss: ", reach.first_failure.c_str());
  return deliberate_ok ? 0 : 1;
}
