// The pictures of docs/simulation.md: with KPO_SIM_PICTURES=<dir> in the environment this writes
// sim_*.png there (workcell views drawn from MuJoCo's geoms, camera frames); without it the
// case only checks the drawing on one small view.
#include <algorithm>
#include <catch2/catch.hpp>
#include <cmath>
#include <cstdlib>
#include <limits>
#include <string>

#include "kpo/sim/mujoco/camera.hpp"
#include "kpo/sim/mujoco/world.hpp"
#include "kpo/vision/image.hpp"
#include "support.hpp"
#if __has_include(<png.h>)
#include "kpo/io/png.hpp"
#define KPO_MJ_PNG 1
#endif

using namespace kpo;
using namespace kpo::test_mj;

namespace {

// An orthographic drawing of the world's capsules and boxes: pixel (u, v) is the point
// lo + s·(u·e1 − v·e2) (+ any multiple of e3); e3 points towards the viewer; nearest wins.
image_u8 draw(const mujoco_world& w, const Eigen::Vector3d& e1, const Eigen::Vector3d& e2,
              const Eigen::Vector3d& e3, const Eigen::Vector2d& lo, double s, int width,
              int height) {
  const mjModel* m = w.model();
  const mjData* d = w.data();
  image_u8 img(width, height, 3, 255);
  std::vector<double> depth(static_cast<std::size_t>(width * height),
                            -std::numeric_limits<double>::infinity());
  for (int g = 0; g < m->ngeom; ++g) {
    const int type = m->geom_type[g];
    if (type != mjGEOM_CAPSULE && type != mjGEOM_BOX && type != mjGEOM_PLANE) continue;
    const Eigen::Vector3d c(d->geom_xpos[3 * g], d->geom_xpos[3 * g + 1], d->geom_xpos[3 * g + 2]);
    Eigen::Matrix3d r;
    const mjtNum* x = d->geom_xmat + 9 * g;
    r << x[0], x[1], x[2], x[3], x[4], x[5], x[6], x[7], x[8];
    const double* sz = m->geom_size + 3 * g;
    const float* rgba = m->geom_rgba + 4 * g;
    for (int v = 0; v < height; ++v)
      for (int u = 0; u < width; ++u) {
        const Eigen::Vector2d q(lo.x() + s * u, lo.y() - s * v);
        const Eigen::Vector3d l0 = q.x() * e1 + q.y() * e2;
        double z = -std::numeric_limits<double>::infinity();
        if (type == mjGEOM_PLANE) {
          if (std::abs(e3.z()) > 0.5)
            z = -10;  // the table under everything
          else if (l0.z() < 0 && l0.z() > -0.02)
            z = 10;  // its edge in a side view
        } else if (type == mjGEOM_CAPSULE) {
          const Eigen::Vector3d a = c - sz[1] * r.col(2), b = c + sz[1] * r.col(2);
          const Eigen::Vector2d a2(a.dot(e1), a.dot(e2)), b2(b.dot(e1), b.dot(e2));
          const Eigen::Vector2d ab = b2 - a2;
          const double t = ab.squaredNorm() > 0
                               ? std::clamp((q - a2).dot(ab) / ab.squaredNorm(), 0.0, 1.0)
                               : 0.0;
          const double dist = (q - (a2 + t * ab)).norm();
          if (dist <= sz[0]) z = (a + t * (b - a)).dot(e3) + std::sqrt(sz[0] * sz[0] - dist * dist);
        } else {
          const Eigen::Vector3d o = r.transpose() * (l0 - c), dir = r.transpose() * e3;
          double s0 = -1e9, s1 = 1e9;
          bool hit = true;
          for (int i = 0; i < 3 && hit; ++i) {
            if (std::abs(dir(i)) < 1e-12) {
              hit = std::abs(o(i)) <= sz[i];
            } else {
              double t0 = (-sz[i] - o(i)) / dir(i), t1 = (sz[i] - o(i)) / dir(i);
              if (t0 > t1) std::swap(t0, t1);
              s0 = std::max(s0, t0);
              s1 = std::min(s1, t1);
              hit = s0 <= s1;
            }
          }
          if (hit) z = s1;
        }
        const std::size_t i = static_cast<std::size_t>(v * width + u);
        if (z > depth[i]) {
          depth[i] = z;
          const double shade = type == mjGEOM_PLANE ? 1.0 : 0.75 + 0.25 * std::tanh(4 * z);
          for (int ch = 0; ch < 3; ++ch)
            img(u, v, ch) =
                static_cast<std::uint8_t>(std::clamp(255.0 * rgba[ch] * shade, 0.0, 255.0));
        }
      }
  }
  return img;
}

// Every second pixel of an RGB image (the docs' pictures stay small).
image_u8 half(const image_u8& f) {
  image_u8 h(f.width() / 2, f.height() / 2, 3);
  for (int y = 0; y < h.height(); ++y)
    for (int x = 0; x < h.width(); ++x)
      for (int c = 0; c < 3; ++c) h(x, y, c) = f(2 * x, 2 * y, c);
  return h;
}

struct views {
  image_u8 top, side;
};
views workcell_views(const mujoco_world& w, double s) {
  const int wt = static_cast<int>(1.6 / s), ht = static_cast<int>(1.0 / s);
  const int hs = static_cast<int>(1.55 / s);
  return {draw(w, Eigen::Vector3d::UnitX(), Eigen::Vector3d::UnitY(), Eigen::Vector3d::UnitZ(),
               {-0.2, 0.5}, s, wt, ht),
          draw(w, Eigen::Vector3d::UnitX(), Eigen::Vector3d::UnitZ(), -Eigen::Vector3d::UnitY(),
               {-0.2, 1.5}, s, wt, hs)};
}

}  // namespace

TEST_CASE("mujoco pictures: the workcell drawings and camera frames of docs/simulation.md",
          "[mujoco]") {
  const char* dir = std::getenv("KPO_SIM_PICTURES");
  mujoco_world w;
  w.place_rope(c_shape());
  w.advance(0.3);
  if (!dir) {
    // The drawing sees the rope lying on the table in the top view.
    const views v = workcell_views(w, 0.02);
    bool rope = false;
    for (int y = 0; y < v.top.height(); ++y)
      for (int x = 0; x < v.top.width(); ++x)
        rope = rope || (v.top(x, y, 0) > 150 && v.top(x, y, 2) < 80);
    CHECK(rope);
    return;
  }
#ifdef KPO_MJ_PNG
  const std::string out(dir);
  mujoco_top_camera cam(w);
  const auto save = [&](const std::string& name, const views& v) {
    write_png(out + "/sim_" + name + "_top.png", v.top.view());
    write_png(out + "/sim_" + name + "_side.png", v.side.view());
  };
  save("workcell", workcell_views(w, 0.0025));
  write_png(out + "/sim_frame_start.png", half(cam.render_now().image.rgb).view());
  // Over: mid-move and after.
  const arm_id a = arm_id::main, h = arm_id::helper;
  const auto [g, yaw] = rope_at(w, 0.02);
  REQUIRE(pick(w, a, g, yaw).holding);
  const Eigen::Vector3d d(0.60, -0.20, g.z());
  run(w, a,
      line_path(w, a, {g + Eigen::Vector3d(0, 0, 0.10), Eigen::Vector3d(0.55, -0.05, 0.1)}, yaw));
  save("over_mid", workcell_views(w, 0.0025));
  write_png(out + "/sim_frame_over_mid.png", half(cam.render_now().image.rgb).view());
  run(w, a, line_path(w, a, {d + Eigen::Vector3d(0, 0, 0.10), d}, yaw));
  w.gripper(a, gripper_action::open);
  run(w, a, line_path(w, a, {d + Eigen::Vector3d(0, 0, 0.25)}, yaw));
  run(w, a, joint_move(w, a, pa10::joint_vector::Zero()));
  w.advance(0.3);
  const auto f = cam.next();
  REQUIRE(f);
  write_png(out + "/sim_frame_over_end.png", half(f->rgb).view());
  // Under: the helper holds up a strand, the main arm drags the end below it.
  mujoco_world u;
  u.place_rope(c_shape());
  u.advance(0.3);
  const auto [g2, yaw2] = rope_at(u, 0.02);
  // The main arm gets ready first: from upright its swing would pass the helper's forearm.
  run(u, a, joint_move(u, a, ready(u, a, g2 + Eigen::Vector3d(0, 0, 0.25), yaw2)));
  const auto [hg, hyaw] = rope_at(u, 0.28 + std::numbers::pi * 0.10 + 0.10);
  REQUIRE(pick(u, h, hg, hyaw).holding);
  run(u, h, line_path(u, h, {hg + Eigen::Vector3d(0, 0, 0.06)}, hyaw, 0.05));
  REQUIRE(pick(u, a, g2, yaw2).holding);
  run(u, a,
      line_path(u, a,
                {g2 + Eigen::Vector3d(0, 0, 0.006), Eigen::Vector3d(0.50, -0.07, g2.z() + 0.006)},
                yaw2));
  save("under_mid", workcell_views(u, 0.0025));
#else
  WARN("no libpng: pictures not written");
#endif
}
