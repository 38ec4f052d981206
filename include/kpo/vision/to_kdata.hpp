/// @file
/// Stage 10 of the vision pipeline (docs/vision.md): the K-data of a rope traced by stage 8
/// (`reorder`) and given its vertical positions by stage 9 (`vertical_positions`), mapped
/// through the camera into table coordinates (K-data: docs/vision-data.md).
#pragma once

#include <Eigen/Core>
#include <cstddef>
#include <string>
#include <vector>

#include "kpo/core/error.hpp"
#include "kpo/geometry/kdata.hpp"
#include "kpo/vision/camera.hpp"
#include "kpo/vision/reorder.hpp"

namespace kpo {

/// Stage 10: the K-data of a traced rope (docs/vision-data.md): point 0 the start terminal,
/// points 1..n the passages in tracing order (`upper[p-1]`: passage p is the upper one of its
/// crossing; partner = the other passage of the crossing), point n+1 the end terminal; segment s the chain of table
/// positions from point s−1 to point s with the unit tangent at each chain point, all mapped
/// through `cam`. A crossing's two passages share its centre.
/// Complexity O(chain length).
/// @throws invalid_image if `upper` does not have one entry per passage, or marks both or
/// neither passage of a crossing upper.
template <class = void>
[[nodiscard]] inline kdata to_kdata(const traced_rope& rope, const std::vector<bool>& upper,
                                    const camera& cam) {
  const std::size_t n = rope.crossing_of.size();
  if (upper.size() != n)
    detail::raise<invalid_image>("to_kdata: " + std::to_string(upper.size()) +
                                 " vertical positions for " + std::to_string(n) + " passages");
  kdata k;
  k.points.resize(n + 2);
  auto place = [&](kpoint& p, std::size_t poly_index) {
    const Eigen::Vector2d& px = rope.polyline[poly_index];
    p.pixel = px;
    p.table = cam.to_table(px);
  };
  k.points[0].kind = point_kind::start;
  place(k.points[0], rope.point_index[0]);
  for (const auto& c : rope.crossings) {
    const int a = c.passages[0];
    const int b = c.passages[1];
    const bool ua = upper[static_cast<std::size_t>(a - 1)];
    const bool ub = upper[static_cast<std::size_t>(b - 1)];
    if (ua == ub)
      detail::raise<invalid_image>("to_kdata: the crossing at pixel " +
                                   detail::pixel_text(c.centre.x(), c.centre.y()) + " has " +
                                   (ua ? "two upper passages" : "no upper passage"));
    for (const int p : {a, b}) {
      kpoint& kp = k.points[static_cast<std::size_t>(p)];
      kp.kind = upper[static_cast<std::size_t>(p - 1)] ? point_kind::upper : point_kind::lower;
      kp.partner = p == a ? b : a;
      place(kp, rope.point_index[static_cast<std::size_t>(p)]);
    }
  }
  k.points[n + 1].kind = point_kind::end;
  place(k.points[n + 1], rope.point_index[n + 1]);
  k.segments.resize(n + 1);
  for (std::size_t s = 0; s <= n; ++s) {
    ksegment& seg = k.segments[s];
    const std::size_t lo = rope.point_index[s];
    const std::size_t hi = rope.point_index[s + 1];
    seg.chain.reserve(hi - lo + 1);
    seg.direction.reserve(hi - lo + 1);
    for (std::size_t i = lo; i <= hi; ++i) {
      const Eigen::Vector2d& p = rope.polyline[i];
      const Eigen::Vector2d& t = rope.tangent[i];
      seg.chain.push_back(cam.to_table(p));
      Eigen::Vector2d d = cam.to_table(p + 0.5 * t) - cam.to_table(p - 0.5 * t);
      const double len = d.norm();
      seg.direction.push_back(len > 0 ? Eigen::Vector2d(d / len) : Eigen::Vector2d(1, 0));
    }
  }
  return k;
}

}  // namespace kpo
