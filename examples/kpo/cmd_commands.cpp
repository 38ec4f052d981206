// `kpo commands --plan PLAN.json --step I --present rgb.png:height.png --camera F [--start X,Y]
// [--svg FILE] [--json]`: the robot-level parameters and robot commands of plan step I (1-based)
// on the present frame, in the default workcell (docs/manipulation.md, docs/cli.md).
//
// The present frame is read by the vision pipeline; its K-data is traced from the end that makes
// its P-data the plan's state before the step (either end is tried). Heights come from the
// frame's height image. Every commanded point is checked for reach by its arm, and both arms'
// joint trajectories are planned from their rest joints and checked (limits, speeds, clearance).
//
// Text: the parameters (G, C, D with θ in degrees, the via points), one command per line, and
// the trajectories' summary. JSON: {"parameters": {"grasp": P, "cross": P, "destination": P,
// "via": [P...]}, "commands": [C...]} (kpo/io/commands_json.hpp). --svg: G, C, D, the Bézier path
// and the via points over the frame. Exit 1 with the reason when a point is out of reach or a
// trajectory cannot be planned; 2 for bad input (a step out of range, a step that is not a
// Cross move, a degenerate path, a present rope in another state).
#include <cmath>
#include <cstdio>
#include <fstream>
#include <numbers>
#include <optional>
#include <utility>
#include <sstream>
#include <string>

#include "kpo/io/commands_json.hpp"
#include "kpo/io/json.hpp"
#include "kpo/io/plan_json.hpp"
#include "kpo/io/png.hpp"
#include "kpo/manipulation.hpp"
#include "kpo/vision/pipeline.hpp"
#include "tool.hpp"

namespace {

using kpo::tool::usage_error;

constexpr const char* usage_text =
    "usage: kpo commands --plan PLAN.json --step I --present rgb.png:height.png --camera F "
    "[--start X,Y] [--svg FILE] [--json]";

std::string base64(const std::vector<std::uint8_t>& b) {
  static const char* t = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string out;
  out.reserve((b.size() + 2) / 3 * 4);
  for (std::size_t i = 0; i < b.size(); i += 3) {
    const unsigned v = static_cast<unsigned>(b[i]) << 16 |
                       (i + 1 < b.size() ? static_cast<unsigned>(b[i + 1]) << 8 : 0u) |
                       (i + 2 < b.size() ? static_cast<unsigned>(b[i + 2]) : 0u);
    out += t[v >> 18 & 63];
    out += t[v >> 12 & 63];
    out += i + 1 < b.size() ? t[v >> 6 & 63] : '=';
    out += i + 2 < b.size() ? t[v & 63] : '=';
  }
  return out;
}

// The SVG: the frame (down-sampled to at most 800 px wide) with the rope's K-data points, the
// Bézier path, the via points, G, C, D and their directions.
std::string commands_svg(const kpo::frame& f, const kpo::camera& cam, const kpo::robot_parameters& r,
                         const std::vector<kpo::robot_command>& cmds) {
  const int step = std::max(1, (f.rgb.width() + 799) / 800);
  const double sd = step;
  const int w = f.rgb.width() / step, h = f.rgb.height() / step;
  kpo::image_u8 small(w, h, 3);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x)
      for (int c = 0; c < 3; ++c) small(x, y, c) = f.rgb(x * step, y * step, c);
  const auto P = [&](const Eigen::Vector2d& xy) {
    const Eigen::Vector2d p = cam.to_pixel(xy) / sd;
    char b[64];
    std::snprintf(b, sizeof b, "%.1f,%.1f", p.x(), p.y());
    return std::string(b);
  };
  std::ostringstream s;
  s << "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" << w << "\" height=\"" << h + 40
    << "\" font-family=\"sans-serif\" font-size=\"13\">\n<image width=\"" << w << "\" height=\"" << h
    << "\" href=\"data:image/png;base64," << base64(kpo::encode_png(small.view())) << "\"/>\n";
  s << "<polyline fill=\"none\" stroke=\"#ffd400\" stroke-width=\"3\" points=\"";
  for (const Eigen::Vector2d& q : r.path.sample(64)) s << P(q) << ' ';
  s << "\"/>\n<polyline fill=\"none\" stroke=\"#ffd400\" stroke-width=\"3\" stroke-dasharray=\"6 4\" points=\""
    << P(r.cross.position.head<2>()) << ' ' << P(r.destination.position.head<2>()) << "\"/>\n";
  const double arrow = 0.03;
  const auto mark = [&](const kpo::rope_point& p, const char* label, const char* colour, double rad) {
    const Eigen::Vector2d a = p.position.head<2>();
    const Eigen::Vector2d b = a + arrow * kpo::unit_at(p.theta);
    const Eigen::Vector2d c = cam.to_pixel(a) / sd;
    const Eigen::Vector2d e = cam.to_pixel(b) / sd;
    s << "<line stroke=\"" << colour << "\" stroke-width=\"2\" x1=\"" << c.x() << "\" y1=\"" << c.y()
      << "\" x2=\"" << e.x() << "\" y2=\"" << e.y()
      << "\"/>\n<circle cx=\"" << c.x() << "\" cy=\"" << c.y() << "\" r=\"" << rad << "\" fill=\""
      << colour << "\" stroke=\"black\"/>\n";
    if (*label)
      s << "<text x=\"" << c.x() + 8 << "\" y=\"" << c.y() - 8 << "\" fill=\"white\" stroke=\"black\" "
        << "stroke-width=\"0.6\" font-weight=\"bold\" font-size=\"16\">" << label << "</text>\n";
  };
  for (const kpo::rope_point& v : r.via) mark(v, "", "#ffd400", 3.5);
  mark(r.grasp, "G", "#2ca02c", 6);
  mark(r.cross, "C", "#d62728", 6);
  mark(r.destination, "D", "#1f77b4", 6);
  for (const kpo::robot_command& c : cmds)
    if (const auto* g = std::get_if<kpo::grasp_rope>(&c); g && g->arm == kpo::arm_id::helper)
      mark(g->at, "H", "#9467bd", 6);
  s << "<text x=\"6\" y=\"" << h + 26 << "\">G grasp, C cross, D destination, H helper grasp; "
    << "yellow: Bezier path with " << r.via.size() << " via points, then C to D</text>\n</svg>\n";
  return s.str();
}

std::string point_text(const kpo::rope_point& p) {
  char b[128];
  std::snprintf(b, sizeof b, "(%.4f, %.4f, %.4f) m, theta %.1f deg", p.position.x(), p.position.y(),
                p.position.z(), p.theta * 180 / std::numbers::pi);
  return b;
}

int run(kpo::tool::context& ctx) {
  const bool json = kpo::tool::take_flag(ctx.args, "--json");
  const auto plan_path = kpo::tool::take_option(ctx.args, "--plan");
  const auto step_arg = kpo::tool::take_option(ctx.args, "--step");
  const auto present_arg = kpo::tool::take_option(ctx.args, "--present");
  const auto cam_path = kpo::tool::take_option(ctx.args, "--camera");
  const auto start = kpo::tool::take_option(ctx.args, "--start");
  const auto svg = kpo::tool::take_option(ctx.args, "--svg");
  kpo::tool::reject_unknown_options(ctx.args);
  if (!ctx.args.empty()) throw usage_error("unexpected argument '" + ctx.args.front() + "'; " + usage_text);
  const std::pair<const std::optional<std::string>*, const char*> required[] = {
      {&plan_path, "--plan"}, {&step_arg, "--step"}, {&present_arg, "--present"}, {&cam_path, "--camera"}};
  for (const auto& [v, name] : required)
    if (!*v) throw usage_error(std::string(name) + " is required; " + usage_text);
  const double step_d = kpo::tool::parse_double(*step_arg, "--step");
  if (step_d != std::floor(step_d) || std::abs(step_d) > 1e6)
    throw usage_error("--step: '" + *step_arg + "' is not a whole number");
  const int step = static_cast<int>(step_d);
  const std::size_t colon = present_arg->rfind(':');
  if (colon == std::string::npos || colon == 0 || colon + 1 == present_arg->size())
    throw usage_error("--present: '" + *present_arg + "' is not rgb.png:height.png");

  const kpo::plan pl = kpo::plan_from_json(kpo::read_json_file(*plan_path));
  const kpo::cross_parameters& cross = kpo::cross_of_step(pl, step);
  const kpo::camera cam = kpo::read_camera(*cam_path);
  const kpo::frame f = kpo::read_frame(present_arg->substr(0, colon), present_arg->substr(colon + 1));
  kpo::pipeline_options po;
  if (start) po.start = kpo::tool::parse_start_point(*start);
  const kpo::pipeline_stages st = kpo::extract_kdata_stages(f.view(), cam, po);
  kpo::kdata present = st.result;
  const kpo::pdata& want = pl.states[static_cast<std::size_t>(step - 1)].p;
  if (kpo::kdata_to_pdata(present) != want) {
    present = kpo::reversed(present);
    if (kpo::kdata_to_pdata(present) != want) {
      std::ostringstream os;
      os << "the present rope (" << kpo::passage_count(present) / 2
         << " crossing(s)) is not in the plan's state before step " << step << " ("
         << want.crossings() << " crossing(s)), traced from either end";
      throw kpo::invalid_command(os.str());
    }
  }
  const double radius = 0.5 * st.rope_width * cam.meters_per_pixel();
  const kpo::frame_heights heights{f.view(), cam, radius, radius};
  const kpo::workcell cell = kpo::default_workcell();
  const kpo::step_plan sp =
      kpo::plan_step_motion(pl, step, present, heights, cell, cell.main.home, cell.helper.home);
  (void)cross;
  if (svg) {
    std::ofstream out(*svg);
    if (!(out << commands_svg(f, cam, sp.parameters, sp.commands)))
      throw usage_error("--svg: cannot write '" + *svg + "'");
  }
  const bool clear = sp.ok() && sp.motion.clearance.ok();
  std::string why = sp.ok() ? std::string() : sp.failure();
  if (sp.ok() && !clear)
    why = "the arms come within " + std::to_string(std::min(sp.motion.clearance.min_link, sp.motion.clearance.min_hand)) +
          " m of each other (" + sp.motion.clearance.where + ")";
  if (json) {
    nlohmann::ordered_json j;
    j["parameters"] = kpo::parameters_to_json(sp.parameters);
    j["commands"] = kpo::commands_to_json(sp.commands);
    if (!why.empty()) j["failure"] = why;
    ctx.out << j.dump() << '\n';
  } else {
    const kpo::robot_parameters& r = sp.parameters;
    ctx.out << "step " << step << ": " << kpo::to_string(r.cross_move) << '\n'
            << "rope length " << r.rope_length << " m, grasp " << r.grasp_arc * 1000
            << " mm from the tip, destination " << r.destination_distance * 1000 << " mm past C\n"
            << "grasp G:       " << point_text(r.grasp) << '\n'
            << "cross C:       " << point_text(r.cross) << '\n'
            << "destination D: " << point_text(r.destination) << '\n';
    for (std::size_t i = 0; i < r.via.size(); ++i)
      ctx.out << "via " << i + 1 << " (t=" << r.via_t[i] << "): " << point_text(r.via[i]) << '\n';
    for (std::size_t i = 0; i < sp.commands.size(); ++i)
      ctx.out << i + 1 << ". " << kpo::to_string(sp.commands[i]) << '\n';
    if (sp.ok()) {
      for (std::size_t a = 0; a < 2; ++a) {
        if (sp.motion.hands[a].poses.empty()) continue;
        const kpo::arm_id arm = a == 0 ? kpo::arm_id::main : kpo::arm_id::helper;
        const kpo::joint_trajectory& t = sp.motion.paths[a].trajectory;
        const kpo::trajectory_check c = kpo::check_trajectory(cell.arm(arm).model, t, sp.motion.hands[a].poses);
        char b[200];
        std::snprintf(b, sizeof b,
                      "%s arm: %zu samples, %.2f s, within limits %s, speeds %s, pose error %.2g m\n",
                      kpo::to_string(arm).c_str(), t.q.size(), t.time.back(),
                      c.within_limits ? "yes" : "no", c.within_speeds ? "yes" : "no",
                      c.max_position_error);
        ctx.out << b;
      }
      char b[120];
      std::snprintf(b, sizeof b, "clearance: links %.3f m, hands %.3f m\n",
                    std::min(sp.motion.clearance.min_link, 9.999), std::min(sp.motion.clearance.min_hand, 9.999));
      ctx.out << b;
    }
    if (!why.empty()) ctx.out << "not executable: " << why << '\n';
  }
  return why.empty() ? kpo::tool::success : kpo::tool::answer_no;
}

const kpo::tool::registrar reg{
    "commands",
    "--plan PLAN.json --step I --present rgb.png:height.png --camera F [--start X,Y] [--svg FILE] "
    "[--json]  robot commands of a plan step on the present frame",
    &run};

}  // namespace
