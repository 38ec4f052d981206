/// @file
/// The one K-data builder from a known curve (docs/geometry.md): a rope's centreline on the
/// table as vertices with directions, and its passages where they lie along it. Every
/// ground-truth K-data of the library (a 3-D centreline, a demonstration's layout, a generated
/// rope) is made here.
#pragma once

#include <Eigen/Core>
#include <cstddef>
#include <span>
#include <vector>

#include "kpo/core/assert.hpp"
#include "kpo/geometry/kdata.hpp"
#include "kpo/geometry/polyline.hpp"

namespace kpo {

/// A passage of a known curve: where it lies on the vertex sequence (piece j, t ∈ [0, 1)),
/// its K-data point (table position), the unit rope direction there, whether it is the upper
/// strand, and the index of its crossing (the two passages of a crossing share it).
struct curve_passage {
  polyline_location at;
  Eigen::Vector2d point = Eigen::Vector2d::Zero();
  Eigen::Vector2d direction = Eigen::Vector2d::UnitX();
  bool upper = true;
  std::size_t crossing = 0;
};

/// The K-data of a rope whose centreline on the table runs through `vertices` (start terminal
/// first) with unit direction `directions[v]` at vertex v, and whose passages are `passages`,
/// sorted along the rope (by piece, then t). Point 0 is the first vertex, point n+1 the last,
/// points 1..n the passages (paired through `crossing`); pixels are `to_pixel(table)`.
/// Segment s's chain is its start point, the vertices strictly between its two points
/// (vertex v lies after a passage at (j, t) iff v > j, before it iff v < j, or v = j and
/// t > 0), and its end point, each with its direction.
/// Preconditions: two passages per crossing, sorted; as many directions as vertices (≥ 2).
/// Complexity: O(N + n).
template <class ToPixel>
[[nodiscard]] kdata kdata_from_curve(std::span<const Eigen::Vector2d> vertices,
                                     std::span<const Eigen::Vector2d> directions,
                                     std::span<const curve_passage> passages, ToPixel&& to_pixel) {
  KPO_ASSERT(vertices.size() >= 2 && directions.size() == vertices.size(),
             "a curve needs two vertices and a direction at each");
  const std::size_t np = vertices.size();
  const int n = static_cast<int>(passages.size());
  kdata k;
  k.points.resize(static_cast<std::size_t>(n) + 2);
  k.points.front() = {point_kind::start, vertices.front(), to_pixel(vertices.front()), 0};
  k.points.back() = {point_kind::end, vertices.back(), to_pixel(vertices.back()), 0};
  std::vector<int> first_of;
  for (int p = 1; p <= n; ++p) {
    const curve_passage& q = passages[static_cast<std::size_t>(p - 1)];
    kpoint& kp = k.points[static_cast<std::size_t>(p)];
    kp.kind = q.upper ? point_kind::upper : point_kind::lower;
    kp.table = q.point;
    kp.pixel = to_pixel(kp.table);
    if (q.crossing >= first_of.size()) first_of.resize(q.crossing + 1, 0);
    int& f = first_of[q.crossing];
    if (f == 0) {
      f = p;
    } else {
      kp.partner = f;
      k.points[static_cast<std::size_t>(f)].partner = p;
    }
  }
  k.segments.resize(static_cast<std::size_t>(n) + 1);
  for (int s = 1; s <= n + 1; ++s) {
    ksegment& g = k.segments[static_cast<std::size_t>(s - 1)];
    long long begin = 1, end = static_cast<long long>(np) - 2;  // vertices strictly inside
    if (s == 1) {
      g.chain.push_back(vertices.front());
      g.direction.push_back(directions.front());
    } else {
      const curve_passage& a = passages[static_cast<std::size_t>(s - 2)];
      g.chain.push_back(a.point);
      g.direction.push_back(a.direction);
      begin = static_cast<long long>(a.at.piece) + 1;
    }
    const curve_passage* b = s <= n ? &passages[static_cast<std::size_t>(s - 1)] : nullptr;
    if (b) end = static_cast<long long>(b->at.piece) - (b->at.t > 0 ? 0 : 1);
    for (long long v = begin; v <= end; ++v) {
      g.chain.push_back(vertices[static_cast<std::size_t>(v)]);
      g.direction.push_back(directions[static_cast<std::size_t>(v)]);
    }
    g.chain.push_back(b ? b->point : vertices.back());
    g.direction.push_back(b ? b->direction : directions.back());
  }
  return k;
}

}  // namespace kpo
