/// @file
/// The RGB-D front end (docs/vision.md#rgbd): a perspective colour + depth frame from a
/// `pinhole_camera` → the fitted table plane → the top-down RGB + height `frame` of the
/// existing pipeline, resampled on a table grid, with "no data" where the camera saw nothing.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <optional>
#include <string>
#include <vector>

#include "kpo/core/error.hpp"
#include "kpo/geometry/kdata.hpp"
#include "kpo/vision/camera.hpp"
#include "kpo/vision/frame.hpp"
#include "kpo/vision/image.hpp"
#include "kpo/vision/pinhole_camera.hpp"
#include "kpo/vision/plane_fit.hpp"

namespace kpo {

/// A non-owning RGB-D frame: the colour image (3 channels) and the depth image registered to
/// it, either 16-bit (`depth_u16`) or 32-bit float (`depth_f32`) as the camera's
/// `depth_format` says; the other view stays empty.
struct rgbd_view {
  view_u8 rgb;
  image_view<const std::uint16_t> depth_u16;
  image_view<const float> depth_f32;
};

/// Checks an RGB-D frame against its camera.
/// @throws invalid_image naming the mismatch: sizes ("depth image is 320x240 but the camera is
/// 640x480"), channels, or a depth image of the other type than the camera file declares.
template <class = void>
inline void validate_rgbd(const rgbd_view& f, const pinhole_camera& cam) {
  const auto size = [](int w, int h) { return std::to_string(w) + "x" + std::to_string(h); };
  const std::string cs = size(cam.width(), cam.height());
  if (f.rgb.empty()) detail::raise<invalid_image>("RGB-D frame: the colour image is empty");
  if (f.rgb.channels() != 3)
    detail::raise<invalid_image>("RGB-D frame: the colour image has " +
                                 std::to_string(f.rgb.channels()) + " channel(s), expected 3");
  if (f.rgb.width() != cam.width() || f.rgb.height() != cam.height())
    detail::raise<invalid_image>("RGB-D frame: the colour image is " +
                                 size(f.rgb.width(), f.rgb.height()) + " but the camera is " + cs);
  const bool want16 = cam.format() == depth_format::uint16;
  if (want16 && f.depth_u16.empty())
    detail::raise<invalid_image>(
        f.depth_f32.empty()
            ? std::string("RGB-D frame: the depth image is empty")
            : std::string("RGB-D frame: the depth image is 32-bit float but the camera's depth "
                          "format is uint16"));
  if (!want16 && f.depth_f32.empty())
    detail::raise<invalid_image>(
        f.depth_u16.empty()
            ? std::string("RGB-D frame: the depth image is empty")
            : std::string("RGB-D frame: the depth image is 16-bit but the camera's depth "
                          "format is float32 (metres)"));
  const int dw = want16 ? f.depth_u16.width() : f.depth_f32.width();
  const int dh = want16 ? f.depth_u16.height() : f.depth_f32.height();
  const int dc = want16 ? f.depth_u16.channels() : f.depth_f32.channels();
  if (dc != 1)
    detail::raise<invalid_image>("RGB-D frame: the depth image has " + std::to_string(dc) +
                                 " channels, expected 1");
  if (dw != cam.width() || dh != cam.height())
    detail::raise<invalid_image>("RGB-D frame: the depth image is " + size(dw, dh) +
                                 " but the camera is " + cs);
}

/// The table grid the front end resamples onto: an orthographic top-down `camera` (scale,
/// origin, height unit) and the grid's size in cells.
struct table_grid {
  camera cam;
  int width = 0;
  int height = 0;
  friend bool operator==(const table_grid&, const table_grid&) = default;
};

/// Checks a grid. @throws invalid_image naming the bad size.
template <class = void>
inline void validate(const table_grid& g) {
  if (g.width < 16 || g.height < 16)
    detail::raise<invalid_image>("table grid: " + std::to_string(g.width) + "x" +
                                 std::to_string(g.height) + " cells is too small (16x16 at least)");
  detail::check_image_shape(g.width, g.height, "table grid");
}

/// A grid covering what the camera sees of its table (z = 0 of the camera file's frame): the
/// bounding box of the image border's rays on the table (rays that meet it within 4× the
/// camera's height), `meters_per_pixel` metres a cell (0: half the footprint of the centre
/// pixel), coarsened if needed to stay within `max_cells`. Heights in 0.1 mm units.
/// @throws invalid_image if no border ray meets the table.
template <class = void>
[[nodiscard]] inline table_grid default_table_grid(const pinhole_camera& cam,
                                                   double meters_per_pixel = 0,
                                                   std::int64_t max_cells = 4'000'000) {
  const Eigen::Matrix3d r = cam.pose().linear();
  const Eigen::Vector3d c = cam.pose().translation();
  Eigen::Vector2d lo(1e300, 1e300), hi(-1e300, -1e300);
  const auto hit = [&](const Eigen::Vector2d& px, Eigen::Vector2d& out) {
    const Eigen::Vector2d n = cam.undistort(px);
    const Eigen::Vector3d d = r * Eigen::Vector3d(n.x(), n.y(), 1);
    if (!(d.z() < 0)) return false;
    const double s = -c.z() / d.z();
    if (s * d.norm() > 4 * c.z()) return false;
    out = (c + s * d).head<2>();
    return true;
  };
  const int w = cam.width(), h = cam.height();
  int hits = 0;
  for (int i = 0; i <= 32; ++i) {
    const double fu = (w - 1) * i / 32.0, fv = (h - 1) * i / 32.0;
    for (const Eigen::Vector2d& px : {Eigen::Vector2d(fu, 0), Eigen::Vector2d(fu, h - 1),
                                     Eigen::Vector2d(0, fv), Eigen::Vector2d(w - 1, fv)}) {
      Eigen::Vector2d q;
      if (!hit(px, q)) continue;
      ++hits;
      lo = lo.cwiseMin(q);
      hi = hi.cwiseMax(q);
    }
  }
  Eigen::Vector2d centre;
  if (hits < 2 || !hit(Eigen::Vector2d(0.5 * (w - 1), 0.5 * (h - 1)), centre))
    detail::raise<invalid_image>("table grid: the camera does not see its table (z = 0)");
  double s = meters_per_pixel;
  if (!(s > 0)) {
    const Eigen::Vector2d n = cam.undistort(Eigen::Vector2d(0.5 * (w - 1), 0.5 * (h - 1)));
    const double dist = (Eigen::Vector3d(centre.x(), centre.y(), 0) - c).norm() /
                        Eigen::Vector3d(n.x(), n.y(), 1).norm();
    s = 0.5 * dist / cam.intrinsics().fx;
  }
  const Eigen::Vector2d ext = hi - lo;
  const double cells = (ext.x() / s + 1) * (ext.y() / s + 1);
  if (cells > static_cast<double>(max_cells))
    s *= std::sqrt(cells / static_cast<double>(max_cells));
  table_grid g;
  g.width = std::max(16, static_cast<int>(std::ceil(ext.x() / s)) + 1);
  g.height = std::max(16, static_cast<int>(std::ceil(ext.y() / s)) + 1);
  g.cam = camera(s, Eigen::Vector2d(lo.x(), hi.y()), 0.0001);
  return g;
}

/// Parameters of `rgbd_to_frame`.
struct rgbd_options {
  plane_fit_options plane;  ///< the table plane fit
  bool fit_plane = true;    ///< false: trust the camera file's table (z = 0), fit nothing
  int plane_stride = 2;     ///< the fit uses every n-th pixel of every n-th row
  /// Half-size of the depth smoothing window (0 = none): each depth is replaced by the mean of
  /// the depths within `smoothing_sigmas` · σ(z) of it in a (2n+1)² window, which keeps edges.
  int smoothing = 1;
  double smoothing_sigmas = 2.5;
  double footprint = 1.25;  ///< each pixel is splatted as its footprint scaled by this
  /// The height (m) of the ray test of the cells without data (step 5): a cell whose ray at
  /// this height passes it and meets something farther is table. Negative = automatic:
  /// `fill_fraction` × the median height of the points above the table (0.7 ≈ 1.3 rope radii:
  /// above a tube's edge, below its top).
  double fill_height = -1;
  double fill_fraction = 0.7;
  /// The incidence (rad) beyond which the sensor gives no depth on a strand's flank; sets how
  /// far a strand is continued over the no-data cells on its side away from the camera (step 5):
  /// r·(1 − sin(flank_incidence − θ)). 90°: only the part a tube hides itself, r·(1 − cos θ)
  /// (chosen on frames 1000–1499 over 75°, the simulated sensor's own limit, which widened the
  /// upper strands of crossings into their shadows).
  double flank_incidence = 90 * 3.14159265358979323846 / 180;
  /// Step 5 d: a strand hidden in an occlusion shadow is continued along its own direction
  /// through the undecided cells (`detail::continue_hidden_strands`); false: only step c.
  bool continue_along_strands = true;
  /// Step 5 c: an undecided cell takes the colour of the first cell with data beyond it, away
  /// from the camera (false: the table's, unless step d paints it).
  bool continue_along_view = true;
  /// Step 5 d's parameters, in rope widths (w = 2 r, r from the median height), chosen on
  /// frames 1000–1499 of example 24: a strand piece gives a direction where three parallel lines
  /// 2·`hidden_offset` w apart run through it for at least `hidden_min_run` w (counted up to
  /// `hidden_run` w; the longest wins); it is continued over at most `hidden_gap` w of
  /// undecided cells to rope standing at least `hidden_rise` r higher than the piece, painting
  /// the undecided cells within `hidden_radius` w of the line. `hidden_towards`: the least
  /// cosine between the line and the way to the camera (a shadow lies away from it).
  double hidden_run = 6.0;
  double hidden_min_run = 1.5;
  double hidden_gap = 4.0;
  double hidden_offset = 0.2;
  double hidden_radius = 0.5;
  double hidden_rise = 0.0;
  double hidden_towards = 0.05;
  /// Optional: pixels (255) left out of the plane fit, e.g. a known rope mask. Empty: none.
  view_u8 exclude;
};

/// The front end's result.
struct rgbd_result {
  kpo::frame top_down;   ///< on the grid: RGB + height (height 0 = table or no data)
  image_u8 coverage;     ///< per grid cell: 255 = seen by the camera, 0 = no data
  image_u8 inliers;      ///< per depth pixel: 255 plane inlier, 128 other depth, 0 no depth
  table_plane plane;     ///< the fitted plane (nominal frame) and its residual
  /// The camera's pose in the fitted table frame (that of the K-data).
  Eigen::Isometry3d camera_in_table = Eigen::Isometry3d::Identity();
  /// The colour no-data cells outside the image get: the median colour of the plane's inliers.
  std::array<std::uint8_t, 3> table_rgb{0, 0, 0};
  double fill_height = 0;  ///< the height used for the no-data cells' colour (m)
};

/// Scratch space of `rgbd_to_frame`, kept between frames (the ray map is rebuilt only when the
/// intrinsics change).
struct rgbd_workspace {
  pinhole_ray_map rays;
  std::vector<float> depth, smooth;
  std::vector<Eigen::Vector3d> points;
  std::vector<double> point_depth;
  std::vector<float> top;
  std::vector<Eigen::Vector3f> corner_dirs;
  std::vector<std::uint8_t> fill_state;
};

namespace detail {
template <class = void>
inline float depth_metres(const rgbd_view& f, const pinhole_camera& cam, int u, int v) {
  double z = 0;
  if (cam.format() == depth_format::uint16)
    z = cam.depth_of(f.depth_u16(u, v));
  else
    z = static_cast<double>(f.depth_f32(u, v));
  if (!(z > 0 && z <= pinhole_max_depth)) return 0.0f;  // NaN, negative, absurd: no data
  return static_cast<float>(z);
}
}  // namespace detail

namespace detail {

// Step 5 d of `rgbd_to_frame`: a strand hidden in an occlusion shadow, continued along its own
// direction. A strand piece that ends at the far border of a shadow (its cells toward the camera
// are undecided) is followed back along its axis through the undecided cells; where that line
// meets rope standing higher than the piece (the strand that casts the shadow), the strand passes
// under it, and the undecided cells within half a rope width of the line take the piece's colour.
// state: 0 data, 1 table, 2 undecided, 3 table hole, 4 rope hole, 5 far flank; cells painted
// here become 6.
template <class = void>
void continue_hidden_strands(rgbd_result& res, const table_grid& grid,
                             std::vector<std::uint8_t>& state, std::uint16_t rope_level,
                             const Eigen::Vector2d& eye, double r_est, const rgbd_options& o) {
  const int gw = grid.width, gh = grid.height;
  std::uint8_t* rgb = res.top_down.rgb.data();
  const std::uint16_t* hv = res.top_down.height.data();
  const double s = grid.cam.meters_per_pixel();
  const double w = std::max(2.0, 2 * r_est / s);  // the rope width in cells
  const int run_cap = static_cast<int>(std::ceil(o.hidden_run * w));
  const int gap_max = static_cast<int>(std::ceil(o.hidden_gap * w));
  const double off = o.hidden_offset * w, rad = o.hidden_radius * w;
  const double rise = grid.cam.height_value(o.hidden_rise * r_est);
  const auto idx = [gw](long x, long y) {
    return static_cast<std::size_t>(y) * static_cast<std::size_t>(gw) + static_cast<std::size_t>(x);
  };
  const auto inside = [gw, gh](long x, long y) { return x >= 0 && y >= 0 && x < gw && y < gh; };
  const auto rope = [&](long x, long y) {
    if (!inside(x, y)) return false;
    const std::size_t j = idx(x, y);
    return (state[j] == 0 && hv[j] > rope_level) || state[j] == 4;
  };
  const auto hidden = [&](long x, long y) {
    if (!inside(x, y)) return false;
    const std::uint8_t st = state[idx(x, y)];
    return st == 2 || st == 5 || st == 6;
  };
  constexpr int n_dir = 32;
  std::array<Eigen::Vector2d, n_dir> step;
  for (int k = 0; k < n_dir; ++k) {
    const double a = 2 * 3.14159265358979323846 * k / n_dir;
    const Eigen::Vector2d e(std::cos(a), std::sin(a));
    step[static_cast<std::size_t>(k)] = e / std::max(std::abs(e.x()), std::abs(e.y()));
  }
  // How far a line from p runs through rope going by -st: cells, from the first rope cell within
  // 2 steps.
  const auto run = [&](Eigen::Vector2d p, const Eigen::Vector2d& st) {
    int n = 0, k = 0;
    for (; k < 3 && n == 0; ++k, p -= st)
      if (rope(std::lround(p.x()), std::lround(p.y()))) n = 1;
    if (n == 0) return 0;
    for (; n < run_cap; ++n) {
      if (!rope(std::lround(p.x()), std::lround(p.y()))) break;
      p -= st;
    }
    return n;
  };
  std::vector<std::uint16_t> hs;
  for (int y = 0; y < gh; ++y)
    for (int x = 0; x < gw; ++x) {
      if (!rope(x, y)) continue;
      bool border = false;
      for (int dy = -1; dy <= 1 && !border; ++dy)
        for (int dx = -1; dx <= 1 && !border; ++dx) border = hidden(x + dx, y + dy);
      if (!border) continue;
      const Eigen::Vector2d h(x, y);
      const Eigen::Vector2d to_eye = (eye - h).normalized();
      int best = -1, best_run = 0, best_gap = 0;
      for (int k = 0; k < n_dir; ++k) {
        const Eigen::Vector2d& st = step[static_cast<std::size_t>(k)];
        const double len = st.norm();
        if (st.dot(to_eye) < o.hidden_towards * len) continue;
        // the gap: undecided cells only, then rope
        Eigen::Vector2d p = h;
        int g = 0;
        long ex = 0, ey = 0;
        bool hit = false;
        for (; g * len <= gap_max; ++g) {
          p += st;
          ex = std::lround(p.x()), ey = std::lround(p.y());
          if (!hidden(ex, ey)) {
            hit = rope(ex, ey);
            break;
          }
        }
        if (!hit || g == 0) continue;
        const Eigen::Vector2d n(-st.y() / len, st.x() / len);
        int r = run(h, st);
        if (off > 0) r = std::min({r, run(h + off * n, st), run(h - off * n, st)});
        if (r * len < o.hidden_min_run * w) continue;
        // higher than the piece: the strand casting the shadow
        hs.clear();
        Eigen::Vector2d q = h;
        for (int m = 0; m < r && m < static_cast<int>(w); ++m, q -= st) {
          const std::size_t j = idx(std::lround(q.x()), std::lround(q.y()));
          if (hv[j] > 0) hs.push_back(hv[j]);
        }
        std::uint16_t top = 0;
        q = Eigen::Vector2d(static_cast<double>(ex), static_cast<double>(ey));
        for (int m = 0; m < 3 && rope(std::lround(q.x()), std::lround(q.y())); ++m, q += st)
          top = std::max(top, hv[idx(std::lround(q.x()), std::lround(q.y()))]);
        if (hs.empty()) continue;
        std::nth_element(hs.begin(), hs.begin() + static_cast<std::ptrdiff_t>(hs.size() / 2), hs.end());
        if (static_cast<double>(top) < static_cast<double>(hs[hs.size() / 2]) + rise) continue;
        if (r > best_run || (r == best_run && g < best_gap)) best = k, best_run = r, best_gap = g;
      }
      if (best < 0) continue;
      const Eigen::Vector2d& st = step[static_cast<std::size_t>(best)];
      const std::uint8_t* col = rgb + 3 * idx(x, y);
      const int ri = static_cast<int>(std::ceil(rad));
      Eigen::Vector2d p = h;
      for (int g = 0; g < best_gap; ++g) {
        p += st;
        const long cx = std::lround(p.x()), cy = std::lround(p.y());
        for (long yy = cy - ri; yy <= cy + ri; ++yy)
          for (long xx = cx - ri; xx <= cx + ri; ++xx) {
            const double ddx = static_cast<double>(xx) - p.x(), ddy = static_cast<double>(yy) - p.y();
            if (ddx * ddx + ddy * ddy > rad * rad) continue;
            if (!hidden(xx, yy)) continue;
            const std::size_t j = idx(xx, yy);
            if (state[j] == 6) continue;
            state[j] = 6;
            rgb[3 * j] = col[0], rgb[3 * j + 1] = col[1], rgb[3 * j + 2] = col[2];
          }
      }
    }
}

// Step 5 of `rgbd_to_frame`: the colour of the grid cells nothing was splatted on.
//  a. Small holes (at least 5 of the 8 neighbours have data): the mean colour of the neighbours
//     of the majority class (rope: height above half the fill height; table: the others).
//  b. The ray test: the pixel looking at the cell's point at the fill height. If the depth there
//     is farther than that point, the ray passed the cell above the table without meeting
//     anything: no rope there, the table's colour. Nearer (something stands in front: an
//     occlusion shadow, or the cell is inside a tube), no depth, or as far: undecided.
//  c. Undecided cells take the colour of the first cell with data or decided as table beyond
//     them, walking away from the camera across the table (the direction an occlusion shadow
//     extends): a shadow behind a strand ends on the table and gets its colour; a lower strand
//     hidden under a crossing's upper strand re-emerges beyond the shadow and continues through
//     it. Off the grid or outside the image: the table's colour.
template <class = void>
void fill_no_data(rgbd_result& res, const pinhole_camera& cam,
                  const table_grid& grid, const float* depth, double fill_h, const rgbd_options& o,
                  rgbd_workspace& ws) {
  const int gw = grid.width, gh = grid.height, w = cam.width(), h = cam.height();
  const std::size_t gn = static_cast<std::size_t>(gw) * static_cast<std::size_t>(gh);
  std::uint8_t* rgb = res.top_down.rgb.data();
  std::uint16_t* hv = res.top_down.height.data();
  const std::uint8_t* cov = res.coverage.data();
  const std::uint8_t* table = res.table_rgb.data();
  // state: 0 data, 1 table (decided), 2 undecided, 3 hole filled from its neighbours
  std::vector<std::uint8_t>& state = ws.fill_state;
  state.assign(gn, 0);
  const auto idx = [gw](int x, int y) {
    return static_cast<std::size_t>(y) * static_cast<std::size_t>(gw) + static_cast<std::size_t>(x);
  };
  const auto paint = [rgb](std::size_t i, const std::uint8_t* c) {
    rgb[3 * i] = c[0];
    rgb[3 * i + 1] = c[1];
    rgb[3 * i + 2] = c[2];
  };
  const std::uint16_t rope_level = grid.cam.height_value(0.5 * fill_h);
  const Eigen::Isometry3d to_camera = res.camera_in_table.inverse();
  const double a = std::max(res.plane.noise_a, 1e-4);
  for (int y = 0; y < gh; ++y)
    for (int x = 0; x < gw; ++x) {
      const std::size_t i = idx(x, y);
      if (cov[i] != 0) continue;
      hv[i] = 0;
      // a. a small hole
      int n_rope = 0, n_table = 0;
      std::array<int, 3> sum_rope{0, 0, 0}, sum_table{0, 0, 0};
      for (int dy = -1; dy <= 1; ++dy)
        for (int dx = -1; dx <= 1; ++dx) {
          const int xx = x + dx, yy = y + dy;
          if ((dx == 0 && dy == 0) || xx < 0 || yy < 0 || xx >= gw || yy >= gh) continue;
          const std::size_t j = idx(xx, yy);
          if (cov[j] == 0) continue;
          const bool rope = hv[j] > rope_level;
          (rope ? n_rope : n_table)++;
          std::array<int, 3>& acc = rope ? sum_rope : sum_table;
          for (std::size_t c = 0; c < 3; ++c) acc[c] += rgb[3 * j + c];
        }
      if (n_rope + n_table >= 5) {
        const bool rope = n_rope > n_table;
        const int cnt = rope ? n_rope : n_table;
        const std::array<int, 3>& acc = rope ? sum_rope : sum_table;
        const std::uint8_t c[3] = {static_cast<std::uint8_t>(acc[0] / cnt),
                                   static_cast<std::uint8_t>(acc[1] / cnt),
                                   static_cast<std::uint8_t>(acc[2] / cnt)};
        paint(i, c);
        state[i] = rope ? 4 : 3;
        continue;
      }
      // b. the ray test
      const Eigen::Vector2d t = grid.cam.to_table(Eigen::Vector2d(x, y));
      const Eigen::Vector3d pc = to_camera * Eigen::Vector3d(t.x(), t.y(), fill_h);
      state[i] = 1;
      if (!(pc.z() > 0)) continue;
      const Eigen::Vector2d px = cam.project(pc);
      const long u = std::lround(px.x()), v = std::lround(px.y());
      if (u < 0 || v < 0 || u >= w || v >= h) continue;  // outside the image: the table
      const float zo = depth[static_cast<std::size_t>(v) * static_cast<std::size_t>(w) +
                             static_cast<std::size_t>(u)];
      const double tol = std::max(o.plane.min_threshold, 2.5 * a * pc.z() * pc.z());
      if (!(zo > 0 && static_cast<double>(zo) > pc.z() + tol)) state[i] = 2;
    }
  // c. undecided cells: walk away from the camera to the first cell with data or table.
  const Eigen::Vector2d eye = grid.cam.to_pixel(res.camera_in_table.translation().head<2>());
  const int max_steps = 2 * (gw + gh);
  const double s = grid.cam.meters_per_pixel();
  const double eye_z = std::max(1e-3, res.camera_in_table.translation().z());
  const double r_est = fill_h / o.fill_fraction / 1.8;  // median height of a tube ≈ 1.8 r
  for (int y = 0; y < gh; ++y)
    for (int x = 0; x < gw; ++x) {
      const std::size_t i = idx(x, y);
      if (state[i] == 0 || state[i] >= 3) continue;
      const std::uint8_t* col = table;
      if (state[i] == 2) {
        Eigen::Vector2d d = Eigen::Vector2d(x, y) - eye;
        const double len = d.norm();
        if (len > 0.5) {
          d *= 0.7 / len;
          // The far flank of a tube: its points seen at more than `flank_incidence` give no
          // depth, so the rope ends short of its true edge by up to r·(1 − sin(φ − θ)) on the
          // side away from the camera (θ: the ray's angle from the vertical). A rope cell that
          // near towards the camera continues over the cell.
          const double theta = std::atan(len * s / eye_z);
          const double flank =
              r_est * (1 - std::sin(std::max(0.0, o.flank_incidence - theta))) / s;
          Eigen::Vector2d q(x, y);
          for (int k = 1; 0.7 * k <= flank; ++k) {
            q -= d;
            const long qx = std::lround(q.x()), qy = std::lround(q.y());
            if (qx < 0 || qy < 0 || qx >= gw || qy >= gh) break;
            const std::size_t j = idx(static_cast<int>(qx), static_cast<int>(qy));
            if (state[j] == 1 ||
                ((state[j] == 0 || state[j] == 3 || state[j] == 4) && hv[j] <= rope_level))
              break;
            if (state[j] == 0 && hv[j] > rope_level) {
              col = rgb + 3 * j;
              break;
            }
          }
          if (col != table) state[i] = 5;  // continued over its far flank
          q = Eigen::Vector2d(x, y);
          for (int k = 0; o.continue_along_view && col == table && k < max_steps; ++k) {
            q += d;
            const long qx = std::lround(q.x()), qy = std::lround(q.y());
            if (qx < 0 || qy < 0 || qx >= gw || qy >= gh) break;
            const std::size_t j = idx(static_cast<int>(qx), static_cast<int>(qy));
            if (state[j] == 1) break;
            if (state[j] == 0 || state[j] == 3 || state[j] == 4) {
              col = rgb + 3 * j;
              break;
            }
          }
        }
      }
      paint(i, col);
    }
  if (o.continue_along_strands) continue_hidden_strands(res, grid, state, rope_level, eye, r_est, o);
}

}  // namespace detail

/// Turns one RGB-D frame into the top-down frame of the pipeline on `grid`.
///
/// 1. Depth → points in the camera file's table frame (p = pose · z·(x, y, 1), with (x, y) the
///    pixel's undistorted ray).
/// 2. The table plane (`fit_table_plane` on every `plane_stride`-th pixel outside `exclude`);
///    the fitted plane becomes z = 0 of the output frame (`table_plane::nominal_to_fitted`).
/// 3. Edge-keeping depth smoothing (`smoothing`).
/// 4. Each pixel with depth is splatted onto the grid as its footprint at its own height: the
///    four corner rays of the pixel meet the horizontal plane through its point; grid cells whose
///    centres lie in that quadrilateral (scaled by `footprint`) take the pixel's colour and
///    height unless a higher point is there already (the top surface wins, as in a top-down
///    view). A footprint smaller than a cell lands in the cell under its point.
/// 5. Cells nothing landed on are no data: height 0 (which stage 9 of the pipeline ignores);
///    their colour comes only from what the camera saw (`detail::fill_no_data`): small holes
///    from their neighbours of the same class; cells whose ray at `fill_height` passes them and
///    meets something farther are table (`table_rgb`); the others take the colour of the first
///    cell with data beyond them, away from the camera (a shadow behind a strand ends on the
///    table; a lower strand hidden under a crossing re-emerges beyond it).
///
/// @throws invalid_image for a frame that does not fit its camera (`validate_rgbd`), a bad grid,
/// or a frame without a table (`fit_table_plane`'s "no table: …").
/// Complexity: O(pixels · footprint cells + grid cells).
template <class = void>
[[nodiscard]] inline rgbd_result rgbd_to_frame(const rgbd_view& f, const pinhole_camera& cam,
                                               const table_grid& grid, const rgbd_options& o,
                                               rgbd_workspace& ws) {
  validate_rgbd(f, cam);
  validate(grid);
  if (!o.exclude.empty() &&
      (o.exclude.width() != cam.width() || o.exclude.height() != cam.height() ||
       o.exclude.channels() != 1))
    detail::raise<invalid_image>("RGB-D frame: the exclusion mask is " +
                                 std::to_string(o.exclude.width()) + "x" +
                                 std::to_string(o.exclude.height()) + " but the camera is " +
                                 std::to_string(cam.width()) + "x" + std::to_string(cam.height()));
  if (o.smoothing < 0 || o.smoothing > 8 || o.plane_stride < 1 || o.plane_stride > 64 ||
      !(o.footprint >= 0.5 && o.footprint <= 4))
    detail::raise<invalid_input>("rgbd_options: smoothing, plane_stride or footprint out of range");
  if (ws.rays.width == 0 || !(ws.rays.intrinsics == cam.intrinsics()))
    ws.rays = pinhole_ray_map(cam);
  const int w = cam.width(), h = cam.height();
  const std::size_t n = static_cast<std::size_t>(w) * static_cast<std::size_t>(h);
  const auto at = [w](int u, int v) {
    return static_cast<std::size_t>(v) * static_cast<std::size_t>(w) + static_cast<std::size_t>(u);
  };
  ws.depth.assign(n, 0.0f);
  for (int v = 0; v < h; ++v)
    for (int u = 0; u < w; ++u) ws.depth[at(u, v)] = detail::depth_metres(f, cam, u, v);
  const Eigen::Matrix3d r0 = cam.pose().linear();
  const Eigen::Vector3d t0 = cam.pose().translation();
  const auto nominal_point = [&](int u, int v, double z) {
    const Eigen::Vector2d q = ws.rays.at(u, v);
    return Eigen::Vector3d(r0 * Eigen::Vector3d(q.x() * z, q.y() * z, z) + t0);
  };

  rgbd_result res;
  // 2. the plane
  ws.points.clear();
  ws.point_depth.clear();
  for (int v = 0; v < h; v += o.plane_stride)
    for (int u = 0; u < w; u += o.plane_stride) {
      const float z = ws.depth[at(u, v)];
      if (z == 0.0f || (!o.exclude.empty() && o.exclude(u, v) != 0)) continue;
      ws.points.push_back(nominal_point(u, v, z));
      ws.point_depth.push_back(z);
    }
  if (o.fit_plane) {
    res.plane = fit_table_plane(ws.points, ws.point_depth, o.plane);
  } else {
    res.plane.points = ws.points.size();
    // The noise model from the residuals of z = 0 (for the smoothing and the inlier picture).
    std::vector<double> ratio;
    for (std::size_t i = 0; i < ws.points.size(); ++i)
      ratio.push_back(std::abs(ws.points[i].z()) / (ws.point_depth[i] * ws.point_depth[i]));
    res.plane.noise_a = 1.4826 * detail::median_of(ratio);
  }
  const Eigen::Isometry3d pose = res.plane.nominal_to_fitted * cam.pose();
  res.camera_in_table = pose;
  const Eigen::Matrix3f rf = pose.linear().cast<float>();
  const Eigen::Vector3f cf = pose.translation().cast<float>();

  // Inlier picture and the table's colour (median per channel of inlier pixels).
  res.inliers = image_u8(w, h);
  std::array<std::array<std::uint32_t, 256>, 3> hist{};
  std::uint32_t inlier_count = 0;
  for (int v = 0; v < h; ++v)
    for (int u = 0; u < w; ++u) {
      const float z = ws.depth[at(u, v)];
      if (z == 0.0f) continue;
      const Eigen::Vector3d p = nominal_point(u, v, z);
      const bool in = std::abs(res.plane.height_of(p)) < res.plane.band(z, o.plane);
      res.inliers(u, v) = in ? 255 : 128;
      if (in) {
        ++inlier_count;
        for (int c = 0; c < 3; ++c) ++hist[static_cast<std::size_t>(c)][f.rgb(u, v, c)];
      }
    }
  for (std::size_t c = 0; c < 3; ++c) {
    std::uint32_t acc = 0;
    for (std::size_t b = 0; b < 256; ++b) {
      acc += hist[c][b];
      if (2 * acc >= inlier_count) {
        res.table_rgb[c] = static_cast<std::uint8_t>(b);
        break;
      }
    }
  }

  // 3. edge-keeping smoothing
  const float* depth = ws.depth.data();
  if (o.smoothing > 0) {
    ws.smooth.assign(n, 0.0f);
    const int k = o.smoothing;
    const double a = std::max(res.plane.noise_a, 1e-4);
    for (int v = 0; v < h; ++v)
      for (int u = 0; u < w; ++u) {
        const float z = ws.depth[at(u, v)];
        if (z == 0.0f) continue;
        const float tol = static_cast<float>(std::max(o.plane.min_threshold,
                                                      o.smoothing_sigmas * a * z * z));
        float sum = 0;
        int cnt = 0;
        for (int dv = std::max(0, v - k); dv <= std::min(h - 1, v + k); ++dv)
          for (int du = std::max(0, u - k); du <= std::min(w - 1, u + k); ++du) {
            const float q = ws.depth[at(du, dv)];
            if (q != 0.0f && std::abs(q - z) < tol) sum += q, ++cnt;
          }
        ws.smooth[at(u, v)] = sum / static_cast<float>(cnt);
      }
    depth = ws.smooth.data();
  }

  // 4. splat
  const int gw = grid.width, gh = grid.height;
  const std::size_t gn = static_cast<std::size_t>(gw) * static_cast<std::size_t>(gh);
  ws.top.assign(gn, -std::numeric_limits<float>::infinity());
  res.top_down = kpo::frame::blank(gw, gh);
  res.coverage = image_u8(gw, gh);
  const float gs = static_cast<float>(grid.cam.meters_per_pixel());
  const float gox = static_cast<float>(grid.cam.origin().x());
  const float goy = static_cast<float>(grid.cam.origin().y());
  const float half = 0.5f * static_cast<float>(o.footprint);
  // The pixels' corner rays in the fitted table frame, once per frame.
  ws.corner_dirs.resize(static_cast<std::size_t>(w + 1) * static_cast<std::size_t>(h + 1));
  for (int v = 0; v <= h; ++v)
    for (int u = 0; u <= w; ++u) {
      const Eigen::Vector2d qq = ws.rays.corner_at(u, v);
      ws.corner_dirs[static_cast<std::size_t>(v) * static_cast<std::size_t>(w + 1) +
                     static_cast<std::size_t>(u)] =
          rf * Eigen::Vector3f(static_cast<float>(qq.x()), static_cast<float>(qq.y()), 1.0f);
    }
  std::uint8_t* rgb = res.top_down.rgb.data();
  std::uint16_t* hv = res.top_down.height.data();
  std::uint8_t* cov = res.coverage.data();
  for (int v = 0; v < h; ++v)
    for (int u = 0; u < w; ++u) {
      const float z = depth[at(u, v)];
      if (z == 0.0f) continue;
      const Eigen::Vector2d qc = ws.rays.at(u, v);
      const Eigen::Vector3f dc = rf * Eigen::Vector3f(static_cast<float>(qc.x()),
                                                      static_cast<float>(qc.y()), 1.0f);
      const Eigen::Vector3f p = cf + z * dc;  // the point in the fitted table frame
      const float hz = p.z();
      if (!(hz < cf.z())) continue;  // at or above the camera: not a surface on the table
      // The footprint: corner rays meet the plane z = hz.
      std::array<Eigen::Vector2f, 4> q;
      const int cu[4] = {u, u + 1, u + 1, u}, cv[4] = {v, v, v + 1, v + 1};
      bool ok = true;
      for (int i = 0; i < 4; ++i) {
        const Eigen::Vector3f& d =
            ws.corner_dirs[static_cast<std::size_t>(cv[i]) * static_cast<std::size_t>(w + 1) +
                           static_cast<std::size_t>(cu[i])];
        if (!(d.z() < 0)) {
          ok = false;
          break;
        }
        const float s = (hz - cf.z()) / d.z();
        const Eigen::Vector2f c = cf.head<2>() + s * d.head<2>();
        const Eigen::Vector2f e = p.head<2>() + 2 * half * (c - p.head<2>());
        q[static_cast<std::size_t>(i)] = {(e.x() - gox) / gs, (goy - e.y()) / gs};
      }
      if (!ok) continue;
      const Eigen::Vector2f pc((p.x() - gox) / gs, (goy - p.y()) / gs);
      const std::uint8_t* col = &f.rgb(u, v, 0);
      const auto hval = grid.cam.height_value(static_cast<double>(hz));
      const auto put = [&](int x, int y) {
        const std::size_t i = static_cast<std::size_t>(y) * static_cast<std::size_t>(gw) +
                              static_cast<std::size_t>(x);
        if (hz <= ws.top[i]) return;
        ws.top[i] = hz;
        rgb[3 * i] = col[0];
        rgb[3 * i + 1] = col[1];
        rgb[3 * i + 2] = col[2];
        hv[i] = hval;
        cov[i] = 255;
      };
      float x0 = q[0].x(), x1 = x0, y0 = q[0].y(), y1 = y0;
      for (const auto& c : q) {
        x0 = std::min(x0, c.x()), x1 = std::max(x1, c.x());
        y0 = std::min(y0, c.y()), y1 = std::max(y1, c.y());
      }
      const int ix0 = std::max(0, static_cast<int>(std::ceil(x0)));
      const int ix1 = std::min(gw - 1, static_cast<int>(std::floor(x1)));
      const int iy0 = std::max(0, static_cast<int>(std::ceil(y0)));
      const int iy1 = std::min(gh - 1, static_cast<int>(std::floor(y1)));
      // Orientation of the quad, for the inside test.
      const auto cross = [](const Eigen::Vector2f& a, const Eigen::Vector2f& b,
                            const Eigen::Vector2f& c) {
        return (b.x() - a.x()) * (c.y() - a.y()) - (b.y() - a.y()) * (c.x() - a.x());
      };
      const float orient = cross(q[0], q[1], q[2]) >= 0 ? 1.0f : -1.0f;
      bool any = false;
      for (int y = iy0; y <= iy1; ++y)
        for (int x = ix0; x <= ix1; ++x) {
          const Eigen::Vector2f c(static_cast<float>(x), static_cast<float>(y));
          bool inside = true;
          for (std::size_t i = 0; i < 4 && inside; ++i)
            inside = orient * cross(q[i], q[(i + 1) % 4], c) >= 0;
          if (!inside) continue;
          any = true;
          put(x, y);
        }
      if (!any) {
        const int x = static_cast<int>(std::lround(pc.x())), y = static_cast<int>(std::lround(pc.y()));
        if (x >= 0 && y >= 0 && x < gw && y < gh) put(x, y);
      }
    }
  // 5. no data. Heights stay 0 (stage 9 ignores them); only the colour is chosen, from what
  // the camera did see, never from a surface standing in front of the cell.
  double fill_h = o.fill_height;
  if (!(fill_h >= 0)) {  // automatic: a share of the median height of the points above the table
    std::vector<double> hs;
    for (std::size_t i = 0; i < ws.points.size(); ++i) {
      const double hh = res.plane.height_of(ws.points[i]);
      if (hh > res.plane.band(ws.point_depth[i], o.plane)) hs.push_back(hh);
    }
    fill_h = o.fill_fraction * detail::median_of(hs);
  }
  res.fill_height = fill_h;
  detail::fill_no_data(res, cam, grid, depth, fill_h, o, ws);
  return res;
}

/// `rgbd_to_frame` with a fresh workspace.
template <class = void>
[[nodiscard]] inline rgbd_result rgbd_to_frame(const rgbd_view& f, const pinhole_camera& cam,
                                               const table_grid& grid,
                                               const rgbd_options& o = {}) {
  rgbd_workspace ws;
  return rgbd_to_frame(f, cam, grid, o, ws);
}

/// The 3-D positions (fitted table frame, metres) of K-data points read off a top-down frame:
/// (x, y) of the point and z = the median height of the cells with data within `radius`
/// metres of it — the top surface there (at a crossing, the upper strand's top; the lower
/// strand's centre is about a rope diameter below it). nullopt where no cell has data.
/// Complexity: O(points · radius²).
template <class = void>
[[nodiscard]] inline std::vector<std::optional<Eigen::Vector3d>> kdata_points_3d(
    const kdata& k, const frame_view& top, const camera& grid, double radius) {
  std::vector<std::optional<Eigen::Vector3d>> out;
  out.reserve(k.points.size());
  const double s = grid.meters_per_pixel();
  const int rp = std::max(0, static_cast<int>(std::ceil(radius / s)));
  std::vector<std::uint16_t> vals;
  for (const kpoint& p : k.points) {
    const Eigen::Vector2d px = grid.to_pixel(p.table);
    const int cx = static_cast<int>(std::lround(px.x())), cy = static_cast<int>(std::lround(px.y()));
    vals.clear();
    for (int y = cy - rp; y <= cy + rp; ++y)
      for (int x = cx - rp; x <= cx + rp; ++x) {
        if (!top.height.contains(x, y)) continue;
        if ((x - px.x()) * (x - px.x()) + (y - px.y()) * (y - px.y()) > rp * rp + 0.25) continue;
        const std::uint16_t hv = top.height(x, y);
        if (hv != 0) vals.push_back(hv);
      }
    if (vals.empty()) {
      out.emplace_back(std::nullopt);
      continue;
    }
    const auto mid = vals.begin() + static_cast<std::ptrdiff_t>(vals.size() / 2);
    std::nth_element(vals.begin(), mid, vals.end());
    out.emplace_back(Eigen::Vector3d(p.table.x(), p.table.y(), grid.height_of(*mid)));
  }
  return out;
}

}  // namespace kpo
