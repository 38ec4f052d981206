// The camera of the executor's tests: the bundled demonstrations' frames shown shrunk into the
// workcell's work area (the shared set-up is kpo/testing/closed_loop_setup.hpp). The bundled
// drawings are thesis-scale (a 3.3 m rope on 1.6 m × 1.2 m); the plan's object-level
// parameters are relative, so the robot executes it on its 0.8 m rope.
#pragma once

#include <Eigen/Core>

#include "kpo/sim/demonstration.hpp"
#include "kpo/sim/knot_demonstrations.hpp"
#include "kpo/vision/camera.hpp"

namespace kpo::test_exec {

// The bundled demonstrations' camera with its pixels mapped onto the work area at a quarter of
// the scale: 0.25 mm per pixel, the 1.6 m × 1.2 m table shown as 0.4 m × 0.3 m centred on
// (0.6, 0). A frame rendered with the bundled camera, read with this one, shows the
// demonstration's rope shrunk to 0.83 m in the work area (its heights unchanged).
inline camera workcell_view_camera() {
  const double k = 0.25;
  return camera(0.001 * k, Eigen::Vector2d(0.6 - 0.8 * k, 0.6 * k), 0.0001);
}

}  // namespace kpo::test_exec
