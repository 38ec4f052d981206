#include "kpo/sim/mujoco/rope_in_state.hpp"

#include <catch2/catch.hpp>
#include <string>
#include <vector>

#include "kpo/core/random.hpp"
#include "kpo/manipulation/workcell.hpp"
#include "kpo/sim/mujoco/world.hpp"

using namespace kpo;

namespace {

// Places a rope in `state`, checks the placed and the settled rope read back as `state`, stay
// in the work area and keep their integrity.
void check_settles_in(mujoco_world& w, const pdata& state, random_seed seed,
                      std::span<const demonstration> sources = {}) {
  INFO("state " << state.to_string() << ", seed " << seed);
  const std::vector<Eigen::Vector3d> rope = random_rope_in_state(w.config(), state, seed, sources);
  const work_area& a = w.config().area;
  for (const auto& p : rope) REQUIRE(a.contains(p.head<2>()));
  w.place_rope(rope);
  CHECK(w.rope_pdata() == state);
  CHECK(w.integrity().min_gap_radii >= 1.6);
  w.advance(0.4);
  CHECK(w.rope_pdata() == state);
  const rope_integrity r = w.run_integrity();
  INFO("length error " << r.length_error << ", gap " << r.min_gap_radii << " radii");
  CHECK(r.ok());
  for (const auto& p : w.centreline()) CHECK(a.contains(p.head<2>(), w.config().rope.radius()));
}

// The default rope alone, in 64 links (12.5 mm): knots need links of about 1.5 diameters.
mujoco_world_config rope_alone() {
  mujoco_world_config c;
  c.with_arms = false;
  c.rope.links = 64;
  return c;
}

}  // namespace

TEST_CASE("mujoco rope in state: every state of the overhand and figure-eight settles in it",
          "[mujoco]") {
  mujoco_world w(rope_alone());
  random_seed seed = 11;
  for (const demonstration& d : {overhand_demonstration(), figure_eight_demonstration()})
    for (const demonstration_state& s : d.states) check_settles_in(w, s.p, seed++);
}

TEST_CASE("mujoco rope in state: states of a random demonstration given as a source", "[mujoco]") {
  mujoco_world w(rope_alone());
  const demonstration d = random_demonstration(2, world_demonstration_options(w.config()), 5);
  const std::span<const demonstration> src(&d, 1);
  for (std::size_t i = 1; i < d.states.size(); ++i) check_settles_in(w, d.states[i].p, 40 + i, src);
}

TEST_CASE("mujoco rope in state: reproducible, and random in pose", "[mujoco]") {
  const mujoco_world_config c = rope_alone();
  const pdata p = overhand_demonstration().states.back().p;
  const auto a = random_rope_in_state(c, p, 3), b = random_rope_in_state(c, p, 3),
             e = random_rope_in_state(c, p, 4);
  CHECK(a == b);
  CHECK((a.front() - e.front()).norm() > 1e-6);
}

TEST_CASE("mujoco rope in state: a state it cannot lay out is a named error", "[mujoco]") {
  const mujoco_world_config c = rope_alone();
  // The figure-eight's last state with every passage's level swapped: no bundled state.
  const pdata f = figure_eight_demonstration().states.back().p;
  std::vector<int> attr;
  for (int i = 1; i <= f.size(); ++i) attr.push_back(attr_code(opposite(f.vertical(i)), f.sign(i)));
  const pdata mirrored = pdata::from_columns(f.sigma_row(), attr);
  CHECK_THROWS_WITH(random_rope_in_state(c, mirrored, 1),
                    Catch::Contains("no layout of the state"));
  // A work area too small for the loop.
  mujoco_world_config small = c;
  small.area = {0.5, 0.6, -0.05, 0.05};
  CHECK_THROWS_AS(random_rope_in_state(small, overhand_demonstration().states[1].p, 1),
                  invalid_input);
  // 32 links of 25 mm (not the default 64 of 12.5 mm) cannot follow the overhand's crossings.
  mujoco_world_config coarse = c;
  coarse.rope.links = 32;
  CHECK_THROWS_WITH(random_rope_in_state(coarse, overhand_demonstration().states.back().p, 1),
                    Catch::Contains("too tight"));
}

TEST_CASE("mujoco world from a workcell: the simulated hands are the planner's", "[mujoco]") {
  const workcell cell = default_workcell();
  const mujoco_world_config c = mujoco_world_config::from(cell);
  const mujoco_world_config d;
  // The default world is the default workcell.
  for (const auto& [arm, id] :
       {std::pair{&d.main, arm_id::main}, std::pair{&d.helper, arm_id::helper}}) {
    CHECK(arm->kinematics.base.isApprox(cell.arm(id).base, 1e-12));
    CHECK(arm->kinematics.tool.isApprox(cell.arm(id).tool, 1e-12));
  }
  CHECK(d.area == cell.area);
  CHECK(d.rope.length == cell.rope_length);
  CHECK(d.rope.diameter == 2 * cell.rope_radius);
  CHECK(c.rope.links == d.rope.links);
  random_engine rng(17);
  for (int trial = 0; trial < 4; ++trial) {
    mujoco_world_config t = c;
    t.rope.links = 16;  // the hands' poses do not depend on the rope; each world is compiled
    pa10::joint_vector q[2];
    for (int a = 0; a < 2; ++a) {
      const pa10_parameters& k = (a == 0 ? t.main : t.helper).kinematics;
      for (std::size_t j = 0; j < 7; ++j)
        q[a](static_cast<Eigen::Index>(j)) = rng.uniform(0.9 * k.lower[j], 0.9 * k.upper[j]);
      (a == 0 ? t.main : t.helper).initial = q[a];
    }
    mujoco_world w(t);
    for (const arm_id id : {arm_id::main, arm_id::helper}) {
      const Eigen::Isometry3d want = cell.arm(id).model.forward(q[id == arm_id::main ? 0 : 1]);
      CHECK((w.tool_pose(id).matrix() - want.matrix()).cwiseAbs().maxCoeff() < 1e-9);
    }
  }
  // The world starts at the cell's home joints.
  mujoco_world_config hc = c;
  hc.rope.links = 16;
  mujoco_world home(hc);
  CHECK((home.joints(arm_id::helper) - cell.helper.home).norm() < 1e-12);
}

TEST_CASE("mujoco world: arm names must be safe MJCF names", "[mujoco]") {
  for (const std::string bad : {"", "a\"b", "a b", "main_2", "1arm", "rope", "<x>"}) {
    mujoco_world_config c;
    c.helper.name = bad;
    INFO("name '" << bad << "'");
    CHECK_THROWS_WITH(validate(c), Catch::Contains("helper.name"));
  }
  mujoco_world_config c;
  c.helper.name = "main";
  CHECK_THROWS_WITH(validate(c), Catch::Contains("distinct"));
  c.helper.name = "left-arm2";
  CHECK_NOTHROW(validate(c));
}
