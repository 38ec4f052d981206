#include "kpo/sim/mujoco/world.hpp"

#include <catch2/catch.hpp>
#include <string>

#include "kpo/geometry/centreline.hpp"
#include "kpo/sim/mujoco/random_rope.hpp"
#include "support.hpp"

using namespace kpo;
using namespace kpo::test_mj;

namespace {
// The default arms with a short, coarse rope: the cases about the arms alone need no knot-fine
// rope, and each simulated second of the default 64 links costs several times more.
mujoco_world_config arms_world() {
  mujoco_world_config c;
  c.rope.links = 16;
  return c;
}
}  // namespace

TEST_CASE("mujoco world: the arms' tool frames equal the PA10 forward kinematics", "[mujoco]") {
  mujoco_world w(arms_world());
  for (arm_id a : {arm_id::main, arm_id::helper}) {
    const pa10& kin = w.kinematics(a);
    CHECK((w.tool_pose(a).matrix() - kin.forward(w.joints(a)).matrix()).cwiseAbs().maxCoeff() <
          1e-9);
    // A joint move to a hand-down pose over the work area: MuJoCo's hand is the DH hand.
    const double y = a == arm_id::main ? 0.2 : -0.2;
    const pa10::joint_vector q = ready(w, a, Eigen::Vector3d(0.6, y, 0.3), 0.5);
    const motion_result r = w.execute(a, joint_move(w, a, q));
    INFO(r.message);
    REQUIRE(r.ok());
    CHECK((w.joints(a) - q).norm() < 1e-12);
    CHECK((w.tool_pose(a).matrix() - kin.forward(q).matrix()).cwiseAbs().maxCoeff() < 1e-9);
  }
}

TEST_CASE("mujoco world: bad configurations are named errors", "[mujoco]") {
  const auto message = [](mujoco_world_config c) {
    try {
      mujoco_world w(c);
    } catch (const invalid_input& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  mujoco_world_config c;
  c.rope.links = 0;
  CHECK_THAT(message(c), Catch::Contains("rope.links"));
  c = {};
  c.rope.length = -0.8;
  CHECK_THAT(message(c), Catch::Contains("rope.length"));
  c = {};
  c.rope.diameter = 0;
  CHECK_THAT(message(c), Catch::Contains("rope.diameter"));
  c = {};
  c.timestep = 0.004;
  c.contact_timeconst = 0.004;
  CHECK_THAT(message(c), Catch::Contains("contact_timeconst"));
  c = {};
  c.solver = "Jacobi";
  CHECK_THAT(message(c), Catch::Contains("solver"));
  c = {};
  c.main.kinematics.lower[3] = 1;
  c.main.kinematics.upper[3] = 0;
  CHECK_THROWS_AS(mujoco_world(c), invalid_kinematics);
  mujoco_world w;
  const std::vector<Eigen::Vector3d> short_rope{{0.4, 0, 0.004}, {0.6, 0, 0.004}};
  CHECK_THROWS_WITH(w.place_rope(short_rope), Catch::Contains("m long"));
}

TEST_CASE("mujoco world: a trajectory off the present joints or past a limit is refused",
          "[mujoco]") {
  mujoco_world w(arms_world());
  joint_trajectory t = joint_move(w, arm_id::main, pa10::joint_vector::Constant(0.2));
  t.q[0](2) += 0.1;
  const motion_result r = w.execute(arm_id::main, t);
  CHECK(r.status == motion_status::rejected);
  CHECK_THAT(r.message, Catch::Contains("joint 3"));
  pa10::joint_vector q = pa10::joint_vector::Zero();
  q(1) = 1.7;  // joint 2's limit is 91 degrees
  const motion_result l = w.execute(arm_id::main, joint_move(w, arm_id::main, q, 3.0));
  CHECK(l.status == motion_status::joint_limit);
  CHECK_THAT(l.message, Catch::Contains("joint 2"));
  CHECK(w.kinematics(arm_id::main).chain().within_limits(w.joints(arm_id::main)));
}

TEST_CASE("mujoco world: a hand driven into the table is a collision", "[mujoco]") {
  mujoco_world w(arms_world());
  const arm_id a = arm_id::main;
  REQUIRE(w.execute(a, joint_move(w, a, ready(w, a, {0.5, 0.25, 0.05}, 0.0))).ok());
  const motion_result r = w.execute(a, line_path(w, a, {{0.5, 0.25, -0.02}}, 0.0, 0.05));
  CHECK(r.status == motion_status::collision);
  CHECK_THAT(r.message, Catch::Contains("table"));
  CHECK(r.time > 0);
}

TEST_CASE("mujoco world: dropped ropes settle keeping their crossings", "[mujoco]") {
  // A random rope without crossings, and a hand-made loop whose later strand lies over the
  // earlier one (unlike anything random_rope makes).
  std::vector<std::vector<Eigen::Vector3d>> ropes;
  ropes.push_back(random_rope({}, 7));
  {
    // A curl (prolate cycloid, one loop) with straight lead-in and lead-out, scaled to the
    // rope's length; the later passage of the crossing is lifted onto the earlier one.
    std::vector<Eigen::Vector3d> p;
    for (int i = 0; i <= 400; ++i) {
      const double t = std::numbers::pi - 1.0 + (2 * std::numbers::pi + 2.0) * i / 400.0;
      const double tc = std::clamp(t, std::numbers::pi, 3 * std::numbers::pi);
      const double x = 0.035 * t - 0.08 * std::sin(tc), y = 0.08 * (1 - std::cos(tc));
      p.emplace_back(x, y, 0.0);
    }
    const double s0 = 0.8 / length(p);
    for (auto& q : p) q = Eigen::Vector3d(0.6 + s0 * q.x() - 0.1, s0 * q.y() - 0.08, 0.005);
    const auto xs = find_self_crossings(p);
    REQUIRE(xs.size() == 1);
    for (std::size_t i = xs[0].second_chord - 12; i <= xs[0].second_chord + 13; ++i) {
      const double d = (p[i].head<2>() - xs[0].point).norm();
      p[i].z() = 0.004 + 0.008 * std::exp(-d * d / (2 * 0.012 * 0.012)) + 0.001;
    }
    ropes.push_back(p);
  }
  for (const auto& start : ropes) {
    mujoco_world_config cfg;
    cfg.with_arms = false;
    mujoco_world w(cfg);
    w.place_rope(start);
    const pdata before = w.rope_pdata();
    w.advance(1.0);  // dropped (2 mm) and settled
    const pdata settled = w.rope_pdata();
    CHECK(settled == before);
    CHECK(w.run_integrity().ok());
    CAPTURE(w.run_integrity().min_gap_radii);
    const auto p0 = w.centreline();
    w.advance(2.0);  // left alone
    CHECK(w.rope_pdata() == settled);
    const auto p1 = w.centreline();
    double moved = 0;
    for (std::size_t i = 0; i < p0.size(); ++i) moved = std::max(moved, (p1[i] - p0[i]).norm());
    CHECK(moved < 0.002);
    for (const auto& q : p1) CHECK(q.z() < 0.02);
  }
}

TEST_CASE("mujoco world: the same seed gives the same rope", "[mujoco]") {
  mujoco_world_config cfg;
  cfg.with_arms = false;
  const auto run = [&](std::uint64_t seed) {
    mujoco_world w(cfg);
    w.place_rope(random_rope({}, seed));
    w.advance(0.3);
    return w.centreline();
  };
  CHECK(run(3) == run(3));
  CHECK(run(3) != run(4));
}
