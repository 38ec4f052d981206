// The executor without a simulator (docs/execution.md): a scripted camera (rendered states of a
// workcell-scale overhand demonstration, in the order a test chooses) and recording backends;
// the visitor's order, the record, replanning decisions on hand-made mismatches, refusals and
// named errors.
#include <catch2/catch.hpp>

#include <deque>
#include <numeric>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include "execution/workcell_demo.hpp"
#include "kpo/execution.hpp"
#include "kpo/robot/recording_backend.hpp"
#include "kpo/testing/closed_loop_setup.hpp"
#include "kpo/sim/rope_renderer.hpp"

using namespace kpo;
using namespace kpo::test_exec;

namespace {

// The bundled overhand and its plan, built once.
struct demo_fixture {
  demonstration demo;
  plan pl;
};
const demo_fixture& fixture() {
  static const demo_fixture f = [] {
    demonstration d = overhand_demonstration();
    std::optional<plan> p = plan_of_demonstration(d);
    REQUIRE(p);
    return demo_fixture{std::move(d), std::move(*p)};
  }();
  return f;
}

// An ImageSource that renders the centrelines it is given, one a frame, in order.
struct scripted_source {
  using frame_type = kpo::frame;
  rope_renderer renderer;
  std::deque<std::vector<Eigen::Vector3d>> script;
  std::uint64_t seed = 1;
  std::optional<frame_type> next() {
    if (script.empty()) return std::nullopt;
    rope_centreline c;
    c.points = script.front();
    c.radius = 0.004;
    script.pop_front();
    return renderer.render(c, seed++).image;
  }
};
static_assert(ImageSource<scripted_source>);

scripted_source source_of(const std::vector<std::size_t>& states) {
  const demonstration_options o = bundled_demonstration_options();
  render_config rc;
  rc.width = o.width;
  rc.height = o.height;
  scripted_source s{rope_renderer(o.cam, rc), {}, 1};
  for (std::size_t i : states) s.script.push_back(fixture().demo.states[i].centreline);
  return s;
}

// A camera that shows every plan state in order: a world that does what the plan says.
scripted_source faithful_source() {
  std::vector<std::size_t> order(fixture().pl.states.size());
  std::iota(order.begin(), order.end(), std::size_t{0});
  return source_of(order);
}

// Logs the stages in the order the executor calls them.
struct order_visitor : executor_visitor {
  std::vector<std::string>* log;
  explicit order_visitor(std::vector<std::string>& l) : log(&l) {}
  void on_frame(const frame_view&) { log->push_back("frame"); }
  void on_observed(const observed_frame&) { log->push_back("observed"); }
  void on_parameters(const robot_parameters&) { log->push_back("parameters"); }
  void on_commands(const std::vector<robot_command>&) { log->push_back("commands"); }
  void on_motion(const step_motion&) { log->push_back("motion"); }
  void on_executed(const execution_result&) { log->push_back("executed"); }
  void on_step(const executed_step&) { log->push_back("step"); }
  void on_decision(const run_decision&) { log->push_back("decision"); }
  void on_finished(const run_record&) { log->push_back("finished"); }
};

struct rig {
  workcell cell = upright_workcell();
  std::ostringstream log;
  recording_backend main{log, "main", cell.main.home};
  recording_backend helper{log, "helper", cell.helper.home};
  // The scripted world has no arms that could collide, and these cases test the loop, not the
  // arms' clearance: manipulation's refusal of under-crossings whose forearms come too close
  // (docs/manipulation.md) is switched off here. The MuJoCo tests, and the case below with the
  // default planner, keep it.
  workcell_planner planner{cell, no_clearance(), {}};
  executor_options opt;

  static step_options no_clearance() {
    step_options o;
    o.motion.min_clearance = -1.0;
    return o;
  }
};

}  // namespace

TEST_CASE("executor: with the default planner every step of the overhand runs, the under-crossing with both arms clear", "[execution]") {
  // The bundled overhand's second step goes under the crossed segment: the helper lifts the
  // strand and carries it aside while the main arm drags the terminal through
  // (docs/manipulation.md). With the default margin between the arms it is executable.
  const plan& pl = fixture().pl;
  scripted_source src = faithful_source();
  rig r;
  const workcell_planner strict{r.cell, {}, {}};
  const run_record rec = execute_plan(pl, src, workcell_view_camera(), r.main, r.helper, strict, r.opt);
  INFO(rec.outcome.message);
  for (const auto& s : rec.steps) INFO(s.move + ": " + s.failure);
  REQUIRE(rec.outcome.success);
  CHECK(rec.outcome.final_knot == "3_1");
  bool under = false;
  for (const executed_step& s : rec.steps)
    if (s.move.find("under") != std::string::npos) under = s.status == step_outcome::matched;
  CHECK(under);
  CHECK(r.log.str().find("\"helper\"") != std::string::npos);  // the helper arm moved
}

TEST_CASE("executor: an under-crossing whose arms would come too close is refused and never executed", "[execution]") {
  // A margin the under-crossing's two arms cannot keep (10 cm between their capsules): the planner
  // refuses the under-crossing, the executor records it with the clearance named, and the
  // helper arm is never sent a motion.
  const plan& pl = fixture().pl;
  scripted_source src = faithful_source();
  rig r;
  step_options far;
  far.motion.min_clearance = 0.10;
  const workcell_planner strict{r.cell, far, {}};
  const run_record rec = execute_plan(pl, src, workcell_view_camera(), r.main, r.helper, strict, r.opt);
  INFO(rec.outcome.message);
  CHECK_FALSE(rec.outcome.success);
  bool refused_under = false;
  for (const executed_step& s : rec.steps) {
    if (s.status != step_outcome::not_executable) continue;
    if (s.move.find("under") == std::string::npos) continue;
    refused_under = true;
    CHECK(s.failure.find("arms come within") != std::string::npos);
  }
  CHECK(refused_under);
  CHECK(r.log.str().find("\"helper\"") == std::string::npos);  // the helper was never moved
}

TEST_CASE("executor: a world that does what the plan says gives a matched run and a full record", "[execution]") {
  const plan& pl = fixture().pl;
  REQUIRE(pl.steps.size() == 3);
  scripted_source src = faithful_source();
  rig r;
  std::vector<std::string> log;
  order_visitor hooks(log);  // passed by reference: the caller keeps what it logged
  const run_record rec = execute_plan(pl, src, workcell_view_camera(), r.main, r.helper,
                                      r.planner, r.opt, hooks);
  INFO(rec.outcome.message);
  for (const auto& d : rec.decisions) INFO(d.text);
  for (const auto& s : rec.steps) INFO(s.move + ": " + s.failure);
  REQUIRE(rec.outcome.success);
  CHECK(rec.outcome.final_knot == "3_1");
  CHECK(rec.outcome.target_knot == "3_1");
  CHECK(rec.frames.size() == pl.states.size());
  REQUIRE(rec.steps.size() == pl.steps.size());
  for (std::size_t i = 0; i < rec.frames.size(); ++i) {
    CHECK(rec.frames[i].index == i);
    CHECK(rec.frames[i].p == pl.states[i].p);  // oriented as the plan's states
    CHECK(rec.frames[i].rgb.width() == bundled_demonstration_options().width);
  }
  for (std::size_t i = 0; i < rec.steps.size(); ++i) {
    const executed_step& s = rec.steps[i];
    CHECK(s.plan_step == i + 1);
    CHECK(s.matched);
    CHECK(s.expected == pl.states[i + 1].p);
    CHECK(s.observed == std::optional<pdata>(pl.states[i + 1].p));
    CHECK(s.frame_before == i);
    CHECK(s.frame_after == i + 1);
    CHECK(s.cross == *pl.steps[i].cross);
    CHECK_FALSE(s.commands.empty());
    REQUIRE_FALSE(s.path.empty());
    // The main arm's path runs over the work area, above the table, starting 5 cm above the
    // grasp point (the approach).
    for (const Eigen::Vector3d& q : s.path) {
      CHECK(r.cell.area.contains(q.head<2>(), 0.05));
      CHECK(q.z() > 0.0);
    }
    CHECK(s.path.front().z() > 0.05);
    CHECK(s.path.front().z() < 0.07);
    CHECK_FALSE(s.trajectories[0].q.empty());
    const bool under = pl.steps[i].cross->direction == level::lower;
    CHECK(s.trajectories[1].q.empty() == !under);  // the helper moves for under-crossings only
    for (std::size_t k = 1; k < s.trajectories[0].time.size(); ++k)
      CHECK(s.trajectories[0].time[k] >= s.trajectories[0].time[k - 1]);
  }
  CHECK(rec.decisions.empty());
  // Visitor order: the first observation, then per step parameters … step, last finished.
  std::vector<std::string> expect{"frame", "observed"};
  for (std::size_t i = 0; i < pl.steps.size(); ++i)
    for (const char* s : {"parameters", "commands", "motion", "executed", "frame", "observed", "step"})
      expect.push_back(s);
  expect.push_back("finished");
  CHECK(log == expect);
  // The recording backends wrote every trajectory as JSON lines.
  CHECK(r.log.str().find("\"arm\":\"helper\"") != std::string::npos);
}

TEST_CASE("executor: a step whose rope stays as it was is replanned and the plan resumed", "[execution]") {
  const plan& pl = fixture().pl;
  // After step 2 the camera sees state 1 again (the terminal slipped back): the search finds
  // the observed state in the plan and the executor repeats step 2.
  scripted_source src = source_of({0, 1, 1, 2, 3});
  rig r;
  const run_record rec = execute_plan(pl, src, workcell_view_camera(), r.main, r.helper, r.planner, r.opt);
  INFO(rec.outcome.message);
  REQUIRE(rec.outcome.success);
  REQUIRE(rec.steps.size() == 4);
  CHECK(rec.steps[1].status == step_outcome::mismatched);
  CHECK(rec.steps[1].plan_step == 2);
  CHECK(rec.steps[2].plan_step == 2);
  CHECK(rec.steps[2].matched);
  REQUIRE(rec.decisions.size() == 2);
  CHECK(rec.decisions[0].plan_step == 2);
  CHECK_THAT(rec.decisions[0].text, Catch::Contains("mismatched"));
  CHECK_THAT(rec.decisions[1].text, Catch::Contains("reaching plan state 1"));
}

TEST_CASE("executor: a wrong crossing is replanned by a search over Cross moves", "[execution]") {
  const plan& pl = fixture().pl;
  // After step 1 the camera sees state 2 (a crossing more than planned, as if the step had
  // gone too far): the search resumes the plan at state 2 with no move.
  scripted_source src = source_of({0, 2, 3});
  rig r;
  const run_record rec = execute_plan(pl, src, workcell_view_camera(), r.main, r.helper, r.planner, r.opt);
  INFO(rec.outcome.message);
  REQUIRE(rec.outcome.success);
  REQUIRE(rec.steps.size() == 2);
  CHECK(rec.steps[0].status == step_outcome::mismatched);
  CHECK(rec.steps[1].plan_step == 3);
  CHECK_THAT(rec.decisions.back().text, Catch::Contains("no move needed reaching plan state 2"));
}

TEST_CASE("executor: the camera running out ends the run with the reason", "[execution]") {
  const plan& pl = fixture().pl;
  scripted_source src = source_of({0, 1});
  rig r;
  const run_record rec = execute_plan(pl, src, workcell_view_camera(), r.main, r.helper, r.planner, r.opt);
  CHECK_FALSE(rec.outcome.success);
  CHECK(rec.frames.back().vision_error == "the image source is exhausted");
  CHECK_THAT(rec.outcome.message, Catch::Contains("exhausted"));
}

TEST_CASE("executor: a demonstration too large or too tight for the rope is refused before moving", "[execution]") {
  plan pl = fixture().pl;
  // Too tight: the robot's rope is ten times longer than the workcell's, the knot's loops
  // scale with it and do not fit the work area.
  rig r;
  scripted_source src = source_of({0});
  r.opt.rope_length = 8.0;
  run_record rec = execute_plan(pl, src, workcell_view_camera(), r.main, r.helper, r.planner, r.opt);
  CHECK_FALSE(rec.outcome.attempted);
  CHECK_FALSE(rec.outcome.success);
  CHECK(rec.frames.empty());
  CHECK(rec.steps.empty());
  REQUIRE(rec.decisions.size() == 1);
  CHECK_THAT(rec.decisions[0].text, Catch::Contains("the work area is 0.480 m x 0.680 m"));
  // Too small: on a short rope the passages come closer than the rope can bend.
  r.opt.rope_length = 0.1;
  rec = execute_plan(pl, src, workcell_view_camera(), r.main, r.helper, r.planner, r.opt);
  CHECK_FALSE(rec.outcome.attempted);
  CHECK_THAT(rec.outcome.message, Catch::Contains("too small for this rope"));
}

TEST_CASE("executor: malformed plans are named errors", "[execution]") {
  rig r;
  scripted_source src = source_of({0});
  plan empty;
  CHECK_THROWS_WITH(execute_plan(empty, src, workcell_view_camera(), r.main, r.helper, r.planner, r.opt),
                    Catch::Contains("no steps"));
  plan bad = fixture().pl;
  bad.states.pop_back();
  CHECK_THROWS_AS(execute_plan(bad, src, workcell_view_camera(), r.main, r.helper, r.planner, r.opt),
                  invalid_input);
}

TEST_CASE("replan: searched Cross moves get the argument their crossing sign needs", "[execution]") {
  // The plan's own Cross moves: the sign of the measured argument's sine gives the move's sign.
  const plan& pl = fixture().pl;
  for (const plan_step& st : pl.steps) {
    const auto m = st.cross_move();
    REQUIRE(m);
    const int sign = std::holds_alternative<cs_move>(*m) ? std::get<cs_move>(*m).sign : std::get<ce_move>(*m).sign;
    CHECK(cross_sign_of(st.cross->terminal, st.cross->direction, st.cross->argument) == sign);
    const cross_parameters c = searched_cross_parameters(*m);
    CHECK(cross_sign_of(c.terminal, c.direction, c.argument) == sign);
    CHECK(c.segment == st.cross->segment);
    CHECK(c.direction == st.cross->direction);
  }
  CHECK_THROWS_AS(searched_cross_parameters(r1_move{1, level::upper, 1}), invalid_move);
}

TEST_CASE("replan: from each state of the plan the search resumes it, and from the unknot finds the knot", "[execution]") {
  const plan& pl = fixture().pl;
  for (std::size_t j = 0; j < pl.states.size(); ++j) {
    const replan_result r = replan(pl.states[j].p, pl, 0, "3_1");
    REQUIRE(r.found);
    CHECK(r.moves.empty());
    CHECK(r.resume_at == std::optional<std::size_t>(j));
  }
  // Past the first state, from the straight rope: the shortest way reaches a later plan state
  // (each move is legal and leads where it says).
  const replan_result r = replan(pl.states[0].p, pl, 1, "3_1");
  REQUIRE(r.found);
  REQUIRE_FALSE(r.moves.empty());
  pdata p = pl.states[0].p;
  for (const replan_move& m : r.moves) {
    REQUIRE_FALSE(m.inverse);
    REQUIRE(is_legal(p, m.m));
    p = kpo::apply(p, m.m);
    CHECK(p == m.expected);
  }
  REQUIRE(r.resume_at);
  CHECK(p == pl.states[*r.resume_at].p);
  CHECK(*r.resume_at >= 1);
}

TEST_CASE("replan: an extra crossing is undone by an inverse Cross move", "[execution]") {
  const plan& pl = fixture().pl;
  // State 1 with one more crossing of a terminal than the plan's next state: one move deep,
  // the search undoes it (back to plan state 1) unless a forward move reaches the knot or a
  // later plan state at once; at least one such extra crossing is undone.
  const pdata s1 = pl.states[1].p;
  replan_options o;
  o.max_depth = 1;
  int undone = 0;
  for (const move& m : legal_moves(s1, move_kinds::cross())) {
    const pdata wrong = kpo::apply(s1, m);
    if (wrong == pl.states[2].p) continue;
    const replan_result r = replan(wrong, pl, 0, "3_1", o);
    REQUIRE(r.found);
    REQUIRE(r.moves.size() == 1);
    if (!r.moves[0].inverse) continue;
    ++undone;
    CHECK(r.moves[0].text().rfind("undo C", 0) == 0);
    CHECK(r.resume_at == std::optional<std::size_t>(1));
    CHECK(r.moves[0].expected == s1);
    // Without inverse moves, one move deep, there is no way back.
    replan_options f = o;
    f.inverse_moves = false;
    const replan_result none = replan(wrong, pl, 0, "3_1", f);
    if (!none.found) CHECK_THAT(none.message, Catch::Contains("depth bound 1"));
  }
  CHECK(undone > 0);
}

TEST_CASE("replan: the search is bounded in states and time", "[execution]") {
  const plan& pl = fixture().pl;
  replan_options o;
  o.max_depth = 6;
  o.max_states = 5;
  const replan_result r = replan(pl.states[0].p, pl, pl.states.size(), "5_1", o);
  CHECK_FALSE(r.found);
  CHECK(r.states <= 5);
  CHECK_THAT(r.message, Catch::Contains("state bound 5"));
  o.max_states = 1000000;
  o.max_seconds = 0.0;
  const replan_result t = replan(pl.states[0].p, pl, pl.states.size(), "5_1", o);
  CHECK_FALSE(t.found);
  CHECK_THAT(t.message, Catch::Contains("time bound"));
  CHECK_THROWS_AS(replan(pdata::parse("1 2\n2 1\n3 3\n"), pl, 0, "3_1"), invalid_input);
}
