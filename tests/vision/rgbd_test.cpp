// The RGB-D front end (docs/vision.md#rgbd): the pinhole camera model, the table plane fit, the
// frame checks, and the whole chain from a simulated oblique camera (kpo/sim/rgbd_renderer.hpp)
// to exact P-data. The acceptance count (≥ 500 frames) is example 24.
#include <catch2/catch.hpp>
#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <numbers>
#include <string>
#include <vector>

#include "kpo/core/random.hpp"
#include "kpo/geometry/kdata_to_pdata.hpp"
#include "kpo/sim/rgbd_renderer.hpp"
#include "kpo/sim/rope_generator.hpp"
#include "kpo/sim/rope_renderer.hpp"
#include "kpo/vision/pinhole_camera.hpp"
#include "kpo/vision/pipeline.hpp"
#include "kpo/vision/plane_fit.hpp"
#include "kpo/vision/rgbd_frame.hpp"

using Catch::Matchers::Contains;

namespace {

constexpr double deg = std::numbers::pi / 180;

kpo::pinhole_intrinsics distorted_intrinsics() {
  kpo::pinhole_intrinsics k;
  k.fx = 610, k.fy = 605, k.cx = 322.5, k.cy = 236.0;
  k.k1 = -0.08, k.k2 = 0.03, k.p1 = 0.001, k.p2 = -0.0015, k.k3 = -0.004;
  return k;
}

kpo::pinhole_camera tilted(double tilt, double dist, double azimuth,
                           const kpo::pinhole_intrinsics& k = distorted_intrinsics(),
                           kpo::depth_format f = kpo::depth_format::uint16) {
  const Eigen::Vector3d eye(dist * std::sin(tilt) * std::cos(azimuth),
                            dist * std::sin(tilt) * std::sin(azimuth), dist * std::cos(tilt));
  return kpo::pinhole_camera(k, kpo::pinhole_camera::look_at(eye, Eigen::Vector3d::Zero()), f);
}

}  // namespace

TEST_CASE("pinhole: projection and undistortion are inverse over the image",
          "[vision][rgbd][property]") {
  const kpo::pinhole_camera cam = tilted(20 * deg, 0.8, 0.3);
  kpo::random_engine rng(5);
  for (int i = 0; i < 200; ++i) {
    const Eigen::Vector2d px(rng.uniform(-0.5, 639.5), rng.uniform(-0.5, 479.5));
    CAPTURE(px.transpose());
    const double z = rng.uniform(0.3, 2.0);
    const Eigen::Vector3d p = cam.back_project(px, z);
    CHECK(p.z() == z);
    CHECK((cam.project(p) - px).norm() < 1e-8);
  }
  // Worked example without distortion: the principal point looks along the optical axis.
  kpo::pinhole_intrinsics k;
  const kpo::pinhole_camera plain(k, kpo::pinhole_camera::looking_down(1.0));
  CHECK((plain.back_project({319.5, 239.5}, 1.0) - Eigen::Vector3d(0, 0, 1)).norm() < 1e-15);
  CHECK((plain.project({0.1, -0.05, 1.0}) - Eigen::Vector2d(319.5 + 60, 239.5 - 30)).norm() <
        1e-12);
  // looking_down: camera x = table x, camera y = table −y.
  const Eigen::Vector3d t = plain.pose() * Eigen::Vector3d(0.1, 0.2, 1.0);
  CHECK((t - Eigen::Vector3d(0.1, -0.2, 0.0)).norm() < 1e-15);
}

TEST_CASE("pinhole: look_at points the optical axis at the target", "[vision][rgbd][example]") {
  const kpo::pinhole_camera cam = tilted(35 * deg, 1.2, 2.0);
  const Eigen::Vector3d target_c = cam.pose().inverse() * Eigen::Vector3d::Zero();
  CHECK(target_c.head<2>().norm() < 1e-12);
  CHECK(target_c.z() == Approx(1.2));
  CHECK(cam.pose().linear().determinant() == Approx(1.0));
  // The optical axis makes the tilt with the table's −z.
  CHECK(std::acos(-cam.pose().linear()(2, 2)) == Approx(35 * deg));
}

TEST_CASE("pinhole: bad intrinsics and poses are named", "[vision][rgbd][error]") {
  const Eigen::Isometry3d down = kpo::pinhole_camera::looking_down(1.0);
  kpo::pinhole_intrinsics k;
  k.fx = 0;
  CHECK_THROWS_WITH(kpo::pinhole_camera(k, down), Contains("fx 0 is not a focal length"));
  k = {};
  k.cx = 5000;
  CHECK_THROWS_WITH(kpo::pinhole_camera(k, down), Contains("cx 5000 is not a principal point"));
  k = {};
  k.width = 1;
  CHECK_THROWS_WITH(kpo::pinhole_camera(k, down), Contains("image size 1x480"));
  k = {};
  k.k1 = -3;  // folds over well inside the image corners
  CHECK_THROWS_WITH(kpo::pinhole_camera(k, down), Contains("distortion"));
  k = {};
  CHECK_THROWS_WITH(kpo::pinhole_camera(k, down, kpo::depth_format::uint16, 0),
                    Contains("depth_scale 0"));
  Eigen::Isometry3d bad = down;
  bad.linear()(0, 0) = 2;
  CHECK_THROWS_WITH(kpo::pinhole_camera(k, bad), Contains("the pose's rotation is not a rotation"));
  bad = down;
  bad.translation().z() = -0.5;
  CHECK_THROWS_WITH(kpo::pinhole_camera(k, bad), Contains("not above the table"));
  bad = Eigen::Isometry3d::Identity();  // optical axis along table +z: looks up
  bad.translation().z() = 1;
  CHECK_THROWS_WITH(kpo::pinhole_camera(k, bad), Contains("does not look down at the table"));
  CHECK_THROWS_AS(kpo::pinhole_camera(k, bad), kpo::invalid_image);
}

TEST_CASE("plane fit: a tilted, noisy table with a rope on it is recovered",
          "[vision][rgbd][property]") {
  kpo::random_engine rng(17);
  for (int trial = 0; trial < 5; ++trial) {
    const double a = rng.uniform(0, 10) * deg, b = rng.uniform(0, 2 * std::numbers::pi);
    const Eigen::Vector3d n(std::sin(a) * std::cos(b), std::sin(a) * std::sin(b), std::cos(a));
    const double d = rng.uniform(-0.02, 0.02);
    const Eigen::Vector3d u = n.unitOrthogonal(), v = n.cross(u);
    std::vector<Eigen::Vector3d> pts;
    std::vector<double> z;
    for (int i = 0; i < 20000; ++i) {
      const double depth = rng.uniform(0.6, 1.1);
      const double sigma = 0.002 * depth * depth;
      Eigen::Vector3d p = d * n + rng.uniform(-0.3, 0.3) * u + rng.uniform(-0.3, 0.3) * v;
      if (i % 10 == 0) p += rng.uniform(0.006, 0.02) * n;  // the rope: 10 % above the table
      p += sigma * rng.normal() * n;
      pts.push_back(p);
      z.push_back(depth);
    }
    CAPTURE(trial, a / deg, d);
    const kpo::table_plane p = kpo::fit_table_plane(pts, z);
    CHECK(std::acos(std::min(1.0, p.normal.dot(n))) < 0.05 * deg);
    CHECK(std::abs(p.offset - d) < 2e-4);
    CHECK(p.tilt == Approx(a).margin(0.05 * deg));
    CHECK(p.rms < 0.002);
    CHECK(p.noise_a == Approx(0.002).epsilon(0.15));
    CHECK(p.inliers > 17000);  // the table's 18000 points, minus its 3σ tails
    CHECK(p.inliers < 18100);  // and almost none of the rope
    // The fitted frame puts the plane at z = 0.
    const Eigen::Vector3d on = p.offset * p.normal + 0.1 * p.normal.unitOrthogonal();
    const Eigen::Vector3d q = p.nominal_to_fitted * on;
    CHECK(std::abs(q.z()) < 1e-12);
  }
}

TEST_CASE("plane fit: no table is a named error", "[vision][rgbd][error]") {
  std::vector<Eigen::Vector3d> pts;
  std::vector<double> z;
  CHECK_THROWS_WITH(kpo::fit_table_plane(pts, z), Contains("no table: only 0 pixels have depth"));
  kpo::random_engine rng(3);
  for (int i = 0; i < 5000; ++i) {  // clutter: points anywhere in a 1 m box
    pts.emplace_back(rng.uniform(-0.5, 0.5), rng.uniform(-0.5, 0.5), rng.uniform(-0.5, 0.5));
    z.push_back(1.0);
  }
  CHECK_THROWS_WITH(kpo::fit_table_plane(pts, z),
                    Contains("no table: the largest plane within 20° of the camera file's table"));
  pts.clear();
  for (int i = 0; i < 5000; ++i)  // a wall: the plane x = 0
    pts.emplace_back(0.0, rng.uniform(-0.5, 0.5), rng.uniform(-0.5, 0.5));
  CHECK_THROWS_AS(kpo::fit_table_plane(pts, z), kpo::invalid_image);
  pts.clear();
  for (int i = 0; i < 5000; ++i)  // a table 30 cm below where the camera file puts it
    pts.emplace_back(rng.uniform(-0.5, 0.5), rng.uniform(-0.5, 0.5), -0.3);
  CHECK_THROWS_WITH(kpo::fit_table_plane(pts, z),
                    Contains("no table: the dominant plane lies -0.3 m from the camera file's table"));
}

TEST_CASE("RGB-D frames of the wrong size or type are named", "[vision][rgbd][error]") {
  const kpo::pinhole_camera cam = tilted(10 * deg, 0.8, 0);
  const kpo::image_u8 rgb(640, 480, 3), grey(640, 480, 1), small(320, 240, 3);
  const kpo::image_u16 d16(640, 480), d16_small(320, 240), d16_3(640, 480, 3);
  const kpo::image<float> d32(640, 480);
  CHECK_NOTHROW(kpo::validate_rgbd({rgb.view(), d16.view(), {}}, cam));
  CHECK_THROWS_WITH(kpo::validate_rgbd({small.view(), d16.view(), {}}, cam),
                    Contains("the colour image is 320x240 but the camera is 640x480"));
  CHECK_THROWS_WITH(kpo::validate_rgbd({grey.view(), d16.view(), {}}, cam),
                    Contains("the colour image has 1 channel(s), expected 3"));
  CHECK_THROWS_WITH(kpo::validate_rgbd({rgb.view(), d16_small.view(), {}}, cam),
                    Contains("the depth image is 320x240 but the camera is 640x480"));
  CHECK_THROWS_WITH(kpo::validate_rgbd({rgb.view(), d16_3.view(), {}}, cam),
                    Contains("the depth image has 3 channels"));
  CHECK_THROWS_WITH(kpo::validate_rgbd({rgb.view(), {}, d32.view()}, cam),
                    Contains("the depth image is 32-bit float but the camera's depth format is uint16"));
  const kpo::pinhole_camera camf = tilted(10 * deg, 0.8, 0, distorted_intrinsics(),
                                          kpo::depth_format::float32);
  CHECK_THROWS_WITH(kpo::validate_rgbd({rgb.view(), d16.view(), {}}, camf),
                    Contains("the depth image is 16-bit but the camera's depth format is float32"));
  CHECK_THROWS_WITH(kpo::validate_rgbd({rgb.view(), {}, {}}, camf),
                    Contains("the depth image is empty"));
  // All depth missing: no table.
  const kpo::table_grid grid = kpo::default_table_grid(cam, 0.002);
  CHECK_THROWS_WITH(kpo::rgbd_to_frame({rgb.view(), d16.view(), {}}, cam, grid),
                    Contains("no table: only 0 pixels have depth"));
}

TEST_CASE("simulated oblique RGB-D frames give the exact P-data, the plane corrects the mount",
          "[vision][rgbd][render]") {
#if defined(__SANITIZE_ADDRESS__)
  const int frames = 2;  // the sanitizer build is ~10x slower
#else
  const int frames = 8;
#endif
  kpo::rgbd_workspace ws;
  kpo::pipeline_workspace pws;
  int run = 0;
  for (int i = 0; run < frames && i < 3 * frames; ++i) {
    kpo::random_engine rng(kpo::splitmix64(700 + static_cast<unsigned>(i)));
    const double tilt = rng.uniform(0, 35) * deg, dist = rng.uniform(0.5, 1.2);
    const auto format = i % 2 == 0 ? kpo::depth_format::uint16 : kpo::depth_format::float32;
    const kpo::pinhole_camera truth = tilted(tilt, dist, rng.uniform(0, 6.28),
                                             distorted_intrinsics(), format);
    Eigen::Isometry3d drift = Eigen::Isometry3d::Identity();  // the camera file is 1.5° off
    drift.linear() = Eigen::AngleAxisd(1.5 * deg, Eigen::Vector3d(1, 1, 0).normalized())
                         .toRotationMatrix();
    drift.translation().z() = 0.004;
    const kpo::pinhole_camera file(truth.intrinsics(), drift * truth.pose(), format);
    const kpo::table_grid grid = kpo::rgbd_work_area(truth, Eigen::Vector2d::Zero(), 4.0 / 3.0,
                                                     0.4, 0.001);
    kpo::rope_generator_config cfg;
    cfg.crossings = i % 5;
    cfg.rope_radius = 0.006;
    const auto g = kpo::try_generate_rope(grid.cam, grid.width, grid.height, cfg,
                                          40 + static_cast<unsigned>(i));
    if (!g) continue;
    ++run;
    kpo::rgbd_render_config look;
    look.depth_noise = rng.uniform(0.001, 0.003);
    const kpo::rgbd_rendered f =
        kpo::rgbd_renderer(truth, look, &ws.rays).render(g->centreline, 5);
    CAPTURE(i, tilt / deg, dist, cfg.crossings);
    const kpo::rgbd_result r = kpo::rgbd_to_frame(f.view(), file, grid, {}, ws);
    // The true table in the camera file's frame.
    const Eigen::Isometry3d m = file.pose() * truth.pose().inverse();
    const Eigen::Vector3d tn = m.linear() * Eigen::Vector3d::UnitZ();
    CHECK(std::acos(std::min(1.0, tn.dot(r.plane.normal))) < 0.05 * deg);
    CHECK(std::abs(tn.dot(m.translation()) - r.plane.offset) < 5e-4);
    CHECK(r.plane.tilt == Approx(1.5 * deg).margin(0.05 * deg));
    kpo::pipeline_options opt;
    opt.start = g->truth_kdata.points.front().table;
    const kpo::kdata k = kpo::extract_kdata(r.top_down.view(), grid.cam, opt, pws);
    CHECK(kpo::kdata_to_pdata(k) == g->truth_pdata);
    // The crossings' 3-D points: on the rope, above the table by one to two rope diameters.
    const auto p3 = kpo::kdata_points_3d(k, r.top_down.view(), grid.cam, 0.003);
    for (std::size_t c = 1; c + 1 < k.points.size(); ++c) {
      REQUIRE(p3[c].has_value());
      CHECK(p3[c]->z() > 0.012);
      CHECK(p3[c]->z() < 0.03);
    }
  }
  CHECK(run == frames);
}

// Regression: the no-data cells (occlusion shadows behind strands, the wedge beside a crossing's
// upper strand) took the colour of the pixel looking at them at a fill height — the strand in
// front — so at tilts above 25° a strand widened into its shadow, joined its neighbour, and the
// frame was rejected ("3 branches meet there"). They now take the colour of what lies beyond the
// shadow (or the table's), never that of the surface standing in front of them.
TEST_CASE("no-data cells behind strands seen from 30-35 degrees get the table's colour",
          "[vision][rgbd][render][regression]") {
  kpo::rgbd_workspace ws;
  for (int i = 0; i < 3; ++i) {
    const double tilt = (30 + 2.5 * i) * deg;
    const kpo::pinhole_camera cam = tilted(tilt, 0.7, 0.8 + 2.1 * i);
    const kpo::table_grid grid =
        kpo::rgbd_work_area(cam, Eigen::Vector2d::Zero(), 4.0 / 3.0, 0.3, 0.001);
    kpo::rope_generator_config cfg;
    cfg.crossings = 1 + i % 2;
    cfg.rope_radius = 0.007;
    const auto g = kpo::try_generate_rope(grid.cam, grid.width, grid.height, cfg,
                                          60 + static_cast<unsigned>(i));
    REQUIRE(g);
    const kpo::rgbd_rendered f = kpo::rgbd_renderer(cam, {}, &ws.rays).render(g->centreline, 3);
    const kpo::rgbd_result r = kpo::rgbd_to_frame(f.view(), cam, grid, {}, ws);
    // The rope's true footprint on the grid.
    kpo::render_config rc;
    rc.width = grid.width;
    rc.height = grid.height;
    const kpo::image_u8 truth = kpo::rope_renderer(grid.cam, rc).render(g->centreline, 1).rope_mask;
    int far = 0, rope_coloured = 0;
    for (int y = 0; y < grid.height; ++y)
      for (int x = 0; x < grid.width; ++x) {
        if (r.coverage(x, y) != 0) continue;
        bool near = false;  // within 2 cells of the true footprint
        for (int dy = -2; dy <= 2 && !near; ++dy)
          for (int dx = -2; dx <= 2 && !near; ++dx)
            near = truth.contains(x + dx, y + dy) && truth(x + dx, y + dy) != 0;
        if (near) continue;
        ++far;
        int d = 0;
        for (int c = 0; c < 3; ++c)
          d = std::max(d, std::abs(int{r.top_down.rgb(x, y, c)} -
                                   int{r.table_rgb[static_cast<std::size_t>(c)]}));
        rope_coloured += d > 40;
      }
    CAPTURE(i, tilt / deg, far, rope_coloured);
    CHECK(far > 500);  // the shadows are there
    // Rope-coloured: 0.7 % at most now; 3.8–5.5 % of them with the old fill.
    CHECK(rope_coloured < far / 50);
    kpo::pipeline_options opt;
    opt.start = g->truth_kdata.points.front().table;
    CHECK(kpo::kdata_to_pdata(kpo::extract_kdata(r.top_down.view(), grid.cam, opt)) ==
          g->truth_pdata);
  }
}

// A lower strand hidden in the occlusion shadow of a crossing's upper strand, at a slant to the
// viewing direction: step 5 c (the colour of what lies beyond, away from the camera) missed it,
// cut the strand and filled the wedge beside it, and these frames of the acceptance count
// (example 24) were rejected ("3 branches meet there", "separate blobs"). Step 5 d continues
// the strand piece that re-emerges beyond the shadow along its own direction to the upper
// strand. Frames 1042 (34.6°, 4 crossings) and 1439 (34.0°, 5 crossings).
TEST_CASE("a lower strand hidden under a slanted crossing is continued along its direction",
          "[vision][rgbd][render][regression]") {
  kpo::rgbd_workspace ws;
  for (const unsigned seed : {1042u, 1439u}) {
    const kpo::rgbd_acceptance_frame a = kpo::rgbd_acceptance_setup(seed, kpo::depth_format::uint16);
    kpo::rope_generator_config cfg;
    cfg.crossings = a.crossings;
    cfg.rope_radius = a.rope_radius;
    const auto g = kpo::try_generate_rope(a.grid.cam, a.grid.width, a.grid.height, cfg, seed);
    REQUIRE(g);
    const kpo::rgbd_rendered f = kpo::rgbd_renderer(a.truth, a.look, &ws.rays).render(g->centreline, 99 + seed);
    kpo::pipeline_options opt;
    opt.start = g->truth_kdata.points.front().table;
    CAPTURE(seed);
    kpo::rgbd_options before;
    before.continue_along_strands = false;
    const kpo::rgbd_result r0 = kpo::rgbd_to_frame(f.view(), a.nominal, a.grid, before, ws);
    CHECK_THROWS_AS(kpo::extract_kdata(r0.top_down.view(), a.grid.cam, opt), kpo::invalid_image);
    const kpo::rgbd_result r = kpo::rgbd_to_frame(f.view(), a.nominal, a.grid, {}, ws);
    CHECK(kpo::kdata_to_pdata(kpo::extract_kdata(r.top_down.view(), a.grid.cam, opt)) ==
          g->truth_pdata);
  }
}
