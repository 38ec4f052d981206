/// @file
/// A K-data's rope as one arc-length parametrised polyline (the kernel's `polyline2`) with the
/// arc positions of its points and a fitted direction (internal to the planning layer).
#pragma once

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <cstddef>
#include <string>
#include <vector>

#include "kpo/core/assert.hpp"
#include "kpo/core/error.hpp"
#include "kpo/geometry/kdata.hpp"
#include "kpo/geometry/polyline.hpp"

namespace kpo::detail {

/// The whole rope of a K-data as one polyline from the start tip to the end tip, with the
/// cumulative arc length at every vertex and the arc position of every K-data point.
///
/// Object-level parameters are measured along the rope, across K-data points (a crossing
/// joins two segments), so the segments' chains are concatenated once here.
class rope_curve {
 public:
  /// Concatenates the segments' chains. @throws invalid_input if the K-data has no segments,
  /// a segment with an empty chain, or a segment that does not start where the previous ended.
  template <class = void>
  explicit rope_curve(const kdata& k) {
    if (k.segments.empty() || k.points.size() != k.segments.size() + 1)
      raise<invalid_input>("K-data: " + std::to_string(k.points.size()) + " points and " +
                           std::to_string(k.segments.size()) +
                           " segments (expected n+2 points and n+1 segments, n+1 >= 1)");
    point_arc_.assign(k.points.size(), 0.0);
    std::vector<Eigen::Vector2d> pts;
    std::vector<double> arc;
    for (std::size_t s = 0; s < k.segments.size(); ++s) {
      const auto& chain = k.segments[s].chain;
      if (chain.empty())
        detail::raise<invalid_input>("K-data segment " + std::to_string(s + 1) + ": empty chain");
      for (std::size_t i = 0; i < chain.size(); ++i) {
        if (!chain[i].allFinite())
          detail::raise<invalid_input>("K-data segment " + std::to_string(s + 1) +
                                       ", chain point " + std::to_string(i) + ": not finite");
        // Consecutive segments share the K-data point between them: a repeated vertex adds
        // nothing; a gap (a chain that starts off its point) is bridged by a straight piece.
        const double step = pts.empty() ? 0.0 : (chain[i] - pts.back()).norm();
        if (!pts.empty() && step == 0.0) continue;
        arc.push_back(pts.empty() ? 0.0 : arc.back() + step);
        pts.push_back(chain[i]);
      }
      point_arc_[s + 1] = arc.back();
    }
    curve_ = polyline2(std::move(pts));  // the same cumulative arcs, summed in the same order
  }

  /// The rope's length (sum of the chains' lengths).
  template <class = void>
  [[nodiscard]] double length() const noexcept { return curve_.length(); }
  /// Arc position of K-data point `i` (0 = start tip, n+1 = end tip).
  template <class = void>
  [[nodiscard]] double point_arc(int i) const noexcept {
    KPO_ASSERT(i >= 0 && static_cast<std::size_t>(i) < point_arc_.size(), "point out of range");
    return point_arc_[static_cast<std::size_t>(i)];
  }

  /// The point at arc position `a`, clamped to [0, length()]. Complexity: O(log N).
  template <class = void>
  [[nodiscard]] Eigen::Vector2d at(double a) const noexcept { return curve_.at(a); }

  /// Unit tracing direction at arc position `a` by a local quadratic fit: the derivative at `a`
  /// of the least-squares parabola through the rope's vertices within arc distance `w` of `a`
  /// (one-sided near a tip), skipping those within `core` of it. A parabola follows a bend
  /// (a chord across a bend of changing curvature does not), and skipping the core ignores the
  /// kink a thinned crossing leaves in a vision chain. Falls back to the chord when fewer than
  /// three vertices qualify. Complexity: O(vertices within w).
  template <class = void>
  [[nodiscard]] Eigen::Vector2d fitted_direction(double a, double w, double core) const noexcept {
    // Normal equations M·c = R of x(u) = c0 + c1·u + c2·u² (u = (arc − a)/w: conditioned),
    // both coordinates at once. M is symmetric positive definite once three distinct u are in
    // (arc positions increase strictly), so c1 = row 1 of M⁻¹ R = (C01, C11, C12)·R / det M
    // with the cofactors C of M: a closed form, no Eigen decomposition (docs/compile-cost.md).
    double m00 = 0, m01 = 0, m02 = 0, m12 = 0, m22 = 0;  // m11 = m02
    Eigen::Vector2d r0 = Eigen::Vector2d::Zero(), r1 = r0, r2 = r0;
    int used = 0;
    const auto& arc_ = curve_.arcs();
    const auto& pts_ = curve_.points();
    const auto lo = std::lower_bound(arc_.begin(), arc_.end(), a - w) - arc_.begin();
    for (auto i = static_cast<std::size_t>(lo); i < arc_.size() && arc_[i] <= a + w; ++i) {
      const double t = arc_[i] - a;
      if (std::abs(t) < core) continue;
      const double u = t / w, u2 = u * u;
      m00 += 1;
      m01 += u;
      m02 += u2;
      m12 += u2 * u;
      m22 += u2 * u2;
      r0 += pts_[i];
      r1 += u * pts_[i];
      r2 += u2 * pts_[i];
      ++used;
    }
    if (used >= 4) {
      const double m11 = m02;
      const double c00 = m11 * m22 - m12 * m12, c01 = m02 * m12 - m01 * m22,
                   c02 = m01 * m12 - m02 * m11, c11 = m00 * m22 - m02 * m02,
                   c12 = m01 * m02 - m00 * m12;
      const double det = m00 * c00 + m01 * c01 + m02 * c02;
      if (det > 0) {
        const Eigen::Vector2d d = (c01 * r0 + c11 * r1 + c12 * r2) / det;
        if (d.allFinite() && d.norm() > 0) return d.normalized();
      }
    }
    return direction(a, w);
  }

  /// Unit tracing direction at arc position `a`: the chord from `a − w` to `a + w` (clamped to
  /// the rope, `polyline2::chord_direction`). Zero if the rope is a point.
  template <class = void>
  [[nodiscard]] Eigen::Vector2d direction(double a, double w) const noexcept {
    return curve_.chord_direction(a, w);
  }

 private:
  polyline2 curve_;
  std::vector<double> point_arc_;
};

}  // namespace kpo::detail
