// Planning from K-data sequences (docs/planning.md): exact K-data of generated demonstrations give
// exactly the generated plans; tracking of the start terminal; frames with the same topology
// are one state; an unexplained step is reported with both states.
#include <catch2/catch.hpp>
#include <optional>

#include "kpo/geometry/kdata_ops.hpp"
#include "kpo/planning/plan_from_frames.hpp"
#include "kpo/sim/demonstration.hpp"
#include "kpo/sim/knot_demonstrations.hpp"
#include "kpo/testing/plan_check.hpp"

namespace {

std::vector<kpo::kdata> kdata_of(const kpo::demonstration& d) {
  std::vector<kpo::kdata> ks;
  for (const auto& s : d.states) ks.push_back(s.k);
  return ks;
}

}  // namespace

TEST_CASE("Exact K-data of random demonstrations give exactly the generated plans",
          "[planning][property]") {
  const kpo::demonstration_options o;
  // Exact K-data: the parameters must come out much tighter than the vision's tolerances.
  const kpo::parameter_tolerance tight{0.01, 5.0, 0.005};
  // Twelve demonstrations, seed i of 1 + i mod 6 steps. The generator may find no room for six
  // steps (docs/planning.md, Known limits): such a seed is skipped and replaced by the next one,
  // as in example_31_planning_acceptance; shorter demonstrations must always be found.
  int made = 0;
  for (std::uint32_t seed = 102; made < 12 && seed < 150; ++seed) {
    const int steps = 1 + static_cast<int>(seed % 6);
    CAPTURE(seed, steps);
    const std::optional<kpo::demonstration> found = kpo::try_random_demonstration(steps, o, seed);
    if (!found) {
      REQUIRE(steps == 6);
      continue;
    }
    const kpo::demonstration& d = *found;
    ++made;
    const auto r = kpo::plan_from_kdata(kdata_of(d));
    REQUIRE(r.ok());
    CHECK(kpo::plan_mismatch(r.plan, d, tight).value_or("") == "");
    kpo::validate_plan(r.plan);
    // The plan's states keep the last frame of each run of equal topology.
    for (const auto& s : r.plan.states) CHECK(s.k == d.states[static_cast<std::size_t>(s.frame)].k);
    REQUIRE(r.plan.knot);
    CHECK(*r.plan.knot == *kpo::over_closure_knot(d.states.back().p));
  }
  CHECK(made == 12);
}

TEST_CASE("The start terminal is tracked when frames are traced from either end",
          "[planning][property]") {
  const kpo::demonstration_options o;
  const kpo::demonstration d = kpo::random_demonstration(4, o, 21);
  std::vector<kpo::kdata> ks = kdata_of(d);
  // Every other frame traced from the other end, as a vision pipeline might return it.
  for (std::size_t i = 1; i < ks.size(); i += 2) ks[i] = kpo::reversed(ks[i]);
  const auto r = kpo::plan_from_kdata(ks);
  REQUIRE(r.ok());
  CHECK(kpo::plan_mismatch(r.plan, d).value_or("") == "");
}

TEST_CASE("Both terminals' Cross moves explain the first crossing: the one that moved is chosen",
          "[planning][example]") {
  const kpo::demonstration_options o;
  const std::vector<Eigen::Vector2d> path{{0.1, -0.35}, {0.9, -0.35}};
  for (const auto t : {kpo::rope_terminal::end, kpo::rope_terminal::start}) {
    kpo::demonstration_builder b(path, o, 5);
    REQUIRE(b.cross(t, 1, 0.5, kpo::level::upper, 90.0, 0.2));
    const auto r = kpo::plan_from_kdata(kdata_of(b.result()));
    REQUIRE(r.ok());
    REQUIRE(r.plan.steps.size() == 1);
    const auto& st = r.plan.steps[0];
    // Cs s=1, Ce s=1 and R1 s=1 give the same P-data on a rope with no crossing.
    CHECK(st.moves.size() >= 2);
    REQUIRE(st.cross);
    CHECK(st.cross->terminal == t);
    const auto m = st.cross_move();
    REQUIRE(m);
    CHECK(std::holds_alternative<kpo::cs_move>(*m) == (t == kpo::rope_terminal::start));
  }
}

TEST_CASE("The bundled knots plan to their Cross moves and knots", "[planning][example]") {
  for (const auto& b : kpo::bundled_demonstrations()) {
    CAPTURE(b.name);
    const auto r = kpo::plan_from_kdata(kdata_of(b.demo));
    REQUIRE(r.ok());
    CHECK(kpo::plan_mismatch(r.plan, b.demo, {0.01, 5.0, 0.005}).value_or("") == "");
    for (const auto& st : r.plan.steps) {
      REQUIRE(st.cross);
      CHECK(st.cross->terminal == kpo::rope_terminal::end);
    }
    REQUIRE(r.plan.knot);
    REQUIRE(r.plan.knot->name);
    CHECK(*r.plan.knot->name == b.knot);
  }
}

TEST_CASE("Frames with the topology of the previous one continue its state",
          "[planning][example]") {
  const kpo::demonstration_options o;
  const kpo::demonstration d = kpo::random_demonstration(2, o, 3);
  std::vector<kpo::kdata> ks;
  for (const auto& s : d.states) {
    ks.push_back(s.k);
    ks.push_back(s.k);  // every frame twice: a camera faster than the hand
  }
  const auto r = kpo::plan_from_kdata(ks);
  REQUIRE(r.ok());
  CHECK(kpo::plan_mismatch(r.plan, d).value_or("") == "");
  // Each state is the last frame of its run.
  for (const auto& s : r.plan.states) CHECK(s.frame % 2 == 1);
  CHECK(kpo::plan_from_kdata(std::vector<kpo::kdata>{}).plan.states.empty());
}

TEST_CASE("A jump of two crossings is an unexplained step carrying both states",
          "[planning][error]") {
  const auto d = kpo::overhand_demonstration();
  // Frames 0, 1 and 3: the step 1 → 3 makes two crossings at once.
  const std::vector<kpo::kdata> ks{d.states[0].k, d.states[1].k, d.states[3].k};
  const auto r = kpo::plan_from_kdata(ks);
  REQUIRE_FALSE(r.ok());
  const kpo::unexplained_step& u = *r.unexplained;
  CHECK(u.step == 1);
  CHECK(u.frame_before == 1);
  CHECK(u.frame_after == 2);
  CHECK(u.before == d.states[1].p);
  CHECK(u.after == d.states[3].p);
  CHECK(u.k_after == d.states[3].k);
  // The plan up to the state before the unexplained step is kept.
  CHECK(r.plan.states.size() == 2);
  CHECK(r.plan.steps.size() == 1);
  CHECK(kpo::identify(u.before, u.after).empty());
}

TEST_CASE("Malformed K-data in a sequence names the frame", "[planning][error]") {
  const auto d = kpo::random_demonstration(1, kpo::demonstration_options{}, 2);
  std::vector<kpo::kdata> ks{d.states[0].k, d.states[1].k};
  ks[1].segments.pop_back();
  CHECK_THROWS_WITH(kpo::plan_from_kdata(ks), Catch::StartsWith("frame 1: "));
}

TEST_CASE("Malformed K-data in a sequence is an invalid_kdata", "[planning][error]") {
  const auto d = kpo::random_demonstration(1, kpo::demonstration_options{}, 2);
  std::vector<kpo::kdata> ks{d.states[0].k, d.states[1].k};
  REQUIRE(ks[1].points.size() >= 4);  // one step: a crossing
  ks[1].points[1].partner = 0;
  CHECK_THROWS_AS(kpo::plan_from_kdata(ks), kpo::invalid_kdata);
  CHECK_THROWS_WITH(kpo::plan_from_kdata(ks), Catch::StartsWith("frame 1: K-data point 1"));
}
