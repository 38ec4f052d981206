/// @file
/// Umbrella header: includes every layer of kpo.
#pragma once

#include "kpo/topology.hpp"
#include "kpo/planning.hpp"
#include "kpo/geometry.hpp"
#include "kpo/vision.hpp"
#include "kpo/robot.hpp"
#include "kpo/manipulation.hpp"
#include "kpo/execution.hpp"
#include "kpo/sim.hpp"
