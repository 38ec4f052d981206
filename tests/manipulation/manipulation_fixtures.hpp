// Shared inputs of the manipulation tests: random rendered ropes in the default work area and
// random Cross parameters, and the bundled demonstrations scaled to the workcell.
#pragma once

#include <Eigen/Core>
#include <cmath>
#include <cstdint>
#include <random>
#include <vector>

#include "kpo/manipulation.hpp"
#include "kpo/sim.hpp"

namespace kpo::test {

// A top camera over the default work area at 1 mm per pixel: x = 0.35 + 0.001·u, y = 0.35 − 0.001·v.
inline camera work_area_camera(double s = 0.001) {
  return camera(s, Eigen::Vector2d(0.35, 0.35), 0.0001);
}

// A rendered random rope in the work area (500 × 700 px) with `crossings` crossings.
struct rendered_state {
  generated_rope rope;
  rendered_frame frame;
  camera cam;
};

inline rendered_state random_state(std::uint64_t seed, int crossings) {
  const camera cam = work_area_camera();
  rope_generator_config cfg;
  cfg.crossings = crossings;
  rendered_state s{generate_rope(cam, 500, 700, cfg, seed), {}, cam};
  render_config rc;
  rc.width = 500;
  rc.height = 700;
  rc.height_noise = 0.0003;
  rc.holes = 6;
  s.frame = rope_renderer(cam, rc).render(s.rope.centreline, seed + 17);
  return s;
}

// Random Cross parameters valid on a rope with n passages.
/// A Cross move of the end terminal across segment 1 (the segment every rope has).
inline cross_parameters end_cross(double position, double length, double argument,
                                  level direction = level::upper) {
  cross_parameters c;
  c.terminal = rope_terminal::end;
  c.segment = 1;
  c.position = position;
  c.length = length;
  c.argument = argument;
  c.direction = direction;
  return c;
}

inline cross_parameters random_cross(std::mt19937_64& rng, int n) {
  std::uniform_real_distribution<double> u(0.0, 1.0);
  cross_parameters c;
  c.terminal = u(rng) < 0.5 ? rope_terminal::start : rope_terminal::end;
  c.segment = 1 + static_cast<int>(u(rng) * (n + 1)) % (n + 1);
  c.position = 0.1 + 0.8 * u(rng);
  c.direction = u(rng) < 0.5 ? level::upper : level::lower;
  c.argument = -179.0 + 358.0 * u(rng);
  c.length = 0.02 + 0.4 * u(rng);
  return c;
}

}  // namespace kpo::test

namespace kpo::test {

// A bundled demonstration seen at the workcell's scale: its frames rendered as the demonstration
// was, read through a camera that maps the 1.6 m × 1.2 m table onto the middle of the work area
// scaled so that the rope is 0.8 m long (rope radius and heights scaled alike: the drawings'
// loops are too tight for an 8 mm rope at that size).
struct workcell_demo {
  plan pl;                         // the demonstration's ground-truth plan
  std::vector<rendered_frame> frames;  // one per state
  camera cam;                      // the workcell-scale camera of the frames
  double scale = 1;                // workcell metres per demonstration metre
  std::vector<Eigen::Vector2d> start_tips;  // each state's start tip, workcell frame
};

inline workcell_demo workcell_scale(const demonstration& d, const demonstration_options& o,
                                    const work_area& area = {}, double rope = 0.8) {
  workcell_demo w;
  w.scale = rope / rope_length(d.states.front().k);
  const Eigen::Vector2d c0 = o.cam.to_table({0.5 * (o.width - 1), 0.5 * (o.height - 1)});
  const Eigen::Vector2d origin = area.centre() + w.scale * (o.cam.to_table({0, 0}) - c0);
  w.cam = camera(o.cam.meters_per_pixel() * w.scale, origin, o.cam.height_scale() * w.scale);
  render_config rc;
  rc.width = o.width;
  rc.height = o.height;
  rc.height_noise = 0.0003;
  const rope_renderer r(o.cam, rc);
  for (std::size_t i = 0; i < d.states.size(); ++i) {
    rope_centreline cl;
    cl.points = d.states[i].centreline;
    cl.radius = d.rope_radius;
    w.frames.push_back(r.render(cl, 100 + i));
    w.start_tips.push_back(area.centre() + w.scale * (d.states[i].k.points.front().table - c0));
    w.pl.states.push_back({d.states[i].k, d.states[i].p, static_cast<int>(i)});
  }
  for (const demonstration_step& s : d.steps) w.pl.steps.push_back({s.moves, s.cross});
  return w;
}

}  // namespace kpo::test
