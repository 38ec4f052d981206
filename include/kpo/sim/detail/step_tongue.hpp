/// @file
/// R2 steps on a rope layout (internal): a finger-shaped tongue of a segment pushed over or
/// under the nearest strand beside it.
#pragma once

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <cstddef>
#include <numbers>
#include <optional>
#include <utility>
#include <vector>

#include "kpo/core/random.hpp"
#include "kpo/geometry/intersect.hpp"
#include "kpo/sim/detail/rope_layout.hpp"
#include "kpo/sim/detail/step_common.hpp"

namespace kpo::detail::demo {

/// The nearest strand along the normal of the rope at arc position `at` on `side`: distance,
/// arc position and direction of the hit, or nothing within [min_d, max_d] and roughly parallel.
struct strand_hit {
  double distance = 0;
  double arc = 0;
};
template <class = void>
[[nodiscard]] inline std::optional<strand_hit> nearest_strand(const rope_layout& l0, double at,
                                                              int side, double min_d, double max_d,
                                                              const layout_limits& lim) {
  const polyline2& path = l0.path;
  const Eigen::Vector2d t0 = path.at(at);
  const Eigen::Vector2d tan = tangent(path, at, 2 * lim.radius);
  const Eigen::Vector2d nrm = side * Eigen::Vector2d(-tan.y(), tan.x());
  double best = std::numeric_limits<double>::infinity(), hit_arc = 0;
  Eigen::Vector2d hit_dir = Eigen::Vector2d::Zero();
  const auto& p = path.points();
  const auto& a = path.arcs();
  for (std::size_t j = 0; j + 1 < p.size(); ++j) {
    if (std::abs(a[j] - at) < 2 * lim.neighbour_arc()) continue;
    const Eigen::Vector2d e = p[j + 1] - p[j];
    const auto x = line_intersection(t0, nrm, p[j], e);  // the normal ray against piece j
    if (!x) continue;
    const double lambda = x->t, mu = x->s;
    if (mu < 0 || mu >= 1 || lambda <= lim.radius || lambda >= best) continue;
    best = lambda;
    hit_arc = a[j] + mu * (a[j + 1] - a[j]);
    hit_dir = e.normalized();
  }
  if (!(best >= min_d && best <= max_d)) return std::nullopt;
  if (std::abs(cross2(nrm, hit_dir)) < std::cos(40.0 * std::numbers::pi / 180.0))
    return std::nullopt;
  return strand_hit{best, hit_arc};
}

/// Pushes a finger-shaped tongue (quarter turn, straight side, half turn, straight side,
/// quarter turn) from arc position `at` across the nearest strand on `side`, the end tip
/// sliding back by the tongue's extra length. `tries` random shapes.
template <class = void>
[[nodiscard]] inline std::optional<layout_step> tongue_at(const rope_layout& l0, double at,
                                                          int side, bool tongue_over,
                                                          const layout_limits& lim,
                                                          random_engine& rng, int tries) {
  const auto hit = nearest_strand(l0, at, side, 1.6 * lim.clearance, 6.0 * lim.clearance, lim);
  if (!hit) return std::nullopt;
  const polyline2& path = l0.path;
  for (int attempt = 0; attempt < tries; ++attempt) {
    const double rho = uniform(rng, 1.0, 1.4) * lim.min_bend_radius;
    const double rho_top = uniform(rng, 0.55, 0.75) * lim.separation * 1.25;
    const double beyond = uniform(rng, 1.4, 2.0) * lim.clearance;
    const double side_len = hit->distance + beyond - rho;
    const double w = rho + rho_top;
    const double a1 = at - w;
    if (a1 <= 0) continue;
    const auto a2 = straight_span(path, a1, 2 * w, 2 * lim.radius);
    if (!a2) continue;
    const Eigen::Vector2d p1 = path.at(a1);
    const Eigen::Vector2d e1 = (path.at(*a2) - p1).normalized();
    const double k = side;
    const double half = std::numbers::pi / 2;
    std::vector<Eigen::Vector2d> piece = turtle(p1, std::atan2(e1.y(), e1.x()),
                                                {{half * rho, k / rho},
                                                 {side_len, 0.0},
                                                 {std::numbers::pi * rho_top, -k / rho_top},
                                                 {side_len, 0.0},
                                                 {half * rho, k / rho}},
                                                lim.spacing / 2);
    // The turtle ends on the chord line up to rounding; land it exactly on path(a2).
    const Eigen::Vector2d miss = path.at(*a2) - piece.back();
    if (miss.norm() > 2 * lim.spacing) continue;
    for (std::size_t i = 0; i < piece.size(); ++i)
      piece[i] += miss * (static_cast<double>(i) / static_cast<double>(piece.size() - 1));
    piece = resample(piece, lim.spacing);
    const double extra = polyline_length(piece) - (*a2 - a1);
    const double mapped = hit->arc > *a2 ? hit->arc + extra : hit->arc;
    const double reach = lim.crossing_zone() + 2 * rho_top;
    auto l1 = splice(
        l0, a1, *a2, std::move(piece), 2, tongue_over,
        [&](double other) { return std::abs(other - mapped) < reach; }, lim);
    if (l1) return layout_step{std::move(*l1), std::nullopt};
  }
  return std::nullopt;
}

/// The R2 step `q` asks for (see `tongue_at`).
template <class = void>
[[nodiscard]] inline std::optional<layout_step> tongue_end(const rope_layout& l0,
                                                           const tongue_request& q,
                                                           const layout_limits& lim,
                                                           random_engine& rng, int tries) {
  return at_request(l0, q,
                    [&](double a) { return tongue_at(l0, a, q.side, q.upper, lim, rng, tries); });
}

/// A random R2 step: a tongue at a random free place that has a strand within reach, leaving
/// both terminal segments `reserve` of rope.
template <class = void>
[[nodiscard]] inline std::optional<layout_step> random_tongue_end(const rope_layout& l0,
                                                                  const layout_limits& lim,
                                                                  random_engine& rng, int tries,
                                                                  double reserve) {
  std::vector<std::pair<double, int>> spots;
  for (double a : free_arcs(l0, 2.5 * lim.separation, 4 * lim.spacing))
    for (int side : {1, -1})
      if (nearest_strand(l0, a, side, 1.6 * lim.clearance, 6.0 * lim.clearance, lim))
        spots.emplace_back(a, side);
  if (spots.empty()) return std::nullopt;
  return first_keeping_reserve(tries, reserve, [&] {
    const auto [at, side] = spots[rng.index(spots.size())];
    const bool over = rng.integer(0, 1) == 1;
    return tongue_at(l0, at, side, over, lim, rng, 1);
  });
}

}  // namespace kpo::detail::demo
