/// @file
/// Polyline helpers of the MuJoCo world (internal): resampling at equal arc length, the
/// smallest gap between non-neighbouring links (`segment_distance` of manipulation/motion.hpp).
/// No MuJoCo needed.
#pragma once

#include <Eigen/Core>
#include <algorithm>
#include <cstddef>
#include <limits>
#include <span>
#include <vector>

#include "kpo/manipulation/motion.hpp"

namespace kpo {

namespace detail::mj {

// `n + 1` points at equal arc-length steps along the polyline `p`.
inline std::vector<Eigen::Vector3d> resample(std::span<const Eigen::Vector3d> p, int n) {
  std::vector<double> s(p.size(), 0.0);
  for (std::size_t i = 1; i < p.size(); ++i) s[i] = s[i - 1] + (p[i] - p[i - 1]).norm();
  std::vector<Eigen::Vector3d> out;
  std::size_t j = 0;
  for (int i = 0; i <= n; ++i) {
    const double si = s.back() * i / n;
    while (j + 2 < p.size() && s[j + 1] < si) ++j;
    const double seg = s[j + 1] - s[j];
    const double t = seg > 0 ? std::clamp((si - s[j]) / seg, 0.0, 1.0) : 0.0;
    out.push_back(p[j] + t * (p[j + 1] - p[j]));
  }
  return out;
}

// Smallest 3-D distance between non-neighbouring chords (|i − j| ≥ 2) of `p`.
inline double min_link_gap(std::span<const Eigen::Vector3d> p) {
  double g = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i + 1 < p.size(); ++i)
    for (std::size_t j = i + 2; j + 1 < p.size(); ++j)
      g = std::min(g, segment_distance(p[i], p[i + 1], p[j], p[j + 1]));
  return g;
}

}  // namespace detail::mj

}  // namespace kpo
