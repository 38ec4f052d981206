/// @file
/// Comparing a plan with the ground truth of the demonstration it was made from: the check
/// behind the planning tests and the acceptance count (examples/31_planning_acceptance.cpp).
#pragma once

#include <algorithm>
#include <cmath>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include "kpo/planning/plan.hpp"
#include "kpo/sim/demonstration.hpp"

namespace kpo {

/// How close planned Cross move parameters must be to a demonstration's ground truth; the
/// defaults are the acceptance criteria of planning from rendered frames (docs/planning.md).
struct parameter_tolerance {
  double position = 0.05;  ///< arc-length fraction
  double argument = 10.0;  ///< degrees
  double length = 0.03;    ///< fraction of the rope
};

/// The difference of two Cross move arguments in degrees, in [0, 180] (angles wrap at 360°).
[[nodiscard]] inline double argument_error(double a, double b) noexcept {
  const double d = std::fmod(std::abs(a - b), 360.0);
  return std::min(d, 360.0 - d);
}

/// Why a plan is not exactly a demonstration's, or nothing if it is: the same topological
/// states (idle steps of the demonstration skipped), per step the same moves (`identify`'s
/// whole answer), and for every Cross step the same terminal, segment and direction with
/// position, argument and length within `tol`. For tests and acceptance counts of a vision
/// pipeline. Complexity: O(states · n).
[[nodiscard]] inline std::optional<std::string> plan_mismatch(const plan& p, const demonstration& d,
                                                              const parameter_tolerance& tol = {}) {
  if (d.states.empty())
    return p.states.empty() ? std::nullopt : std::optional<std::string>("no demonstration");
  std::vector<const demonstration_step*> truth;
  std::vector<const pdata*> states{&d.states.front().p};
  for (std::size_t i = 0; i < d.steps.size(); ++i)
    if (d.steps[i].kind != demo_step_kind::idle) {
      truth.push_back(&d.steps[i]);
      states.push_back(&d.states[i + 1].p);
    }
  std::ostringstream why;
  if (p.steps.size() != truth.size()) {
    why << p.steps.size() << " steps planned, " << truth.size() << " demonstrated";
    return why.str();
  }
  for (std::size_t i = 0; i < p.states.size(); ++i)
    if (p.states[i].p != *states[i]) {
      why << "state " << i << " differs";
      return why.str();
    }
  for (std::size_t i = 0; i < truth.size(); ++i) {
    const auto& got = p.steps[i];
    const auto& want = *truth[i];
    if (got.moves != want.moves) {
      why << "step " << i + 1 << ": moves differ";
      return why.str();
    }
    if (!want.cross) continue;
    if (!got.cross) {
      why << "step " << i + 1 << ": no Cross parameters";
      return why.str();
    }
    const cross_parameters& a = *want.cross;
    const cross_parameters& b = *got.cross;
    const double da = argument_error(a.argument, b.argument);
    if (a.terminal != b.terminal || a.segment != b.segment || a.direction != b.direction ||
        std::abs(a.position - b.position) > tol.position || da > tol.argument ||
        std::abs(a.length - b.length) > tol.length) {
      why << "step " << i + 1 << ": truth {" << to_string(a) << "} planned {" << to_string(b)
          << "}";
      return why.str();
    }
  }
  return std::nullopt;
}

}  // namespace kpo
