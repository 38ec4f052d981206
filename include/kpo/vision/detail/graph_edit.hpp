/// @file
/// Edits of the skeleton graph shared by stages 5–7 (internal to the vision layer).
#pragma once

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <vector>

#include "kpo/vision/detail/ring.hpp"
#include "kpo/vision/skeleton_graph.hpp"

namespace kpo::detail {

/// The segment traversed the other way.
template <class = void>
[[nodiscard]] inline skeleton_segment reversed(skeleton_segment s) {
  std::swap(s.from, s.to);
  std::swap(s.from_pixel, s.to_pixel);
  std::reverse(s.path.begin(), s.path.end());
  return s;
}

/// Drops the points no segment touches and renumbers the rest (order kept).
template <class = void>
inline void drop_unused_points(skeleton_graph& g) {
  const std::vector<int> deg = g.degrees();
  std::vector<int> remap(g.points.size(), -1);
  std::vector<skeleton_point> kept;
  for (std::size_t i = 0; i < g.points.size(); ++i) {
    if (deg[i] == 0) continue;
    remap[i] = static_cast<int>(kept.size());
    kept.push_back(std::move(g.points[i]));
  }
  g.points = std::move(kept);
  for (auto& s : g.segments) {
    s.from = remap[static_cast<std::size_t>(s.from)];
    s.to = remap[static_cast<std::size_t>(s.to)];
  }
}

/// Joins the two segments at every junction with exactly two segment ends into one segment
/// through the junction's pixels (a junction that lost a branch is no junction), turns
/// junctions with one segment end into ends, and moves a closed curve that has become a
/// single loop segment at a degree-2 point into `loops`. Repeats until nothing changes, then
/// drops the unused points.
template <class = void>
inline void dissolve_degree_two(skeleton_graph& g) {
  bool changed = true;
  while (changed) {
    changed = false;
    const std::vector<int> deg = g.degrees();
    for (std::size_t i = 0; i < g.points.size(); ++i) {
      if (g.points[i].kind != skeleton_point_kind::junction) continue;
      if (deg[i] == 1) {
        g.points[i].kind = skeleton_point_kind::end;
        continue;
      }
      if (deg[i] != 2) continue;
      const int node = static_cast<int>(i);
      std::vector<std::size_t> at;
      for (std::size_t k = 0; k < g.segments.size(); ++k)
        if (g.segments[k].from == node || g.segments[k].to == node) at.push_back(k);
      if (at.size() == 1) {  // one loop segment through the point: a closed curve
        g.loops.push_back(g.points[i].pixel);
        g.segments.erase(g.segments.begin() + static_cast<std::ptrdiff_t>(at[0]));
        changed = true;
        break;
      }
      skeleton_segment a = g.segments[at[0]];
      skeleton_segment b = g.segments[at[1]];
      if (a.to != node) a = reversed(std::move(a));
      if (b.from != node) b = reversed(std::move(b));
      skeleton_segment joined;
      joined.from = a.from;
      joined.from_pixel = a.from_pixel;
      joined.to = b.to;
      joined.to_pixel = b.to_pixel;
      joined.path = std::move(a.path);
      joined.path.push_back(a.to_pixel);
      if (!(b.from_pixel == a.to_pixel)) joined.path.push_back(b.from_pixel);
      joined.path.insert(joined.path.end(), b.path.begin(), b.path.end());
      const double gap =
          std::hypot(double(b.from_pixel.x - a.to_pixel.x), double(b.from_pixel.y - a.to_pixel.y));
      joined.length = a.length + gap + b.length;
      g.segments.erase(g.segments.begin() + static_cast<std::ptrdiff_t>(at[1]));
      g.segments.erase(g.segments.begin() + static_cast<std::ptrdiff_t>(at[0]));
      g.segments.push_back(std::move(joined));
      changed = true;
      break;
    }
  }
  drop_unused_points(g);
}

}  // namespace kpo::detail
