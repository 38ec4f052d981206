/// @file
/// Umbrella header of the geometry layer: K-data (docs/vision-data.md#k-data), its operations,
/// K-data → P-data and K-data from a 3-D rope centreline.
#pragma once

#include "kpo/geometry/bezier.hpp"
#include "kpo/geometry/centreline.hpp"
#include "kpo/geometry/kdata.hpp"
#include "kpo/geometry/kdata_ops.hpp"
#include "kpo/geometry/kdata_to_pdata.hpp"
#include "kpo/geometry/intersect.hpp"
