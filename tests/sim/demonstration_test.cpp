// The demonstration generator (sim/demonstration.hpp, sim/knot_demonstrations.hpp): every step
// is the move it was built as, the rope keeps its length and the untouched part of the rope,
// the ground truth agrees with the geometry layer's, and bad requests are rejected.
#include "kpo/sim/demonstration.hpp"

#include <catch2/catch.hpp>
#include <optional>
#include <cmath>

#include "kpo/geometry/centreline.hpp"
#include "kpo/geometry/kdata_ops.hpp"
#include "kpo/geometry/kdata_to_pdata.hpp"
#include "kpo/planning/plan.hpp"
#include "kpo/sim/knot_demonstrations.hpp"

namespace {

double rope_length_of(const kpo::demonstration_state& s) {
  double l = 0;
  for (std::size_t i = 1; i < s.centreline.size(); ++i)
    l += (s.centreline[i] - s.centreline[i - 1]).head<2>().norm();
  return l;
}

// The step's moves contain the Cross move its ground-truth parameters describe.
bool has_cross_move(const kpo::demonstration_step& s) {
  for (const auto& x : s.moves) {
    if (x.inverse || x.reversed) continue;
    if (const auto* cs = std::get_if<kpo::cs_move>(&x.m);
        cs && s.cross->terminal == kpo::rope_terminal::start && cs->s == s.cross->segment &&
        cs->terminal == s.cross->direction)
      return true;
    if (const auto* ce = std::get_if<kpo::ce_move>(&x.m);
        ce && s.cross->terminal == kpo::rope_terminal::end && ce->s == s.cross->segment &&
        ce->terminal == s.cross->direction)
      return true;
  }
  return false;
}

void check_demonstration(const kpo::demonstration& d, const kpo::camera& cam) {
  REQUIRE(d.steps.size() + 1 == d.states.size());
  const double len0 = rope_length_of(d.states.front());
  for (std::size_t i = 0; i < d.states.size(); ++i) {
    const auto& st = d.states[i];
    CAPTURE(i);
    // The rope keeps its length (to the resampling's rounding).
    CHECK(rope_length_of(st) == Approx(len0).epsilon(1e-3));
    // Exact K-data, its P-data, and the geometry layer's reading of the 3-D centreline agree.
    kpo::validate_kdata(st.k);
    CHECK(kpo::kdata_to_pdata(st.k) == st.p);
    const auto to_pixel = [&](const Eigen::Vector2d& x) { return cam.to_pixel(x); };
    CHECK(kpo::kdata_to_pdata(kpo::kdata_from_centreline(st.centreline, to_pixel)) == st.p);
    CHECK(kpo::is_realisable(st.p));
  }
  for (std::size_t i = 0; i < d.steps.size(); ++i) {
    const auto& s = d.steps[i];
    CAPTURE(i, kpo::to_string(s.kind));
    const kpo::pdata& before = d.states[i].p;
    const kpo::pdata& after = d.states[i + 1].p;
    // Ground-truth moves are exactly identify's answer, and each explains the step.
    CHECK(s.moves == kpo::identify(before, after));
    for (const auto& x : s.moves) CHECK(kpo::explains(x, before, after));
    switch (s.kind) {
      case kpo::demo_step_kind::cross:
        REQUIRE(s.cross);
        CHECK(has_cross_move(s));
        CHECK(after.size() == before.size() + 2);
        CHECK(s.cross->position > 0);
        CHECK(s.cross->position < 1);
        CHECK(s.cross->length > 0);
        CHECK(s.cross->length < 1);
        CHECK(s.cross->argument > -180);
        CHECK(s.cross->argument <= 180);
        break;
      case kpo::demo_step_kind::r1:
        CHECK(after.size() == before.size() + 2);
        CHECK(std::any_of(s.moves.begin(), s.moves.end(), [](const auto& x) {
          return std::holds_alternative<kpo::r1_move>(x.m);
        }));
        break;
      case kpo::demo_step_kind::r2:
        CHECK(after.size() == before.size() + 4);
        CHECK(std::any_of(s.moves.begin(), s.moves.end(), [](const auto& x) {
          return std::holds_alternative<kpo::r2_move>(x.m);
        }));
        break;
      case kpo::demo_step_kind::idle:
        CHECK(after == before);
        CHECK(s.moves.empty());
        break;
    }
  }
}

}  // namespace

TEST_CASE("Random demonstrations: every step is the move it was built as",
          "[sim][demonstration][property]") {
  const kpo::demonstration_options o;
  int kinds[4] = {0, 0, 0, 0};
  // Eighteen demonstrations, seed i of 1 + i mod 6 steps. The generator may find no room for six
  // steps (docs/planning.md#known-limits): such a seed is skipped and replaced by the next one,
  // as in example_31_planning_acceptance; shorter demonstrations must always be found.
  int made = 0;
  for (std::uint32_t seed = 0; made < 18 && seed < 60; ++seed) {
    const int steps = 1 + static_cast<int>(seed % 6);
    CAPTURE(seed, steps);
    const std::optional<kpo::demonstration> found = kpo::try_random_demonstration(steps, o, seed);
    if (!found) {
      REQUIRE(steps == 6);
      continue;
    }
    const kpo::demonstration& d = *found;
    ++made;
    int topological = 0;
    for (const auto& s : d.steps) {
      ++kinds[static_cast<int>(s.kind)];
      topological += s.kind != kpo::demo_step_kind::idle;
    }
    CHECK(topological == steps);
    check_demonstration(d, o.cam);
  }
  REQUIRE(made == 18);
  // The sample exercises every kind of step.
  CHECK(kinds[static_cast<int>(kpo::demo_step_kind::cross)] > 0);
  CHECK(kinds[static_cast<int>(kpo::demo_step_kind::r1)] > 0);
  CHECK(kinds[static_cast<int>(kpo::demo_step_kind::r2)] > 0);
  CHECK(kinds[static_cast<int>(kpo::demo_step_kind::idle)] > 0);
}

TEST_CASE("Random demonstrations are deterministic in the seed", "[sim][demonstration]") {
  const kpo::demonstration_options o;
  const auto a = kpo::random_demonstration(3, o, 7);
  const auto b = kpo::random_demonstration(3, o, 7);
  REQUIRE(a.states.size() == b.states.size());
  for (std::size_t i = 0; i < a.states.size(); ++i) CHECK(a.states[i].k == b.states[i].k);
}

TEST_CASE("A requested Cross move keeps the rest of the rope and has the requested parameters",
          "[sim][demonstration][example]") {
  kpo::demonstration_options o;
  const std::vector<Eigen::Vector2d> path{{0.1, -0.3}, {0.9, -0.3}};
  kpo::demonstration_builder b(path, o, 3);
  // The end loops back over the rope's middle, coming down (argument −90°).
  REQUIRE(b.cross(kpo::rope_terminal::end, 1, 0.45, kpo::level::upper, -90.0, 0.2));
  const auto& step = b.result().steps.back();
  REQUIRE(step.cross);
  CHECK(step.cross->terminal == kpo::rope_terminal::end);
  CHECK(step.cross->segment == 1);
  CHECK(step.cross->direction == kpo::level::upper);
  CHECK(step.cross->position == Approx(0.45).margin(0.01));
  CHECK(step.cross->argument == Approx(-90.0).margin(2.0));
  CHECK(step.cross->length == Approx(0.2).margin(0.01));
  // The start terminal's part did not move.
  const auto& k0 = b.result().states[0].k;
  const auto& k1 = b.current().k;
  CHECK((k1.points.front().table - k0.points.front().table).norm() < 1e-12);
  // Now the start terminal crosses under the loop (segment 2), heading up.
  const int n = b.current().p.size();
  REQUIRE(n == 2);
  const bool ok = b.cross(kpo::rope_terminal::start, 1, 0.5, kpo::level::lower, 60.0, 0.1);
  if (ok) {
    const auto& s2 = b.result().steps.back();
    CHECK(s2.cross->terminal == kpo::rope_terminal::start);
    CHECK(s2.cross->direction == kpo::level::lower);
    CHECK(s2.cross->argument == Approx(60.0).margin(2.0));
  }
  check_demonstration(b.result(), o.cam);
}

TEST_CASE("Bundled knots: the Cross moves tie the knots their names say",
          "[sim][demonstration][example]") {
  const auto all = kpo::bundled_demonstrations();
  REQUIRE(all.size() == 5);
  const std::size_t expected_steps[] = {3, 4, 4, 5, 5};
  for (std::size_t i = 0; i < all.size(); ++i) {
    const auto& b = all[i];
    CAPTURE(b.name);
    CHECK(b.demo.steps.size() == expected_steps[i]);
    for (const auto& s : b.demo.steps) CHECK(s.kind == kpo::demo_step_kind::cross);
    const auto k = kpo::over_closure_knot(b.demo.states.back().p);
    REQUIRE(k);
    REQUIRE(k->name);
    CHECK(*k->name == b.knot);
    check_demonstration(b.demo, kpo::bundled_demonstration_options().cam);
  }
}

TEST_CASE("Demonstration requests out of range are rejected", "[sim][demonstration][error]") {
  const kpo::demonstration_options o;
  const std::vector<Eigen::Vector2d> path{{0.1, -0.3}, {0.9, -0.3}};
  kpo::demonstration_builder b(path, o, 1);
  CHECK_THROWS_WITH(b.cross(kpo::rope_terminal::end, 2, 0.5, kpo::level::upper, 90, 0.1),
                    Catch::Contains("segment 2 is not in 1..1"));
  CHECK_THROWS_AS(b.cross(kpo::rope_terminal::end, 1, 1.5, kpo::level::upper, 90, 0.1),
                  kpo::invalid_input);
  CHECK_THROWS_AS(b.curl(1, 0.5, 2, kpo::level::upper, kpo::rope_terminal::end),
                  kpo::invalid_input);
  CHECK_THROWS_AS(b.lay(kpo::rope_terminal::end, {{0.5, -0.3}}, kpo::level::upper),
                  kpo::invalid_input);
  // A path that leaves the table or crosses itself is not a starting rope.
  CHECK_THROWS_WITH(kpo::demonstration_builder({{-0.5, -0.3}, {0.5, -0.3}}, o, 1),
                    Catch::Contains("off the table"));
  CHECK_THROWS_WITH(
      kpo::demonstration_builder({{0.1, -0.3}, {0.5, -0.3}, {0.3, -0.1}, {0.3, -0.5}}, o, 1),
      Catch::Contains("crosses itself"));
  CHECK_THROWS_AS(kpo::random_demonstration(-1, o, 1), kpo::invalid_input);
  // A request that cannot be built leaves the demonstration unchanged.
  const auto before = b.result().states.size();
  CHECK_FALSE(b.tongue(1, 0.5, 1, kpo::level::upper, kpo::rope_terminal::end));  // no strand
  CHECK(b.result().states.size() == before);
}
