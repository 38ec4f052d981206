/// @file
/// Random starting layouts of demonstrations (internal): smooth ropes without crossings.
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

/// A random smooth rope with no crossings: two to four arcs whose turns add up to 60°–250°
/// (a J, U, C or S shape), or one time in four a hairpin (two legs side by side), from a
/// random heading, centred on the table with a random offset,
/// kept if it fits in 85% of the table and passes `check_layout`.
template <class = void>
[[nodiscard]] inline std::optional<rope_layout> random_rope(double length, const layout_limits& lim,
                                                            random_engine& rng, int tries) {
  const Eigen::Vector2d mid = 0.5 * (lim.table_min + lim.table_max);
  const Eigen::Vector2d ext = lim.table_max - lim.table_min;
  const double pi = std::numbers::pi;
  for (int attempt = 0; attempt < tries; ++attempt) {
    const double heading = uniform(rng, -pi, pi);
    std::vector<std::pair<double, double>> pieces;
    if (rng.integer(0, 3) == 0) {
      // A hairpin: two legs side by side (a neighbouring strand for R2 tongues).
      const double rho = uniform(rng, 2.0, 3.0) * lim.clearance;
      const double turn = (rng.integer(0, 1) ? 1.0 : -1.0) * pi;
      const double legs = length - pi * rho;
      const double l1 = legs * uniform(rng, 0.35, 0.65);
      pieces = {{l1, uniform(rng, -0.5, 0.5) / length},
                {pi * rho, turn / (pi * rho)},
                {legs - l1, uniform(rng, -0.5, 0.5) / length}};
    } else {
      const int k = rng.integer(2, 4);
      std::vector<double> w(static_cast<std::size_t>(k));
      double sw = 0;
      for (double& x : w) sw += (x = uniform(rng, 0.5, 1.5));
      const double total = uniform(rng, 60.0, 250.0) * pi / 180.0;
      const bool s_shape = rng.integer(0, 3) == 0;
      for (int i = 0; i < k; ++i) {
        const double l = length * w[static_cast<std::size_t>(i)] / sw;
        const double turn = total * uniform(rng, 0.3, 1.7) / k * (s_shape && i % 2 ? -1 : 1);
        pieces.emplace_back(l, turn / l);
      }
    }
    std::vector<Eigen::Vector2d> pts =
        turtle(Eigen::Vector2d::Zero(), heading, pieces, lim.spacing);
    Eigen::Vector2d lo = pts[0], hi = pts[0];
    for (const auto& x : pts) lo = lo.cwiseMin(x), hi = hi.cwiseMax(x);
    if (((hi - lo).array() > 0.85 * ext.array() - 2 * lim.margin).any()) continue;
    const Eigen::Vector2d slack = 0.5 * (ext - (hi - lo)) - Eigen::Vector2d::Constant(lim.margin);
    const double jx = uniform(rng, -0.5, 0.5) * slack.x();  // x, then y: a fixed order
    const double jy = uniform(rng, -0.5, 0.5) * slack.y();
    const Eigen::Vector2d jitter(jx, jy);
    const Eigen::Vector2d shift = mid - 0.5 * (lo + hi) + jitter;
    for (auto& x : pts) x += shift;
    rope_layout l{path_through(pts), {}};
    if (!self_intersections(l.path, lim.clearance).empty()) continue;
    if (check_layout(l, lim)) continue;
    return l;
  }
  return std::nullopt;
}

}  // namespace kpo::detail::demo
