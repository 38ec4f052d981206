/// @file
/// Umbrella header of the execution layer (docs/execution.md): the closed loop that executes a
/// plan on a robot through a camera — the run record, the executor and its visitor, and the
/// replanning search.
#pragma once

#include "kpo/execution/run_record.hpp"
#include "kpo/execution/replan.hpp"
#include "kpo/execution/executor.hpp"
