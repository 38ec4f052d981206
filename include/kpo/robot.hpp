/// @file
/// Umbrella header of the robot layer: the kinematics policy (concepts), DH serial chains, the
/// PA10-7C model with closed-form S-R-S inverse kinematics, numeric IK, and joint paths.
#pragma once

#include "kpo/robot/backend.hpp"
#include "kpo/robot/concepts.hpp"
#include "kpo/robot/ik_result.hpp"
#include "kpo/robot/joint_path.hpp"
#include "kpo/robot/numeric_ik.hpp"
#include "kpo/robot/pa10.hpp"
#include "kpo/robot/recording_backend.hpp"
#include "kpo/robot/serial_chain.hpp"
#include "kpo/robot/srs_ik.hpp"
#include "kpo/robot/trajectory.hpp"
