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
    return fit(a, w, core, nullptr, 0, nullptr);
  }

  /// `fitted_direction`, and the fitted parabola's curvature at `a` in `kappa` (0 when the fit
  /// falls back to the chord). `side` −1 or +1 fits the vertices on that side of `a` only (the
  /// parabola extrapolated to `a`), 0 both sides; `fitted` (if given) tells whether the fit was
  /// made (false: too few vertices, the chord returned).
  template <class = void>
  [[nodiscard]] Eigen::Vector2d fit(double a, double w, double core, double* kappa, int side,
                                    bool* fitted) const noexcept {
    if (kappa) *kappa = 0;
    if (fitted) *fitted = false;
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
      if (std::abs(t) < core || t * side < 0) continue;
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
        if (d.allFinite() && d.norm() > 0) {
          if (kappa) {
            // x'(a) = c1 / w, x''(a) = 2 c2 / w² (c2 = row 2 of M⁻¹ R, M symmetric: C20 = C02),
            // so κ = |x' × x''| / |x'|³ = |c1 × 2 c2| / |c1|³: w cancels.
            const double c22 = m00 * m11 - m01 * m01;
            const Eigen::Vector2d dd = 2.0 * (c02 * r0 + c12 * r1 + c22 * r2) / det;
            const double n = d.norm();
            const double k = std::abs(d.x() * dd.y() - d.y() * dd.x()) / (n * n * n);
            *kappa = std::isfinite(k) ? k : 0.0;
          }
          if (fitted) *fitted = true;
          return d.normalized();
        }
      }
    }
    return direction(a, w);
  }

  /// Unit tracing direction at arc position `a` by a local fit whose window follows the rope's
  /// curvature: `fitted_direction` over `w_max`, then, while the fitted parabola turns more than
  /// `max_turn` radians over the window (κ·w, κ its curvature at `a`), again over
  /// max(`w_min`, max_turn/κ) — a tight loop is measured over a short stretch of itself, a gentle
  /// bend over a long one that averages out a vision chain's pixel steps. The core (`core`,
  /// where a thinned crossing kinks the chain) is always left out. The fit spans both sides of
  /// `a`, so a bend of constant curvature through `a` costs nothing (the fitted slope of a
  /// symmetric sample is the tangent); a bend that changes at `a` biases it (one-sided fits,
  /// tried, extrapolate worse across the core). At most four fits.
  /// Complexity: O(vertices within w_max).
  template <class = void>
  [[nodiscard]] Eigen::Vector2d adaptive_direction(double a, double w_max, double w_min,
                                                   double core, double max_turn) const noexcept {
    double w = w_max, kappa = 0;
    Eigen::Vector2d d = fit(a, w, core, &kappa, 0, nullptr);
    for (int k = 0; k < 3; ++k) {
      if (!(kappa * w > max_turn)) break;
      const double next = std::max(w_min, max_turn / kappa);
      if (!(next < 0.9 * w)) break;
      w = next;
      d = fit(a, w, core, &kappa, 0, nullptr);
    }
    return d;
  }

  /// The nearest point to `q` of the rope between arc positions `a0` < `a1`, as its arc
  /// position and distance. Complexity: O(vertices between a0 and a1).
  struct nearest_arc {
    double arc = 0;
    double distance = 0;
  };
  template <class = void>
  [[nodiscard]] nearest_arc nearest_between(const Eigen::Vector2d& q, double a0,
                                            double a1) const noexcept {
    a0 = std::clamp(a0, 0.0, length());
    a1 = std::clamp(a1, a0, length());
    const auto& arc_ = curve_.arcs();
    const auto& pts_ = curve_.points();
    nearest_arc best{a0, (q - at(a0)).norm()};
    const double d1 = (q - at(a1)).norm();
    if (d1 < best.distance) best = {a1, d1};
    // Pieces [i, i+1] overlapping (a0, a1), clipped to it.
    auto i =
        static_cast<std::size_t>(std::upper_bound(arc_.begin(), arc_.end(), a0) - arc_.begin());
    i = i > 0 ? i - 1 : 0;
    for (; i + 1 < pts_.size() && arc_[i] < a1; ++i) {
      const double s0 = std::max(a0, arc_[i]), s1 = std::min(a1, arc_[i + 1]);
      if (!(s1 > s0)) continue;
      const Eigen::Vector2d p0 = at(s0), p1 = at(s1), d = p1 - p0;
      const double l2 = d.squaredNorm();
      const double t = l2 > 0 ? std::clamp((q - p0).dot(d) / l2, 0.0, 1.0) : 0.0;
      const double dist = (q - (p0 + t * d)).norm();
      if (dist < best.distance) best = {s0 + t * (s1 - s0), dist};
    }
    return best;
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
