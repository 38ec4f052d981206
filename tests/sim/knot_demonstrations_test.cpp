// The bundled demonstrations (sim/knot_demonstrations.hpp): each ties the knot its name says —
// its last state's over-closure by the Jones and Alexander polynomials and the knot table — its
// plan explains every step as the Cross move of the end terminal it was drawn as, the vision
// pipeline reads every rendered state back as the state's P-data, and the plan fits the default
// workcell's 0.8 m rope (`check_plan_fits`).
#include "kpo/sim/knot_demonstrations.hpp"

#include <catch2/catch.hpp>
#include <map>
#include <string>
#include <vector>

#include "kpo/execution/executor.hpp"
#include "kpo/manipulation/workcell.hpp"
#include "kpo/planning/plan_from_frames.hpp"
#include "kpo/sim/rope_renderer.hpp"
#include "kpo/testing/plan_check.hpp"
#include "kpo/topology/invariants.hpp"
#include "kpo/topology/knot_table.hpp"
#include "kpo/topology/legal_moves.hpp"
#include "kpo/topology/simplify.hpp"
#include "kpo/vision/pipeline.hpp"

namespace {

const std::vector<kpo::bundled_demonstration>& all_bundled() {
  static const std::vector<kpo::bundled_demonstration> all = kpo::bundled_demonstrations();
  return all;
}

kpo::plan plan_of(const kpo::demonstration& d) {
  std::vector<kpo::kdata> ks;
  for (const auto& s : d.states) ks.push_back(s.k);
  const kpo::planning_result r = kpo::plan_from_kdata(ks);
  REQUIRE(r.ok());
  return r.plan;
}

}  // namespace

TEST_CASE("Bundled knots: five demonstrations of 3_1, 4_1, 5_2, 5_1 and 6_1",
          "[sim][demonstration][example]") {
  std::map<std::string, std::string> knots;
  for (const auto& b : all_bundled()) knots[b.name] = b.knot;
  CHECK(knots == std::map<std::string, std::string>{{"overhand", "3_1"},
                                                    {"figure-eight", "4_1"},
                                                    {"tucked-overhand", "5_2"},
                                                    {"cinquefoil", "5_1"},
                                                    {"stevedore", "6_1"}});
}

TEST_CASE("Bundled knots: the last state's over-closure is the named knot by its invariants",
          "[sim][demonstration][example]") {
  for (const auto& b : all_bundled()) {
    CAPTURE(b.name);
    const kpo::pdata& last = b.demo.states.back().p;
    const kpo::rope_invariants inv = kpo::invariants_of(last);
    REQUIRE(inv.over);
    // The table knot's own polynomials, up to mirror image.
    const auto e = kpo::find_knot(b.knot);
    REQUIRE(e);
    CHECK(inv.over->alexander == e->alexander());
    const bool direct = inv.over->jones == e->jones();
    const bool mirrored = inv.over->jones == e->jones().substitute_power(-1);
    CHECK((direct || mirrored));
    // Every other knot of the table with these invariants needs more crossings than the
    // over-closure has once its curls are removed: the knot is the named one.
    const int bound = kpo::remove_curls(kpo::over_closure(last)).crossings();
    bool named = false;
    for (const auto& c : inv.over->candidates) {
      if (c.name == b.knot) {
        named = true;
        continue;
      }
      CHECK(kpo::find_knot(c.name)->crossing_number() > bound);
    }
    CHECK(named);
    const auto k = kpo::over_closure_knot(last);
    REQUIRE(k);
    REQUIRE(k->name);
    CHECK(*k->name == b.knot);
  }
}

TEST_CASE("The cinquefoil is named 5_1 although its polynomials are also 10_132's",
          "[sim][demonstration][planning]") {
  const kpo::demonstration d = kpo::cinquefoil_demonstration();
  const kpo::closed_diagram closure = kpo::over_closure(d.states.back().p);
  const kpo::knot_invariants inv = kpo::invariants_of(closure);
  // The table alone cannot tell: 5_1 and 10_132 share both polynomials (mirrors aside).
  REQUIRE(inv.candidates.size() == 2);
  CHECK_FALSE(inv.knot());
  CHECK(kpo::remove_curls(closure).crossings() == 5);
  const auto k = kpo::over_closure_knot(d.states.back().p);
  REQUIRE(k);
  CHECK(k->name == std::optional<std::string>("5_1"));
  // The chirality is the candidate's: the drawn cinquefoil is KnotInfo's mirror image.
  for (const auto& c : inv.candidates)
    if (c.name == "5_1") CHECK(k->mirror == c.mirror);
}

TEST_CASE("Bundled knots: the plan explains every step as the drawn Cross move",
          "[sim][demonstration][planning]") {
  for (const auto& b : all_bundled()) {
    CAPTURE(b.name);
    const kpo::plan pl = plan_of(b.demo);
    REQUIRE(pl.steps.size() == b.demo.steps.size());
    CHECK(kpo::plan_mismatch(pl, b.demo, {0.01, 5.0, 0.005}).value_or("") == "");
    for (std::size_t i = 0; i < pl.steps.size(); ++i) {
      CAPTURE(i + 1);
      const auto& st = pl.steps[i];
      CHECK(b.demo.steps[i].kind == kpo::demo_step_kind::cross);
      REQUIRE(st.cross);
      CHECK(st.cross->terminal == kpo::rope_terminal::end);
      CHECK(st.cross->direction == b.demo.steps[i].cross->direction);
      // The plan's move takes its state to the next one.
      const auto m = st.cross_move();
      REQUIRE(m);
      CHECK(kpo::apply(pl.states[i].p, *m) == pl.states[i + 1].p);
    }
    REQUIRE(pl.knot);
    CHECK(pl.knot->name == std::optional<std::string>(b.knot));
  }
}

TEST_CASE("Bundled knots: every plan fits the default workcell's rope",
          "[sim][demonstration][execution]") {
  const kpo::workcell cell = kpo::default_workcell();
  for (const auto& b : all_bundled()) {
    CAPTURE(b.name);
    const auto why =
        kpo::check_plan_fits(plan_of(b.demo), cell.rope_length, cell.rope_radius, cell.area);
    CHECK(why.value_or("") == "");
  }
}

TEST_CASE("Bundled cinquefoil and stevedore: the vision reads every rendered state back",
          "[sim][demonstration][vision]") {
  const kpo::demonstration_options o = kpo::bundled_demonstration_options();
  kpo::render_config rc;
  rc.width = o.width;
  rc.height = o.height;
  const kpo::rope_renderer ren(o.cam, rc);
  for (const auto& b : all_bundled()) {
    if (b.knot != "5_1" && b.knot != "6_1") continue;  // the others: plan_from_frames_test
    CAPTURE(b.name);
    const std::vector<kpo::frame> frames = kpo::render_demonstration(b.demo, ren, 11);
    kpo::pipeline_options po;
    kpo::pipeline_workspace ws;
    po.start = b.demo.states.front().k.points.front().table;
    for (std::size_t i = 0; i < frames.size(); ++i) {
      CAPTURE(i);
      const kpo::kdata k = kpo::extract_kdata(frames[i].view(), o.cam, po, ws);
      CHECK(kpo::kdata_to_pdata(k) == b.demo.states[i].p);
      po.start = k.points.front().table;  // the start terminal follows the previous frame's
    }
  }
}

TEST_CASE("The crossing-number bound names a knot only when one candidate is small enough",
          "[sim][demonstration][planning]") {
  // KnotInfo's 8_16 cut open (tests/data/invariants_8_16.pdata): its polynomials are also
  // 10_156's, and its over-closure has 8 crossings, so only 8_16 can have this diagram.
  const std::vector<int> sigma{6, 7, 14, 9, 12, 1, 2, 13, 4, 15, 16, 5, 8, 3, 10, 11};
  const std::vector<int> attr{1, 2, 1, 4, 3, 2, 1, 4, 3, 2, 1, 4, 3, 2, 1, 2};
  const kpo::pdata p = kpo::pdata::from_columns(sigma, attr);
  const kpo::knot_invariants inv = kpo::invariants_of(kpo::over_closure(p));
  REQUIRE(inv.candidates.size() == 2);
  CHECK_FALSE(inv.knot());
  const auto k = kpo::over_closure_knot(p);
  REQUIRE(k);
  CHECK(k->name == std::optional<std::string>("8_16"));
  // After an R2 move the over-closure has at least 10 crossings: 10_156 could draw it too, and
  // no name is given.
  kpo::move_kinds r2_only{false, true, false, false, false};
  const std::vector<kpo::move> r2 = kpo::legal_moves(p, r2_only);
  REQUIRE_FALSE(r2.empty());
  const kpo::pdata q = kpo::apply(p, r2.front());
  REQUIRE(kpo::remove_curls(kpo::over_closure(q)).crossings() >= 10);
  const auto kq = kpo::over_closure_knot(q);
  REQUIRE(kq);
  CHECK(kq->jones == k->jones);
  CHECK_FALSE(kq->name);
}
