/// @file
/// A second generator of rope frames for tests and acceptance counts (docs/vision.md, "The
/// second generator"), deliberately unlike the simulator's renderer (`sim/rope_renderer.hpp`):
/// the rope is a chain of clamped cubic B-splines and Bézier connectors around designed
/// motifs — shallow crossings (10–90° between the strands) on loops down to three rope widths
/// across, bent so that both strands curve through the crossing, and stretches where two strands
/// lie in contact — smoothed by a Gaussian of half a rope width; it is drawn with a width that
/// varies along the rope, Lambert shading under a tilted light, twist stripes, a table with a
/// colour gradient and grain, Gaussian colour and height noise and missing depth. The ground
/// truth (P-data, K-data, every passage's arc length, tangent and crossing angle) is computed
/// from the drawn centreline itself.
#pragma once

#include <Eigen/Core>
#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <numbers>
#include <optional>
#include <utility>
#include <vector>

#include "kpo/core/error.hpp"
#include "kpo/core/random.hpp"
#include "kpo/geometry/curve_kdata.hpp"
#include "kpo/geometry/kdata_to_pdata.hpp"
#include "kpo/vision/camera.hpp"
#include "kpo/vision/frame.hpp"

namespace kpo::testing {

/// What a strand image shows. Lengths in pixels unless said otherwise.
struct strand_image_config {
  int width = 640;
  int height = 480;
  double rope_width = 10;        ///< mean rope width (px)
  double width_variation = 0.1;  ///< the width varies by ± this fraction along the rope
  int loops = 1;                 ///< designed loop motifs, each one crossing (0–3)
  double min_angle = 10;         ///< the designed crossings' angles are uniform in this range
  double max_angle = 90;         ///< (degrees; every crossing of the rope must be ≥ min_angle − 1)
  double min_loop = 3;           ///< loops at least this many rope widths across
  double bend = 0.6;             ///< probability that a motif is bent (strands curve through it)
  bool touch = false;            ///< add a stretch where two strands lie in contact
  double height_noise = 0.0015;  ///< σ of the height noise (m)
  double missing = 0.02;         ///< fraction of height pixels with no data (0)
  double colour_noise = 5;       ///< σ of the colour noise (8-bit levels)
  int max_tries = 400;           ///< random layouts tried before giving up
};

/// One passage of the ground truth, in order along the rope.
struct strand_passage {
  int crossing = 0;      ///< index into `strand_image::crossing_angle`
  bool upper = false;    ///< over (true) or under
  double arc = 0;        ///< arc length from the start tip (m, on the table)
  Eigen::Vector2d at = Eigen::Vector2d::Zero();       ///< table position (m)
  Eigen::Vector2d tangent = Eigen::Vector2d::UnitX();  ///< unit rope direction (table frame)
  double curvature = 0;  ///< |curvature| of the rope there (1/m)
};

/// A generated frame and its ground truth.
struct strand_image {
  frame image;
  kdata truth_kdata;
  pdata truth_pdata;
  std::vector<strand_passage> passages;  ///< along the rope
  std::vector<double> crossing_angle;    ///< degrees in (0, 90], per crossing
  double length = 0;                     ///< rope length (m)
  double rope_width = 0;                 ///< mean width (px)
  double min_gap = 0;  ///< smallest surface gap between strands away from crossings (widths)
  bool touching = false;  ///< some strands lie in contact (gap < 0.1 rope widths)
  int tries = 0;          ///< layouts tried
};

namespace detail {

using vec2 = Eigen::Vector2d;

inline vec2 rot(const vec2& v, double a) {
  return {std::cos(a) * v.x() - std::sin(a) * v.y(), std::sin(a) * v.x() + std::cos(a) * v.y()};
}

inline void append_points(std::vector<vec2>& out, const std::vector<vec2>& add) {
  for (const auto& p : add)
    if (out.empty() || (p - out.back()).norm() > 1e-9) out.push_back(p);
}

// Points every `step` along a straight line from a to b (b included, a not).
inline std::vector<vec2> line_points(const vec2& a, const vec2& b, double step) {
  const int n = std::max(1, static_cast<int>(std::ceil((b - a).norm() / step)));
  std::vector<vec2> out;
  for (int i = 1; i <= n; ++i) out.push_back(a + (b - a) * (static_cast<double>(i) / n));
  return out;
}

// A cubic Bézier curve, sampled densely (t = 0 excluded).
inline std::vector<vec2> bezier_points(const vec2& p0, const vec2& p1, const vec2& p2,
                                       const vec2& p3) {
  const double len = (p1 - p0).norm() + (p2 - p1).norm() + (p3 - p2).norm();
  const int n = std::max(4, static_cast<int>(len));
  std::vector<vec2> out;
  for (int i = 1; i <= n; ++i) {
    const double t = static_cast<double>(i) / n, u = 1 - t;
    out.push_back(u * u * u * p0 + 3 * u * u * t * p1 + 3 * u * t * t * p2 + t * t * t * p3);
  }
  return out;
}

// A clamped uniform cubic B-spline through control points (de Boor), sampled densely.
inline std::vector<vec2> bspline_points(const std::vector<vec2>& ctrl) {
  const int n = static_cast<int>(ctrl.size());
  if (n < 4) return ctrl;
  std::vector<double> knot;
  for (int i = 0; i < 4; ++i) knot.push_back(0);
  for (int i = 1; i < n - 3; ++i) knot.push_back(i);
  for (int i = 0; i < 4; ++i) knot.push_back(n - 3);
  double len = 0;
  for (int i = 1; i < n; ++i)
    len += (ctrl[static_cast<std::size_t>(i)] - ctrl[static_cast<std::size_t>(i - 1)]).norm();
  const int samples = std::max(8, static_cast<int>(len));
  std::vector<vec2> out;
  for (int k = 0; k <= samples; ++k) {
    const double u = (n - 3) * static_cast<double>(k) / samples;
    int span = 3;
    while (span < n - 1 && u >= knot[static_cast<std::size_t>(span + 1)]) ++span;
    std::array<vec2, 4> d;
    for (int j = 0; j < 4; ++j) d[static_cast<std::size_t>(j)] = ctrl[static_cast<std::size_t>(span - 3 + j)];
    for (int r = 1; r <= 3; ++r)
      for (int j = 3; j >= r; --j) {
        const int i = span - 3 + j;
        const double a0 = knot[static_cast<std::size_t>(i)];
        const double a1 = knot[static_cast<std::size_t>(i + 4 - r)];
        const double alpha = a1 > a0 ? (u - a0) / (a1 - a0) : 0.0;
        d[static_cast<std::size_t>(j)] =
            (1 - alpha) * d[static_cast<std::size_t>(j - 1)] + alpha * d[static_cast<std::size_t>(j)];
      }
    out.push_back(d[3]);
  }
  return out;
}

// Uniform resampling every `step` along a polyline (first and last points kept).
inline std::vector<vec2> resample_px(const std::vector<vec2>& p, double step) {
  std::vector<double> s(p.size(), 0.0);
  for (std::size_t i = 1; i < p.size(); ++i) s[i] = s[i - 1] + (p[i] - p[i - 1]).norm();
  const int n = std::max(1, static_cast<int>(std::lround(s.back() / step)));
  std::vector<vec2> out;
  std::size_t j = 0;
  for (int k = 0; k <= n; ++k) {
    const double t = s.back() * k / n;
    while (j + 2 < p.size() && s[j + 1] < t) ++j;
    const double span = s[j + 1] - s[j];
    const double f = span > 0 ? std::clamp((t - s[j]) / span, 0.0, 1.0) : 0.0;
    out.push_back(p[j] + f * (p[j + 1] - p[j]));
  }
  return out;
}

// Gaussian smoothing of the points (σ in samples), the two ends kept fixed; repeated
// three-tap box filters would do too, a direct kernel is clearer.
inline std::vector<vec2> gaussian_smooth(const std::vector<vec2>& p, double sigma) {
  const int r = static_cast<int>(std::ceil(3 * sigma));
  std::vector<double> k(static_cast<std::size_t>(2 * r + 1));
  for (int i = -r; i <= r; ++i)
    k[static_cast<std::size_t>(i + r)] = std::exp(-0.5 * i * i / (sigma * sigma));
  std::vector<vec2> out(p.size());
  const int n = static_cast<int>(p.size());
  for (int i = 0; i < n; ++i) {
    // The window shrinks symmetrically at the ends, so the tips stay put.
    const int rr = std::min({r, i, n - 1 - i});
    vec2 sum = vec2::Zero();
    double wsum = 0;
    for (int j = -rr; j <= rr; ++j) {
      const double wk = k[static_cast<std::size_t>(j + r)];
      sum += wk * p[static_cast<std::size_t>(i + j)];
      wsum += wk;
    }
    out[static_cast<std::size_t>(i)] = sum / wsum;
  }
  return out;
}

// A loop motif in local coordinates: in along a line at −θ/2 through the origin, a turn of
// radius `radius` around (c, 0), back along the line at +θ/2 through the origin (the crossing),
// arms reaching `arm` beyond it. Returns the points and the in/out directions.
inline std::vector<vec2> loop_motif(double theta, double radius, double arm) {
  const double h = theta / 2;
  const double c = radius / std::sin(h);
  const vec2 u1(std::cos(h), std::sin(h));   // the way in, after the crossing
  const vec2 u2(std::cos(h), -std::sin(h));  // the way back goes along −u2
  const vec2 t1 = c * std::cos(h) * u1;
  const vec2 t2 = c * std::cos(h) * u2;
  std::vector<vec2> out{-arm * u1};
  append_points(out, line_points(-arm * u1, t1, 1.0));
  // The arc from t1 to t2 around (c, 0), turning clockwise through the far side.
  const vec2 centre(c, 0);
  const double a0 = std::atan2(t1.y() - centre.y(), t1.x() - centre.x());
  const double a1 = std::atan2(t2.y() - centre.y(), t2.x() - centre.x());
  double sweep = a1 - a0;  // clockwise: negative
  while (sweep > 0) sweep -= 2 * std::numbers::pi;
  const int m = std::max(8, static_cast<int>(std::abs(sweep) * radius));
  for (int i = 1; i <= m; ++i) {
    const double a = a0 + sweep * i / m;
    out.push_back(centre + radius * vec2(std::cos(a), std::sin(a)));
  }
  append_points(out, line_points(t2, -arm * u2, 1.0));
  return out;
}

// A contact motif: in along y = 0, a bulb-shaped turn, back along y = d for `contact` pixels
// beside the way in (the two strands touch when d is the rope width).
inline std::vector<vec2> touch_motif(double d, double contact, double radius, double arm) {
  std::vector<vec2> out{vec2(-arm, 0)};
  append_points(out, line_points(vec2(-arm, 0), vec2(contact, 0), 1.0));
  // Swing out (away from the other strand), round, and back in above it.
  append_points(out, bezier_points(vec2(contact, 0), vec2(contact + radius, 0),
                                   vec2(contact + radius, -radius),
                                   vec2(contact + 2 * radius, -radius)));
  append_points(out, bezier_points(vec2(contact + 2 * radius, -radius),
                                   vec2(contact + 4 * radius, -radius),
                                   vec2(contact + 4 * radius, d + radius),
                                   vec2(contact + 2 * radius, d + radius)));
  append_points(out, bezier_points(vec2(contact + 2 * radius, d + radius),
                                   vec2(contact + radius, d + radius), vec2(contact + radius, d),
                                   vec2(contact, d)));
  append_points(out, line_points(vec2(contact, d), vec2(-arm, d), 1.0));
  return out;
}

// Bends local coordinates around a circle of radius `rb` (signed): the x axis becomes an arc,
// angles at the origin are kept, so both strands of a crossing there curve through it.
inline vec2 bend_point(const vec2& p, double rb) {
  if (!std::isfinite(rb)) return p;
  const double a = p.x() / rb;
  return {(rb - p.y()) * std::sin(a), rb - (rb - p.y()) * std::cos(a)};
}

struct crossing_found {
  std::size_t i = 0, j = 0;  // pieces (i < j)
  double ti = 0, tj = 0;
  vec2 at = vec2::Zero();
};

// Self-crossings of the polyline, through a grid of cells.
inline std::vector<crossing_found> self_crossings_px(const std::vector<vec2>& p, int width,
                                                     int height) {
  const double cell = 8;
  const int nx = static_cast<int>(width / cell) + 3, ny = static_cast<int>(height / cell) + 3;
  std::vector<std::vector<std::size_t>> grid(static_cast<std::size_t>(nx * ny));
  const auto cell_of = [&](const vec2& q) {
    const int cx = std::clamp(static_cast<int>(std::floor(q.x() / cell)) + 1, 0, nx - 1);
    const int cy = std::clamp(static_cast<int>(std::floor(q.y() / cell)) + 1, 0, ny - 1);
    return std::pair{cx, cy};
  };
  for (std::size_t i = 0; i + 1 < p.size(); ++i) {
    const auto [x0, y0] = cell_of(p[i]);
    const auto [x1, y1] = cell_of(p[i + 1]);
    for (int y = std::min(y0, y1); y <= std::max(y0, y1); ++y)
      for (int x = std::min(x0, x1); x <= std::max(x0, x1); ++x)
        grid[static_cast<std::size_t>(y * nx + x)].push_back(i);
  }
  std::vector<crossing_found> out;
  for (const auto& c : grid)
    for (std::size_t a = 0; a < c.size(); ++a)
      for (std::size_t b = a + 1; b < c.size(); ++b) {
        const std::size_t i = std::min(c[a], c[b]), j = std::max(c[a], c[b]);
        if (j <= i + 1) continue;
        const vec2 u = p[i + 1] - p[i], v = p[j + 1] - p[j], q = p[j] - p[i];
        const double den = u.x() * v.y() - u.y() * v.x();
        if (std::abs(den) < 1e-12) continue;
        const double t = (q.x() * v.y() - q.y() * v.x()) / den;
        const double k = (q.x() * u.y() - q.y() * u.x()) / den;
        if (t < 0 || t >= 1 || k < 0 || k >= 1) continue;
        bool dup = false;
        for (const auto& f : out) dup = dup || (f.i == i && f.j == j);
        if (!dup) out.push_back({i, j, t, k, p[i] + t * u});
      }
  std::sort(out.begin(), out.end(),
            [](const crossing_found& x, const crossing_found& y) { return x.i < y.i; });
  return out;
}

inline double clamp_byte(double v) { return std::clamp(v, 0.0, 255.0); }

}  // namespace detail

/// The default camera of strand images: 1 mm per pixel, the image centred on the table origin,
/// heights in 0.1 mm.
[[nodiscard]] inline camera strand_image_camera(const strand_image_config& cfg) {
  return camera(0.001, Eigen::Vector2d(-0.0005 * cfg.width, 0.0005 * cfg.height), 0.0001);
}

/// Frame `i` of the strand acceptance count (examples/23_strand_acceptance.cpp): its
/// configuration (rope width 6–12 px, one or two loops, strands brought to touch in every tenth
/// frame, every other frame's designed crossings from the shallow end, ≤ 30°) and its seed
/// (`strand_acceptance_seed`), so that tests replay the count's frames.
[[nodiscard]] inline strand_image_config strand_acceptance_config(int i) {
  strand_image_config cfg;
  cfg.rope_width = 6 + (i * 7919) % 7;
  cfg.loops = 1 + i % 2;
  cfg.touch = i % 10 == 9;
  if (i % 2 == 0) cfg.max_angle = 30;
  return cfg;
}
/// The seed of frame `i` of the strand acceptance count.
[[nodiscard]] inline unsigned strand_acceptance_seed(int i) { return 5000 + static_cast<unsigned>(i); }

/// A random rope frame as `cfg` describes, reproducible from `seed`, drawn through `cam`
/// (orthographic; see `strand_image_camera`). Returns nothing when no layout satisfying the
/// constraints (inside the image, loops ≥ `min_loop` widths, every crossing ≥ `min_angle` − 1°
/// and its strands running on past the overlap before a tip, strands apart by ≥ 0.6 widths away
/// from crossings unless `touch`, crossings apart) is found in
/// `max_tries` tries.
/// @throws invalid_input for a configuration outside its ranges (sizes, widths, angles).
[[nodiscard]] inline std::optional<strand_image> try_strand_image(const strand_image_config& cfg,
                                                                 random_seed seed,
                                                                 const camera& cam) {
  using detail::vec2;
  if (cfg.width < 64 || cfg.height < 64 || cfg.width > 4096 || cfg.height > 4096)
    kpo::detail::raise<invalid_input>("strand_image: the image must be 64..4096 pixels a side");
  if (!(cfg.rope_width >= 3 && cfg.rope_width <= 40))
    kpo::detail::raise<invalid_input>("strand_image: the rope width must be 3..40 px");
  if (!(cfg.min_angle >= 5 && cfg.min_angle <= cfg.max_angle && cfg.max_angle <= 90))
    kpo::detail::raise<invalid_input>("strand_image: the angles must satisfy 5 <= min <= max <= 90");
  if (cfg.loops < 0 || cfg.loops > 3)
    kpo::detail::raise<invalid_input>("strand_image: 0..3 loop motifs");
  if (!(cfg.width_variation >= 0 && cfg.width_variation < 0.5) || !(cfg.min_loop >= 2))
    kpo::detail::raise<invalid_input>("strand_image: width variation in [0, 0.5), loops >= 2 widths");
  random_engine rng(seed);
  const double w = cfg.rope_width;
  const double pi = std::numbers::pi;
  const double deg = pi / 180;
  const double margin = 2 * w;
  const vec2 lo(margin, margin), hi(cfg.width - margin, cfg.height - margin);
  const auto inside = [&](const vec2& q) {
    return q.x() >= lo.x() && q.y() >= lo.y() && q.x() <= hi.x() && q.y() <= hi.y();
  };
  const auto random_point = [&] {
    return vec2(rng.uniform(lo.x(), hi.x()), rng.uniform(lo.y(), hi.y()));
  };
  for (int attempt = 1; attempt <= cfg.max_tries; ++attempt) {
    // 1. The layout: motifs placed at random, joined by Bézier connectors and B-spline tails.
    std::vector<std::vector<vec2>> motifs;
    for (int m = 0; m < cfg.loops + (cfg.touch ? 1 : 0); ++m) {
      const bool touch_motif = cfg.touch && m == cfg.loops;
      const double radius = 0.5 * w * cfg.min_loop * rng.uniform(1.0, 1.3);
      std::vector<vec2> local;
      if (touch_motif) {
        local = detail::touch_motif(w * rng.uniform(0.9, 1.05), w * rng.uniform(3, 8), radius,
                                    w * rng.uniform(2, 4));
      } else {
        const double theta = rng.uniform(cfg.min_angle, cfg.max_angle) * deg;
        const double arm = 1.6 * w / std::sin(theta) + w * rng.uniform(2.5, 4);
        local = detail::loop_motif(theta, radius, arm);
      }
      if (rng.chance(cfg.bend)) {
        double extent = 0;
        for (const auto& q : local) extent = std::max(extent, q.norm());
        const double rb = (rng.chance(0.5) ? 1 : -1) * std::max(4 * w, extent * rng.uniform(0.7, 2));
        for (auto& q : local) q = detail::bend_point(q, rb);
      }
      // A random turn, then a random place where the whole motif fits in the image.
      const double phi = rng.uniform(0, 2 * pi);
      vec2 bmin(1e18, 1e18), bmax(-1e18, -1e18);
      for (auto& q : local) {
        q = detail::rot(q, phi);
        bmin = bmin.cwiseMin(q);
        bmax = bmax.cwiseMax(q);
      }
      const vec2 room_lo = lo - bmin, room_hi = hi - bmax;
      if (room_lo.x() > room_hi.x() || room_lo.y() > room_hi.y()) break;
      const vec2 at(rng.uniform(room_lo.x(), room_hi.x()), rng.uniform(room_lo.y(), room_hi.y()));
      for (auto& q : local) q += at;
      motifs.push_back(std::move(local));
    }
    if (static_cast<int>(motifs.size()) < cfg.loops + (cfg.touch ? 1 : 0)) continue;
    const auto clamp_in = [&](const vec2& q) { return vec2(q.cwiseMax(lo).cwiseMin(hi)); };
    std::vector<vec2> path;
    {
      // A tail: a B-spline through 3–5 random points, ending where the first piece begins.
      std::vector<vec2> ctrl;
      const int k = rng.integer(2, 4);
      for (int i = 0; i < k; ++i) ctrl.push_back(random_point());
      if (motifs.empty()) {
        for (int i = 0; i < 3; ++i) ctrl.push_back(random_point());
        path = detail::bspline_points(ctrl);
      } else {
        const auto& f = motifs.front();
        const vec2 dir = (f[1] - f[0]).normalized();
        ctrl.push_back(clamp_in(f[0] - 3 * w * dir));
        ctrl.push_back(clamp_in(f[0] - 1.5 * w * dir));
        ctrl.push_back(f[0]);
        path = detail::bspline_points(ctrl);
      }
    }
    for (std::size_t m = 0; m < motifs.size(); ++m) {
      if (m > 0) {
        const auto& prev = motifs[m - 1];
        const auto& next = motifs[m];
        const vec2 a = prev.back(), b = next.front();
        const vec2 da = (prev.back() - prev[prev.size() - 2]).normalized();
        const vec2 db = (next[1] - next[0]).normalized();
        const double len = std::max(3 * w, (b - a).norm() / 3);
        detail::append_points(
            path, detail::bezier_points(a, a + len * da, b - len * db, b));
      }
      detail::append_points(path, motifs[m]);
    }
    if (!motifs.empty()) {
      const auto& l = motifs.back();
      const vec2 dir = (l.back() - l[l.size() - 2]).normalized();
      std::vector<vec2> ctrl{l.back(), clamp_in(l.back() + 1.5 * w * dir),
                             clamp_in(l.back() + 3 * w * dir)};
      const int k = rng.integer(2, 4);
      for (int i = 0; i < k; ++i) ctrl.push_back(random_point());
      const auto tail = detail::bspline_points(ctrl);
      detail::append_points(path, tail);
    }
    // 2. Smooth (no kinks where pieces join), resample every half pixel.
    std::vector<vec2> p = detail::resample_px(path, 0.5);
    p = detail::resample_px(detail::gaussian_smooth(p, w), 0.5);  // σ = w/2 px = w samples
    if (p.size() < 8) continue;
    bool ok = std::all_of(p.begin(), p.end(), inside);
    if (!ok) continue;
    const std::size_t np = p.size();
    std::vector<double> s(np, 0.0);
    for (std::size_t i = 1; i < np; ++i) s[i] = s[i - 1] + (p[i] - p[i - 1]).norm();
    // Tangents and curvature (over ± 2 samples).
    std::vector<vec2> tan(np);
    std::vector<double> kappa(np, 0.0);
    for (std::size_t i = 0; i < np; ++i) {
      const std::size_t a = i >= 2 ? i - 2 : 0, b = std::min(np - 1, i + 2);
      tan[i] = (p[b] - p[a]).normalized();
    }
    const std::size_t kw = std::max<std::size_t>(2, static_cast<std::size_t>(w / 2));
    for (std::size_t i = kw; i + kw < np; ++i) {
      const vec2 d1 = p[i] - p[i - kw], d2 = p[i + kw] - p[i];
      const double turn = std::atan2(d1.x() * d2.y() - d1.y() * d2.x(), d1.dot(d2));
      kappa[i] = std::abs(turn) / (0.5 * (s[i + kw] - s[i - kw]));
    }
    const double min_radius = 0.5 * cfg.min_loop * w * 0.7;
    if (*std::max_element(kappa.begin(), kappa.end()) > 1 / min_radius) continue;
    // 3. Crossings: angles, spacing.
    const auto found = detail::self_crossings_px(p, cfg.width, cfg.height);
    struct xing {
      double s1, s2, angle;
      vec2 at;
      std::size_t i, j;
      double ti, tj;
    };
    std::vector<xing> xs;
    for (const auto& f : found) {
      const vec2 u = (p[f.i + 1] - p[f.i]).normalized(), v = (p[f.j + 1] - p[f.j]).normalized();
      const double angle = std::acos(std::clamp(std::abs(u.dot(v)), 0.0, 1.0)) / deg;
      xs.push_back({s[f.i] + f.ti * (s[f.i + 1] - s[f.i]), s[f.j] + f.tj * (s[f.j + 1] - s[f.j]),
                    angle, f.at, f.i, f.j, f.ti, f.tj});
    }
    const auto reach = [&](const xing& x) {  // where the crossing's strands are still close
      return 1.6 * w / std::sin(std::max(x.angle, 1.0) * deg) + 2 * w;
    };
    // Each crossing visible as an X: both strands run on until they are 0.6 widths apart (the
    // crossing's reach, below) before a tip.
    for (const auto& x : xs) {
      const double past = 1.6 * w / std::sin(std::max(x.angle, 1.0) * deg) + 2 * w;
      ok = ok && x.angle >= cfg.min_angle - 1 && x.s2 - x.s1 > 2.5 * w && x.s1 > past &&
           s.back() - x.s2 > past;
    }
    for (std::size_t a = 0; a < xs.size() && ok; ++a)
      for (std::size_t b = 0; b < xs.size() && ok; ++b) {
        if (a == b) continue;
        const double r = reach(xs[a]);
        for (const double sb : {xs[b].s1, xs[b].s2})
          ok = ok && std::abs(sb - xs[a].s1) > r && std::abs(sb - xs[a].s2) > r;
      }
    if (!ok) continue;
    // 4. Close approaches away from crossings: a gap of 0.6 widths at least, or contact (a
    //    touch motif). Brute force over a coarse subsample, then exact.
    double min_gap = 1e9;
    {
      const std::size_t stride = 2;
      for (std::size_t i = 0; i < np && ok; i += stride)
        for (std::size_t j = i + stride; j < np; j += stride) {
          if (s[j] - s[i] < 3 * w) continue;
          const double d = (p[i] - p[j]).norm();
          if (d > 2 * w) continue;
          bool explained = false;
          for (const auto& x : xs) {
            const double r = reach(x);
            explained = explained || (std::abs(s[i] - x.s1) < r && std::abs(s[j] - x.s2) < r);
          }
          if (explained) continue;
          min_gap = std::min(min_gap, d / w - 1);
        }
    }
    if (min_gap < 0.6 && !cfg.touch) continue;
    if (cfg.touch && (min_gap > 0.1 || min_gap < -0.15)) continue;
    // 5. The drawing: width profile, lifts at the upper passages, shading, noise.
    strand_image out;
    out.tries = attempt;
    out.rope_width = w;
    out.min_gap = min_gap;
    out.touching = min_gap < 0.1;
    const double lambda = w * rng.uniform(8, 20), phase = rng.uniform(0, 2 * pi);
    const auto radius_at = [&](double sv) {
      return 0.5 * w * (1 + cfg.width_variation * std::sin(2 * pi * sv / lambda + phase));
    };
    std::vector<char> first_upper(xs.size());
    for (auto& f : first_upper) f = rng.chance(0.5) ? 1 : 0;
    const auto lift_at = [&](double sv) {
      double l = 0;
      for (std::size_t c = 0; c < xs.size(); ++c) {
        const double su = first_upper[c] ? xs[c].s1 : xs[c].s2;
        const double half = w / std::sin(xs[c].angle * deg) + 1.5 * w;
        const double x = std::abs(sv - su) / half;
        if (x < 1) l = std::max(l, 1.1 * w * (1 - x * x) * (1 - x * x));
      }
      return l;
    };
    const int W = cfg.width, H = cfg.height;
    const auto at = [&](int x, int y) {
      return static_cast<std::size_t>(y) * static_cast<std::size_t>(W) + static_cast<std::size_t>(x);
    };
    std::vector<double> top(static_cast<std::size_t>(W) * static_cast<std::size_t>(H), -1.0);
    std::vector<std::array<double, 3>> colour(top.size());
    // Light: tilted, from a random azimuth; a rope colour unlike the table's.
    const double az = rng.uniform(0, 2 * pi), el = rng.uniform(35, 70) * deg;
    const Eigen::Vector3d light(std::cos(el) * std::cos(az), std::cos(el) * std::sin(az),
                                std::sin(el));
    const std::array<std::array<double, 3>, 5> rope_colours = {
        {{200, 60, 50}, {60, 90, 200}, {230, 200, 60}, {40, 160, 80}, {235, 235, 225}}};
    const std::array<std::array<double, 3>, 3> table_colours = {
        {{120, 118, 112}, {150, 110, 70}, {70, 75, 80}}};
    const auto& rc = rope_colours[rng.index(rope_colours.size())];
    const auto& tc = table_colours[rng.index(table_colours.size())];
    const double pitch = w * rng.uniform(1.2, 2.5);
    for (std::size_t i = 0; i < np; ++i) {
      const double r = radius_at(s[i]);
      const double lift = lift_at(s[i]);
      const vec2 c = p[i];
      const vec2 nrm(-tan[i].y(), tan[i].x());
      for (int y = static_cast<int>(std::floor(c.y() - r)); y <= static_cast<int>(std::ceil(c.y() + r)); ++y)
        for (int x = static_cast<int>(std::floor(c.x() - r)); x <= static_cast<int>(std::ceil(c.x() + r)); ++x) {
          if (x < 0 || y < 0 || x >= W || y >= H) continue;
          const vec2 d = vec2(x, y) - c;
          const double d2 = d.squaredNorm();
          if (d2 > r * r) continue;
          const double zs = std::sqrt(r * r - d2);
          const double z = r + lift + zs;
          auto& t = top[at(x, y)];
          if (z <= t) continue;
          t = z;
          const Eigen::Vector3d n(d.x() / r, -d.y() / r, zs / r);  // y up for the light
          const double lambert = std::max(0.0, n.dot(light));
          const double u = std::clamp(d.dot(nrm) / r, -1.0, 1.0);
          const double stripe = 0.88 + 0.12 * std::sin(2 * pi * (s[i] / pitch + std::asin(u) / pi));
          const double shade = (0.55 + 0.55 * lambert) * stripe;
          for (int k = 0; k < 3; ++k)
            colour[at(x, y)][static_cast<std::size_t>(k)] = rc[static_cast<std::size_t>(k)] * shade;
        }
    }
    out.image = frame::blank(W, H);
    const double gx = rng.uniform(-0.15, 0.15), gy = rng.uniform(-0.15, 0.15);
    const double grain_f = rng.uniform(0.05, 0.2), grain_a = rng.uniform(0, 8);
    const double mpp = cam.meters_per_pixel();
    for (int y = 0; y < H; ++y)
      for (int x = 0; x < W; ++x) {
        const double z = top[at(x, y)];
        const double grad = 1 + gx * (x - W / 2.0) / W + gy * (y - H / 2.0) / H;
        for (int k = 0; k < 3; ++k) {
          const double base = z >= 0 ? colour[at(x, y)][static_cast<std::size_t>(k)]
                                     : tc[static_cast<std::size_t>(k)] * grad +
                                           grain_a * std::sin(grain_f * (x + 0.3 * y) +
                                                              std::sin(0.05 * y));
          out.image.rgb(x, y, k) =
              static_cast<std::uint8_t>(std::lround(detail::clamp_byte(base + cfg.colour_noise * rng.normal())));
        }
        double hm = (z >= 0 ? z * mpp : 0.0) + cfg.height_noise * rng.normal();
        if (rng.chance(cfg.missing)) hm = 0;
        out.image.height(x, y) = cam.height_value(hm);
      }
    // 6. The ground truth from the drawn centreline.
    std::vector<vec2> table(np), dirs(np);
    for (std::size_t i = 0; i < np; ++i) table[i] = cam.to_table(p[i]);
    for (std::size_t i = 0; i < np; ++i) {
      const std::size_t a = i > 0 ? i - 1 : 0, b = std::min(np - 1, i + 1);
      dirs[i] = (table[b] - table[a]).normalized();
    }
    std::vector<curve_passage> passages;
    std::vector<std::pair<double, strand_passage>> along;
    for (std::size_t c = 0; c < xs.size(); ++c) {
      out.crossing_angle.push_back(xs[c].angle);
      const vec2 pt = cam.to_table(xs[c].at);
      for (int k = 0; k < 2; ++k) {
        const std::size_t piece = k == 0 ? xs[c].i : xs[c].j;
        const double tt = k == 0 ? xs[c].ti : xs[c].tj;
        curve_passage cp;
        cp.at = {piece, tt};
        cp.point = pt;
        cp.direction = (table[piece + 1] - table[piece]).normalized();
        cp.upper = (k == 0) == (first_upper[c] != 0);
        cp.crossing = c;
        passages.push_back(cp);
        strand_passage sp;
        sp.crossing = static_cast<int>(c);
        sp.upper = cp.upper;
        sp.arc = (k == 0 ? xs[c].s1 : xs[c].s2) * mpp;
        sp.at = pt;
        sp.tangent = cp.direction;
        sp.curvature = kappa[piece] / mpp;
        along.emplace_back(sp.arc, sp);
      }
    }
    std::sort(passages.begin(), passages.end(), [](const curve_passage& a, const curve_passage& b) {
      return a.at.piece != b.at.piece ? a.at.piece < b.at.piece : a.at.t < b.at.t;
    });
    std::sort(along.begin(), along.end(),
              [](const auto& a, const auto& b) { return a.first < b.first; });
    for (const auto& [sv, sp] : along) out.passages.push_back(sp);
    out.length = s.back() * mpp;
    out.truth_kdata = kdata_from_curve(std::span<const vec2>(table), std::span<const vec2>(dirs),
                                       std::span<const curve_passage>(passages),
                                       [&](const vec2& q) { return cam.to_pixel(q); });
    out.truth_pdata = kdata_to_pdata(out.truth_kdata);
    return out;
  }
  return std::nullopt;
}

}  // namespace kpo::testing
