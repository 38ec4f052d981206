/// @file
/// Umbrella header: includes every layer of kpo that a program planning and executing a knot
/// needs — all but `sim/` (the simulator: include `kpo/sim.hpp`), `io/` and `testing/`
/// (docs/architecture.md, docs/compile-cost.md).
#pragma once

#include "kpo/topology.hpp"
#include "kpo/planning.hpp"
#include "kpo/geometry.hpp"
#include "kpo/vision.hpp"
#include "kpo/robot.hpp"
#include "kpo/manipulation.hpp"
#include "kpo/execution.hpp"
