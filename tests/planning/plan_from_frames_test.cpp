// Planning from rendered frames (docs/planning.md, thesis §5.3): random demonstrations through the
// renderer and the vision pipeline give exactly the generated plans within the parameter
// tolerances; the bundled knots give their plans and knot names; a frame with two ropes and a
// jump of two crossings give clear errors.
#include "kpo/planning/plan_from_frames.hpp"

#include <catch2/catch.hpp>

#include "kpo/sim/demonstration.hpp"
#include "kpo/sim/knot_demonstrations.hpp"
#include "kpo/sim/rope_renderer.hpp"
#include "kpo/testing/plan_check.hpp"

namespace {

kpo::rope_renderer renderer_for(const kpo::demonstration_options& o) {
  kpo::render_config rc;
  rc.width = o.width;
  rc.height = o.height;
  return kpo::rope_renderer(o.cam, rc);
}

std::vector<kpo::frame_view> views_of(const std::vector<kpo::frame>& frames) {
  std::vector<kpo::frame_view> v;
  for (const auto& f : frames) v.push_back(f.view());
  return v;
}

// The first frame's start terminal is the one the demonstration calls so.
kpo::planning_options options_for(const kpo::demonstration& d) {
  kpo::planning_options po;
  po.vision.start = d.states.front().k.points.front().table;
  return po;
}

}  // namespace

TEST_CASE("Rendered random demonstrations give exactly the generated plans",
          "[planning][property]") {
  const kpo::demonstration_options o;
  const kpo::rope_renderer ren = renderer_for(o);
  // Two demonstrations of each length 1..6 (the full acceptance count is examples/31_…).
  for (std::uint32_t seed = 0; seed < 12; ++seed) {
    const int steps = 1 + static_cast<int>(seed % 6);
    CAPTURE(seed, steps);
    const kpo::demonstration d = kpo::random_demonstration(steps, o, seed);
    const auto frames = kpo::render_demonstration(d, ren, 100 * seed);
    const auto r = kpo::plan_from_frames(views_of(frames), o.cam, options_for(d));
    REQUIRE(r.ok());
    CHECK(kpo::plan_mismatch(r.plan, d).value_or("") == "");
  }
}

TEST_CASE("Rendered bundled knots: the overhand is a trefoil, the figure-eight 4_1",
          "[planning][example]") {
  const kpo::demonstration_options o = kpo::bundled_demonstration_options();
  const kpo::rope_renderer ren = renderer_for(o);
  for (const auto& b : kpo::bundled_demonstrations()) {
    CAPTURE(b.name);
    const auto frames = kpo::render_demonstration(b.demo, ren, 7);
    const auto r = kpo::plan_from_frames(views_of(frames), o.cam, options_for(b.demo));
    REQUIRE(r.ok());
    CHECK(kpo::plan_mismatch(r.plan, b.demo).value_or("") == "");
    REQUIRE(r.plan.knot);
    REQUIRE(r.plan.knot->name);
    CHECK(*r.plan.knot->name == b.knot);
    // Every step is a Cross move of the end terminal, as tied.
    for (const auto& st : r.plan.steps) {
      REQUIRE(st.cross);
      CHECK(st.cross->terminal == kpo::rope_terminal::end);
    }
  }
}

TEST_CASE("A frame with two ropes is an error naming the frame", "[planning][error]") {
  const kpo::demonstration_options o;
  const kpo::rope_renderer ren = renderer_for(o);
  const auto a = kpo::random_demonstration(1, o, 4);
  // A second rope: another random rope, shifted clear of the first.
  kpo::rope_centreline other = kpo::centreline_of(kpo::random_demonstration(0, o, 9), 0);
  const kpo::rendered_frame first = ren.render(kpo::centreline_of(a, 0), 1);
  kpo::rendered_frame two = ren.render(kpo::centreline_of(a, 1), 2);
  const kpo::rendered_frame second = ren.render(other, 3);
  // Composite: the second rope drawn over the first frame, but only where the first rope is
  // not (two separate ropes, no crossing between them).
  int added = 0;
  for (int y = 0; y < o.height; ++y)
    for (int x = 0; x < o.width; ++x)
      if (second.rope_mask.view()(x, y) != 0 && two.rope_mask.view()(x, y) == 0) {
        bool near_first = false;
        for (int dy = -12; dy <= 12 && !near_first; ++dy)
          for (int dx = -12; dx <= 12 && !near_first; ++dx)
            near_first = two.rope_mask.view().contains(x + dx, y + dy) &&
                         two.rope_mask.view()(x + dx, y + dy) != 0;
        if (near_first) continue;
        for (int c = 0; c < 3; ++c)
          two.image.rgb.view()(x, y, c) = second.image.rgb.view()(x, y, c);
        two.image.height.view()(x, y) = second.image.height.view()(x, y);
        ++added;
      }
  REQUIRE(added > 1000);
  const std::vector<kpo::frame_view> frames{first.image.view(), two.image.view()};
  CHECK_THROWS_AS(kpo::plan_from_frames(frames, o.cam, options_for(a)), kpo::invalid_image);
  CHECK_THROWS_WITH(kpo::plan_from_frames(frames, o.cam, options_for(a)),
                    Catch::StartsWith("frame 1: "));
}

TEST_CASE("A jump of two crossings between rendered frames is reported with both states",
          "[planning][error]") {
  const kpo::demonstration_options o = kpo::bundled_demonstration_options();
  const kpo::rope_renderer ren = renderer_for(o);
  const auto d = kpo::overhand_demonstration();
  const auto frames = kpo::render_demonstration(d, ren, 3);
  const std::vector<kpo::frame_view> jump{frames[0].view(), frames[1].view(), frames[3].view()};
  const auto r = kpo::plan_from_frames(jump, o.cam, options_for(d));
  REQUIRE_FALSE(r.ok());
  CHECK(r.unexplained->step == 1);
  CHECK(r.unexplained->frame_after == 2);
  CHECK(r.unexplained->before == d.states[1].p);
  CHECK(r.unexplained->after == d.states[3].p);
  CHECK(r.plan.steps.size() == 1);
}
