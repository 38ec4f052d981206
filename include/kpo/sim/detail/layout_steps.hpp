/// @file
/// Geometric constructions of demonstration steps on a rope layout (internal), one header per
/// primitive: a Cross move re-routes the terminal part (step_cross.hpp), an R1 inserts a curl
/// (step_curl.hpp), an R2 pushes a tongue over a neighbouring strand (step_tongue.hpp), an idle
/// step moves the terminal part without crossing anything (step_idle.hpp); random starting
/// layouts (random_layout.hpp).
#pragma once

#include "kpo/sim/detail/random_layout.hpp"
#include "kpo/sim/detail/step_common.hpp"
#include "kpo/sim/detail/step_cross.hpp"
#include "kpo/sim/detail/step_curl.hpp"
#include "kpo/sim/detail/step_idle.hpp"
#include "kpo/sim/detail/step_tongue.hpp"
