/// @file
/// How much of a workcell's work area its arms reach hand-down, measured on a grid, and a top
/// view of the workcell as SVG (bases, reach annuli, work area, the grid cells out of reach).
#pragma once

#include <Eigen/Core>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <iomanip>
#include <sstream>
#include <string>
#include <vector>

#include "kpo/core/error.hpp"
#include "kpo/manipulation/workcell.hpp"

namespace kpo {

/// The work area's reach on a grid: a cell counts as reached by an arm when the arm reaches its
/// centre hand-down at every height of `heights` and every hand yaw of `yaws` (θ and θ + π
/// alike).
struct work_area_reach {
  double cell = 0.01;
  int nx = 0, ny = 0;
  std::vector<unsigned char> main_ok, helper_ok;  ///< row-major, x fastest
  std::size_t main_cells = 0, helper_cells = 0, both_cells = 0;
  std::string first_failure;  ///< the first grid point an arm misses, named
  [[nodiscard]] std::size_t cells() const noexcept { return static_cast<std::size_t>(nx) * static_cast<std::size_t>(ny); }
};

/// Measures `work_area_reach` over `cell.area` with grid spacing `step` [m].
/// @throws invalid_input for a non-positive step.
template <class = void>
[[nodiscard]] inline work_area_reach measure_work_area_reach(
    const workcell& cell, double step = 0.01, std::vector<double> heights = {0.004, 0.11},
    std::vector<double> yaws = {0, std::numbers::pi / 4, std::numbers::pi / 2,
                                3 * std::numbers::pi / 4}) {
  if (!(step > 0)) detail::raise<invalid_input>("work area reach: grid step must be positive");
  const work_area& a = cell.area;
  work_area_reach r;
  r.cell = step;
  r.nx = std::max(1, static_cast<int>(std::lround((a.x_max - a.x_min) / step)));
  r.ny = std::max(1, static_cast<int>(std::lround((a.y_max - a.y_min) / step)));
  r.main_ok.assign(r.cells(), 0);
  r.helper_ok.assign(r.cells(), 0);
  for (int j = 0; j < r.ny; ++j)
    for (int i = 0; i < r.nx; ++i) {
      const double x = a.x_min + (i + 0.5) * (a.x_max - a.x_min) / r.nx;
      const double y = a.y_min + (j + 0.5) * (a.y_max - a.y_min) / r.ny;
      std::vector<named_point> pts;
      for (const double z : heights)
        for (const double t : yaws) {
          char name[96];
          std::snprintf(name, sizeof name, "work-area point (yaw %.0f deg)", t * 180 / std::numbers::pi);
          pts.push_back({name, {x, y, z}, t});
        }
      const std::size_t k = static_cast<std::size_t>(j) * static_cast<std::size_t>(r.nx) + static_cast<std::size_t>(i);
      const reach_report m = check_reach(cell, arm_id::main, pts);
      const reach_report h = check_reach(cell, arm_id::helper, pts);
      r.main_ok[k] = m.ok();
      r.helper_ok[k] = h.ok();
      r.main_cells += m.ok();
      r.helper_cells += h.ok();
      r.both_cells += m.ok() && h.ok();
      if (r.first_failure.empty() && !(m.ok() && h.ok())) r.first_failure = m.ok() ? h.message : m.message;
    }
  return r;
}

/// A top view of `cell` (table frame, x right, y up) as SVG: the arms' bases with their facing,
/// each arm's reach annulus for a hand-down pose on the table (wrist centre within
/// upper arm + forearm of the shoulder, outside the elbow's tightest fold), the work area, and
/// the grid cells of `reach` that the main (red) or helper (blue) arm misses.
template <class = void>
[[nodiscard]] inline std::string workcell_svg(const workcell& cell, const work_area_reach& reach) {
  const double px = 400;  // pixels per metre
  const double x0 = -0.55, y0 = 0.75, w = 2.3, h = 1.5;
  const auto X = [&](double x) { return (x - x0) * px; };
  const auto Y = [&](double y) { return (y0 - y) * px; };
  std::ostringstream s;
  s.setf(std::ios::fixed);
  s.precision(1);
  s << "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" << w * px << "\" height=\"" << h * px + 60
    << "\" font-family=\"sans-serif\" font-size=\"13\">\n<rect width=\"100%\" height=\"100%\" fill=\"white\"/>\n";
  const pa10_parameters& pp = cell.main.model.parameters();
  const double reach_len = pp.upper_arm + pp.forearm;
  const double fold =  // tightest elbow fold allowed by joint 4's limit
      std::sqrt(pp.upper_arm * pp.upper_arm + pp.forearm * pp.forearm -
                2 * pp.upper_arm * pp.forearm * std::cos(std::numbers::pi - pp.upper[3]));
  const double tool = cell.main.tool.translation().z() + pp.wrist;
  const double dz = cell.rope_radius + tool - pp.shoulder_height;
  const double r_out = std::sqrt(std::max(0.0, reach_len * reach_len - dz * dz));
  const double r_in = std::sqrt(std::max(0.0, fold * fold - dz * dz));
  const auto arm = [&](const workcell_arm<pa10>& a, const char* colour, const char* name) {
    const Eigen::Vector3d b = a.base.translation();
    const Eigen::Vector3d f = a.base.linear().col(0);
    s << "<circle cx=\"" << X(b.x()) << "\" cy=\"" << Y(b.y()) << "\" r=\"" << r_out * px
      << "\" fill=\"" << colour << "\" fill-opacity=\"0.06\" stroke=\"" << colour
      << "\" stroke-dasharray=\"6 4\"/>\n<circle cx=\"" << X(b.x()) << "\" cy=\"" << Y(b.y())
      << "\" r=\"" << r_in * px << "\" fill=\"white\" stroke=\"" << colour
      << "\" stroke-dasharray=\"2 3\"/>\n<circle cx=\"" << X(b.x()) << "\" cy=\"" << Y(b.y())
      << "\" r=\"" << 0.08 * px << "\" fill=\"" << colour << "\"/>\n<line x1=\"" << X(b.x())
      << "\" y1=\"" << Y(b.y()) << "\" x2=\"" << X(b.x() + 0.2 * f.x()) << "\" y2=\""
      << Y(b.y() + 0.2 * f.y()) << "\" stroke=\"black\" stroke-width=\"3\"/>\n<text x=\""
      << X(b.x()) << "\" y=\"" << Y(b.y()) + 50 << "\" text-anchor=\"middle\">" << name
      << " (" << b.x() << ", " << b.y() << ")</text>\n";
  };
  s.precision(2);
  arm(cell.main, "#c8102e", "main PA10-7C");
  arm(cell.helper, "#1f5fbf", "helper PA10-7C");
  s.precision(1);
  const work_area& a = cell.area;
  for (int j = 0; j < reach.ny; ++j)
    for (int i = 0; i < reach.nx; ++i) {
      const std::size_t k = static_cast<std::size_t>(j) * static_cast<std::size_t>(reach.nx) + static_cast<std::size_t>(i);
      if (reach.main_ok[k] && reach.helper_ok[k]) continue;
      const double cw = (a.x_max - a.x_min) / reach.nx, ch = (a.y_max - a.y_min) / reach.ny;
      const char* c = !reach.main_ok[k] && !reach.helper_ok[k] ? "#7a1f8f"
                      : !reach.main_ok[k]                      ? "#c8102e"
                                                               : "#1f5fbf";
      s << "<rect x=\"" << X(a.x_min + i * cw) << "\" y=\"" << Y(a.y_min + (j + 1) * ch)
        << "\" width=\"" << cw * px << "\" height=\"" << ch * px << "\" fill=\"" << c
        << "\" fill-opacity=\"0.6\"/>\n";
    }
  s << "<rect x=\"" << X(a.x_min) << "\" y=\"" << Y(a.y_max) << "\" width=\""
    << (a.x_max - a.x_min) * px << "\" height=\"" << (a.y_max - a.y_min) * px
    << "\" fill=\"none\" stroke=\"black\" stroke-width=\"2\"/>\n<text x=\"" << X(a.x_min)
    << "\" y=\"" << Y(a.y_max) - 6 << "\">work area x in [" << std::setprecision(2) << a.x_min
    << ", " << a.x_max << "], y in [" << a.y_min << ", " << a.y_max << "] m</text>\n"
    << std::setprecision(1);
  // axes
  s << "<line x1=\"" << X(0) << "\" y1=\"" << Y(-0.7) << "\" x2=\"" << X(0.1) << "\" y2=\"" << Y(-0.7)
    << "\" stroke=\"black\"/><text x=\"" << X(0.11) << "\" y=\"" << Y(-0.7) + 4 << "\">x</text>\n<line x1=\""
    << X(0) << "\" y1=\"" << Y(-0.7) << "\" x2=\"" << X(0) << "\" y2=\"" << Y(-0.6)
    << "\" stroke=\"black\"/><text x=\"" << X(0) - 4 << "\" y=\"" << Y(-0.59) << "\">y</text>\n";
  char buf[400];
  std::snprintf(buf, sizeof buf,
                "hand-down reach at table height: dashed = wrist within %.2f m of the shoulder, "
                "dotted = elbow fold; cells: grid %.0f mm, heights table and lift, 4 yaws. "
                "Missed by main (red) %zu, helper (blue) %zu, of %zu cells.",
                reach_len, reach.cell * 1000, reach.cells() - reach.main_cells,
                reach.cells() - reach.helper_cells, reach.cells());
  s << "<text x=\"10\" y=\"" << h * px + 35 << "\" font-size=\"12\">" << buf << "</text>\n</svg>\n";
  return s.str();
}

}  // namespace kpo
