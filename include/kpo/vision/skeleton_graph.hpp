/// @file
/// The skeleton graph that stages 3–7 of the vision pipeline build and simplify (docs/vision.md,
/// thesis §5.2.2): points (rope ends and junctions of the skeleton) and the skeleton segments
/// between them.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <vector>

namespace kpo {

/// A pixel position (column x, row y).
struct pixel_pos {
  int x = 0;
  int y = 0;
  friend bool operator==(const pixel_pos&, const pixel_pos&) = default;
};

/// Kind of a skeleton point: an end of the skeleton (one branch) or a junction (three or more
/// branches; a crossing once stage 7 has merged its pieces).
enum class skeleton_point_kind : std::uint8_t { end, junction };

/// A point of the skeleton graph. After stage 3 it is one skeleton pixel; stage 7 merges the
/// pieces of one crossing into one point, whose `pixels` then lists all of them (and the pixels
/// of the removed bridges between them).
struct skeleton_point {
  skeleton_point_kind kind = skeleton_point_kind::end;
  pixel_pos pixel;                ///< the representative pixel (stage 3: the point's pixel)
  std::vector<pixel_pos> pixels;  ///< every pixel the point covers
  Eigen::Vector2d centre = Eigen::Vector2d::Zero();  ///< mean of `pixels` (pixel coordinates)
  int branches = 0;  ///< stage 3: 0→1 transitions around the pixel (its number of branches)
  friend bool operator==(const skeleton_point&, const skeleton_point&) = default;
};

/// A skeleton segment between two points (a segment may start and end at the same point).
struct skeleton_segment {
  int from = 0;                 ///< index of the point it starts at
  int to = 0;                   ///< index of the point it ends at
  pixel_pos from_pixel;         ///< the pixel of `from` it leaves from
  pixel_pos to_pixel;           ///< the pixel of `to` it arrives at
  std::vector<pixel_pos> path;  ///< skeleton pixels strictly between, in order from → to
  double length = 0;            ///< polyline length from_pixel → path → to_pixel, in pixels
  friend bool operator==(const skeleton_segment&, const skeleton_segment&) = default;
};

/// The skeleton graph: points, segments, and the closed curves of the skeleton that have no
/// point at all (a rope whose ends touch, a ring) — one pixel of each.
struct skeleton_graph {
  std::vector<skeleton_point> points;
  std::vector<skeleton_segment> segments;
  std::vector<pixel_pos> loops;
  friend bool operator==(const skeleton_graph&, const skeleton_graph&) = default;

  /// Number of segment ends at each point (a segment from a point to itself counts twice).
  /// Complexity O(points + segments).
  template <class = void>
  [[nodiscard]] std::vector<int> degrees() const {
    std::vector<int> d(points.size(), 0);
    for (const auto& s : segments) {
      ++d[static_cast<std::size_t>(s.from)];
      ++d[static_cast<std::size_t>(s.to)];
    }
    return d;
  }
};

}  // namespace kpo
