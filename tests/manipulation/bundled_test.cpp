// The bundled overhand and figure-eight demonstrations executed in the default workcell: every
// step's present frame (the 0.8 m rope in the work area) read by the vision pipeline, and every
// step gives reachable commands and trajectories that pass the checks, the arms carrying on from
// where the previous step left them.
#include <catch2/catch.hpp>

#include "kpo/vision.hpp"
#include "manipulation_fixtures.hpp"

namespace {

void run_demo(const kpo::demonstration& d) {
  const kpo::workcell cell = kpo::default_workcell();
  const kpo::test::workcell_demo w =
      kpo::test::workcell_scale(d, kpo::bundled_demonstration_options());
  Eigen::VectorXd qm = cell.main.home, qh = cell.helper.home;
  int under_too_close = 0, under_clear = 0;
  for (std::size_t i = 0; i < w.pl.steps.size(); ++i) {
    CAPTURE(i + 1);
    kpo::pipeline_options po;
    po.start = w.start_tips[i];
    const kpo::kdata present = kpo::extract_kdata(w.frames[i].image.view(), w.cam, po);
    REQUIRE(kpo::kdata_to_pdata(present) == w.pl.states[i].p);
    // the rope lies in the work area and is 0.8 m long (to the vision's accuracy)
    for (const kpo::kpoint& p : present.points) CHECK(cell.area.contains(p.table));
    CHECK(kpo::rope_length(present) == Approx(0.8).epsilon(0.03));
    const double r = d.rope_radius * w.scale;
    const kpo::frame_heights fh{w.frames[i].image.view(), w.cam, r, r};
    const kpo::step_plan sp =
        kpo::plan_step_motion(w.pl, static_cast<int>(i + 1), present, fh, cell, qm, qh);
    INFO(sp.failure());
    const bool under = w.pl.steps[i].cross->direction == kpo::level::lower;
    // Every step keeps the arms 2 cm apart, the under-crossings (lift and swing aside)
    // included (regression: all of them were refused arms_too_close under the arch
    // choreography).
    if (under && sp.status == kpo::step_status::arms_too_close) ++under_too_close;
    REQUIRE(sp.ok());
    CHECK(std::min(sp.motion.clearance.min_link, sp.motion.clearance.min_hand) >= 0.02);
    under_clear += under;
    for (std::size_t a = 0; a < 2; ++a) {
      const kpo::arm_id arm = a == 0 ? kpo::arm_id::main : kpo::arm_id::helper;
      if (sp.motion.hands[a].poses.empty()) continue;
      const auto c = kpo::check_trajectory(cell.arm(arm).model, sp.motion.paths[a].trajectory,
                                           sp.motion.hands[a].poses, true);
      CHECK(c.within_limits);
      CHECK(c.within_speeds);
      CHECK(c.max_position_error < 1e-3);
    }
    for (const kpo::motion_action& a : sp.motion.actions)
      if (const auto* t = std::get_if<kpo::joint_trajectory>(&a.what))
        (a.arm == kpo::arm_id::main ? qm : qh) = t->q.back();
  }
  WARN("under-crossing steps: " << under_clear << " clear, " << under_too_close << " arms too close");
}

}  // namespace

TEST_CASE("bundled overhand plan: commands for every step in the default workcell",
          "[manipulation][bundled]") {
  run_demo(kpo::overhand_demonstration());
}

TEST_CASE("bundled figure-eight plan: commands for every step in the default workcell",
          "[manipulation][bundled]") {
  run_demo(kpo::figure_eight_demonstration());
}
