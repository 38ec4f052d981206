/// @file
/// A knot-tying plan (thesis §2, §3.3, §4.2; docs/planning.md): the states of a demonstration, the
/// movement primitive(s) of every step with the Cross moves' object-level parameters, and the
/// knot of the final state's over-closure.
#pragma once

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <variant>
#include <vector>

#include "kpo/core/error.hpp"
#include "kpo/geometry/kdata.hpp"
#include "kpo/planning/object_parameters.hpp"
#include "kpo/topology/closure.hpp"
#include "kpo/topology/identify.hpp"
#include "kpo/topology/invariants.hpp"
#include "kpo/topology/knot_table.hpp"
#include "kpo/topology/laurent.hpp"
#include "kpo/topology/moves.hpp"
#include "kpo/topology/pdata.hpp"
#include "kpo/topology/simplify.hpp"

namespace kpo {

/// One state of a plan: the geometric (K-data) and topological (P-data) state of the rope in
/// one frame of the demonstration, and that frame's index in the demonstration (the last frame
/// of a run of frames with this topology).
struct plan_state {
  kdata k;
  pdata p;
  int frame = 0;
  friend bool operator==(const plan_state&, const plan_state&) = default;
};

/// One step of a plan, from `states[i]` to `states[i+1]`.
///
/// `moves` holds every movement primitive that explains the transition, in `identify`'s
/// canonical order (docs/topology.md#identification-contract: `Cs s=1` and `R1 s=1` describe the
/// same step, and on a rope with no crossing so does `Ce s=1`). `cross` holds the object-level
/// parameters when the step is a (forward) Cross move; its `terminal` and `segment` name which of
/// the listed Cross moves the robot executes (`cross_move()`).
struct plan_step {
  std::vector<identified_move> moves;
  std::optional<cross_parameters> cross;
  friend bool operator==(const plan_step&, const plan_step&) = default;

  /// The Cross move `cross` describes, if any: the listed forward, direct `Cs`/`Ce` move of
  /// `cross->terminal` across `cross->segment`.
  [[nodiscard]] std::optional<move> cross_move() const {
    if (!cross) return std::nullopt;
    for (const identified_move& x : moves) {
      if (x.inverse || x.reversed) continue;
      if (const auto* cs = std::get_if<cs_move>(&x.m);
          cs && cross->terminal == rope_terminal::start && cs->s == cross->segment)
        return x.m;
      if (const auto* ce = std::get_if<ce_move>(&x.m);
          ce && cross->terminal == rope_terminal::end && ce->s == cross->segment)
        return x.m;
    }
    return std::nullopt;
  }
};

/// The knot a person gets by lifting the rope's ends and joining them (the over-closure,
/// docs/invariants.md#closures): its Jones polynomial V(t), Conway-normalised Alexander polynomial
/// Δ(t) and determinant |Δ(−1)|, and — when the shipped table determines it — its name with its
/// chirality relative to KnotInfo's diagram (`mirror`: false = the table's knot, true = its mirror
/// image, nullopt = these invariants cannot tell, as for the amphichiral 4_1).
struct knot_summary {
  laurent jones;
  laurent alexander;
  std::int64_t determinant = 1;
  std::optional<std::string> name;
  std::optional<bool> mirror;
  friend bool operator==(const knot_summary&, const knot_summary&) = default;
};

/// The over-closure knot of a rope's state, or nothing if the state is not realisable (no
/// rope on a table has it, so it has no over-closure). The name is the table's when the
/// invariants determine it (`knot_invariants::knot`); when they leave several candidates, a
/// candidate whose crossing number exceeds the crossings of the over-closure with its curls
/// removed cannot be the knot (a knot's crossing number is at most the crossings of any of its
/// diagrams), and the name is given if exactly one candidate remains — so a rope tied as the
/// five-crossing cinquefoil is named 5_1, not left between 5_1 and 10_132
/// (docs/planning.md#bundled-demonstrations). Complexity: that of `invariants_of`.
template <class = void>
[[nodiscard]] inline std::optional<knot_summary> over_closure_knot(const pdata& rope) {
  if (!is_realisable(rope)) return std::nullopt;
  const closed_diagram closure = over_closure(rope);
  const knot_invariants inv = invariants_of(closure);
  knot_summary k;
  k.jones = inv.jones;
  k.alexander = inv.alexander;
  k.determinant = inv.determinant;
  std::optional<knot_match> m = inv.knot();
  if (!m && inv.candidates.size() > 1) {
    const int bound = remove_curls(closure).crossings();
    std::vector<knot_match> small;
    for (const knot_match& c : inv.candidates)
      if (const auto e = find_knot(c.name); e && e->crossing_number() <= bound) small.push_back(c);
    if (small.size() == 1) m = small.front();
  }
  if (m) {
    k.name = std::string(m->name);
    k.mirror = m->mirror;
  }
  return k;
}

/// A knot-tying plan: `states.size() == steps.size() + 1` (or both empty), step i leading from
/// `states[i]` to `states[i+1]`, and the over-closure knot of the last state.
struct plan {
  std::vector<plan_state> states;
  std::vector<plan_step> steps;
  std::optional<knot_summary> knot;
  friend bool operator==(const plan&, const plan&) = default;
};

/// A step of the demonstration that no single movement primitive explains (two moves in one
/// step, or a vision error that changed the topology): both states, with the frames they came
/// from. `step` is the index in `plan.states` of the state before.
struct unexplained_step {
  std::size_t step = 0;
  int frame_before = 0;
  int frame_after = 0;
  pdata before;
  pdata after;
  kdata k_before;
  kdata k_after;
};

/// The result of planning: the plan — complete, or up to the state before the first
/// unexplained step — and that step, if there is one (never silently dropped).
struct planning_result {
  kpo::plan plan;
  std::optional<unexplained_step> unexplained;
  /// True if every step was explained.
  [[nodiscard]] bool ok() const noexcept { return !unexplained.has_value(); }
};

/// True if `x` explains the transition `before → after` as `identify` means it
/// (docs/topology.md#identification-contract): apply(before, m) == after, or apply(after, m) ==
/// before for an inverse move, with `after` traced from its other end for a reversed one.
/// Complexity: O(n).
template <class = void>
[[nodiscard]] inline bool explains(const identified_move& x, const pdata& before,
                                   const pdata& after) {
  const pdata a = x.reversed ? after.reversed() : after;
  const pdata& from = x.inverse ? a : before;
  const pdata& to = x.inverse ? before : a;
  if (!applicable(from, x.m)) return false;
  return kpo::apply(from, x.m) == to;
}

/// Checks a plan's consistency: sizes, every listed move explains its step, each step lists at
/// least one move, `cross` names one of the listed Cross moves with the same vertical position
/// (`direction`), parameters in range (position and length in [0, 1], argument in (−180, 180]),
/// and each state's K-data has as many passages as its P-data.
/// @throws invalid_input naming the step or state. Complexity: O(total size).
template <class = void>
inline void validate_plan(const plan& pl) {
  if (pl.states.empty() && pl.steps.empty()) return;
  if (pl.steps.size() + 1 != pl.states.size())
    detail::raise<invalid_input>("plan: " + std::to_string(pl.states.size()) + " states and " +
                                 std::to_string(pl.steps.size()) +
                                 " steps (expected one step fewer than states)");
  for (std::size_t i = 0; i < pl.states.size(); ++i) {
    const plan_state& s = pl.states[i];
    if (!s.k.points.empty() && static_cast<int>(s.k.points.size()) != s.p.size() + 2)
      detail::raise<invalid_input>("plan state " + std::to_string(i) + ": K-data has " +
                                   std::to_string(s.k.points.size()) + " points but P-data has " +
                                   std::to_string(s.p.size()) + " passages (expected n+2 points)");
  }
  for (std::size_t i = 0; i < pl.steps.size(); ++i) {
    const plan_step& st = pl.steps[i];
    const std::string w = "plan step " + std::to_string(i + 1);
    if (st.moves.empty()) detail::raise<invalid_input>(w + ": no move");
    for (const identified_move& x : st.moves)
      if (!explains(x, pl.states[i].p, pl.states[i + 1].p))
        detail::raise<invalid_input>(w + ": '" + to_string(x) + "' does not lead from state " +
                                     std::to_string(i) + " to state " + std::to_string(i + 1));
    if (!st.cross) continue;
    const cross_parameters& c = *st.cross;
    const auto m = st.cross_move();
    if (!m)
      detail::raise<invalid_input>(w + ": cross parameters name the " + to_string(c.terminal) +
                                   " terminal and segment " + std::to_string(c.segment) +
                                   ", but no listed Cross move matches");
    const level v = std::holds_alternative<cs_move>(*m) ? std::get<cs_move>(*m).terminal
                                                        : std::get<ce_move>(*m).terminal;
    if (v != c.direction)
      detail::raise<invalid_input>(w + ": cross direction " + over_under(c.direction) +
                                   " disagrees with '" + to_string(*m) + "'");
    if (!(c.position >= 0 && c.position <= 1))
      detail::raise<invalid_input>(w + ": cross position " + std::to_string(c.position) +
                                   " is not in [0, 1]");
    if (!(c.length >= 0 && c.length <= 1))
      detail::raise<invalid_input>(w + ": cross length " + std::to_string(c.length) +
                                   " is not in [0, 1]");
    if (!(c.argument > -180 && c.argument <= 180))
      detail::raise<invalid_input>(w + ": cross argument " + std::to_string(c.argument) +
                                   " is not in (-180, 180]");
  }
}

}  // namespace kpo
