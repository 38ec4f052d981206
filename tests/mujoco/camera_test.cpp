#include "kpo/sim/mujoco/camera.hpp"

#include <catch2/catch.hpp>

#include "kpo/geometry/centreline.hpp"
#include "kpo/geometry/kdata_to_pdata.hpp"
#include "kpo/sim/mujoco/world.hpp"
#include "kpo/vision/pipeline.hpp"
#include "support.hpp"

using namespace kpo;
using namespace kpo::test_mj;

// One drag for two properties: an end dragged over the rope at lift height makes exactly one
// new crossing with the dragged part on top (read from the simulator's centreline), and the
// camera's frame after the arm retreats gives the vision pipeline that same P-data.
TEST_CASE(
    "mujoco camera: an end dragged over the rope at lift height crosses it on top and the "
    "camera's frame shows that crossing",
    "[mujoco]") {
  mujoco_world w = c_world();
  mujoco_top_camera cam(w);
  const arm_id a = arm_id::main;
  const auto [g, yaw] = rope_at(w, 0.02);
  REQUIRE(pick(w, a, g, yaw).holding);
  const Eigen::Vector3d d(0.60, -0.20, g.z());
  run(w, a,
      line_path(w, a, {g + Eigen::Vector3d(0, 0, 0.10), d + Eigen::Vector3d(0, 0, 0.10), d}, yaw));
  // The hand is over the table: the camera refuses and names it.
  CHECK_THROWS_WITH(cam.next(), Catch::Contains("main arm"));
  w.gripper(a, gripper_action::open);
  run(w, a, line_path(w, a, {d + Eigen::Vector3d(0, 0, 0.10)}, yaw));
  run(w, a, joint_move(w, a, pa10::joint_vector::Zero()));  // upright, out of view
  // The simulator's rope: one crossing, the dragged part (the start terminal's) the earlier
  // passage and on top.
  const auto p = w.centreline();
  const auto xs = find_self_crossings(p);
  REQUIRE(xs.size() == 1);
  CHECK(xs[0].first_chord < p.size() / 4);  // within the start terminal's quarter
  CHECK(xs[0].first_z > xs[0].second_z);
  CAPTURE(w.run_integrity().min_gap_radii, w.run_integrity().length_error,
          w.run_integrity().gap_link_a, w.run_integrity().gap_link_b);
  CHECK(w.run_integrity().ok());
  REQUIRE_FALSE(cam.occlusion());
  const auto f = cam.next();
  REQUIRE(f);
  // The exact rope mask covers about length x diameter.
  long rope_px = 0;
  const auto& m = cam.last_render().rope_mask;
  for (int y = 0; y < m.height(); ++y)
    for (int x = 0; x < m.width(); ++x) rope_px += m(x, y) != 0;
  CHECK(rope_px == Approx(0.8 * 0.008 / 1e-6).epsilon(0.15));
  // The vision pipeline reads the frame with the camera model as it is and finds the
  // simulator's P-data.
  const kpo::frame bg = cam.background(1);
  pipeline_options opt;
  opt.background = bg.view();
  opt.start = w.centreline().front().head<2>();
  const kdata seen = extract_kdata(f->view(), cam.camera_model(), opt);
  CHECK(kdata_to_pdata(seen) == w.rope_pdata());
}
