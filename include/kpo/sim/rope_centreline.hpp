/// @file
/// The rope centreline the renderer draws and the ground truth is measured on: 3-D points on
/// the table with the projection's tangents, the radius and the sample spacing.
#pragma once

#include <Eigen/Core>
#include <cmath>
#include <numbers>
#include <vector>

namespace kpo {

/// A rope's centreline as the renderer and the ground truth see it.
struct rope_centreline {
  /// Centreline points in table metres (x, y on the table, z = height of the centre above the
  /// table: `radius` where the rope lies on the table). For generated ropes, consecutive points
  /// are exactly `spacing` apart in the table plane (arc-length parametrisation of the
  /// projection, which is what K-data measures).
  std::vector<Eigen::Vector3d> points;
  /// Unit tangent of the projection at each point (empty if unknown).
  std::vector<Eigen::Vector2d> tangents;
  /// Rope radius in metres.
  double radius = 0.004;
  /// Planar distance between consecutive points (0 if not uniform).
  double spacing = 0;
  friend bool operator==(const rope_centreline&, const rope_centreline&) = default;
};

namespace detail {
/// The height profile of a strand lifted over another at a crossing, at arc distance `a` from
/// its passage: 1 on the plateau |a| ≤ `plateau`, a C¹ cosine ramp down to 0 at
/// `plateau + ramp`. A simulated centreline's height is r + 2r·lift (the upper strand rests
/// on the lower one). Shared by the rope generator and the demonstrations' layouts.
template <class = void>
[[nodiscard]] inline double lift_profile(double a, double plateau, double ramp) noexcept {
  a = std::abs(a);
  if (a <= plateau) return 1;
  if (a >= plateau + ramp) return 0;
  return 0.5 * (1 + std::cos(std::numbers::pi * (a - plateau) / ramp));
}
}  // namespace detail

}  // namespace kpo
