/// @file
/// Umbrella header of the I/O adapters: PNG (libpng, link `kpo::png`), JSON of K-data, P-data,
/// cameras and plans (nlohmann_json, link `kpo::json`), and SVG pictures of K-data and plans
/// (no dependency). Not included by `kpo/kpo.hpp`, which needs only Eigen.
#pragma once

#include "kpo/io/json.hpp"
#include "kpo/io/plan_json.hpp"
#include "kpo/io/plan_svg.hpp"
#include "kpo/io/png.hpp"
#include "kpo/io/svg.hpp"
