/// @file
/// Random starting layouts of demonstrations (internal): smooth ropes without crossings, from
/// the library's one rope walk (`try_crossing_free_rope`, kpo/sim/rope_generator.hpp).
#pragma once

#include <Eigen/Core>
#include <optional>
#include <vector>

#include "kpo/core/random.hpp"
#include "kpo/sim/detail/rope_layout.hpp"
#include "kpo/sim/rope_generator.hpp"

namespace kpo::detail::demo {

/// A random smooth rope of `length` with no crossings: the rope walk's `arc_shape` (two to four
/// arcs whose turns add up to 60°–250° — a J, U, C or S — or one time in four a hairpin, two
/// legs 4–6 clearances apart), from a random heading, centred on the table with a random
/// offset, spanning at most 85% of the table inside its margin, and kept if it passes
/// `check_layout`.
template <class = void>
[[nodiscard]] inline std::optional<rope_layout> random_rope(double length, const layout_limits& lim,
                                                            random_engine& rng, int tries) {
  arc_shape shape;
  shape.hairpin_radius_min = 2.0 * lim.clearance;
  shape.hairpin_radius_max = 3.0 * lim.clearance;
  const Eigen::Vector2d m = Eigen::Vector2d::Constant(lim.margin);
  const rope_generator_config cfg =
      crossing_free_config(lim.radius, lim.clearance, lim.min_bend_radius, 1);
  for (int attempt = 0; attempt < tries; ++attempt) {
    const auto pts = try_crossing_free_rope(cfg, lim.table_min + m, lim.table_max - m, length,
                                            shape, rng, lim.spacing);
    if (!pts) continue;
    rope_layout l{path_through(*pts), {}};
    if (check_layout(l, lim)) continue;
    return l;
  }
  return std::nullopt;
}

}  // namespace kpo::detail::demo
