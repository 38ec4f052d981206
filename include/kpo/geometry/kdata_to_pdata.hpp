/// @file
/// K-data → P-data (docs/vision-data.md#kdata-to-pdata, thesis §4.1.1 "K-data and P-data"): pairing
/// of the two points of each crossing, vertical positions from the point kinds, signs from the
/// direction chains.
#pragma once

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "kpo/core/error.hpp"
#include "kpo/geometry/intersect.hpp"
#include "kpo/geometry/kdata.hpp"
#include "kpo/geometry/kdata_ops.hpp"
#include "kpo/topology/pdata.hpp"

namespace kpo {

/// The sign of a crossing (docs/topology.md#crossing-sign): sign((l_upper × l_lower) · e_z) for the
/// directions of the upper and lower strands along the tracing direction, e_z towards the viewer.
/// Returns +1, −1, or 0 when the strands are parallel (|sin| ≤ 1e-9). Complexity: O(1).
template <class = void>
[[nodiscard]] inline int crossing_sign(const Eigen::Vector2d& upper,
                                       const Eigen::Vector2d& lower) noexcept {
  const double z = cross2(upper, lower);
  const double scale = upper.norm() * lower.norm();
  if (!(std::abs(z) > 1e-9 * scale)) return 0;
  return z > 0 ? 1 : -1;
}

namespace detail {
// The P-data of a K-data that satisfies `validate_kdata` (see `kdata_to_pdata`).
template <class = void>
[[nodiscard]] inline pdata kdata_to_pdata_of_valid(const kdata& k) {
  const int n = passage_count(k);
  std::vector<int> sigma(static_cast<std::size_t>(n)), attr(static_cast<std::size_t>(n));
  for (int p = 1; p <= n; ++p) {
    const kpoint& pt = k.points[static_cast<std::size_t>(p)];
    const int q = pt.partner;
    const bool upper = pt.kind == point_kind::upper;
    const int u = upper ? p : q, l = upper ? q : p;
    const int s = crossing_sign(passage_direction(k, u), passage_direction(k, l));
    if (s == 0)
      detail::raise<invalid_input>("K-data points " + std::to_string(std::min(p, q)) + " and " +
                                   std::to_string(std::max(p, q)) +
                                   ": the strands are parallel at the crossing (no sign)");
    sigma[static_cast<std::size_t>(p - 1)] = q;
    attr[static_cast<std::size_t>(p - 1)] = attr_code(upper ? level::upper : level::lower, s);
  }
  return pdata::from_columns(sigma, attr);
}
}  // namespace detail

/// The P-data of a K-data (docs/vision-data.md#kdata-to-pdata): passage p (1 ≤ p ≤ n) of the P-data
/// is K-data point p; σ(p) is its `partner` (which `validate_kdata` checks against the table
/// positions: both passages of a crossing lie at the same point), the vertical position is its
/// kind, and the crossing's sign is `crossing_sign` of the rope directions at the upper and lower
/// passage (`passage_direction`: mean of the direction chains on both sides of the point).
/// @throws invalid_kdata from `validate_kdata`, or invalid_input naming the two points of a
/// crossing whose strands are parallel there (no sign). Complexity: O(size).
template <class = void>
[[nodiscard]] inline pdata kdata_to_pdata(const kdata& k, const kdata_tolerance& tol = {}) {
  validate_kdata(k, tol);
  return detail::kdata_to_pdata_of_valid(k);
}

/// `kdata_to_pdata` of K-data already validated (no second check).
/// @throws invalid_input naming the two points of a crossing whose strands are parallel there.
template <class = void>
[[nodiscard]] inline pdata kdata_to_pdata(const valid_kdata& k) {
  return detail::kdata_to_pdata_of_valid(k.get());
}

}  // namespace kpo
