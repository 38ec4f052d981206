// `kpo demo [--knot NAME] [--seed S] [--out DIR] [--json]` (docs/cli.md, docs/closed-loop.md):
// the whole system in the simulated world. A bundled demonstration of the knot is planned; a
// rope is dropped in the work area of the two-arm workcell (MuJoCo), in the demonstration's
// first state, turned and placed at random (seed S); the executor ties the knot with both arms,
// seeing the rope only through the simulated top camera and replanning on a mismatch; the tied
// knot is named from the last observed frame. Writes DIR/report.html (default DIR: kpo-demo).
//
// Text output: one line per executed step and per decision, then the outcome. JSON:
// {"knot": NAME|null, "target": NAME, "tied": bool, "pdata": {"sigma", "attr"} (the observed
// final P-data), "centreline": [[x, y, z], ...] (the simulator's rope, table frame, metres),
// "steps": [...], "decisions": [...], "simulated_s": T, "report": PATH}.
// Exit 0 when the demonstrated knot was tied, 1 when not, 2 for bad input (or no MuJoCo).
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "kpo/io/json.hpp"
#include "tool.hpp"

#ifdef KPO_HAVE_MUJOCO
#include "kpo/execution.hpp"
#include "kpo/io/report_html.hpp"
#include "kpo/planning/plan_from_frames.hpp"
#include "kpo/sim/knot_demonstrations.hpp"
#include "kpo/sim/mujoco/arm.hpp"
#include "kpo/sim/mujoco/camera.hpp"
#include "kpo/sim/mujoco/rope_in_state.hpp"
#include "kpo/sim/mujoco/world.hpp"
#include "kpo/testing/closed_loop_setup.hpp"
#endif

namespace {

using kpo::tool::usage_error;

#ifdef KPO_HAVE_MUJOCO

std::string names_of(const std::vector<kpo::bundled_demonstration>& all) {
  std::string s;
  for (const auto& b : all) s += (s.empty() ? "" : ", ") + b.name;
  return s;
}

int run(kpo::tool::context& ctx) {
  const bool json = kpo::tool::take_flag(ctx.args, "--json");
  const std::string knot = kpo::tool::take_option(ctx.args, "--knot").value_or("overhand");
  const std::string seed_text = kpo::tool::take_option(ctx.args, "--seed").value_or("1");
  const std::string out_dir = kpo::tool::take_option(ctx.args, "--out").value_or("kpo-demo");
  kpo::tool::reject_unknown_options(ctx.args);
  if (!ctx.args.empty())
    throw usage_error("unexpected argument '" + ctx.args.front() +
                      "' (usage: kpo demo [--knot NAME] [--seed S] [--out DIR] [--json])");
  std::uint64_t seed = 0;
  {
    std::size_t used = 0;
    try {
      seed = std::stoull(seed_text, &used);
    } catch (const std::exception&) {
      used = 0;
    }
    if (used == 0 || used != seed_text.size() || seed_text[0] == '-')
      throw usage_error("--seed: '" + seed_text + "' is not a non-negative integer");
  }
  std::vector<kpo::bundled_demonstration> all = kpo::bundled_demonstrations();
  const auto it = std::find_if(all.begin(), all.end(), [&](const auto& b) { return b.name == knot; });
  if (it == all.end())
    throw usage_error("--knot: no bundled demonstration '" + knot + "' (known: " + names_of(all) + ")");
  const kpo::demonstration& demo = it->demo;

  // The plan: the demonstration's states read as K-data, their moves identified.
  const std::optional<kpo::plan> planned = kpo::plan_of_demonstration(demo);
  if (!planned) throw kpo::invalid_input("the bundled demonstration '" + knot + "' does not plan");
  const kpo::plan& pl = *planned;

  // The workcell with both arms resting upright (out of the camera's view), its MuJoCo world
  // with the rope in 64 links (docs/simulation.md: knots need links of about 1.5 diameters),
  // the planner with the over-crossing scaled to the 0.8 m rope (docs/closed-loop.md).
  const kpo::workcell cell = kpo::upright_workcell();
  const kpo::mujoco_world_config cfg = kpo::closed_loop_world_config(cell);
  kpo::mujoco_world world(cfg);
  world.place_rope(kpo::place_rope_layout(cfg, demo.states.front().centreline, seed));
  world.advance(1.0);
  kpo::mujoco_top_camera cam(world);
  const kpo::frame bg = cam.background(seed);
  kpo::mujoco_arm main(world, kpo::arm_id::main), helper(world, kpo::arm_id::helper);
  const kpo::workcell_planner planner = kpo::closed_loop_planner(cell);
  kpo::executor_options opt;
  opt.vision.background = bg.view();
  opt.clock = [&] { return world.time(); };
  opt.rope_length = cfg.rope.length;
  opt.rope_radius = cfg.rope.radius();
  opt.area = cfg.area;
  const kpo::run_record r = kpo::execute_plan(pl, cam, cam.camera_model(), main, helper, planner, opt);

  std::filesystem::create_directories(out_dir);
  const std::string report = (std::filesystem::path(out_dir) / "report.html").string();
  kpo::report_options ro;
  ro.title = "kpo demo: " + knot + " (" + it->knot + "), seed " + seed_text;
  kpo::write_report_html(report, r, ro);

  const kpo::run_outcome& o = r.outcome;
  if (json) {
    nlohmann::ordered_json j;
    j["knot"] = o.final_knot.empty() ? nlohmann::ordered_json(nullptr) : nlohmann::ordered_json(o.final_knot);
    j["target"] = it->knot;
    j["tied"] = o.success;
    nlohmann::json p;
    kpo::to_json(p, o.final_p);
    j["pdata"] = p;
    nlohmann::ordered_json c = nlohmann::ordered_json::array();
    for (const Eigen::Vector3d& x : world.centreline()) c.push_back({x.x(), x.y(), x.z()});
    j["centreline"] = c;
    nlohmann::ordered_json steps = nlohmann::ordered_json::array();
    for (const kpo::executed_step& s : r.steps)
      steps.push_back({{"plan_step", s.plan_step}, {"attempt", s.attempt}, {"replanned", s.replanned},
                       {"move", s.move}, {"status", kpo::to_string(s.status)}, {"failure", s.failure}});
    j["steps"] = steps;
    nlohmann::ordered_json ds = nlohmann::ordered_json::array();
    for (const kpo::run_decision& d : r.decisions) ds.push_back({{"plan_step", d.plan_step}, {"text", d.text}});
    j["decisions"] = ds;
    j["message"] = o.message;
    j["simulated_s"] = world.time();
    j["report"] = report;
    ctx.out << j.dump(2) << '\n';
  } else {
    for (const kpo::executed_step& s : r.steps)
      ctx.out << "step " << s.plan_step << (s.replanned ? " (replanned)" : "")
              << (s.attempt ? " retry " + std::to_string(s.attempt) : std::string()) << ": " << s.move
              << ": " << kpo::to_string(s.status) << (s.failure.empty() ? "" : " (" + s.failure + ")")
              << '\n';
    for (const kpo::run_decision& d : r.decisions)
      ctx.out << "decision (step " << d.plan_step << "): " << d.text << '\n';
    ctx.out << (o.success ? "tied " : "not tied: ") << (o.success ? it->knot : o.message)
            << "; final knot from the camera: " << (o.final_knot.empty() ? "unknown" : o.final_knot)
            << "; simulated " << world.time() << " s\nreport: " << report << '\n';
  }
  return o.success ? kpo::tool::success : kpo::tool::answer_no;
}

#else

int run(kpo::tool::context&) {
  throw usage_error("kpo demo needs the simulated world: MuJoCo (libmujoco-dev) was not found "
                    "when kpo was built (docs/simulation.md)");
}

#endif

const kpo::tool::registrar reg{
    "demo", "[--knot NAME] [--seed S] [--out DIR] [--json]  tie a bundled knot in the simulated world",
    &run};

}  // namespace
