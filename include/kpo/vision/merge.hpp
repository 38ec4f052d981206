/// @file
/// Stage 7 of the vision pipeline (docs/vision.md, thesis §5.2.2 "point merging"): merge the points
/// that are too close to be distinct — above all the two Y-junctions into which thinning splits
/// the X of a crossing, joined by a short bridge.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <limits>
#include <numbers>
#include <numeric>
#include <string>
#include <utility>
#include <vector>

#include "kpo/core/error.hpp"
#include "kpo/vision/detail/graph_edit.hpp"
#include "kpo/vision/rope_width.hpp"
#include "kpo/vision/skeleton_graph.hpp"

namespace kpo {

namespace detail {

struct union_find {
  std::vector<int> parent;
  explicit union_find(std::size_t n) : parent(n) { std::iota(parent.begin(), parent.end(), 0); }
  template <class = void>
  int find(int a) {
    while (parent[static_cast<std::size_t>(a)] != a) {
      const auto ua = static_cast<std::size_t>(a);
      parent[ua] = parent[static_cast<std::size_t>(parent[ua])];
      a = parent[ua];
    }
    return a;
  }
  template <class = void>
  void unite(int a, int b) {
    a = find(a);
    b = find(b);
    if (a != b) parent[static_cast<std::size_t>(std::max(a, b))] = std::min(a, b);
  }
};

// One point per union-find class: the pixels of its members and of the `removed` segments
// inside it; kept segments renumbered, segments between two pixels of one class with no pixel
// between them dropped.
template <class = void>
inline skeleton_graph collapse(const skeleton_graph& g, union_find& uf,
                               const std::vector<char>& removed) {
  skeleton_graph out;
  out.loops = g.loops;
  std::vector<int> id(g.points.size(), -1);
  for (std::size_t i = 0; i < g.points.size(); ++i) {
    const auto root = static_cast<std::size_t>(uf.find(static_cast<int>(i)));
    if (id[root] < 0) {
      id[root] = static_cast<int>(out.points.size());
      skeleton_point p;
      p.kind = skeleton_point_kind::end;
      p.branches = 0;
      out.points.push_back(p);
    }
    skeleton_point& p = out.points[static_cast<std::size_t>(id[root])];
    const skeleton_point& q = g.points[i];
    if (q.kind == skeleton_point_kind::junction) p.kind = skeleton_point_kind::junction;
    p.branches = std::max(p.branches, q.branches);
    p.pixels.insert(p.pixels.end(), q.pixels.begin(), q.pixels.end());
  }
  auto cls = [&](int point) { return id[static_cast<std::size_t>(uf.find(point))]; };
  for (std::size_t k = 0; k < g.segments.size(); ++k) {
    const skeleton_segment& s = g.segments[k];
    const int a = cls(s.from);
    const int b = cls(s.to);
    if (removed[k] != 0 || (a == b && s.path.empty())) {
      auto& px = out.points[static_cast<std::size_t>(a)].pixels;
      px.insert(px.end(), s.path.begin(), s.path.end());
      continue;
    }
    skeleton_segment t = s;
    t.from = a;
    t.to = b;
    out.segments.push_back(std::move(t));
  }
  for (auto& p : out.points) {
    Eigen::Vector2d c = Eigen::Vector2d::Zero();
    for (const auto& q : p.pixels) c += Eigen::Vector2d(q.x, q.y);
    c /= static_cast<double>(p.pixels.size());
    p.centre = c;
    double best = std::numeric_limits<double>::infinity();
    for (const auto& q : p.pixels) {
      const double d = (Eigen::Vector2d(q.x, q.y) - c).squaredNorm();
      if (d < best) {
        best = d;
        p.pixel = q;
      }
    }
  }
  return out;
}

}  // namespace detail

/// Stage 7: merges points that are too close to be distinct, in three steps.
///  1. Junction pixels that touch (8-adjacent) are one junction.
///  2. Junctions left with two segment ends (a spur was removed) are no junctions: their two
///     segments are joined; junctions left with one become ends (a fork at a rope's tip).
///  3. Junctions joined by a bridge shorter than `max_bridge` pixels are merged, shortest
///     bridge first, as long as the merged point keeps at most four segment ends (parallel
///     short bridges between the same two points — a hole inside a crossing — all go): the X of
///     a crossing thins into two Y-junctions joined by a bridge about one rope width long
///     (longer at shallow crossing angles); two separate crossings that happen to be close
///     give two 4-way points and are never merged into one. Short loops at a junction (shorter
///     than `max_bridge`: no rope can loop that tightly) are removed too. Step 2 is repeated.
/// `max_bridge` is a multiple of the rope width (`pipeline_options::merge_distance`).
/// A merged point's `pixels` holds its junction pixels and bridges, `centre` their mean.
/// Expects single segments (after stage 6). Complexity O(J log J + bridges · segments) for J
/// junction pixels.
/// @throws invalid_image if `max_bridge` is negative or not finite.
template <class = void>
[[nodiscard]] inline skeleton_graph merge_points(skeleton_graph g, double max_bridge) {
  if (!(max_bridge >= 0) || !std::isfinite(max_bridge))
    detail::raise<invalid_image>("merge_points: the bridge length must be a finite number >= 0");
  using detail::union_find;
  auto junction = [](const skeleton_graph& h, int p) {
    return h.points[static_cast<std::size_t>(p)].kind == skeleton_point_kind::junction;
  };
  // 1. touching junction pixels (looked up in a sorted list of junction pixels: O(J log J)).
  {
    union_find uf(g.points.size());
    std::vector<std::pair<std::pair<int, int>, int>> at;  // ((y, x), point)
    for (std::size_t i = 0; i < g.points.size(); ++i)
      if (junction(g, static_cast<int>(i)))
        for (const auto& q : g.points[i].pixels) at.push_back({{q.y, q.x}, static_cast<int>(i)});
    std::sort(at.begin(), at.end());
    for (const auto& [yx, i] : at)
      for (int dy = 0; dy <= 1; ++dy)
        for (int dx = -1; dx <= 1; ++dx) {
          if (dy == 0 && dx <= 0) continue;  // each touching pair once
          const std::pair<int, int> key{yx.first + dy, yx.second + dx};
          const auto it = std::lower_bound(at.begin(), at.end(), std::make_pair(key, -1));
          if (it != at.end() && it->first == key) uf.unite(i, it->second);
        }
    g = detail::collapse(g, uf, std::vector<char>(g.segments.size(), 0));
  }
  // 2. junctions that are no longer junctions.
  detail::dissolve_degree_two(g);
  // 3. bridges and tiny loops.
  {
    std::vector<char> removed(g.segments.size(), 0);
    std::vector<int> deg = g.degrees();
    for (std::size_t k = 0; k < g.segments.size(); ++k) {
      const auto& s = g.segments[k];
      if (s.from == s.to && junction(g, s.from) && s.length < max_bridge) {
        removed[k] = 1;
        deg[static_cast<std::size_t>(s.from)] -= 2;
      }
    }
    std::vector<std::size_t> cand;
    for (std::size_t k = 0; k < g.segments.size(); ++k) {
      const auto& s = g.segments[k];
      if (removed[k] == 0 && s.from != s.to && junction(g, s.from) && junction(g, s.to) &&
          s.length < max_bridge)
        cand.push_back(k);
    }
    std::stable_sort(cand.begin(), cand.end(), [&](std::size_t a, std::size_t b) {
      return g.segments[a].length < g.segments[b].length;
    });
    union_find uf(g.points.size());
    for (const std::size_t k : cand) {
      if (removed[k] != 0) continue;
      const int u = uf.find(g.segments[k].from);
      const int v = uf.find(g.segments[k].to);
      if (u == v) continue;
      std::vector<std::size_t> between;
      for (const std::size_t c : cand) {
        if (removed[c] != 0) continue;
        const int a = uf.find(g.segments[c].from);
        const int b = uf.find(g.segments[c].to);
        if ((a == u && b == v) || (a == v && b == u)) between.push_back(c);
      }
      const int merged = deg[static_cast<std::size_t>(u)] + deg[static_cast<std::size_t>(v)] -
                         2 * static_cast<int>(between.size());
      if (merged > 4) continue;
      for (const std::size_t c : between) removed[c] = 1;
      uf.unite(u, v);
      deg[static_cast<std::size_t>(uf.find(u))] = merged;
    }
    g = detail::collapse(g, uf, removed);
  }
  detail::dissolve_degree_two(g);
  return g;
}


namespace detail {

// The pixels of segment `k` leaving point `at_from ? from : to`, in order away from it.
template <class = void>
inline std::vector<Eigen::Vector2d> branch_pixels(const skeleton_graph& g, std::size_t k,
                                                  bool at_from) {
  const skeleton_segment& s = g.segments[k];
  std::vector<Eigen::Vector2d> out;
  out.reserve(s.path.size() + 2);
  const auto add = [&](const pixel_pos& q) { out.emplace_back(q.x, q.y); };
  if (at_from) {
    add(s.from_pixel);
    for (const auto& q : s.path) add(q);
    add(s.to_pixel);
  } else {
    add(s.to_pixel);
    for (auto it = s.path.rbegin(); it != s.path.rend(); ++it) add(*it);
    add(s.from_pixel);
  }
  return out;
}

// The unit direction of a branch (its pixels in order away from its junction): from its first
// pixel to the mean of its pixels between arc lengths `near` and `far` along it (all of them
// if it is shorter).
template <class = void>
inline Eigen::Vector2d branch_heading(const std::vector<Eigen::Vector2d>& px, double near,
                                      double far) {
  Eigen::Vector2d sum = Eigen::Vector2d::Zero();
  int n = 0;
  double s = 0;
  for (std::size_t i = 1; i < px.size(); ++i) {
    s += (px[i] - px[i - 1]).norm();
    if (s > far) break;
    if (s >= near) {
      sum += px[i];
      ++n;
    }
  }
  const Eigen::Vector2d d = (n > 0 ? Eigen::Vector2d(sum / n) : px.back()) - px.front();
  return d.norm() > 0 ? Eigen::Vector2d(d.normalized()) : Eigen::Vector2d(1, 0);
}

}  // namespace detail

/// Stage 7, step 4: the shallow crossings. Where two strands cross at a small angle θ their
/// overlap is a long thin rhombus (its long diagonal w / sin(θ/2): 3.9 w at 30°, 11.5 w at 10°),
/// and thinning leaves two Y-junctions (three branches each) joined by a bridge longer than
/// `merge_points`' fixed bridge length. Such a pair is merged into one crossing when the
/// geometry is that of an X, not a fixed length:
///  - the bridge is one rope thick: the median distance to the background over its middle
///    half is under 0.75 w (the overlap of an X is w / cos(θ/2) across; two strands lying in
///    contact side by side make a band 2 w across, whose junctions are left alone — the rope is
///    then rejected by name, never misread);
///  - at each junction the two other branches leave on opposite sides of the bridge's own
///    direction there (measured along the bridge, so that curved strands pass), each within 75°
///    of it (a wedge opening away from the bridge; one branch may run on almost straight);
///  - the bridge is no longer than the wedges' angle allows: L ≤ 4 w / sin(h) + w, h the mean
///    half-angle between the bridge and the four outer branches (measured along each branch
///    between 0.5 w and 3 w from its junction; thinning flares them, so h overestimates θ/2);
///  - no other segment joins the two junctions (a loop from one of them back to itself may:
///    the loop of a rope crossing itself), and neither is merged with a third.
/// `w` is the rope width, `max_bridge` the longest bridge considered (a multiple of w,
/// `pipeline_options::shallow_merge_distance`), `dist` the mask's distance map.
/// Complexity O(segments + bridge pixels).
/// @throws invalid_image if `w` or `max_bridge` is not a positive finite number.
template <class = void>
[[nodiscard]] inline skeleton_graph merge_shallow_crossings(skeleton_graph g,
                                                            const distance_map& dist, double w,
                                                            double max_bridge) {
  if (!(w > 0) || !std::isfinite(w) || !(max_bridge > 0) || !std::isfinite(max_bridge))
    detail::raise<invalid_image>(
        "merge_shallow_crossings: the rope width and bridge length must be positive");
  const std::vector<int> deg = g.degrees();
  const auto is_y = [&](int p) {
    return g.points[static_cast<std::size_t>(p)].kind == skeleton_point_kind::junction &&
           deg[static_cast<std::size_t>(p)] == 3;
  };
  std::vector<int> joins(g.points.size(), 0);  // candidate bridges at each point
  std::vector<char> bridge(g.segments.size(), 0);
  for (std::size_t k = 0; k < g.segments.size(); ++k) {
    const auto& s = g.segments[k];
    if (s.from == s.to || !is_y(s.from) || !is_y(s.to) || s.length > max_bridge ||
        s.path.size() < 2)
      continue;
    // One rope thick along its middle half.
    std::vector<double> r;
    for (std::size_t i = s.path.size() / 4; i < s.path.size() - s.path.size() / 4; ++i) {
      const auto& q = s.path[i];
      if (q.x >= 0 && q.y >= 0 && q.x < dist.width && q.y < dist.height) r.push_back(dist.at(q.x, q.y));
    }
    if (r.empty()) continue;
    std::nth_element(r.begin(), r.begin() + static_cast<std::ptrdiff_t>(r.size() / 2), r.end());
    if (!(r[r.size() / 2] < 0.75 * w)) continue;
    // The wedges at both ends.
    bool ok = true;
    double half_sum = 0;
    for (const bool at_from : {true, false}) {
      const int here = at_from ? s.from : s.to;
      const int there = at_from ? s.to : s.from;
      // The bridge's outward direction at this end, measured along the bridge itself (on
      // curved strands the line between the two junctions is not the bridge's direction).
      const Eigen::Vector2d b = -detail::branch_heading(detail::branch_pixels(g, k, at_from),
                                                        0.25 * s.length, 0.5 * s.length);
      double side[2] = {0, 0};
      int n = 0;
      for (std::size_t o = 0; o < g.segments.size() && ok; ++o) {
        if (o == k) continue;
        const auto& t = g.segments[o];
        for (const bool f : {true, false}) {
          if ((f ? t.from : t.to) != here) continue;
          if (t.from != t.to && (f ? t.to : t.from) == there) {
            ok = false;  // a second link between the two: a triangle, not an X
            break;
          }
          const Eigen::Vector2d d = detail::branch_heading(detail::branch_pixels(g, o, f), 0.5 * w, 3 * w);
          const double c = std::clamp(d.dot(b), -1.0, 1.0);
          if (c < 0.25 || n >= 2) {
            ok = false;
            break;
          }
          side[n++] = b.x() * d.y() - b.y() * d.x();
          half_sum += std::acos(c);
        }
      }
      ok = ok && n == 2 && side[0] * side[1] < 0.02;
      if (!ok) break;
    }
    if (!ok) continue;
    const double h = std::max(half_sum / 4, 1.0 * std::numbers::pi / 180);
    if (s.length > 4 * w / std::sin(h) + w) continue;
    bridge[k] = 1;
    ++joins[static_cast<std::size_t>(s.from)];
    ++joins[static_cast<std::size_t>(s.to)];
  }
  detail::union_find uf(g.points.size());
  std::vector<char> removed(g.segments.size(), 0);
  bool any = false;
  for (std::size_t k = 0; k < g.segments.size(); ++k) {
    if (bridge[k] == 0) continue;
    const auto& s = g.segments[k];
    if (joins[static_cast<std::size_t>(s.from)] != 1 || joins[static_cast<std::size_t>(s.to)] != 1)
      continue;  // a chain of Y's: not one X
    removed[k] = 1;
    uf.unite(s.from, s.to);
    any = true;
  }
  if (!any) return g;
  return detail::collapse(g, uf, removed);
}

}  // namespace kpo
