/// @file
/// R1 steps on a rope layout (internal): an alpha-shaped curl inserted at a point of a segment.
#pragma once

#include <Eigen/Core>
#include <cmath>
#include <cstddef>
#include <numbers>
#include <optional>
#include <utility>
#include <vector>

#include "kpo/core/random.hpp"
#include "kpo/sim/detail/rope_layout.hpp"
#include "kpo/sim/detail/step_common.hpp"

namespace kpo::detail::demo {

/// Inserts a curl at arc position `ac`, on the left (`side` = +1) or right (−1), the end tip
/// sliding back by the curl's extra length. The curl is an alpha loop: a turn of θ, a straight
/// run, a turn of 360° − 2θ on a circle of radius ρ, the same run and a turn of θ; the two runs
/// cross at an angle 2θ below the loop. `tries` random shapes.
template <class = void>
[[nodiscard]] inline std::optional<layout_step> curl_at(const rope_layout& l0, double ac, int side,
                                                        bool first_upper, const layout_limits& lim,
                                                        random_engine& rng, int tries) {
  const double r = lim.radius;
  const double pi = std::numbers::pi;
  for (int attempt = 0; attempt < tries; ++attempt) {
    const double theta = uniform(rng, 35.0, 60.0) * pi / 180.0;
    const double rho = uniform(rng, 3.5, 5.0) * r;
    const double r1 = uniform(rng, 1.0, 1.5) * lim.min_bend_radius;
    const double beyond = uniform(rng, 0.7, 1.1) * lim.crossing_zone();
    const double run = rho * std::tan(theta) + beyond;
    const double chord = 2 * r1 * std::sin(theta) + 2 * beyond * std::cos(theta);
    const double a1 = ac - 0.5 * chord;
    if (a1 <= 0) continue;
    const auto a2 = straight_span(l0.path, a1, chord, 2 * r);
    if (!a2) continue;
    const Eigen::Vector2d p1 = l0.path.at(a1);
    const Eigen::Vector2d e1 = (l0.path.at(*a2) - p1).normalized();
    const double k = side;
    std::vector<Eigen::Vector2d> piece = turtle(p1, std::atan2(e1.y(), e1.x()),
                                                {{theta * r1, k / r1},
                                                 {run, 0.0},
                                                 {(2 * pi - 2 * theta) * rho, k / rho},
                                                 {run, 0.0},
                                                 {theta * r1, k / r1}},
                                                lim.spacing / 2);
    const Eigen::Vector2d miss = l0.path.at(*a2) - piece.back();
    if (miss.norm() > 2 * lim.spacing) continue;
    for (std::size_t i = 0; i < piece.size(); ++i)
      piece[i] += miss * (static_cast<double>(i) / static_cast<double>(piece.size() - 1));
    piece = resample(piece, lim.spacing);
    auto l1 = splice(
        l0, a1, *a2, std::move(piece), 1, first_upper, [](double) { return false; }, lim);
    if (l1) return layout_step{std::move(*l1), std::nullopt};
  }
  return std::nullopt;
}

/// The R1 step `q` asks for (see `curl_at`).
template <class = void>
[[nodiscard]] inline std::optional<layout_step> curl_end(const rope_layout& l0,
                                                         const curl_request& q,
                                                         const layout_limits& lim,
                                                         random_engine& rng, int tries) {
  return at_request(l0, q,
                    [&](double a) { return curl_at(l0, a, q.side, q.upper, lim, rng, tries); });
}

/// A random R1 step: a curl at a random free place, side and vertical order, leaving both
/// terminal segments `reserve` of rope.
template <class = void>
[[nodiscard]] inline std::optional<layout_step> random_curl_end(const rope_layout& l0,
                                                                const layout_limits& lim,
                                                                random_engine& rng, int tries,
                                                                double reserve) {
  const auto cand = free_arcs(l0, 2.5 * lim.separation, 4 * lim.spacing);
  if (cand.empty()) return std::nullopt;
  return first_keeping_reserve(tries, reserve, [&] {
    const double ac = cand[rng.index(cand.size())];
    const int side = rng.integer(0, 1) ? 1 : -1;
    const bool first_upper = rng.integer(0, 1) == 1;
    return curl_at(l0, ac, side, first_upper, lim, rng, 1);
  });
}

}  // namespace kpo::detail::demo
