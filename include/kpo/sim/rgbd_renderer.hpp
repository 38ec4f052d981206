/// @file
/// A simulated RGB-D camera (docs/vision.md#rgbd): ray-casts the rope model of
/// `sim/rope_centreline.hpp` (the tube of capsules the top-down `rope_renderer` draws) and
/// the table through a `pinhole_camera` — pose, intrinsics, distortion — into a colour image
/// and a registered depth image, with depth noise that grows with distance and missing depth
/// at steep angles, at rope edges and at random, plus the exact depth and masks.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <numbers>
#include <string>
#include <vector>

#include "kpo/core/error.hpp"
#include "kpo/core/random.hpp"
#include "kpo/sim/detail/value_noise.hpp"
#include "kpo/sim/rope_centreline.hpp"
#include "kpo/vision/image.hpp"
#include "kpo/vision/pinhole_camera.hpp"
#include "kpo/vision/rgbd_frame.hpp"

namespace kpo {

/// Parameters of `rgbd_renderer`.
struct rgbd_render_config {
  std::array<double, 3> rope_rgb{205, 70, 45};     ///< rope albedo, 0..255 per channel
  std::array<double, 3> table_rgb{120, 130, 140};  ///< table albedo, 0..255 per channel
  double table_texture = 0.10;         ///< relative brightness variation of the table, 0..1
  double table_texture_scale = 0.024;  ///< feature size of the table texture (m)
  std::uint64_t texture_seed = 1;
  Eigen::Vector3d light{0.35, -0.25, 1.0};  ///< towards the light, table frame
  double ambient = 0.4;       ///< ambient share of the lighting, 0..1
  double rgb_noise = 2.0;     ///< σ of Gaussian noise on each colour sample (8-bit levels)
  /// σ of the depth noise at 1 m (m); at depth z it is `depth_noise` · z² (z in m), the law of
  /// structured-light and stereo sensors (disparity noise is constant).
  double depth_noise = 0.002;
  double missing = 0.02;      ///< share of pixels whose depth is missing at random
  /// Surfaces seen at more than this angle between ray and normal give no depth (rad).
  double max_incidence = 75 * std::numbers::pi / 180;
  /// Probability that a pixel beside a depth edge (a 4-neighbour more than `edge_jump` metres
  /// nearer or farther) loses its depth, as stereo and time-of-flight sensors do at silhouettes.
  double edge_dropout = 0.5;
  double edge_jump = 0.004;
};

/// Checks a configuration. @throws invalid_input naming the field.
template <class = void>
inline void validate(const rgbd_render_config& c) {
  const auto bad = [](const char* f, const std::string& why) {
    detail::raise<invalid_input>(std::string("rgbd_render_config.") + f + ": " + why);
  };
  for (double v : c.rope_rgb)
    if (!(v >= 0 && v <= 255)) bad("rope_rgb", "channels must be in 0..255");
  for (double v : c.table_rgb)
    if (!(v >= 0 && v <= 255)) bad("table_rgb", "channels must be in 0..255");
  if (!(c.table_texture >= 0 && c.table_texture <= 1)) bad("table_texture", "must be in 0..1");
  if (!(c.table_texture_scale > 1e-5 && c.table_texture_scale < 100))
    bad("table_texture_scale", "must be in (1e-5, 100) m");
  if (!c.light.allFinite() || !(c.light.norm() > 0)) bad("light", "must be a non-zero vector");
  if (!(c.ambient >= 0 && c.ambient <= 1)) bad("ambient", "must be in 0..1");
  if (!(c.rgb_noise >= 0 && c.rgb_noise < 256)) bad("rgb_noise", "must be in [0, 256)");
  if (!(c.depth_noise >= 0 && c.depth_noise < 0.1)) bad("depth_noise", "must be in [0, 0.1) m");
  if (!(c.missing >= 0 && c.missing <= 1)) bad("missing", "must be in 0..1");
  if (!(c.max_incidence > 0 && c.max_incidence <= std::numbers::pi / 2))
    bad("max_incidence", "must be in (0, π/2]");
  if (!(c.edge_dropout >= 0 && c.edge_dropout <= 1)) bad("edge_dropout", "must be in 0..1");
  if (!(c.edge_jump > 0 && c.edge_jump < 10)) bad("edge_jump", "must be in (0, 10) m");
}

/// A simulated RGB-D frame with its ground truth.
struct rgbd_rendered {
  image_u8 rgb;                 ///< colour, 3 channels
  image_u16 depth_u16;          ///< depth in the camera's units (uint16 cameras)
  image<float> depth_f32;       ///< depth in metres, 0 = no data (float32 cameras)
  image<float> depth_exact;     ///< noise-free depth of every pixel (m), 0 where the ray misses
  image_u8 rope_mask;           ///< 255 where the ray meets the rope first
  image_u8 missing_mask;        ///< 255 where the depth was dropped
  /// The view the front end takes.
  [[nodiscard]] rgbd_view view() const noexcept {
    return {rgb.view(), depth_u16.view(), depth_f32.view()};
  }
};

/// Ray-casts rope centrelines (table frame, as `generate_rope` makes them) through a pinhole
/// camera. The rope is the union of capsules of radius r around the centreline's chords —
/// exactly the tube `rope_renderer` draws top-down — on the table z = 0 (two-octave value-noise
/// texture). Per pixel: the undistorted ray of the pixel centre, the nearest hit; colour =
/// albedo · (ambient + (1 − ambient)·max(0, n·l)) + noise; depth = Z of the hit + N(0, σ(Z))
/// with σ(Z) = `depth_noise`·Z², stored in the camera's format (millimetres rounded, or float);
/// dropped where the incidence exceeds `max_incidence`, beside depth edges, and at random.
/// Deterministic: a seed reproduces a frame exactly. `render` is const and thread-safe.
class rgbd_renderer {
 public:
  /// @throws invalid_input for a bad configuration; invalid_image for a camera whose
  /// distortion cannot be inverted.
  /// `rays`: a ray map of the same intrinsics to reuse (e.g. from an `rgbd_workspace`); any
  /// other is ignored and the map is built.
  rgbd_renderer(const pinhole_camera& cam, const rgbd_render_config& cfg,
                const pinhole_ray_map* rays = nullptr)
      : cam_(cam), cfg_(cfg),
        rays_(rays != nullptr && rays->width > 0 && rays->intrinsics == cam.intrinsics()
                  ? *rays
                  : pinhole_ray_map(cam)) {
    validate(cfg_);
    light_ = cfg_.light.normalized();
  }

  [[nodiscard]] const pinhole_camera& camera_model() const noexcept { return cam_; }
  [[nodiscard]] const rgbd_render_config& config() const noexcept { return cfg_; }

  /// Renders `rope` (an empty centreline: the table alone) with noise from `seed`.
  /// @throws invalid_input if a point is not finite or the radius is not positive.
  [[nodiscard]] rgbd_rendered render(const rope_centreline& rope, std::uint64_t seed) const {
    for (std::size_t i = 0; i < rope.points.size(); ++i)
      if (!rope.points[i].allFinite())
        detail::raise<invalid_input>("rgbd render: centreline point " + std::to_string(i) +
                                     " is not finite");
    if (!rope.points.empty() && !(std::isfinite(rope.radius) && rope.radius > 0))
      detail::raise<invalid_input>("rgbd render: rope radius must be positive");
    const int w = cam_.width(), h = cam_.height();
    rgbd_rendered out;
    out.rgb = image_u8(w, h, 3);
    out.depth_exact = image<float>(w, h);
    out.rope_mask = image_u8(w, h);
    out.missing_mask = image_u8(w, h);
    const buckets b(rope);
    const Eigen::Matrix3d r = cam_.pose().linear();
    const Eigen::Vector3d c = cam_.pose().translation();
    random_engine rng(splitmix64(seed) ^ 0x9e3779b97f4a7c15ull);
    const double cos_max = std::cos(cfg_.max_incidence);
    const double amb = cfg_.ambient, dif = 1 - cfg_.ambient;
    const double table_shade = amb + dif * std::max(0.0, light_.z());
    std::vector<std::uint8_t> steep(static_cast<std::size_t>(w) * static_cast<std::size_t>(h), 0);
    for (int v = 0; v < h; ++v)
      for (int u = 0; u < w; ++u) {
        const Eigen::Vector2d q = rays_.at(u, v);
        const Eigen::Vector3d ray_c(q.x(), q.y(), 1.0);
        const double len = ray_c.norm();
        const Eigen::Vector3d d = r * ray_c / len;
        double t = std::numeric_limits<double>::infinity();
        Eigen::Vector3d normal = Eigen::Vector3d::UnitZ();
        bool on_rope = false;
        if (d.z() < 0) t = -c.z() / d.z();
        double tr = 0;
        Eigen::Vector3d nr;
        if (b.hit(rope, c, d, tr, nr) && tr < t) t = tr, normal = nr, on_rope = true;
        std::array<double, 3> col{0, 0, 0};
        if (std::isfinite(t)) {
          const Eigen::Vector3d p = c + t * d;
          out.depth_exact(u, v) = static_cast<float>(t / len);  // Z = t·(ray_c.z / |ray_c|)
          if (std::abs(normal.dot(d)) < cos_max) steep[static_cast<std::size_t>(v * w + u)] = 1;
          if (on_rope) {
            out.rope_mask(u, v) = 255;
            const double s = amb + dif * std::max(0.0, normal.dot(light_));
            for (std::size_t k = 0; k < 3; ++k) col[k] = cfg_.rope_rgb[k] * s;
          } else {
            const double s = table_shade * texture(p.x(), p.y());
            for (std::size_t k = 0; k < 3; ++k) col[k] = cfg_.table_rgb[k] * s;
          }
        }
        for (int k = 0; k < 3; ++k) {
          const double vv = col[static_cast<std::size_t>(k)] + cfg_.rgb_noise * rng.normal();
          out.rgb(u, v, k) = static_cast<std::uint8_t>(std::clamp(std::lround(vv), 0l, 255l));
        }
      }
    // Depth: noise, drop-outs, the camera's format.
    image<float> depth(w, h);
    for (int v = 0; v < h; ++v)
      for (int u = 0; u < w; ++u) {
        const float z = out.depth_exact(u, v);
        const double noise = rng.normal();
        const bool random_drop = rng.chance(cfg_.missing);
        const bool edge_drop = rng.chance(cfg_.edge_dropout);
        if (z == 0.0f) continue;
        bool drop = random_drop || steep[static_cast<std::size_t>(v * w + u)] != 0;
        if (!drop && edge_drop) {
          const int nu[4] = {u - 1, u + 1, u, u}, nv[4] = {v, v, v - 1, v + 1};
          for (int i = 0; i < 4 && !drop; ++i) {
            if (nu[i] < 0 || nv[i] < 0 || nu[i] >= w || nv[i] >= h) continue;
            const float zn = out.depth_exact(nu[i], nv[i]);
            drop = zn == 0.0f || std::abs(zn - z) > cfg_.edge_jump;
          }
        }
        if (drop) {
          out.missing_mask(u, v) = 255;
          continue;
        }
        const double sigma = cfg_.depth_noise * static_cast<double>(z) * static_cast<double>(z);
        depth(u, v) = static_cast<float>(std::max(1e-6, static_cast<double>(z) + sigma * noise));
      }
    if (cam_.format() == depth_format::float32) {
      out.depth_f32 = std::move(depth);
    } else {
      out.depth_u16 = image_u16(w, h);
      const double inv = 1.0 / cam_.depth_scale();
      for (int v = 0; v < h; ++v)
        for (int u = 0; u < w; ++u) {
          const double q = static_cast<double>(depth(u, v)) * inv;
          if (q > 0) out.depth_u16(u, v) = static_cast<std::uint16_t>(std::min(65535.0, q + 0.5));
        }
    }
    return out;
  }

 private:
  // A uniform grid of the chords' xy bounding boxes (grown by r), so that each ray tests only
  // the chords near the stretch of table it crosses below the rope's highest point.
  struct buckets {
    double cell = 1, r = 0, ztop = 0;
    Eigen::Vector2d lo = Eigen::Vector2d::Zero();
    int nx = 0, ny = 0;
    std::vector<std::vector<std::uint32_t>> cells;
    mutable std::vector<std::uint32_t> stamp;
    mutable std::uint32_t now = 0;

    explicit buckets(const rope_centreline& rope) {
      if (rope.points.empty()) return;
      r = rope.radius;
      cell = std::max(4 * r, 1e-4);
      Eigen::Vector2d hi = rope.points[0].head<2>();
      lo = hi;
      ztop = -1e300;
      for (const auto& p : rope.points) {
        lo = lo.cwiseMin(p.head<2>());
        hi = hi.cwiseMax(p.head<2>());
        ztop = std::max(ztop, p.z());
      }
      ztop += r;
      lo -= Eigen::Vector2d(r, r);
      hi += Eigen::Vector2d(r, r);
      nx = static_cast<int>((hi.x() - lo.x()) / cell) + 1;
      ny = static_cast<int>((hi.y() - lo.y()) / cell) + 1;
      cells.resize(static_cast<std::size_t>(nx) * static_cast<std::size_t>(ny));
      const std::size_t chords = rope.points.size() == 1 ? 1 : rope.points.size() - 1;
      stamp.assign(chords, 0);
      for (std::size_t i = 0; i < chords; ++i) {
        const Eigen::Vector2d a = rope.points[i].head<2>();
        const Eigen::Vector2d bb = rope.points[std::min(i + 1, rope.points.size() - 1)].head<2>();
        const int x0 = ix(std::min(a.x(), bb.x()) - r), x1 = ix(std::max(a.x(), bb.x()) + r);
        const int y0 = iy(std::min(a.y(), bb.y()) - r), y1 = iy(std::max(a.y(), bb.y()) + r);
        for (int y = y0; y <= y1; ++y)
          for (int x = x0; x <= x1; ++x)
            cells[static_cast<std::size_t>(y) * static_cast<std::size_t>(nx) +
                  static_cast<std::size_t>(x)]
                .push_back(static_cast<std::uint32_t>(i));
      }
    }
    [[nodiscard]] int ix(double x) const {
      return std::clamp(static_cast<int>(std::floor((x - lo.x()) / cell)), 0, nx - 1);
    }
    [[nodiscard]] int iy(double y) const {
      return std::clamp(static_cast<int>(std::floor((y - lo.y()) / cell)), 0, ny - 1);
    }

    // Nearest hit of the ray c + t d (|d| = 1) with the capsules: t and the outward normal.
    bool hit(const rope_centreline& rope, const Eigen::Vector3d& c, const Eigen::Vector3d& d,
             double& t_out, Eigen::Vector3d& n_out) const {
      if (cells.empty() || !(d.z() < 0)) return false;
      // The ray between heights ztop and 0.
      const double t0 = std::max(0.0, (ztop - c.z()) / d.z()), t1 = -c.z() / d.z();
      if (t1 < 0) return false;
      const Eigen::Vector2d a = (c + t0 * d).head<2>(), e = (c + t1 * d).head<2>();
      if (std::max(a.x(), e.x()) < lo.x() || std::min(a.x(), e.x()) > lo.x() + nx * cell ||
          std::max(a.y(), e.y()) < lo.y() || std::min(a.y(), e.y()) > lo.y() + ny * cell)
        return false;
      ++now;
      if (now == 0) std::fill(stamp.begin(), stamp.end(), 0u), now = 1;
      bool found = false;
      double best = std::numeric_limits<double>::infinity();
      // Walk the cells along the segment a → e in small steps (the segment is short).
      const double seg = (e - a).norm();
      const int steps = std::max(1, static_cast<int>(std::ceil(seg / (0.5 * cell))));
      int last = -1;
      for (int s = 0; s <= steps; ++s) {
        const Eigen::Vector2d p = a + (e - a) * (static_cast<double>(s) / steps);
        for (int dy = -1; dy <= 1; ++dy)
          for (int dx = -1; dx <= 1; ++dx) {
            const int x = ix(p.x()) + dx, y = iy(p.y()) + dy;
            if (x < 0 || y < 0 || x >= nx || y >= ny) continue;
            const int id = y * nx + x;
            if (id == last && dx == 0 && dy == 0) continue;
            for (std::uint32_t k : cells[static_cast<std::size_t>(id)]) {
              if (stamp[k] == now) continue;
              stamp[k] = now;
              const Eigen::Vector3d& pa = rope.points[k];
              const Eigen::Vector3d& pb = rope.points[std::min<std::size_t>(k + 1, rope.points.size() - 1)];
              double t = 0;
              Eigen::Vector3d nn;
              if (capsule(c, d, pa, pb, r, t, nn) && t < best) best = t, n_out = nn, found = true;
            }
          }
        last = iy(p.y()) * nx + ix(p.x());
      }
      t_out = best;
      return found;
    }
  };

  // Ray (ro + t rd, |rd| = 1) against the capsule of radius r around segment pa–pb: the first
  // t > 0 and the outward normal there.
  static bool capsule(const Eigen::Vector3d& ro, const Eigen::Vector3d& rd,
                      const Eigen::Vector3d& pa, const Eigen::Vector3d& pb, double r, double& t,
                      Eigen::Vector3d& n) {
    const Eigen::Vector3d ba = pb - pa, oa = ro - pa;
    const double baba = ba.dot(ba);
    double best = std::numeric_limits<double>::infinity();
    if (baba > 0) {  // the cylinder's side
      const double bard = ba.dot(rd), baoa = ba.dot(oa), rdoa = rd.dot(oa), oaoa = oa.dot(oa);
      const double a = baba - bard * bard, b = baba * rdoa - baoa * bard,
                   c = baba * oaoa - baoa * baoa - r * r * baba;
      const double hh = b * b - a * c;
      if (a > 1e-18 && hh >= 0) {
        const double tt = (-b - std::sqrt(hh)) / a;
        const double y = baoa + tt * bard;
        if (tt > 0 && y > 0 && y < baba) best = tt;
      }
    }
    for (const Eigen::Vector3d* s : {&pa, &pb}) {  // the end balls
      const Eigen::Vector3d oc = ro - *s;
      const double b = oc.dot(rd), c = oc.dot(oc) - r * r, hh = b * b - c;
      if (hh < 0) continue;
      const double tt = -b - std::sqrt(hh);
      if (tt > 0 && tt < best) best = tt;
    }
    if (!std::isfinite(best)) return false;
    t = best;
    const Eigen::Vector3d p = ro + t * rd;
    const double along = baba > 0 ? std::clamp((p - pa).dot(ba) / baba, 0.0, 1.0) : 0.0;
    n = (p - (pa + along * ba)).normalized();
    return true;
  }

  [[nodiscard]] double texture(double x, double y) const {
    if (cfg_.table_texture == 0) return 1;
    return detail::value_noise(cfg_.texture_seed)
        .brightness(x, y, cfg_.table_texture_scale, cfg_.table_texture);
  }

  pinhole_camera cam_;
  rgbd_render_config cfg_;
  pinhole_ray_map rays_;
  Eigen::Vector3d light_;
};

/// The largest table area, centred on `centre` (table frame, z = 0) with sides in the ratio
/// `aspect` (width / height) and at most `max_width` metres wide, that a camera sees whole with a
/// margin of `margin` metres: a `table_grid` of `meters_per_pixel` cells over it, for rendering
/// a rope that is entirely in view.
/// @throws invalid_image if the camera does not see `centre`.
template <class = void>
[[nodiscard]] inline table_grid rgbd_work_area(const pinhole_camera& cam,
                                               const Eigen::Vector2d& centre, double aspect,
                                               double max_width, double meters_per_pixel,
                                               double margin = 0.01) {
  // The border of the image on the table, as a polygon.
  const Eigen::Matrix3d r = cam.pose().linear();
  const Eigen::Vector3d c = cam.pose().translation();
  std::vector<Eigen::Vector2d> poly;
  const int w = cam.width(), h = cam.height(), k = 64;
  const auto add = [&](double u, double v) {
    const Eigen::Vector2d n = cam.undistort(Eigen::Vector2d(u, v));
    const Eigen::Vector3d d = r * Eigen::Vector3d(n.x(), n.y(), 1);
    const double s = d.z() < 0 ? std::min(-c.z() / d.z(), 10 * c.z()) : 10 * c.z();
    poly.push_back((c + s * d).head<2>());
  };
  for (int i = 0; i < k; ++i) add((w - 1.0) * i / k, 0);
  for (int i = 0; i < k; ++i) add(w - 1.0, (h - 1.0) * i / k);
  for (int i = k; i > 0; --i) add((w - 1.0) * i / k, h - 1.0);
  for (int i = k; i > 0; --i) add(0, (h - 1.0) * i / k);
  const auto inside = [&](const Eigen::Vector2d& p) {  // winding number
    int wn = 0;
    for (std::size_t i = 0; i < poly.size(); ++i) {
      const Eigen::Vector2d& a = poly[i];
      const Eigen::Vector2d& b = poly[(i + 1) % poly.size()];
      const double cr = (b.x() - a.x()) * (p.y() - a.y()) - (p.x() - a.x()) * (b.y() - a.y());
      if (a.y() <= p.y()) {
        if (b.y() > p.y() && cr > 0) ++wn;
      } else if (b.y() <= p.y() && cr < 0) {
        --wn;
      }
    }
    return wn != 0;
  };
  const auto fits = [&](double half_w) {
    const double half_h = half_w / aspect;
    for (int i = 0; i <= 8; ++i) {
      const double f = -1 + i / 4.0;
      for (const Eigen::Vector2d& q :
           {Eigen::Vector2d(f * (half_w + margin), half_h + margin),
            Eigen::Vector2d(f * (half_w + margin), -half_h - margin),
            Eigen::Vector2d(half_w + margin, f * (half_h + margin)),
            Eigen::Vector2d(-half_w - margin, f * (half_h + margin))})
        if (!inside(centre + q)) return false;
    }
    return true;
  };
  if (!inside(centre))
    detail::raise<invalid_image>("rgbd_work_area: the camera does not see the centre");
  double lo = 0, hi = 0.5 * max_width;
  if (!fits(hi))
    for (int it = 0; it < 40; ++it) {
      const double mid = 0.5 * (lo + hi);
      (fits(mid) ? lo : hi) = mid;
    }
  else
    lo = hi;
  table_grid g;
  g.width = std::max(16, static_cast<int>(2 * lo / meters_per_pixel));
  g.height = std::max(16, static_cast<int>(2 * lo / aspect / meters_per_pixel));
  g.cam = camera(meters_per_pixel,
                 Eigen::Vector2d(centre.x() - 0.5 * (g.width - 1) * meters_per_pixel,
                                 centre.y() + 0.5 * (g.height - 1) * meters_per_pixel),
                 0.0001);
  return g;
}

/// One frame of the RGB-D acceptance count (example 24, docs/vision.md#rgbd), drawn from its
/// seed: the true camera (tilted 0–35° from vertical at 0.5–1.2 m, random azimuth, intrinsics
/// and Brown–Conrady distortion), the camera file handed to the front end (the mount drifted by
/// up to 1° and 5 mm), the sensor (depth noise 1–3 mm at 1 m, 2 % missing), the grid the rope
/// is generated in, and the rope's crossings (seed mod 6) and radius (5–8 mm). The example, its
/// regression tests and the debugging tools share this one definition.
struct rgbd_acceptance_frame {
  pinhole_camera truth;
  pinhole_camera nominal;
  rgbd_render_config look;
  table_grid grid;
  int crossings = 0;
  double rope_radius = 0;
};

/// The acceptance frame of `seed` with depth in `format` (the count alternates them).
template <class = void>
[[nodiscard]] inline rgbd_acceptance_frame rgbd_acceptance_setup(unsigned seed,
                                                                 depth_format format) {
  constexpr double deg = std::numbers::pi / 180;
  random_engine rng(splitmix64(seed + 0x1234u));
  const double tilt = rng.uniform(0, 35) * deg, dist = rng.uniform(0.5, 1.2);
  const double az = rng.uniform(0, 2 * std::numbers::pi);
  rgbd_render_config look;
  look.depth_noise = rng.uniform(0.001, 0.003);
  look.missing = 0.02;
  pinhole_intrinsics k;
  k.fx = 615 * rng.uniform(0.95, 1.05);
  k.fy = k.fx * rng.uniform(0.99, 1.01);
  k.cx = 319.5 + rng.uniform(-6, 6);
  k.cy = 239.5 + rng.uniform(-6, 6);
  k.k1 = rng.uniform(-0.1, 0.1);
  k.k2 = rng.uniform(-0.05, 0.05);
  k.p1 = rng.uniform(-0.002, 0.002);
  k.p2 = rng.uniform(-0.002, 0.002);
  const Eigen::Vector3d eye(dist * std::sin(tilt) * std::cos(az),
                            dist * std::sin(tilt) * std::sin(az), dist * std::cos(tilt));
  const pinhole_camera truth(k, pinhole_camera::look_at(eye, Eigen::Vector3d::Zero()), format);
  Eigen::Isometry3d drift = Eigen::Isometry3d::Identity();
  const Eigen::Vector3d axis =
      Eigen::Vector3d(rng.uniform(-1, 1), rng.uniform(-1, 1), rng.uniform(-1, 1)).normalized();
  drift.linear() = Eigen::AngleAxisd(rng.uniform(0, 1) * deg, axis).toRotationMatrix();
  drift.translation() = Eigen::Vector3d(0, 0, rng.uniform(-0.005, 0.005));
  const pinhole_camera nominal(k, drift * truth.pose(), format);
  const table_grid grid = rgbd_work_area(truth, Eigen::Vector2d::Zero(), 4.0 / 3.0, 0.5, 0.001);
  const int crossings = static_cast<int>(seed % 6);
  const double radius = rng.uniform(0.005, 0.008);
  return {truth, nominal, look, grid, crossings, radius};
}

}  // namespace kpo
