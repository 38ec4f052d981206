/// @file
/// Planar cubic Bézier curves: evaluation, sampling, and the thesis' path from a grasp point to
/// a cross point with its via points (Miyazaki 2005 §4.4; docs/manipulation.md).
#pragma once

#include <Eigen/Core>
#include <algorithm>
#include <array>
#include <cmath>
#include <numbers>
#include <string>
#include <vector>

#include "kpo/core/error.hpp"

namespace kpo {

/// A planar cubic Bézier curve with control points p[0..3]:
/// B(t) = (1−t)³p0 + 3t(1−t)²p1 + 3t²(1−t)p2 + t³p3, t ∈ [0, 1]. A regular value.
struct cubic_bezier {
  std::array<Eigen::Vector2d, 4> p{Eigen::Vector2d::Zero(), Eigen::Vector2d::Zero(),
                                   Eigen::Vector2d::Zero(), Eigen::Vector2d::Zero()};

  /// B(t). No range check: t outside [0, 1] extrapolates.
  template <class = void>
  [[nodiscard]] Eigen::Vector2d point(double t) const noexcept {
    const double s = 1 - t;
    return s * s * s * p[0] + 3 * s * s * t * p[1] + 3 * s * t * t * p[2] + t * t * t * p[3];
  }
  /// B'(t).
  template <class = void>
  [[nodiscard]] Eigen::Vector2d derivative(double t) const noexcept {
    const double s = 1 - t;
    return 3 * s * s * (p[1] - p[0]) + 6 * s * t * (p[2] - p[1]) + 3 * t * t * (p[3] - p[2]);
  }
  /// B''(t).
  template <class = void>
  [[nodiscard]] Eigen::Vector2d second_derivative(double t) const noexcept {
    return 6 * (1 - t) * (p[2] - 2 * p[1] + p[0]) + 6 * t * (p[3] - 2 * p[2] + p[1]);
  }

  /// The unit tangent direction at t. Where B'(t) vanishes (a cusp, or coincident control
  /// points at an end) the direction is the limit of the tangent: that of B''(t), then of the
  /// chord p3 − p0; the zero vector only for a curve that is a single point.
  template <class = void>
  [[nodiscard]] Eigen::Vector2d tangent(double t) const noexcept {
    const double scale = std::max({(p[1] - p[0]).norm(), (p[2] - p[1]).norm(),
                                   (p[3] - p[2]).norm(), 1e-300});
    const Eigen::Vector2d d = derivative(t);
    if (d.norm() > 1e-9 * scale) return d.normalized();
    // B'(t0 + h) ≈ h·B''(t0) near a zero of B'; the sign of h is the side we leave towards.
    const Eigen::Vector2d dd = second_derivative(t);
    if (dd.norm() > 1e-9 * scale) return (t < 1 ? dd : Eigen::Vector2d(-dd)).normalized();
    const Eigen::Vector2d c = p[3] - p[0];
    if (c.norm() > 0) return c.normalized();
    return Eigen::Vector2d::Zero();
  }
  /// The tangent's angle atan2(ty, tx) at t [rad], in (−π, π]; 0 for a one-point curve.
  template <class = void>
  [[nodiscard]] double tangent_angle(double t) const noexcept {
    const Eigen::Vector2d u = tangent(t);
    return u.isZero() ? 0.0 : std::atan2(u.y(), u.x());
  }

  /// B at n + 1 evenly spaced parameters 0, 1/n, …, 1.
  /// @throws invalid_input if n < 1.
  template <class = void>
  [[nodiscard]] std::vector<Eigen::Vector2d> sample(int n) const {
    if (n < 1) detail::raise<invalid_input>("cubic_bezier::sample: n = " + std::to_string(n) +
                                            " (need at least 1 interval)");
    std::vector<Eigen::Vector2d> out;
    out.reserve(static_cast<std::size_t>(n) + 1);
    for (int i = 0; i <= n; ++i) out.push_back(point(static_cast<double>(i) / n));
    return out;
  }
  /// The length of the polyline through `sample(n)` (converges to the arc length from below).
  template <class = void>
  [[nodiscard]] double length(int n = 64) const {
    double l = 0;
    Eigen::Vector2d prev = p[0];
    for (int i = 1; i <= n; ++i) {
      const Eigen::Vector2d q = point(static_cast<double>(i) / n);
      l += (q - prev).norm();
      prev = q;
    }
    return l;
  }
  friend bool operator==(const cubic_bezier&, const cubic_bezier&) = default;
};

/// The points of the cubic Bézier b0..b3 at `n` + 1 evenly spaced parameters (`sample`).
/// @throws invalid_input if n < 1.
template <class = void>
[[nodiscard]] inline std::vector<Eigen::Vector2d> bezier_points(const Eigen::Vector2d& b0,
                                                                const Eigen::Vector2d& b1,
                                                                const Eigen::Vector2d& b2,
                                                                const Eigen::Vector2d& b3, int n) {
  return cubic_bezier{{b0, b1, b2, b3}}.sample(n);
}

/// The unit vector (cos θ, sin θ).
template <class = void>
[[nodiscard]] inline Eigen::Vector2d unit_at(double theta) noexcept {
  return {std::cos(theta), std::sin(theta)};
}

/// Options of the thesis' path (Miyazaki 2005 §4.4).
struct bezier_path_options {
  /// The handles: P1 = G + handle·dis·(cos θ_G, sin θ_G), P2 = C − handle·dis·(cos θ_C, sin θ_C)
  /// with dis = |C − G|. The thesis takes 0.5.
  double handle = 0.5;
  /// G and C closer than this [m] give no path (the Bézier degenerates to a point and no
  /// direction can be read from it): `invalid_command`.
  double min_distance = 1e-3;
};

/// The thesis' path from grasp point G (rope direction θ_G) to cross point C (direction θ_C):
/// the cubic Bézier with P0 = G, P1 = G + ½·dis·(cos θ_G, sin θ_G),
/// P2 = C − ½·dis·(cos θ_C, sin θ_C), P3 = C, dis = |C − G| (Miyazaki 2005 §4.4). It starts at G
/// heading along θ_G and arrives at C heading along θ_C.
/// @throws invalid_command naming both points if they are not finite or closer than
///   `opt.min_distance` (a degenerate path), or for an unusable handle.
template <class = void>
[[nodiscard]] inline cubic_bezier thesis_bezier(const Eigen::Vector2d& g, double theta_g,
                                                const Eigen::Vector2d& c, double theta_c,
                                                const bezier_path_options& opt = {}) {
  const auto fmt = [](const Eigen::Vector2d& v) {
    return "(" + std::to_string(v.x()) + ", " + std::to_string(v.y()) + ")";
  };
  if (!g.allFinite() || !c.allFinite() || !std::isfinite(theta_g) || !std::isfinite(theta_c))
    detail::raise<invalid_command>("Bezier path: grasp point " + fmt(g) + " or cross point " +
                                   fmt(c) + " or a direction is not finite");
  if (!(opt.handle > 0) || !std::isfinite(opt.handle))
    detail::raise<invalid_command>("Bezier path: handle " + std::to_string(opt.handle) +
                                   " is not a positive number");
  const double dis = (c - g).norm();
  if (!(dis >= opt.min_distance))
    detail::raise<invalid_command>("degenerate Bezier path: grasp point G " + fmt(g) +
                                   " and cross point C " + fmt(c) + " are " +
                                   std::to_string(dis * 1000) + " mm apart (minimum " +
                                   std::to_string(opt.min_distance * 1000) + " mm)");
  return {{g, g + opt.handle * dis * unit_at(theta_g), c - opt.handle * dis * unit_at(theta_c), c}};
}

/// Options of `via_points`.
struct via_point_options {
  /// Parameters the path always passes through (the thesis chose 0.3 and 0.7).
  std::vector<double> fixed = {0.3, 0.7};
  /// The curve is cut into `sections` equal parameter sections; the start of a section is a via
  /// point when the chord direction turns there, from the previous section's chord, by more
  /// than `turn_threshold` [rad].
  int sections = 10;
  double turn_threshold = 10.0 * std::numbers::pi / 180.0;
  /// Via points closer than this in parameter are one (the fixed one is kept).
  double merge = 0.02;
};

/// A point the path passes through: its parameter, position and tangent direction [rad].
struct via_point {
  double t = 0;
  Eigen::Vector2d position = Eigen::Vector2d::Zero();
  double theta = 0;
  friend bool operator==(const via_point&, const via_point&) = default;
};

/// The via points of a path (Miyazaki 2005 §4.4), in increasing t, excluding the ends: the fixed
/// parameters (0.3, 0.7) and the start of every section where the path turns by more than the
/// threshold. θ at a via point is the tangent direction there (`cubic_bezier::tangent`, so a
/// cusp gives the limiting direction, never NaN).
/// @throws invalid_input for a fixed parameter outside (0, 1), sections < 1, or a negative or
///   non-finite threshold or merge distance.
template <class = void>
[[nodiscard]] inline std::vector<via_point> via_points(const cubic_bezier& b,
                                                       const via_point_options& opt = {}) {
  if (opt.sections < 1)
    detail::raise<invalid_input>("via points: sections = " + std::to_string(opt.sections) +
                                 " (need at least 1)");
  if (!(opt.turn_threshold >= 0) || !std::isfinite(opt.turn_threshold) || !(opt.merge >= 0) ||
      !std::isfinite(opt.merge))
    detail::raise<invalid_input>("via points: turn threshold and merge must be non-negative");
  std::vector<double> ts;
  for (const double t : opt.fixed) {
    if (!(t > 0 && t < 1))
      detail::raise<invalid_input>("via points: fixed parameter " + std::to_string(t) +
                                   " is not in (0, 1)");
    ts.push_back(t);
  }
  const int k = opt.sections;
  Eigen::Vector2d prev = b.point(1.0 / k) - b.point(0.0);
  for (int j = 1; j < k; ++j) {
    const double t = static_cast<double>(j) / k;
    const Eigen::Vector2d chord = b.point(static_cast<double>(j + 1) / k) - b.point(t);
    if (prev.norm() > 0 && chord.norm() > 0) {
      const double turn = std::abs(std::atan2(prev.x() * chord.y() - prev.y() * chord.x(),
                                              prev.dot(chord)));
      if (turn > opt.turn_threshold) {
        bool near = false;
        for (const double f : opt.fixed) near = near || std::abs(f - t) < opt.merge;
        if (!near) ts.push_back(t);
      }
    }
    if (chord.norm() > 0) prev = chord;
  }
  std::sort(ts.begin(), ts.end());
  std::vector<via_point> out;
  for (const double t : ts) {
    if (!out.empty() && t - out.back().t < opt.merge) continue;
    out.push_back({t, b.point(t), b.tangent_angle(t)});
  }
  return out;
}

}  // namespace kpo
