// The default workcell (docs/manipulation.md): bases, tools and rest joints as documented, the
// reach of the work area measured hand-down, and the reach check naming the failing point.
#include <catch2/catch.hpp>
#include <cmath>

#include "kpo/manipulation.hpp"

TEST_CASE("default workcell: bases, tools, rest joints", "[manipulation][workcell]") {
  const kpo::workcell c = kpo::default_workcell();
  CHECK(c.main.base.translation().isZero());
  CHECK(c.main.base.linear().isIdentity());
  CHECK((c.helper.base.translation() - Eigen::Vector3d(1.2, 0, 0)).norm() < 1e-15);
  CHECK((c.helper.base.linear().col(0) - Eigen::Vector3d(-1, 0, 0)).norm() < 1e-15);
  for (const auto* a : {&c.main, &c.helper}) {
    CHECK((a->tool.translation() - Eigen::Vector3d(0, 0, 0.10)).norm() < 1e-15);
    // the model includes base and tool: the flange frame of the chain times the tool
    const Eigen::Isometry3d t = a->model.forward(a->home);
    CHECK(t.linear().col(2).z() < -1 + 1e-9);  // resting hand-down
    CHECK(t.translation().z() == Approx(0.35));
    CHECK(a->model.chain().within_limits(a->home));
  }
  CHECK(c.area == kpo::work_area{0.35, 0.85, -0.35, 0.35});
  CHECK(c.rope_length == 0.8);
  CHECK(c.arm(kpo::arm_id::helper).base.translation().x() == 1.2);
  CHECK(kpo::arm_from_string("helper") == kpo::arm_id::helper);
  CHECK_THROWS_WITH(kpo::arm_from_string("left"), Catch::Contains("arm 'left'"));
}

TEST_CASE("default workcell: how much of the work area both arms reach hand-down",
          "[manipulation][workcell]") {
  const kpo::workcell c = kpo::default_workcell();
  const kpo::work_area_reach r = kpo::measure_work_area_reach(c, 0.025);
  INFO(r.first_failure);
  // Every cell centre of a 2.5 cm grid is reached by both arms at table and lift height.
  CHECK(r.both_cells == r.cells());
  // The work area's far corners themselves lie just beyond full stretch for the arm farther
  // away: the wrist centre would be 0.931 m from the shoulder, the PA10's upper arm + forearm is
  // 0.93 m (docs/manipulation.md).
  const std::vector<kpo::named_point> corner{{"corner", {0.85, 0.35, 0.004}, 0.0}};
  CHECK(!kpo::check_reach(c, kpo::arm_id::main, corner).ok());
  const std::vector<kpo::named_point> corner2{{"corner", {0.35, -0.35, 0.004}, 0.0}};
  CHECK(!kpo::check_reach(c, kpo::arm_id::helper, corner2).ok());
  // the region y ∈ [−0.30, 0.30] is reached everywhere by both
  kpo::workcell inner = c;
  inner.area.y_min = -0.30;
  inner.area.y_max = 0.30;
  const kpo::work_area_reach ri = kpo::measure_work_area_reach(inner, 0.025);
  INFO(ri.first_failure);
  CHECK(ri.both_cells == ri.cells());
}

TEST_CASE("check_reach names the first point out of reach", "[manipulation][workcell]") {
  const kpo::workcell c = kpo::default_workcell();
  const std::vector<kpo::named_point> pts{{"grasp G", {0.6, 0.1, 0.004}, 0.3},
                                          {"cross C", {0.6, -0.1, 0.104}, 2.0},
                                          {"destination D", {1.35, 0.0, 0.004}, 0.0}};
  CHECK(kpo::check_reach(c, kpo::arm_id::main, std::span(pts).first(2)).ok());
  const kpo::reach_report m = kpo::check_reach(c, kpo::arm_id::main, pts);
  REQUIRE(m.failed);
  CHECK(*m.failed == 2);
  CHECK(m.message == "main arm cannot reach destination D at (1.350, 0.000, 0.004) m: unreachable");
  // the helper stands at 1.2 m: 0.15 m from its base, hand-down on the table, is too close
  const kpo::reach_report h = kpo::check_reach(c, kpo::arm_id::helper, pts);
  REQUIRE(h.failed);
  CHECK(*h.failed == 2);
  CHECK_THAT(h.message, Catch::StartsWith("helper arm cannot reach destination D"));
  const std::vector<kpo::named_point> nan{{"via 1", {NAN, 0, 0}, 0}};
  CHECK(kpo::check_reach(c, kpo::arm_id::main, nan).message ==
        "main arm cannot reach via 1 at (nan, 0.000, 0.000) m: not finite");
}
