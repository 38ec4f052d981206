// Renderer: pixels exactly where the tube projects, heights of the tube's top (upper strand
// higher at every crossing), Lambert shading, noise and holes as configured, reproducibility.
#include "kpo/sim/rope_renderer.hpp"

#include <catch2/catch.hpp>
#include <cmath>

#include "kpo/sim/rope_generator.hpp"
#include "sim_checks.hpp"

using Catch::Matchers::Contains;

namespace {

const kpo::camera cam(0.001, Eigen::Vector2d(-0.16, 0.12), 0.0001);

kpo::generated_rope rope(int crossings, double width_px, int w, int h, std::uint64_t seed) {
  kpo::rope_generator_config c;
  c.crossings = crossings;
  c.rope_radius = width_px / 2 * cam.meters_per_pixel();
  return kpo::generate_rope(cam, w, h, c, seed);
}

kpo::render_config quiet(int w, int h) {
  kpo::render_config rc;
  rc.width = w;
  rc.height = h;
  rc.rgb_noise = 0;
  rc.height_noise = 0;
  return rc;
}

}  // namespace

TEST_CASE("rope pixels are exactly where the tube projects", "[sim][renderer][property]") {
  const auto [width_px, crossings] =
      GENERATE(std::pair{6.0, 3}, std::pair{13.0, 2}, std::pair{20.0, 1});
  CAPTURE(width_px, crossings);
  const kpo::generated_rope g = rope(crossings, width_px, 320, 240, 7);
  const kpo::rope_renderer ren(cam, quiet(320, 240));
  const kpo::rendered_frame f = ren.render(g.centreline, 1);
  const double r = g.centreline.radius;
  int rope_pixels = 0;
  for (int y = 0; y < 240; ++y)
    for (int x = 0; x < 320; ++x) {
      const double d =
          kpo_test::distance_to_polyline(g.centreline.points, cam.to_table(Eigen::Vector2d(x, y)));
      const bool in = f.rope_mask(x, y) == 255;
      if (std::abs(d - r) < 1e-9) continue;  // on the boundary: either is right
      CAPTURE(x, y, d / cam.meters_per_pixel());
      REQUIRE(in == (d < r));
      rope_pixels += in ? 1 : 0;
      // the table is 0 high, the rope between its base and its top
      if (!in) REQUIRE(f.image.height(x, y) == 0);
      if (in) REQUIRE(f.image.height(x, y) > 0);
    }
  // area ≈ length · width (+ the two end caps)
  const double len_px = kpo::rope_length(g.truth_kdata) / cam.meters_per_pixel();
  CHECK(rope_pixels < len_px * width_px + 4 * width_px * width_px);
  CHECK(rope_pixels > 0.8 * len_px * width_px);
}

TEST_CASE("heights are the tube's top and the upper strand is higher at every crossing",
          "[sim][renderer][property]") {
  const int crossings = GENERATE(1, 4, 8);
  const std::uint64_t seed = GENERATE(3u, 4u);
  CAPTURE(crossings, seed);
  const kpo::generated_rope g = rope(crossings, 10, 640, 480, seed);
  const kpo::rope_renderer ren(cam, quiet(640, 480));
  const kpo::rendered_frame f = ren.render(g.centreline, 2);
  const double r = g.centreline.radius, hs = cam.height_scale();
  const auto& pts = g.centreline.points;
  const auto height_at = [&](const Eigen::Vector2d& table) {
    const Eigen::Vector2d px = cam.to_pixel(table);
    return f.image.height(static_cast<int>(std::lround(px.x())),
                          static_cast<int>(std::lround(px.y())));
  };
  const auto point_at = [&](double s) {
    const auto i = static_cast<std::size_t>(std::lround(s / g.centreline.spacing));
    return Eigen::Vector2d(pts[std::min(i, pts.size() - 1)].head<2>());
  };
  for (const auto& x : g.crossings) {
    CAPTURE(x.first_arc, x.second_arc, x.first_upper);
    // at the crossing the top is the upper strand's: 3r + r
    CHECK(height_at(x.point) == Approx(4 * r / hs).margin(1.5));
    // just outside the upper strand's footprint, along each strand
    const double off = (r + 2.5 * cam.meters_per_pixel()) / std::sin(x.angle);
    const double su = x.first_upper ? x.first_arc : x.second_arc;
    const double sl = x.first_upper ? x.second_arc : x.first_arc;
    for (double sgn : {-1.0, 1.0}) {
      const int hu = height_at(point_at(su + sgn * off));
      const int hl = height_at(point_at(sl + sgn * off));
      CHECK(hu > hl);
      CHECK(hl == Approx(2 * r / hs).margin(2));  // the lower strand lies on the table
      CHECK(hu > 3 * r / hs);                     // the upper strand is still lifted
    }
  }
  // where the rope lies on the table and nothing lies on it, its top is one diameter high
  for (std::size_t i = 0; i < pts.size(); i += 25) {
    bool covered = false;
    for (const auto& x : g.crossings)
      covered = covered || (pts[i].head<2>() - x.point).norm() <
                               r / std::sin(x.angle) + 2 * cam.meters_per_pixel();
    if (pts[i].z() == r && !covered)
      CHECK(height_at(pts[i].head<2>()) == Approx(2 * r / hs).margin(1.5));
  }
}

TEST_CASE("Lambert shading and colours", "[sim][renderer][example]") {
  // one straight horizontal rope, light straight from above
  kpo::rope_centreline c;
  c.radius = 0.005;
  c.points = {Eigen::Vector3d(-0.1, 0.0, 0.005), Eigen::Vector3d(0.1, 0.0, 0.005)};
  kpo::render_config rc = quiet(320, 240);
  rc.light = Eigen::Vector3d(0, 0, 1);
  rc.ambient = 0.2;
  rc.table_texture = 0;
  const kpo::rope_renderer ren(cam, rc);
  const kpo::rendered_frame f = ren.render(c, 0);
  // the table: albedo · (ambient + diffuse · 1)
  CHECK(f.image.rgb(10, 10, 0) == 120);
  CHECK(f.image.rgb(10, 10, 2) == 140);
  // on the rope's axis (row v = 120) the normal is up: full albedo
  CHECK(f.image.rgb(160, 120, 0) == 205);
  CHECK(f.image.rgb(160, 120, 1) == 70);
  // 3 px off the axis: n_z = √(1 − 0.36) = 0.8 → 0.2 + 0.8·0.8 = 0.84
  CHECK(f.image.rgb(160, 123, 0) == static_cast<int>(205 * 0.84 + 0.5));
  CHECK(f.image.rgb(160, 117, 0) == static_cast<int>(205 * 0.84 + 0.5));
  CHECK(f.image.height(160, 120) == 100);  // top of a 5 mm rope: 10 mm / 0.1 mm
  CHECK(f.image.height(160, 124) == static_cast<int>(std::lround((0.005 + 0.003) / 0.0001)));
  // texture varies the table by at most its amplitude
  rc.table_texture = 0.1;
  const kpo::rendered_frame t = kpo::rope_renderer(cam, rc).render(c, 0);
  int lo = 255, hi = 0;
  for (int x = 0; x < 320; ++x) {
    lo = std::min(lo, static_cast<int>(t.image.rgb(x, 20, 0)));
    hi = std::max(hi, static_cast<int>(t.image.rgb(x, 20, 0)));
  }
  CHECK(lo >= 108 - 1);
  CHECK(hi <= 132 + 1);
  CHECK(hi - lo > 3);
}

TEST_CASE("sensor noise has the configured spread", "[sim][renderer][property]") {
  const kpo::generated_rope g = rope(2, 12, 320, 240, 11);
  kpo::render_config rc = quiet(320, 240);
  const kpo::rendered_frame clean = kpo::rope_renderer(cam, rc).render(g.centreline, 5);
  rc.rgb_noise = 4.0;
  rc.height_noise = 0.001;  // 1 mm = 10 height units
  const kpo::rendered_frame noisy = kpo::rope_renderer(cam, rc).render(g.centreline, 5);
  double s1 = 0, s2 = 0, h1 = 0, h2 = 0;
  int n = 0, m = 0;
  for (int y = 0; y < 240; ++y)
    for (int x = 0; x < 320; ++x) {
      const double d = noisy.image.rgb(x, y, 1) - clean.image.rgb(x, y, 1);
      s1 += d;
      s2 += d * d;
      ++n;
      if (clean.rope_mask(x, y) == 255) {  // rope pixels: heights far from the 0 clamp
        const double e = (noisy.image.height(x, y) - clean.image.height(x, y)) * cam.height_scale();
        h1 += e;
        h2 += e * e;
        ++m;
      }
    }
  CHECK(std::abs(s1 / n) < 0.1);
  CHECK(std::sqrt(s2 / n) == Approx(4.0).epsilon(0.05));
  CHECK(std::abs(h1 / m) < 1e-4);
  CHECK(std::sqrt(h2 / m) == Approx(0.001).epsilon(0.06));
  CHECK(noisy.rope_mask == clean.rope_mask);  // noise never moves the rope
  // no noise: the image does not depend on the noise seed
  rc.rgb_noise = 0;
  rc.height_noise = 0;
  CHECK(kpo::rope_renderer(cam, rc).render(g.centreline, 1).image ==
        kpo::rope_renderer(cam, rc).render(g.centreline, 2).image);
}

TEST_CASE("missing-depth holes are blobs of the configured size", "[sim][renderer][property]") {
  const kpo::generated_rope g = rope(3, 12, 320, 240, 13);
  kpo::render_config rc = quiet(320, 240);
  const kpo::rendered_frame none = kpo::rope_renderer(cam, rc).render(g.centreline, 9);
  for (int y = 0; y < 240; ++y)
    for (int x = 0; x < 320; ++x) REQUIRE(none.hole_mask(x, y) == 0);
  rc.holes = 25;
  rc.hole_radius_min_px = 2;
  rc.hole_radius_max_px = 5;
  rc.holes_on_rope = 1.0;
  const kpo::rendered_frame f = kpo::rope_renderer(cam, rc).render(g.centreline, 9);
  int hole = 0, hole_on_rope = 0;
  for (int y = 0; y < 240; ++y)
    for (int x = 0; x < 320; ++x) {
      if (f.hole_mask(x, y) == 255) {
        ++hole;
        REQUIRE(f.image.height(x, y) == 0);
        if (f.rope_mask(x, y) == 255) ++hole_on_rope;
        // every hole pixel is within the largest semi-axis of the rope (blobs centred on it)
        const double d = kpo_test::distance_to_polyline(g.centreline.points,
                                                        cam.to_table(Eigen::Vector2d(x, y)));
        REQUIRE(d <= (5.0 + 0.01) * cam.meters_per_pixel());
      } else {
        // outside the holes the height image is untouched
        REQUIRE(f.image.height(x, y) == none.image.height(x, y));
      }
    }
  CHECK(hole <= 25 * static_cast<int>(3.1416 * 5.5 * 5.5));
  CHECK(hole >= 10 * static_cast<int>(3.1416 * 2 * 2));
  CHECK(hole_on_rope > hole / 3);
  CHECK(f.image.rgb == none.image.rgb);  // holes touch only the height image
}

TEST_CASE("renders are reproducible and backgrounds match the table", "[sim][renderer][example]") {
  const kpo::generated_rope g = rope(2, 8, 320, 240, 17);
  kpo::render_config rc;
  rc.width = 320;
  rc.height = 240;
  rc.height_noise = 0.001;
  rc.holes = 5;
  const kpo::rope_renderer ren(cam, rc);
  const kpo::rendered_frame a = ren.render(g.centreline, 42);
  const kpo::rendered_frame b = ren.render(g.centreline, 42);
  CHECK(a.image == b.image);
  CHECK(a.hole_mask == b.hole_mask);
  CHECK_FALSE(ren.render(g.centreline, 43).image == a.image);
  // the reusing overload gives the same result
  kpo::rendered_frame reuse;
  kpo::render_workspace ws;
  ren.render(g.centreline, 7, reuse, ws);
  ren.render(g.centreline, 42, reuse, ws);
  CHECK(reuse.image == a.image);
  CHECK(reuse.rope_mask == a.rope_mask);
  CHECK(reuse.hole_mask == a.hole_mask);
  // without noise the background is the rendered table pixel for pixel
  kpo::render_config q = quiet(320, 240);
  const kpo::rope_renderer qr(cam, q);
  const kpo::frame bg = qr.render_background(0);
  const kpo::rendered_frame f = qr.render(g.centreline, 0);
  for (int y = 0; y < 240; ++y)
    for (int x = 0; x < 320; ++x)
      if (f.rope_mask(x, y) == 0)
        for (int c = 0; c < 3; ++c) REQUIRE(bg.rgb(x, y, c) == f.image.rgb(x, y, c));
  CHECK_NOTHROW(kpo::validate_frame(bg.view()));
}

TEST_CASE("a homography equal to the orthographic map renders the same image",
          "[sim][renderer][example]") {
  const kpo::generated_rope g = rope(2, 9, 200, 150, 21);
  Eigen::Matrix3d hm;
  hm << 0.001, 0, -0.16, 0, -0.001, 0.12, 0, 0, 1;
  const kpo::camera hc = kpo::camera::from_homography(hm, 0.0001);
  const kpo::rendered_frame a = kpo::rope_renderer(cam, quiet(200, 150)).render(g.centreline, 1);
  const kpo::rendered_frame b = kpo::rope_renderer(hc, quiet(200, 150)).render(g.centreline, 1);
  int differ = 0;
  for (int y = 0; y < 150; ++y)
    for (int x = 0; x < 200; ++x) differ += a.rope_mask(x, y) != b.rope_mask(x, y) ? 1 : 0;
  CHECK(differ <= 2);  // only pixels on the boundary up to rounding
}

TEST_CASE("bad render settings and centrelines are rejected", "[sim][renderer][error]") {
  kpo::render_config rc;
  rc.width = 0;
  CHECK_THROWS_WITH(kpo::rope_renderer(cam, rc), Contains("render_config.width"));
  rc = {};
  rc.ambient = 1.5;
  CHECK_THROWS_WITH(kpo::rope_renderer(cam, rc), Contains("ambient"));
  rc = {};
  rc.rope_rgb[1] = 300;
  CHECK_THROWS_WITH(kpo::rope_renderer(cam, rc), Contains("rope_rgb"));
  rc = {};
  rc.hole_radius_min_px = 9;
  rc.hole_radius_max_px = 3;
  CHECK_THROWS_WITH(kpo::rope_renderer(cam, rc), Contains("hole_radius"));
  const kpo::rope_renderer ren(cam, quiet(64, 48));
  kpo::rope_centreline c;
  CHECK_THROWS_WITH(ren.render(c, 0), Contains("empty"));
  c.points = {Eigen::Vector3d(0, 0, 0.004), Eigen::Vector3d(std::nan(""), 0, 0.004)};
  CHECK_THROWS_WITH(ren.render(c, 0), Contains("point 1"));
  c.points = {Eigen::Vector3d(0, 0, 0.004)};
  c.radius = 0;
  CHECK_THROWS_WITH(ren.render(c, 0), Contains("radius"));
  c.radius = 0.004;
  CHECK_NOTHROW(ren.render(c, 0));  // a single point renders as a ball
}
