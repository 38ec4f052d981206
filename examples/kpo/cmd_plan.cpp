// `kpo plan --camera F [--start X,Y] FRAME... [--svg FILE] [--json]` (docs/cli.md,
// docs/planning.md): a demonstration — frames FRAME = rgb.png:height.png in order — to a knot-tying
// plan: the states' P-data, the movement primitive(s) of every step, the Cross moves' object-level
// parameters and the final over-closure knot (docs/planning.md).
//
// Text output: one line per state and per step, then the knot. JSON: the plan file of
// kpo/io/plan_json.hpp, {"states": [pdata...], "steps": [{"moves": [...], "cross": {...}}],
// "knot": ..., "frames": [...], "kdata": [...]}, which `kpo::read_plan` reads back.
// --svg FILE: the demonstration as a strip of states with the moves and parameters.
// Exit 1 when a step is not explained by a single primitive: the plan up to it is printed, then
// the step with both states (JSON: an "unexplained" object).
#include <fstream>
#include <optional>
#include <string>
#include <vector>

#include "kpo/io/json.hpp"
#include "kpo/io/plan_json.hpp"
#include "kpo/io/plan_svg.hpp"
#include "kpo/io/png.hpp"
#include "kpo/planning/plan_from_frames.hpp"
#include "tool.hpp"

namespace {

using kpo::tool::usage_error;

constexpr const char* usage_text =
    "usage: kpo plan --camera F [--start X,Y] FRAME... [--svg FILE] [--json]  "
    "(FRAME = rgb.png:height.png)";

// Reads FRAME = rgb.png:height.png (split at the last ':').
kpo::frame read_frame_arg(const std::string& arg, std::size_t index) {
  const std::size_t colon = arg.rfind(':');
  if (colon == std::string::npos || colon == 0 || colon + 1 == arg.size())
    throw usage_error("frame " + std::to_string(index) + ": '" + arg +
                      "' is not rgb.png:height.png");
  try {
    return kpo::read_frame(arg.substr(0, colon), arg.substr(colon + 1));
  } catch (const kpo::invalid_input& e) {
    throw kpo::invalid_image("frame " + std::to_string(index) + ": " + e.what());
  }
}

std::string moves_text(const std::vector<kpo::identified_move>& moves) {
  std::string out;
  for (std::size_t i = 0; i < moves.size(); ++i) {
    if (i == 1) out += "  (also ";
    if (i > 1) out += ", ";
    out += to_string(moves[i]);
  }
  if (moves.size() > 1) out += ")";
  return out;
}

void write_text(std::ostream& out, const kpo::planning_result& r) {
  const kpo::plan& p = r.plan;
  for (std::size_t i = 0; i < p.states.size(); ++i) {
    const kpo::pdata& s = p.states[i].p;
    out << "state " << i + 1 << " (frame " << p.states[i].frame << "): " << s.crossings()
        << " crossing(s)";
    if (!s.empty()) {
      out << ", sigma";
      for (int q : s.sigma_row()) out << ' ' << q;
      out << ", attr";
      for (auto a : s.attr_row()) out << ' ' << static_cast<int>(a);
    }
    out << '\n';
    if (i < p.steps.size()) {
      const kpo::plan_step& st = p.steps[i];
      out << "step " << i + 1 << ": " << moves_text(st.moves) << '\n';
      if (st.cross) out << "  cross: " << to_string(*st.cross) << '\n';
    }
  }
  if (r.unexplained) {
    const kpo::unexplained_step& u = *r.unexplained;
    out << "step " << u.step + 1 << ": unexplained (frames " << u.frame_before << " -> "
        << u.frame_after << ": no single movement primitive leads from the one state to the "
        << "other)\n  before:\n"
        << u.before << "  after:\n"
        << u.after;
  } else if (p.knot) {
    out << "knot: " << p.knot->name.value_or("unknown");
    if (p.knot->name && p.knot->mirror) out << (*p.knot->mirror ? " (mirror image)" : "");
    out << " (over-closure: jones " << p.knot->jones.to_string() << ")\n";
  }
}

int run(kpo::tool::context& ctx) {
  const bool json = kpo::tool::take_flag(ctx.args, "--json");
  const auto cam_path = kpo::tool::take_option(ctx.args, "--camera");
  const auto start = kpo::tool::take_option(ctx.args, "--start");
  const auto svg = kpo::tool::take_option(ctx.args, "--svg");
  kpo::tool::reject_unknown_options(ctx.args);
  if (!cam_path) throw usage_error(std::string("--camera is required; ") + usage_text);
  if (ctx.args.empty()) throw usage_error(std::string("no FRAME given; ") + usage_text);
  const kpo::camera cam = kpo::read_camera(*cam_path);
  kpo::planning_options options;
  if (start) options.vision.start = kpo::tool::parse_start_point(*start);
  std::vector<kpo::frame> frames;
  for (std::size_t i = 0; i < ctx.args.size(); ++i)
    frames.push_back(read_frame_arg(ctx.args[i], i));
  std::vector<kpo::frame_view> views;
  for (const auto& f : frames) views.push_back(f.view());
  const kpo::planning_result r = kpo::plan_from_frames(views, cam, options);
  if (svg) {
    std::ofstream f(*svg);
    if (!(f << kpo::plan_svg(r))) throw usage_error("--svg: cannot write '" + *svg + "'");
  }
  if (json) {
    nlohmann::ordered_json j = kpo::plan_to_json(r.plan);
    if (r.unexplained) {
      const kpo::unexplained_step& u = *r.unexplained;
      nlohmann::ordered_json uj;
      uj["step"] = u.step + 1;
      uj["frames"] = {u.frame_before, u.frame_after};
      uj["before"] = kpo::detail::pdata_to_ordered(u.before);
      uj["after"] = kpo::detail::pdata_to_ordered(u.after);
      j["unexplained"] = uj;
    }
    ctx.out << j.dump() << '\n';
  } else {
    write_text(ctx.out, r);
  }
  return r.ok() ? kpo::tool::success : kpo::tool::answer_no;
}

const kpo::tool::registrar reg{
    "plan", "--camera F [--start X,Y] FRAME... [--svg FILE] [--json]  a demonstration to a plan",
    &run};

}  // namespace
