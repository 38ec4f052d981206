/// @file
/// Umbrella header of the planning layer: demonstrations to plans with object-level parameters
/// (docs/planning.md#object-level-parameters, thesis §2, §3, §4.2).
#pragma once

#include "kpo/planning/object_parameters.hpp"
#include "kpo/planning/plan.hpp"
#include "kpo/planning/plan_from_frames.hpp"
