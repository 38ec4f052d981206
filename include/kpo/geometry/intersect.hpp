/// @file
/// Planar primitives every layer shares: the 2-D cross product, line–line and segment–segment
/// intersection with one documented tolerance. See docs/geometry.md.
#pragma once

#include <Eigen/Core>
#include <cmath>
#include <optional>

namespace kpo {

/// Relative tolerance of the planar predicates: two directions whose normalised cross product
/// is below it count as parallel. The same figure everywhere in the library.
inline constexpr double parallel_tolerance = 1e-9;

/// z component of the 3-D cross product of two table vectors: positive when `b` lies
/// counter-clockwise of `a`.
[[nodiscard]] inline double cross2(const Eigen::Vector2d& a, const Eigen::Vector2d& b) noexcept {
  return a.x() * b.y() - a.y() * b.x();
}

namespace detail {
// |u × v| > parallel_tolerance·|u|·|v| for den = u × v, squared (no square roots).
[[nodiscard]] inline bool transversal(double den, const Eigen::Vector2d& u,
                                      const Eigen::Vector2d& v) noexcept {
  return den * den > parallel_tolerance * parallel_tolerance * u.squaredNorm() * v.squaredNorm();
}
}  // namespace detail

/// Where two lines `a + t·u` and `b + s·v` meet: the parameters on each and the point.
struct line_hit {
  double t = 0;  ///< parameter on the first line (or segment, then in [0, 1])
  double s = 0;  ///< parameter on the second
  Eigen::Vector2d point = Eigen::Vector2d::Zero();
};

/// Intersection of the lines `a + t·u` and `b + s·v`; `nullopt` when they are parallel, i.e.
/// |u × v| ≤ `parallel_tolerance`·|u|·|v| (or either direction is zero).
[[nodiscard]] inline std::optional<line_hit> line_intersection(const Eigen::Vector2d& a,
                                                               const Eigen::Vector2d& u,
                                                               const Eigen::Vector2d& b,
                                                               const Eigen::Vector2d& v) noexcept {
  const double den = cross2(u, v);
  if (!detail::transversal(den, u, v)) return std::nullopt;
  const Eigen::Vector2d d = b - a;
  const double t = cross2(d, v) / den;
  const double s = cross2(d, u) / den;
  return line_hit{t, s, a + t * u};
}

/// Intersection of the segments [p0, p1] and [q0, q1], half-open on both (t, s ∈ [0, 1)), so
/// that a crossing through a shared vertex of a polyline is found once. `nullopt` when they
/// do not meet or are parallel (collinear overlaps are not transversal crossings; callers that
/// must reject them test `collinear_overlap`).
[[nodiscard]] inline std::optional<line_hit> segment_intersection(
    const Eigen::Vector2d& p0, const Eigen::Vector2d& p1, const Eigen::Vector2d& q0,
    const Eigen::Vector2d& q1) noexcept {
  // `line_intersection`, leaving early: this is the inner loop of every crossing search.
  const Eigen::Vector2d u = p1 - p0, v = q1 - q0;
  const double den = cross2(u, v);
  if (!detail::transversal(den, u, v)) return std::nullopt;
  const Eigen::Vector2d d = q0 - p0;
  const double t = cross2(d, v) / den;
  if (!(t >= 0 && t < 1)) return std::nullopt;
  const double s = cross2(d, u) / den;
  if (!(s >= 0 && s < 1)) return std::nullopt;
  return line_hit{t, s, p0 + t * u};
}

/// True when the segments are parallel (as `line_intersection` judges) and overlap along a
/// stretch of positive length.
[[nodiscard]] inline bool collinear_overlap(const Eigen::Vector2d& p0, const Eigen::Vector2d& p1,
                                            const Eigen::Vector2d& q0,
                                            const Eigen::Vector2d& q1) noexcept {
  const Eigen::Vector2d u = p1 - p0;
  const double uu = u.squaredNorm();
  if (!(uu > 0)) return false;
  if (std::abs(cross2(u, q1 - q0)) > parallel_tolerance * u.norm() * (q1 - q0).norm()) return false;
  if (std::abs(cross2(u, q0 - p0)) > parallel_tolerance * u.norm() * (q0 - p0).norm()) return false;
  const double a = u.dot(q0 - p0) / uu, b = u.dot(q1 - p0) / uu;
  return std::max(std::min(a, b), 0.0) < std::min(std::max(a, b), 1.0);
}

}  // namespace kpo
