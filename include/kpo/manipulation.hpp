/// @file
/// Umbrella header of the manipulation layer (docs/manipulation.md): the workcell, robot-level
/// parameters with their height sources and rules, robot commands, hand poses and both arms'
/// joint trajectories, clearance, and a plan step end to end.
#pragma once

#include "kpo/manipulation/commands.hpp"
#include "kpo/manipulation/motion.hpp"
#include "kpo/manipulation/parameters.hpp"
#include "kpo/manipulation/step.hpp"
#include "kpo/manipulation/workcell.hpp"
#include "kpo/manipulation/workcell_svg.hpp"
