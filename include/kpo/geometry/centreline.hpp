/// @file
/// K-data of a 3-D rope centreline (docs/vision-data.md#k-data): the self-crossings of its
/// projection on the table, the vertical position of each passage from the heights, and the
/// direction chains. The geometric ground truth for a simulated rope, without rendering or vision.
#pragma once

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <concepts>
#include <cstddef>
#include <span>
#include <string>
#include <utility>
#include <vector>

#include "kpo/core/error.hpp"
#include "kpo/geometry/curve_kdata.hpp"
#include "kpo/geometry/kdata.hpp"
#include "kpo/geometry/kdata_ops.hpp"
#include "kpo/geometry/polyline.hpp"

namespace kpo {

/// A transversal self-crossing of a polyline's projection on the table (z dropped).
struct centreline_crossing {
  std::size_t first_chord = 0;   ///< chord i = (p[i], p[i+1]) of the earlier passage
  double first_t = 0;            ///< parameter on it, in [0, 1)
  std::size_t second_chord = 0;  ///< chord of the later passage (> first_chord + 1)
  double second_t = 0;           ///< parameter on it, in [0, 1)
  Eigen::Vector2d point = Eigen::Vector2d::Zero();  ///< table position of the crossing
  double first_z = 0;   ///< height of the earlier passage there (linear along the chord)
  double second_z = 0;  ///< height of the later passage there
};

/// All self-crossings of the projection of the polyline `pts` (table x, y; z ignored), sorted
/// by the earlier passage's position along the polyline: `self_crossings` (half-open chords,
/// so a crossing through a vertex is found once; neighbouring chords are not compared; the
/// tolerance of `intersect.hpp`) with the heights of both passages.
/// @throws invalid_input if two non-neighbouring chords overlap collinearly (not a
/// transversal crossing) or a coordinate is not finite.
/// Complexity: expected O(N + C) with a `uniform_grid`, for N points and C crossings (O(N²)
/// only if the whole curve sits in a few cells).
template <class = void>
[[nodiscard]] inline std::vector<centreline_crossing> find_self_crossings(
    std::span<const Eigen::Vector3d> pts) {
  for (std::size_t i = 0; i < pts.size(); ++i)
    if (!pts[i].allFinite())
      detail::raise<invalid_input>("centreline point " + std::to_string(i) + " is not finite");
  std::vector<polyline_crossing> xs;
  try {
    xs = self_crossings(pts, 0.0, collinear_pieces::reject);
  } catch (const invalid_input& e) {
    detail::raise<invalid_input>(std::string("centreline: ") + e.what());
  }
  std::vector<centreline_crossing> out;
  out.reserve(xs.size());
  const auto height = [&](std::size_t i, double t) {
    return (1 - t) * pts[i].z() + t * pts[i + 1].z();  // linear along the chord
  };
  for (const polyline_crossing& x : xs)
    out.push_back({x.first_piece, x.first_t, x.second_piece, x.second_t, x.point,
                   height(x.first_piece, x.first_t), height(x.second_piece, x.second_t)});
  return out;
}

/// The K-data of a rope whose centreline is the polyline `pts` (table metres, z = height of
/// the centreline above the table), traced from `pts.front()` (start terminal) to `pts.back()`
/// (end terminal). Passages are the crossings of `find_self_crossings`, upper where the
/// centreline is higher; point pixels are `to_pixel(table)`. Chains hold the polyline's
/// vertices between two points plus the points themselves; directions are unit tangents
/// (central differences at vertices, interpolated at passages).
/// @throws invalid_input for fewer than 2 points, coinciding consecutive points, a crossing
/// where both strands have the same height (|Δz| ≤ `min_height_gap`), or as
/// `find_self_crossings`. Built by `kdata_from_curve`. Complexity: O(N + C log C).
template <class ToPixel>
requires std::invocable<ToPixel&, const Eigen::Vector2d&>
[[nodiscard]] kdata kdata_from_centreline(std::span<const Eigen::Vector3d> pts, ToPixel&& to_pixel,
                                          double min_height_gap = 0.0) {
  if (pts.size() < 2)
    detail::raise<invalid_input>("centreline: " + std::to_string(pts.size()) +
                                 " point(s), expected at least 2");
  for (std::size_t i = 0; i + 1 < pts.size(); ++i)
    if (!((pts[i + 1] - pts[i]).head<2>().norm() > 0))
      detail::raise<invalid_input>("centreline points " + std::to_string(i) + " and " +
                                   std::to_string(i + 1) + " coincide in the table plane");
  const std::vector<centreline_crossing> xs = find_self_crossings(pts);
  // Vertex tangents (central differences), and the tangent at parameter t on chord i.
  const std::size_t np = pts.size();
  std::vector<Eigen::Vector2d> table(np), tan(np);
  for (std::size_t i = 0; i < np; ++i) {
    const std::size_t a = i == 0 ? 0 : i - 1, b = i + 1 == np ? i : i + 1;
    table[i] = pts[i].head<2>();
    tan[i] = (pts[b] - pts[a]).head<2>().normalized();
  }
  const auto tangent_at = [&](std::size_t i, double t) -> Eigen::Vector2d {
    Eigen::Vector2d d = (1 - t) * tan[i] + t * tan[i + 1];
    if (d.norm() < 1e-9) d = (pts[i + 1] - pts[i]).head<2>();
    return d.normalized();
  };
  std::vector<curve_passage> ps;
  ps.reserve(2 * xs.size());
  for (std::size_t c = 0; c < xs.size(); ++c) {
    const auto& x = xs[c];
    if (!(std::abs(x.first_z - x.second_z) > min_height_gap))
      detail::raise<invalid_input>("centreline crossing at " + detail::kfmt(x.point) +
                                   ": both strands at height " + std::to_string(x.first_z) +
                                   " (cannot tell upper from lower)");
    ps.push_back({{x.first_chord, x.first_t},
                  x.point,
                  tangent_at(x.first_chord, x.first_t),
                  x.first_z > x.second_z,
                  c});
    ps.push_back({{x.second_chord, x.second_t},
                  x.point,
                  tangent_at(x.second_chord, x.second_t),
                  x.second_z > x.first_z,
                  c});
  }
  std::sort(ps.begin(), ps.end(), [](const curve_passage& a, const curve_passage& b) {
    return std::pair{a.at.piece, a.at.t} < std::pair{b.at.piece, b.at.t};
  });
  return kdata_from_curve(table, tan, ps, to_pixel);
}

/// `kdata_from_centreline` without a camera: pixel positions equal the table positions.
template <class = void>
[[nodiscard]] inline kdata kdata_from_centreline(std::span<const Eigen::Vector3d> pts,
                                                 double min_height_gap = 0.0) {
  return kdata_from_centreline(
      pts, [](const Eigen::Vector2d& t) { return t; }, min_height_gap);
}

}  // namespace kpo
