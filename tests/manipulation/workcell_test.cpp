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
  CHECK(c.area == kpo::work_area{0.36, 0.84, -0.34, 0.34});
  CHECK(c.rope_length == 0.8);
  CHECK(c.arm(kpo::arm_id::helper).base.translation().x() == 1.2);
  CHECK(kpo::arm_from_string("helper") == kpo::arm_id::helper);
  CHECK_THROWS_WITH(kpo::arm_from_string("left"), Catch::Contains("arm 'left'"));
}

TEST_CASE("default workcell: both arms reach every point of the work area hand-down",
          "[manipulation][workcell]") {
  const kpo::workcell c = kpo::default_workcell();
  const kpo::work_area& a = c.area;
  // A grid of the whole area, edges and corners included (1.2 cm × 1.7 cm), at the heights the
  // commands use (table, lift, approach above the lift, the highest arch), four hand yaws.
  for (int i = 0; i <= 40; ++i)
    for (int j = 0; j <= 40; ++j) {
      const double x = a.x_min + (a.x_max - a.x_min) * i / 40.0;
      const double y = a.y_min + (a.y_max - a.y_min) * j / 40.0;
      std::vector<kpo::named_point> pts;
      for (const double z : {0.004, 0.104, 0.154, 0.204})
        for (const double t : {0.0, 0.785, 1.571, 2.356}) pts.push_back({"work-area point", {x, y, z}, t});
      for (const kpo::arm_id arm : {kpo::arm_id::main, kpo::arm_id::helper}) {
        const kpo::reach_report r = kpo::check_reach(c, arm, pts);
        INFO(r.message);
        CHECK(r.ok());
      }
    }
  // Regression: the earlier area's far corners lay 1 mm beyond full stretch of the arm farther
  // away (wrist centre 0.9303 m from the shoulder, upper arm + forearm 0.93 m).
  const std::vector<kpo::named_point> corner{{"corner", {0.85, 0.35, 0.004}, 0.0}};
  CHECK_THAT(kpo::check_reach(c, kpo::arm_id::main, corner).message, Catch::EndsWith("unreachable"));
  const std::vector<kpo::named_point> corner2{{"corner", {0.35, -0.35, 0.004}, 0.0}};
  CHECK(!kpo::check_reach(c, kpo::arm_id::helper, corner2).ok());
  // and the cell-centre measure agrees
  const kpo::work_area_reach r = kpo::measure_work_area_reach(c, 0.04);
  CHECK(r.both_cells == r.cells());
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
