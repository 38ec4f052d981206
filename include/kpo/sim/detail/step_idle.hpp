/// @file
/// Idle steps on a rope layout (internal): the terminal part moved without crossing anything.
#pragma once

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <cstddef>
#include <functional>
#include <numbers>
#include <optional>
#include <utility>
#include <vector>

#include "kpo/core/random.hpp"
#include "kpo/sim/detail/rope_layout.hpp"
#include "kpo/sim/detail/step_common.hpp"

namespace kpo::detail::demo {

/// Moves the end terminal's part to a new place without crossing anything (a step the plan
/// must skip): a Bézier from a pivot on the terminal segment to a random tip of the same
/// length.
template <class = void>
[[nodiscard]] inline std::optional<layout_step> wiggle_end(const rope_layout& l0,
                                                           const layout_limits& lim,
                                                           random_engine& rng, int tries) {
  const std::vector<double> b = l0.breakpoints();
  const double len = l0.path.length();
  const double lo = b[static_cast<std::size_t>(l0.passages())] + lim.separation;
  const double hi = len - 2 * lim.separation;
  if (hi <= lo) return std::nullopt;
  for (int attempt = 0; attempt < tries; ++attempt) {
    const double ap = uniform(rng, lo, hi);
    const double want = len - ap;
    const Eigen::Vector2d p = l0.path.at(ap);
    const Eigen::Vector2d tp = tangent(l0.path, ap, 2 * lim.radius);
    const double turn = uniform(rng, -1.2, 1.2);
    const Eigen::Vector2d heading = rotated(tp, turn);
    const Eigen::Vector2d tip = p + uniform(rng, 0.55, 0.85) * want * rotated(tp, 0.5 * turn);
    const double chord = (tip - p).norm();
    const auto curve = [&](double k) {
      return bezier_points(p, p + k * chord * tp, tip - k * chord * heading, tip, 160);
    };
    double klo = 0, khi = 3;
    if (polyline_length(curve(khi)) < want) continue;
    for (int it = 0; it < 40; ++it) {
      const double km = 0.5 * (klo + khi);
      (polyline_length(curve(km)) < want ? klo : khi) = km;
    }
    std::vector<Eigen::Vector2d> pts = l0.path.part(0, ap);
    append_tail(pts, resample(curve(0.5 * (klo + khi)), lim.spacing));
    set_length(pts, len);
    rope_layout l1{path_through(pts), l0.crossings};
    const auto xs = self_intersections(l1.path, lim.clearance);
    const auto fresh_x = new_intersections(xs, l1.crossings, lim.spacing);
    if (!fresh_x || !fresh_x->empty()) continue;
    if (check_layout(l1, lim)) continue;
    return layout_step{std::move(l1), std::nullopt};
  }
  return std::nullopt;
}

}  // namespace kpo::detail::demo
