/// @file
/// Umbrella header of the sim layer: simulated models of the policies — random ropes with
/// exact ground truth, their renderer, and the `synthetic_source` image source.
#pragma once

#include "kpo/sim/demonstration.hpp"
#include "kpo/sim/knot_demonstrations.hpp"
#include "kpo/sim/rope_generator.hpp"
#include "kpo/sim/rope_renderer.hpp"
#include "kpo/sim/synthetic_source.hpp"
