/// @file
/// Stage 3 of the vision pipeline (docs/vision.md, thesis §5.2.2 "point extraction"): the ends and
/// junctions of a skeleton, found by counting the branches around each skeleton pixel.
#pragma once

#include <string>

#include "kpo/core/error.hpp"
#include "kpo/vision/detail/ring.hpp"
#include "kpo/vision/detail/scan.hpp"
#include "kpo/vision/image.hpp"
#include "kpo/vision/skeleton_graph.hpp"

namespace kpo {

/// Number of branches at skeleton pixel (x, y): the 0→1 transitions in the circular sequence of
/// its eight neighbours. Counting transitions rather than neighbours means that a pixel on a
/// diagonal staircase (three neighbours, two of them touching) has 2 branches, not 3.
/// Precondition: (x, y) lies in the image. Complexity O(1).
template <class = void>
[[nodiscard]] inline int skeleton_branches(const view_u8& skeleton, int x, int y) noexcept {
  return detail::ring_transitions(detail::ring_code(skeleton, x, y));
}

/// Stage 3: every skeleton pixel that is not an interior pixel of a curve becomes a point —
/// 1 branch (or none: an isolated pixel) = an end, ≥ 3 branches = a junction (a crossing
/// candidate; the X of a crossing often thins into two such junctions, which stage 7 merges).
/// The pixels of a 2×2 block of skeleton pixels are junctions too: Hilditch's thinning leaves
/// one where a crossing's four branches meet exactly diagonally, one branch per block pixel.
/// Points are listed in raster order; the graph has no segments yet.
/// Complexity O(W·H).
/// @throws invalid_image if the skeleton is not single-channel.
template <class = void>
[[nodiscard]] inline skeleton_graph extract_points(const view_u8& skeleton) {
  if (skeleton.channels() != 1)
    detail::raise<invalid_image>("extract_points: the skeleton has " +
                                 std::to_string(skeleton.channels()) + " channels (expected 1)");
  skeleton_graph g;
  detail::for_each_nonzero(skeleton, [&](int x, int y) {
    {
      const unsigned code = detail::ring_code(skeleton, x, y);
      const int t = detail::ring_transitions(code);
      // A 2×2 block of skeleton pixels is a junction: Hilditch keeps one only where four
      // branches meet (the perfectly diagonal X), each block pixel holding one of them, and each
      // block pixel on its own counts just two branches.
      const bool block = (code & 0xC1u) == 0xC1u || (code & 0x70u) == 0x70u ||
                         (code & 0x1Cu) == 0x1Cu || (code & 0x07u) == 0x07u;
      if (t == 2 && !block) return;
      skeleton_point p;
      p.kind = (t >= 3 || block) ? skeleton_point_kind::junction : skeleton_point_kind::end;
      p.pixel = {x, y};
      p.pixels = {p.pixel};
      p.centre = Eigen::Vector2d(x, y);
      p.branches = t;
      g.points.push_back(std::move(p));
    }
  });
  return g;
}

}  // namespace kpo
