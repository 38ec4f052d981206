// The demonstration the closed-loop tests execute: the bundled overhand (docs/planning.md), and
// a scripted camera that shows its states shrunk into the workcell's work area. The bundled
// drawings are thesis-scale (a 3.3 m rope on 1.6 m × 1.2 m); the plan's object-level
// parameters are relative, so the robot executes it on its 0.8 m rope.
#pragma once

#include <Eigen/Core>
#include <optional>
#include <vector>

#include "kpo/planning/plan_from_frames.hpp"
#include "kpo/sim/demonstration.hpp"
#include "kpo/sim/knot_demonstrations.hpp"
#include "kpo/vision/camera.hpp"

namespace kpo::test_exec {

// The plan of a demonstration, from its states' exact K-data (nullopt if a step is unexplained).
inline std::optional<plan> plan_of(const demonstration& d) {
  std::vector<kdata> ks;
  for (const demonstration_state& s : d.states) ks.push_back(s.k);
  planning_result r = plan_from_kdata(ks);
  if (!r.ok()) return std::nullopt;
  return r.plan;
}

// The bundled demonstrations' camera with its pixels mapped onto the work area at a quarter of
// the scale: 0.25 mm per pixel, the 1.6 m × 1.2 m table shown as 0.4 m × 0.3 m centred on
// (0.6, 0). A frame rendered with the bundled camera, read with this one, shows the
// demonstration's rope shrunk to 0.83 m in the work area (its heights unchanged).
inline camera workcell_view_camera() {
  const double k = 0.25;
  return camera(0.001 * k, Eigen::Vector2d(0.6 - 0.8 * k, 0.6 * k), 0.0001);
}

}  // namespace kpo::test_exec
