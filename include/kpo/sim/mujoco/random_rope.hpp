/// @file
/// A random initial rope for the MuJoCo world: a smooth curve of given length without
/// crossings, inside the work area, just above the table (docs/simulation.md).
#pragma once

#include <Eigen/Core>
#include <cmath>
#include <cstdint>
#include <numbers>
#include <random>
#include <string>
#include <vector>

#include "kpo/core/error.hpp"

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

/// A smooth random curve of `length` (points `spacing` apart from the start terminal), inside
/// the work area by `radius`, whose parts farther apart along the curve than 3·`clearance`
/// stay `clearance` apart (so there are no crossings), at height `radius + drop_height`.
/// Curvature is `1/min_bend_radius · tanh(Σ a_j sin(ω_j s + φ_j))` with four random modes.
/// Reproducible: the same seed and config give the same curve (std::mt19937_64 bits mapped
/// by hand, no std distributions).
/// @throws invalid_input for a bad configuration (names the field) or when no curve fits
/// within `max_attempts` draws.
[[nodiscard]] inline std::vector<Eigen::Vector3d> random_rope(const random_rope_config& c,
                                                              std::uint64_t seed) {
  const auto bad = [](const char* f, const std::string& why) {
    detail::raise<invalid_input>(std::string("random_rope_config.") + f + ": " + why);
  };
  const auto pos = [](double v) { return std::isfinite(v) && v > 0; };
  if (!pos(c.length)) bad("length", "must be positive");
  if (!pos(c.radius)) bad("radius", "must be positive");
  if (!c.area_min.allFinite() || !c.area_max.allFinite() ||
      !((c.area_max - c.area_min).minCoeff() > 4 * c.radius))
    bad("area_max", "the work area must be finite and wider than the rope");
  if (!pos(c.min_bend_radius)) bad("min_bend_radius", "must be positive");
  if (!(std::isfinite(c.clearance) && c.clearance >= 2 * c.radius))
    bad("clearance", "must be at least the rope diameter");
  if (!(std::isfinite(c.drop_height) && c.drop_height >= 0)) bad("drop_height", "must be >= 0");
  if (!pos(c.spacing) || c.spacing > c.length / 8) bad("spacing", "must be in (0, length/8]");
  if (c.max_attempts < 1) bad("max_attempts", "must be at least 1");
  std::mt19937_64 bits(seed);
  const auto uni = [&bits](double a, double b) {
    return a + (b - a) * static_cast<double>(bits() >> 11) * 0x1.0p-53;
  };
  const int n = static_cast<int>(std::ceil(c.length / c.spacing));
  const double ds = c.length / n, kmax = 1 / c.min_bend_radius;
  const Eigen::Vector2d lo = c.area_min.array() + c.radius, hi = c.area_max.array() - c.radius;
  const auto sep = static_cast<std::size_t>(std::ceil(3 * c.clearance / ds));
  std::vector<Eigen::Vector2d> p(static_cast<std::size_t>(n) + 1);
  for (int attempt = 0; attempt < c.max_attempts; ++attempt) {
    double a[4], w[4], ph[4];
    for (int j = 0; j < 4; ++j) {
      a[j] = uni(-1.5, 1.5) / (j + 1);
      w[j] = 2 * std::numbers::pi * (j + 1) * uni(0.5, 1.5) / c.length;
      ph[j] = uni(0, 2 * std::numbers::pi);
    }
    p[0] = Eigen::Vector2d(uni(lo.x(), hi.x()), uni(lo.y(), hi.y()));
    double heading = uni(0, 2 * std::numbers::pi);
    bool ok = true;
    for (int i = 1; i <= n && ok; ++i) {
      const double s = (i - 0.5) * ds;
      double f = 0;
      for (int j = 0; j < 4; ++j) f += a[j] * std::sin(w[j] * s + ph[j]);
      heading += kmax * std::tanh(f) * ds;
      const auto ui = static_cast<std::size_t>(i);
      p[ui] = p[ui - 1] + ds * Eigen::Vector2d(std::cos(heading), std::sin(heading));
      ok = (p[ui].array() >= lo.array()).all() && (p[ui].array() <= hi.array()).all();
      for (std::size_t k = 0; ok && k + sep <= ui; ++k) ok = (p[k] - p[ui]).norm() >= c.clearance;
    }
    if (!ok) continue;
    std::vector<Eigen::Vector3d> out;
    out.reserve(p.size());
    for (const auto& q : p) out.emplace_back(q.x(), q.y(), c.radius + c.drop_height);
    return out;
  }
  detail::raise<invalid_input>("random_rope: no curve of length " + std::to_string(c.length) +
                               " m fits the work area in " + std::to_string(c.max_attempts) +
                               " attempts (seed " + std::to_string(seed) + ")");
}

}  // namespace kpo
