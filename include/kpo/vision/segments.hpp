/// @file
/// Stage 4 of the vision pipeline (docs/vision.md, thesis §5.2.2 "segment generation"): trace the
/// skeleton from every point along each of its branches to the next point.
#pragma once

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include "kpo/core/error.hpp"
#include "kpo/vision/detail/ring.hpp"
#include "kpo/vision/detail/scan.hpp"
#include "kpo/vision/image.hpp"
#include "kpo/vision/skeleton_graph.hpp"

namespace kpo {

namespace detail {

class skeleton_tracer {
 public:
  skeleton_tracer(const view_u8& s, const skeleton_graph& g) : s_(s) {
    index_.reserve(g.points.size());
    for (std::size_t i = 0; i < g.points.size(); ++i)
      for (const auto& p : g.points[i].pixels) index_.push_back({key(p), static_cast<int>(i)});
    std::sort(index_.begin(), index_.end());
  }

  template <class = void>
  [[nodiscard]] int point_at(pixel_pos p) const {
    const auto k = key(p);
    const auto it =
        std::lower_bound(index_.begin(), index_.end(), std::pair<std::int64_t, int>{k, -1});
    return (it != index_.end() && it->first == k) ? it->second : -1;
  }

  // The neighbour of `cur` in ring run `run` to step to, and whether it is a point: a point if
  // the run has one (4-adjacent first), else the pixel farthest from `prev`.
  [[nodiscard]] std::pair<pixel_pos, int> choose(pixel_pos cur, pixel_pos prev,
                                                 unsigned run) const {
    int best_point = -1;
    int best_point_pos = -1;
    int best_pos = -1;
    int best_d2 = -1;
    for (int i = 0; i < 8; ++i) {
      if (((run >> i) & 1u) == 0) continue;
      const pixel_pos q{cur.x + ring_dx[i], cur.y + ring_dy[i]};
      const int pt = point_at(q);
      if (pt >= 0) {
        if (best_point < 0 || (i % 2 == 0 && best_point_pos % 2 == 1)) {
          best_point = pt;
          best_point_pos = i;
        }
        continue;
      }
      const int d2 = (q.x - prev.x) * (q.x - prev.x) + (q.y - prev.y) * (q.y - prev.y);
      if (d2 > best_d2) {
        best_d2 = d2;
        best_pos = i;
      }
    }
    if (best_point >= 0)
      return {{cur.x + ring_dx[best_point_pos], cur.y + ring_dy[best_point_pos]}, best_point};
    return {{cur.x + ring_dx[best_pos], cur.y + ring_dy[best_pos]}, -1};
  }

  // Traces from point `from` (pixel p) along ring run `run` to the next point.
  skeleton_segment trace(int from, pixel_pos p, unsigned run, std::int64_t limit,
                         std::vector<std::uint8_t>& visited) const {
    skeleton_segment seg;
    seg.from = from;
    seg.from_pixel = p;
    pixel_pos prev = p;
    auto [cur, pt] = choose(p, p, run);
    seg.length = step_length(p, cur);
    std::int64_t steps = 0;
    while (pt < 0) {
      seg.path.push_back(cur);
      visited[static_cast<std::size_t>(key(cur))] = 1;
      if (++steps > limit)
        detail::raise<invalid_image>("skeleton tracing did not end at pixel (" +
                                     std::to_string(cur.x) + ", " + std::to_string(cur.y) + ")");
      const unsigned code = ring_code(s_, cur.x, cur.y);
      unsigned runs[4] = {0, 0, 0, 0};
      const int n = ring_runs(code, runs);
      const int back = ring_index(prev.x - cur.x, prev.y - cur.y);
      unsigned forward = 0;
      for (int r = 0; r < n; ++r)
        if (((runs[r] >> back) & 1u) == 0) forward |= runs[r];
      if (forward == 0)
        detail::raise<invalid_image>("generate_segments: skeleton pixel (" + std::to_string(cur.x) +
                                     ", " + std::to_string(cur.y) +
                                     ") ends the skeleton but is not a point of the graph");
      auto [next, next_pt] = choose(cur, prev, forward);
      seg.length += step_length(cur, next);
      prev = cur;
      cur = next;
      pt = next_pt;
    }
    seg.to = pt;
    seg.to_pixel = cur;
    return seg;
  }

  template <class = void>
  [[nodiscard]] std::int64_t key(pixel_pos p) const noexcept {
    return std::int64_t{p.y} * s_.width() + p.x;
  }

 private:
  view_u8 s_;
  std::vector<std::pair<std::int64_t, int>> index_;
};

}  // namespace detail

/// Stage 4: from every point of `g` (stage 3), one segment along each of its branches, traced
/// pixel by pixel to the next point (at each pixel: the branch that does not lead back; a point
/// ahead is taken first). Every segment is therefore found twice, once from each end (a loop
/// from a point to itself likewise, once per branch): stage 6 removes the double counts.
/// Closed curves of the skeleton without any point are reported in `loops`.
/// Complexity O(W·H + skeleton pixels · log points).
/// @throws invalid_image if the skeleton is not single-channel or does not fit `g`.
template <class = void>
[[nodiscard]] inline skeleton_graph generate_segments(const view_u8& skeleton, skeleton_graph g) {
  if (skeleton.channels() != 1)
    detail::raise<invalid_image>("generate_segments: the skeleton has " +
                                 std::to_string(skeleton.channels()) + " channels (expected 1)");
  for (const auto& p : g.points)
    for (const auto& q : p.pixels)
      if (!detail::on_skeleton(skeleton, q.x, q.y))
        detail::raise<invalid_image>("generate_segments: point pixel (" + std::to_string(q.x) +
                                     ", " + std::to_string(q.y) + ") is not on the skeleton");
  g.segments.clear();
  g.loops.clear();
  const detail::skeleton_tracer tracer(skeleton, g);
  const std::size_t total =
      static_cast<std::size_t>(skeleton.width()) * static_cast<std::size_t>(skeleton.height());
  std::vector<std::uint8_t> visited(total, 0);
  const auto limit = static_cast<std::int64_t>(total);
  for (std::size_t i = 0; i < g.points.size(); ++i) {
    const skeleton_point& pt = g.points[i];
    for (const auto& p : pt.pixels) visited[static_cast<std::size_t>(tracer.key(p))] = 1;
    if (pt.pixels.size() != 1) continue;  // merged points have no single ring
    const unsigned code = detail::ring_code(skeleton, pt.pixel.x, pt.pixel.y);
    unsigned runs[4] = {0, 0, 0, 0};
    const int n = detail::ring_runs(code, runs);
    for (int r = 0; r < n; ++r)
      g.segments.push_back(tracer.trace(static_cast<int>(i), pt.pixel, runs[r], limit, visited));
  }
  // Closed curves no trace reached: skeleton pixels neither visited nor next to a visited one.
  detail::for_each_nonzero(skeleton, [&](int x, int y) {
    {
      if (visited[static_cast<std::size_t>(tracer.key({x, y}))] != 0) return;
      bool near = false;
      for (int k = 0; k < 8 && !near; ++k) {
        const int nx = x + detail::ring_dx[k];
        const int ny = y + detail::ring_dy[k];
        near = skeleton.contains(nx, ny) &&
               visited[static_cast<std::size_t>(tracer.key({nx, ny}))] == 1;
      }
      if (near) return;
      g.loops.push_back({x, y});
      // Mark the whole curve (value 2: not a trace) so it is reported once.
      std::vector<pixel_pos> stack{{x, y}};
      visited[static_cast<std::size_t>(tracer.key({x, y}))] = 2;
      while (!stack.empty()) {
        const pixel_pos c = stack.back();
        stack.pop_back();
        for (int k = 0; k < 8; ++k) {
          const pixel_pos q{c.x + detail::ring_dx[k], c.y + detail::ring_dy[k]};
          if (!detail::on_skeleton(skeleton, q.x, q.y)) continue;
          auto& v = visited[static_cast<std::size_t>(tracer.key(q))];
          if (v != 0) continue;
          v = 2;
          stack.push_back(q);
        }
      }
    }
  });
  return g;
}

}  // namespace kpo
