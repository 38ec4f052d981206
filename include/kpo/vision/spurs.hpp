/// @file
/// Stage 5 of the vision pipeline (docs/vision.md, thesis §5.2.2 "redundant segment elimination"):
/// remove the segments too short to be real — spurs of the skeleton.
#pragma once

#include <algorithm>
#include <cmath>
#include <string>

#include "kpo/core/error.hpp"
#include "kpo/vision/detail/graph_edit.hpp"
#include "kpo/vision/skeleton_graph.hpp"

namespace kpo {

/// Stage 5: removes every segment that joins an end to a junction and is shorter than
/// `min_length` pixels (a spur: thinning grows one from any bump of the mask's outline, and
/// from the corners of the overlap where two strands cross), then the points left without a
/// segment. A segment between two ends (a rope without crossings) is never a spur.
/// `min_length` is a multiple of the rope width (`pipeline_options::spur_length`).
/// Works on doubled segments (stage 4) as well as on single ones. Complexity O(points +
/// segments).
/// @throws invalid_image if `min_length` is negative or not finite.
template <class = void>
[[nodiscard]] inline skeleton_graph remove_spurs(skeleton_graph g, double min_length) {
  if (!(min_length >= 0) || !std::isfinite(min_length))
    detail::raise<invalid_image>("remove_spurs: the minimum length must be a finite number >= 0");
  auto is_end = [&](int p) {
    return g.points[static_cast<std::size_t>(p)].kind == skeleton_point_kind::end;
  };
  std::erase_if(g.segments, [&](const skeleton_segment& s) {
    return is_end(s.from) != is_end(s.to) && s.length < min_length;
  });
  detail::drop_unused_points(g);
  return g;
}

}  // namespace kpo
