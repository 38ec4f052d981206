/// @file
/// A random initial rope for the MuJoCo world: a smooth curve of given length without
/// crossings, inside the work area, just above the table (docs/simulation.md).
#pragma once

#include <Eigen/Core>
#include <cmath>
#include <cstdint>
#include <string>
#include <vector>

#include "kpo/core/error.hpp"
#include "kpo/core/random.hpp"
#include "kpo/sim/rope_generator.hpp"

namespace kpo {

/// Parameters of `random_rope`. Defaults: the default rope in the default work area.
struct random_rope_config {
  double length = 0.8;                    ///< [m]
  double radius = 0.004;                  ///< [m]
  Eigen::Vector2d area_min{0.35, -0.35};  ///< work area corner [m]
  Eigen::Vector2d area_max{0.85, 0.35};   ///< opposite corner [m]
  double min_bend_radius = 0.04;          ///< [m] smallest radius of curvature
  double clearance = 0.02;     ///< [m] least centre distance between non-neighbouring parts
  double drop_height = 0.002;  ///< [m] the curve lies at z = radius + drop_height
  double spacing = 0.005;      ///< [m] point spacing along the curve
  int max_attempts = 5000;     ///< draws before giving up
};

/// A smooth random curve of `length` (points `length / ceil(length / spacing)` apart from the
/// start terminal), inside the work area by `radius`, whose parts farther apart along the curve
/// than π/2 · `clearance` stay `clearance` apart (so there are no crossings; the ends too), at
/// height `radius + drop_height`: the library's one rope walk (`try_crossing_free_rope`,
/// kpo/sim/rope_generator.hpp) with its `wandering_curvature` (an Ornstein–Uhlenbeck
/// curvature within 1/`min_bend_radius`, steered away from the area's walls and from the
/// rope's own strands). Reproducible: the same seed and config give the same curve with every
/// standard library (`random_engine` seeded with `splitmix64(seed)`).
/// @throws invalid_input for a bad configuration (names the field) or when no curve fits
/// within `max_attempts` attempts.
template <class = void>
[[nodiscard]] inline std::vector<Eigen::Vector3d> random_rope(const random_rope_config& c,
                                                              std::uint64_t seed) {
  const auto bad = [](const char* f, const std::string& why) {
    detail::raise<invalid_input>(std::string("random_rope_config.") + f + ": " + why);
  };
  const auto pos = [](double v) { return std::isfinite(v) && v > 0; };
  if (!pos(c.length)) bad("length", "must be positive");
  if (!pos(c.radius)) bad("radius", "must be positive");
  if (!c.area_min.allFinite() || !c.area_max.allFinite() ||
      !((c.area_max - c.area_min).minCoeff() > 6 * c.radius))
    bad("area_max", "the work area must be finite and wider than the rope");
  if (!(std::isfinite(c.clearance) && c.clearance >= 2 * c.radius && c.clearance < 100 * c.radius))
    bad("clearance", "must be at least the rope diameter (and below 50 diameters)");
  if (!(std::isfinite(c.min_bend_radius) && c.min_bend_radius >= 0.5 * c.clearance &&
        c.min_bend_radius < 100 * c.radius))
    bad("min_bend_radius", "must be at least clearance / 2 (and below 50 diameters)");
  if (!(std::isfinite(c.drop_height) && c.drop_height >= 0)) bad("drop_height", "must be >= 0");
  if (!pos(c.spacing) || c.spacing > c.length / 8) bad("spacing", "must be in (0, length/8]");
  if (c.max_attempts < 1) bad("max_attempts", "must be at least 1");
  const rope_generator_config g =
      crossing_free_config(c.radius, c.clearance, c.min_bend_radius, c.max_attempts);
  random_engine rng(splitmix64(seed));
  const Eigen::Vector2d inset = Eigen::Vector2d::Constant(c.radius);
  const auto p = try_crossing_free_rope(g, c.area_min + inset, c.area_max - inset, c.length,
                                        wandering_curvature::of(g), rng, c.spacing);
  if (!p)
    detail::raise<invalid_input>("random_rope: no curve of length " + std::to_string(c.length) +
                                 " m fits the work area in " + std::to_string(c.max_attempts) +
                                 " attempts (seed " + std::to_string(seed) + ")");
  std::vector<Eigen::Vector3d> out;
  out.reserve(p->size());
  for (const auto& q : *p) out.emplace_back(q.x(), q.y(), c.radius + c.drop_height);
  return out;
}

}  // namespace kpo
