/// @file
/// A random initial rope in a given state for the MuJoCo world (docs/simulation.md, "Random
/// ropes"): a layout whose projection has the requested P-data, from the library's demonstration
/// generators, scaled to the world's rope, posed at random inside the work area, with every
/// crossing's upper strand lifted by a rope diameter. Needs no MuJoCo.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "kpo/core/error.hpp"
#include "kpo/core/random.hpp"
#include "kpo/geometry/centreline.hpp"
#include "kpo/geometry/kdata_to_pdata.hpp"
#include "kpo/sim/demonstration.hpp"
#include "kpo/sim/knot_demonstrations.hpp"
#include "kpo/sim/mujoco/config.hpp"
#include "kpo/sim/mujoco/polyline.hpp"
#include "kpo/sim/mujoco/random_rope.hpp"
#include "kpo/sim/rope_centreline.hpp"
#include "kpo/topology/pdata.hpp"

namespace kpo {

/// Demonstration options laying ropes out at the world's scale: the world's rope (length,
/// radius) on a table that is the work area (a 1 mm per pixel camera over it).
[[nodiscard]] inline demonstration_options world_demonstration_options(
    const mujoco_world_config& c) {
  validate(c);
  demonstration_options o;
  const double s = 0.001;
  o.cam = camera(s, Eigen::Vector2d(c.area.x_min, c.area.y_max), 0.0001);
  o.width = static_cast<int>(std::floor((c.area.x_max - c.area.x_min) / s)) + 1;
  o.height = static_cast<int>(std::floor((c.area.y_max - c.area.y_min) / s)) + 1;
  o.rope_length = c.rope.length;
  o.rope_radius = c.rope.radius();
  return o;
}

/// Places the rope layout `layout` (a 3-D centreline from its start terminal whose heights
/// tell each crossing's upper strand, e.g. a demonstration state's) in the world: scaled about
/// its first point so that its projection has the rope's length, resampled into the rope's
/// links, turned by a random angle and moved to a random place such that the rope stays inside
/// the work area (placements leaving it are drawn again). The links lie at height
/// `radius + drop_height`; around each crossing the upper strand is lifted by a rope diameter
/// (a plateau over the lower strand, at least half a link long, then a cosine ramp of two
/// diameters), whatever the layout's own lift was. Returns the `links + 1` link ends.
/// @throws invalid_input if the layout has fewer than 2 points or a non-finite one, a crossing
/// whose two passages are at the same height, fits the work area in no pose (200 draws), or
/// its links would read another P-data than the layout or bring two non-neighbouring links
/// closer than 1.6 radii (the layout is too tight for this rope).
[[nodiscard]] inline std::vector<Eigen::Vector3d> place_rope_layout(
    const mujoco_world_config& c, std::span<const Eigen::Vector3d> layout, random_seed seed) {
  validate(c);
  const auto fail = [](const std::string& why) {
    detail::raise<invalid_input>("place_rope_layout: " + why);
  };
  if (layout.size() < 2) fail("the layout needs at least 2 points");
  std::vector<double> arc(layout.size(), 0.0);
  for (std::size_t i = 0; i < layout.size(); ++i) {
    if (!layout[i].allFinite()) fail("point " + std::to_string(i) + " is not finite");
    if (i > 0) arc[i] = arc[i - 1] + (layout[i] - layout[i - 1]).head<2>().norm();
  }
  if (!(arc.back() > 0)) fail("the layout has no length");
  const double r = c.rope.radius(), k = c.rope.length / arc.back();
  const int n = c.rope.links;
  // The lifts, on the scaled arc length: one per crossing, at its upper passage.
  struct lift {
    double at, plateau;
  };
  std::vector<lift> lifts;
  for (const centreline_crossing& x : find_self_crossings(layout)) {
    if (x.first_z == x.second_z)
      fail("the passages of the crossing at (" + std::to_string(x.point.x()) + ", " +
           std::to_string(x.point.y()) + ") are at the same height");
    const bool first = x.first_z > x.second_z;
    const std::size_t ci = first ? x.first_chord : x.second_chord;
    const double t = first ? x.first_t : x.second_t;
    const auto dir = [&](std::size_t j) {
      return Eigen::Vector2d((layout[j + 1] - layout[j]).head<2>()).normalized();
    };
    const Eigen::Vector2d u = dir(x.first_chord), v = dir(x.second_chord);
    const double sin_angle = std::max(0.2, std::abs(u.x() * v.y() - u.y() * v.x()));
    lifts.push_back({k * (arc[ci] + t * (arc[ci + 1] - arc[ci])),
                     std::max(1.5 * r / sin_angle, 0.5 * c.rope.link_length())});
  }
  std::vector<Eigen::Vector3d> flat;
  for (const auto& p : layout)
    flat.emplace_back(k * (p.x() - layout[0].x()), k * (p.y() - layout[0].y()), 0.0);
  std::vector<Eigen::Vector3d> links = detail::mj::resample(flat, n);
  for (int i = 0; i <= n; ++i) {
    const double s = c.rope.length * i / n;
    double h = 0;
    for (const lift& l : lifts) h = std::max(h, detail::lift_profile(s - l.at, l.plateau, 4 * r));
    links[static_cast<std::size_t>(i)].z() = r + c.rope.drop_height + 2 * r * h;
  }
  // Equal steps in 3-D, as `mujoco_world::place_rope` takes them: the checks below see its links.
  links = detail::mj::resample(links, n);
  const pdata want = kdata_to_pdata(kdata_from_centreline(layout));
  if (kdata_to_pdata(kdata_from_centreline(links)) != want)
    fail("the rope's " + std::to_string(n) +
         " links cannot follow the layout (they read another P-data): the layout is too tight "
         "for this rope");
  const double gap = detail::mj::min_link_gap(links) / r;
  if (gap < 1.6)
    fail("two non-neighbouring links come " + std::to_string(gap) +
         " radii close (at least 1.6 needed): the layout is too tight for this rope");
  const Eigen::Vector2d lo(c.area.x_min + r, c.area.y_min + r),
      hi(c.area.x_max - r, c.area.y_max - r);
  random_engine rng(seed);
  for (int draw = 0; draw < 200; ++draw) {
    const Eigen::Rotation2Dd turn(rng.uniform(0, 2 * std::numbers::pi));
    Eigen::Vector2d bmin = Eigen::Vector2d::Constant(std::numeric_limits<double>::infinity());
    Eigen::Vector2d bmax = -bmin;
    for (const auto& q : links) {
      const Eigen::Vector2d t = turn * q.head<2>();
      bmin = bmin.cwiseMin(t);
      bmax = bmax.cwiseMax(t);
    }
    const Eigen::Vector2d from = lo - bmin, to = hi - bmax;
    if (!(from.array() <= to.array()).all()) continue;
    const Eigen::Vector2d at(rng.uniform(from.x(), to.x()), rng.uniform(from.y(), to.y()));
    std::vector<Eigen::Vector3d> out;
    out.reserve(links.size());
    for (const auto& q : links) {
      const Eigen::Vector2d t = turn * q.head<2>() + at;
      out.emplace_back(t.x(), t.y(), q.z());
    }
    return out;
  }
  detail::raise<invalid_input>("place_rope_layout: the layout scaled to " +
                               std::to_string(c.rope.length) +
                               " m fits the work area in no pose of 200 drawn");
}

/// A random rope of the world in the state `state`: a polyline of the rope's length inside the
/// work area whose projection, traced from its start terminal, has exactly the P-data `state`
/// (as `kdata_to_pdata(kdata_from_centreline(...))` reads it), with each crossing's upper strand
/// lifted by about a rope diameter so that the settled rope keeps the over/under. Where its
/// layout comes from:
/// - no crossings: `random_rope` (a smooth random curve in the work area);
/// - a state of one of `sources` with that P-data: its centreline, by `place_rope_layout`;
/// - a state of a bundled demonstration (overhand, figure-eight, tucked overhand): its layout
///   by `place_rope_layout` (scaled from the bundled 3.46 m rope to the world's; a knot needs
///   links of at most about 1.5 diameters, e.g. the default 64 links on the 0.8 m rope: with
///   32 links (25 mm) its crossings come too close for the links to follow and it throws).
/// Pass e.g. a `random_demonstration` made with `world_demonstration_options(c)` as a source to
/// reach its states. Reproducible in `seed`.
/// @throws invalid_input for a state none of these lays out in the world ("no layout of …").
[[nodiscard]] inline std::vector<Eigen::Vector3d> random_rope_in_state(
    const mujoco_world_config& c, const pdata& state, random_seed seed,
    std::span<const demonstration> sources = {}) {
  validate(c);
  random_engine rng(seed);
  if (state.empty()) {
    random_rope_config rc;
    rc.length = c.rope.length;
    rc.radius = c.rope.radius();
    rc.area_min = Eigen::Vector2d(c.area.x_min, c.area.y_min);
    rc.area_max = Eigen::Vector2d(c.area.x_max, c.area.y_max);
    rc.drop_height = c.rope.drop_height;
    return random_rope(rc, rng.bits());
  }
  std::string last;
  const auto place =
      [&](const std::vector<Eigen::Vector3d>& l) -> std::optional<std::vector<Eigen::Vector3d>> {
    try {
      return place_rope_layout(c, l, rng.bits());
    } catch (const invalid_input& e) {
      last = e.what();
      return std::nullopt;
    }
  };
  for (const demonstration& d : sources)
    for (const demonstration_state& s : d.states)
      if (s.p == state)
        if (auto p = place(s.centreline)) return *p;
  for (const bundled_demonstration& b : bundled_demonstrations())
    for (const demonstration_state& s : b.demo.states)
      if (s.p == state)
        if (auto p = place(s.centreline)) return *p;
  detail::raise<invalid_input>("random_rope_in_state: no layout of the state " + state.to_string() +
                               " in this world" + (last.empty() ? "" : " (" + last + ")"));
}

}  // namespace kpo
