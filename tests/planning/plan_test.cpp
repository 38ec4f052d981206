// The plan type (planning/plan.hpp) and its JSON form (io/plan_json.hpp): round trips, the
// consistency checks of a plan read from a file, and the errors for malformed files.
#include "kpo/planning/plan.hpp"

#include <catch2/catch.hpp>
#include <cstdio>
#include <fstream>

#include "kpo/io/plan_json.hpp"
#include "kpo/planning/plan_from_frames.hpp"
#include "kpo/sim/knot_demonstrations.hpp"

namespace {

kpo::plan overhand_plan() {
  std::vector<kpo::kdata> ks;
  for (const auto& s : kpo::overhand_demonstration().states) ks.push_back(s.k);
  auto r = kpo::plan_from_kdata(ks);
  REQUIRE(r.ok());
  return r.plan;
}

}  // namespace

TEST_CASE("The overhand plan in JSON: the documented shape and an exact round trip",
          "[planning][io][example]") {
  const kpo::plan p = overhand_plan();
  const nlohmann::ordered_json j = kpo::plan_to_json(p);
  // The plan JSON form (docs/cli.md#json-plan): {"states": [pdata…], "steps": [{"moves": [...],
  // "cross": {...}}]} first.
  auto it = j.begin();
  CHECK(it.key() == "states");
  CHECK((++it).key() == "steps");
  REQUIRE(j["states"].size() == 4);
  CHECK(j["states"][0]["sigma"].empty());
  REQUIRE(j["steps"].size() == 3);
  // R1 s=1, Cs s=1 and Ce s=1 all give the first crossing of a rope.
  CHECK(j["steps"][0]["moves"].size() == 3);
  CHECK(j["steps"][0]["cross"]["terminal"] == "end");
  CHECK(j["steps"][0]["cross"]["direction"] == "over");
  CHECK(j["steps"][1]["moves"][0] == "Ce s=2 terminal=under sign=+");
  CHECK(j["steps"][2]["cross"]["segment"] == 3);
  CHECK(j["knot"]["name"] == "3_1");
  CHECK(j["knot"]["jones"] == nlohmann::ordered_json::parse(R"({"1": 1, "3": 1, "4": -1})"));
  // Exact round trip through text (doubles are written in full precision).
  const kpo::plan q = kpo::plan_from_json(nlohmann::json::parse(j.dump()));
  CHECK(q == p);
  // Without K-data: the P-data, moves and parameters survive; the K-data are empty.
  const kpo::plan r =
      kpo::plan_from_json(nlohmann::json::parse(kpo::plan_to_json(p, false).dump()));
  CHECK(r.steps == p.steps);
  CHECK(r.states.back().p == p.states.back().p);
  CHECK(r.states.back().k.points.empty());
  CHECK(r.knot == p.knot);
}

TEST_CASE("Plan files round-trip", "[planning][io]") {
  const kpo::plan p = overhand_plan();
  const std::string path = "kpo_plan_test.json";
  kpo::write_plan(path, p);
  CHECK(kpo::read_plan(path) == p);
  std::remove(path.c_str());
  CHECK_THROWS_AS(kpo::read_plan("no/such/plan.json"), kpo::invalid_input);
}

TEST_CASE("A plan read from a file must hang together", "[planning][io][error]") {
  const kpo::plan p = overhand_plan();
  const nlohmann::json good = nlohmann::json::parse(kpo::plan_to_json(p).dump());
  SECTION("a move that does not lead from one state to the next") {
    nlohmann::json j = good;
    j["steps"][1]["moves"][0] = "Ce s=1 terminal=under sign=+";
    CHECK_THROWS_WITH(kpo::plan_from_json(j),
                      Catch::Contains("plan step 2: 'Ce s=1 terminal=under sign=+' does not lead "
                                      "from state 1 to state 2"));
  }
  SECTION("a move that does not parse") {
    nlohmann::json j = good;
    j["steps"][0]["moves"][0] = "Cx s=1";
    CHECK_THROWS_AS(kpo::plan_from_json(j), kpo::invalid_move);
  }
  SECTION("cross parameters that name no listed Cross move") {
    nlohmann::json j = good;
    j["steps"][1]["cross"]["segment"] = 1;
    CHECK_THROWS_WITH(kpo::plan_from_json(j), Catch::Contains("no listed Cross move matches"));
  }
  SECTION("a direction that disagrees with the move") {
    nlohmann::json j = good;
    j["steps"][1]["cross"]["direction"] = "over";
    CHECK_THROWS_WITH(kpo::plan_from_json(j), Catch::Contains("disagrees"));
  }
  SECTION("a parameter out of range or of the wrong kind") {
    nlohmann::json j = good;
    j["steps"][0]["cross"]["position"] = 1.5;
    CHECK_THROWS_WITH(kpo::plan_from_json(j), Catch::Contains("position 1.5"));
    j = good;
    j["steps"][0]["cross"]["argument"] = "ninety";
    CHECK_THROWS_WITH(kpo::plan_from_json(j), Catch::Contains("field \"argument\""));
    j = good;
    j["steps"][0]["cross"]["terminal"] = "middle";
    CHECK_THROWS_WITH(kpo::plan_from_json(j), Catch::Contains("\"start\" or \"end\""));
  }
  SECTION("states and steps that do not match in number") {
    nlohmann::json j = good;
    j["steps"].erase(2);
    CHECK_THROWS_WITH(kpo::plan_from_json(j), Catch::Contains("4 states and 2 steps"));
  }
  SECTION("K-data that is not its state's") {
    nlohmann::json j = good;
    std::swap(j["kdata"][1], j["kdata"][2]);
    CHECK_THROWS_WITH(kpo::plan_from_json(j), Catch::Contains("kdata[1]"));
  }
  SECTION("a knot that is not the last state's") {
    nlohmann::json j = good;
    j["knot"]["jones"] = nlohmann::json::parse(R"({"0": 1})");
    CHECK_THROWS_WITH(kpo::plan_from_json(j, {.verify_knot = true}),
                      Catch::Contains("Jones polynomial"));
  }
  SECTION("a missing field") {
    nlohmann::json j = good;
    j.erase("steps");
    CHECK_THROWS_WITH(kpo::plan_from_json(j), Catch::Contains("\"steps\" is missing"));
  }
  SECTION("a malformed P-data") {
    nlohmann::json j = good;
    j["states"][1]["sigma"] = nlohmann::json::array({1, 1});
    CHECK_THROWS_WITH(kpo::plan_from_json(j), Catch::Contains("states[1]"));
  }
}

TEST_CASE("explains() is identify's contract for one move", "[planning][property]") {
  const kpo::plan p = overhand_plan();
  for (std::size_t i = 0; i < p.steps.size(); ++i) {
    const auto& before = p.states[i].p;
    const auto& after = p.states[i + 1].p;
    for (const auto& x : kpo::identify(before, after, {true}))
      CHECK(kpo::explains(x, before, after));
    // The inverse step is explained by the same moves marked inverse.
    for (auto x : p.steps[i].moves) {
      x.inverse = true;
      CHECK(kpo::explains(x, after, before));
      CHECK_FALSE(kpo::explains(x, before, after));
    }
  }
}

TEST_CASE("The over-closure knot of a state", "[planning][example]") {
  const auto k = kpo::over_closure_knot(kpo::pdata{});
  REQUIRE(k);
  CHECK(k->name == "0_1");
  // The cut-open trefoil with one crossing sign flipped is virtual: no over-closure.
  const auto virt = kpo::pdata::parse("1 2 3 4 5 6\n4 5 6 1 2 3\n2 3 4 1 4 3\n");
  REQUIRE_FALSE(kpo::is_realisable(virt));
  CHECK_FALSE(kpo::over_closure_knot(virt));
}
