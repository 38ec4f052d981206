/// @file
/// Replanning on a mismatch (docs/execution.md#replanning): a bounded search over the moves the
/// arms can execute — Cross moves of either terminal, over and under, and the inverse Cross
/// moves that undo a terminal's last crossing — from the observed state towards a state of the
/// plan (whose remaining steps then lead on) or any state whose over-closure is the
/// demonstrated knot; and the object-level parameters a searched Cross move is executed with.
#pragma once

#include <chrono>
#include <cmath>
#include <cstddef>
#include <map>
#include <optional>
#include <string>
#include <variant>
#include <vector>

#include "kpo/core/error.hpp"
#include "kpo/planning/object_parameters.hpp"
#include "kpo/planning/plan.hpp"
#include "kpo/topology/legal_moves.hpp"
#include "kpo/topology/moves.hpp"
#include "kpo/topology/pdata.hpp"

namespace kpo {

/// Bounds and preferences of `replan`.
struct replan_options {
  /// Longest move sequence searched (breadth first, so the shortest is found first).
  int max_depth = 3;
  /// States expanded at most.
  std::size_t max_states = 20000;
  /// Wall-clock bound of one search [s].
  double max_seconds = 2.0;
  /// How many replanning searches one run may start before giving up.
  int max_replans = 4;
  /// Inverse Cross moves (a terminal withdrawn from its last crossing) are searched too.
  bool inverse_moves = true;
  /// A searched Cross move crosses its segment at this arc-length fraction, at ±`argument`
  /// degrees (the sign the move's crossing sign needs), leaving a tail of `length` of the rope.
  double position = 0.5;
  double argument = 90.0;
  double length = 0.12;
};

/// One move of a replanned sequence: a forward Cross move (`cs_move` / `ce_move`) or the
/// inverse of one (`inverse`: the terminal withdrawn from its last crossing), the state it
/// should produce, and — when that state is a plan state — its index there.
struct replan_move {
  move m;
  bool inverse = false;
  pdata expected;
  std::optional<std::size_t> plan_state;
  template <class = void>
  [[nodiscard]] rope_terminal terminal() const {
    return std::holds_alternative<cs_move>(m) ? rope_terminal::start : rope_terminal::end;
  }
  /// `Cs s=2 terminal=under sign=-`, prefixed with "undo " for an inverse move.
  [[nodiscard]] std::string text() const { return (inverse ? "undo " : "") + to_string(m); }
};

/// The answer of `replan`.
struct replan_result {
  /// The moves to execute, in order (empty with `found` when the observed state already
  /// reaches the goal: it is a plan state, or its over-closure is the knot).
  std::vector<replan_move> moves;
  /// The plan state the last move reaches (the plan's remaining steps follow), or nullopt
  /// when the sequence ends at a state whose over-closure is the knot itself.
  std::optional<std::size_t> resume_at;
  bool found = false;
  std::size_t states = 0;  ///< states expanded
  double seconds = 0;      ///< time the search took
  /// One line for the log: what was searched and what was found, or why nothing was.
  std::string message;
};

/// A P-data on one line for logs: `σ=2,1 attr=3,4` (`no crossing` when empty).
template <class = void>
[[nodiscard]] inline std::string pdata_line(const pdata& p) {
  if (p.empty()) return "no crossing";
  std::string s = "sigma=";
  for (std::size_t i = 0; i < p.sigma_row().size(); ++i)
    s += (i ? "," : "") + std::to_string(p.sigma_row()[i]);
  s += " attr=";
  for (std::size_t i = 0; i < p.attr_row().size(); ++i)
    s += (i ? "," : "") + std::to_string(static_cast<int>(p.attr_row()[i]));
  return s;
}

namespace detail {

// The over-closure knot's name of a realisable state ("" when undetermined).
template <class = void>
inline std::string knot_name_of(const pdata& p) {
  const auto k = over_closure_knot(p);
  return k && k->name ? *k->name : std::string();
}

// The inverse Cross moves that apply to `p`: the start terminal withdrawn from its first
// passage's crossing (σ(1) = i+1) and the end terminal from its last (σ(n) = i).
template <class = void>
inline std::vector<std::pair<replan_move, pdata>> inverse_cross_moves(const pdata& p) {
  std::vector<std::pair<replan_move, pdata>> out;
  const int n = p.size();
  if (n < 2) return out;
  {
    const int i = p.sigma(1) - 1;
    if (i >= 1 && i + 1 <= n)
      if (auto q = transition_cs(p, i))
        out.push_back({replan_move{cs_move{i, p.is_upper(1) ? level::upper : level::lower, p.sign(1)},
                                   true, *q, std::nullopt},
                       *q});
  }
  {
    const int i = p.sigma(n);
    if (i >= 1 && i + 1 <= n)
      if (auto q = transition_ce(p, i))
        out.push_back({replan_move{ce_move{i, p.is_upper(n) ? level::upper : level::lower, p.sign(n)},
                                   true, *q, std::nullopt},
                       *q});
  }
  return out;
}

}  // namespace detail

/// The sign a crossing gets when terminal `t` crosses a segment at `argument` degrees from
/// its direction, over (`direction = upper`) or under (docs/execution.md#replanning): the
/// sign of (upper × lower)·z with both strands along the tracing direction; the start
/// terminal's tracing direction at the crossing is opposite to its heading towards the tip.
template <class = void>
[[nodiscard]] inline int cross_sign_of(rope_terminal t, level direction, double argument) {
  const double s = std::sin(argument * 3.14159265358979323846 / 180.0);
  int sign = s > 0 ? 1 : -1;
  if (direction == level::upper) sign = -sign;
  if (t == rope_terminal::start) sign = -sign;
  return sign;
}

/// The object-level parameters a searched forward Cross move `m` (`cs_move` or `ce_move`) is
/// executed with: the move's terminal, segment and direction; `opt.position`; ±`opt.argument`
/// with the sign that gives the move's crossing sign (`cross_sign_of`); `opt.length`.
/// @throws invalid_move if `m` is not a Cross move.
template <class = void>
[[nodiscard]] inline cross_parameters searched_cross_parameters(const move& m,
                                                                const replan_options& opt = {}) {
  cross_parameters c;
  int sign = 1;
  if (const auto* cs = std::get_if<cs_move>(&m)) {
    c.terminal = rope_terminal::start;
    c.segment = cs->s;
    c.direction = cs->terminal;
    sign = cs->sign;
  } else if (const auto* ce = std::get_if<ce_move>(&m)) {
    c.terminal = rope_terminal::end;
    c.segment = ce->s;
    c.direction = ce->terminal;
    sign = ce->sign;
  } else {
    detail::raise<invalid_move>("replanning executes Cross moves only, not '" + to_string(m) + "'");
  }
  c.position = opt.position;
  c.length = opt.length;
  c.argument = cross_sign_of(c.terminal, c.direction, opt.argument) == sign ? opt.argument
                                                                            : -opt.argument;
  return c;
}

/// Searches, breadth first from the observed state `observed`, a shortest sequence of
/// executable moves (legal Cross moves of either terminal over or under any segment, with the sign their direction dictates; with `opt.inverse_moves` the
/// inverse Cross moves) to a goal: a state of `pl` after `from_state` — the plan's remaining
/// steps lead on from there — or a state whose over-closure is `target_knot`. Of the goals
/// found at the shallowest depth the one leaving the fewest plan steps wins. Bounded by
/// `max_depth`, `max_states` and `max_seconds`; the result says which bound stopped it.
/// @throws invalid_pdata if `observed` is not realisable.
template <class = void>
[[nodiscard]] inline replan_result replan(const pdata& observed, const plan& pl,
                                          std::size_t from_state, const std::string& target_knot,
                                          const replan_options& opt = {}) {
  using clock = std::chrono::steady_clock;
  const auto t0 = clock::now();
  replan_result out;
  if (!is_realisable(observed))
    detail::raise<invalid_pdata>("replan: the observed state is not realisable");
  const auto plan_index = [&](const pdata& p) -> std::optional<std::size_t> {
    for (std::size_t j = pl.states.size(); j-- > from_state;)
      if (pl.states[j].p == p) return j;  // the latest matching plan state
    return std::nullopt;
  };
  const auto is_goal = [&](const pdata& p) {
    return plan_index(p).has_value() || (!target_knot.empty() && detail::knot_name_of(p) == target_knot);
  };
  const auto remaining = [&](const pdata& p) {
    const auto j = plan_index(p);
    return j ? pl.states.size() - 1 - *j : std::size_t{0};
  };
  const auto finish = [&](std::vector<replan_move> seq, const pdata& last) {
    out.found = true;
    out.resume_at = plan_index(last);
    out.moves = std::move(seq);
    std::string s;
    for (const replan_move& m : out.moves) s += (s.empty() ? "" : ", ") + m.text();
    out.message = "found " + (out.moves.empty() ? std::string("no move needed") : s) +
                  (out.resume_at ? " reaching plan state " + std::to_string(*out.resume_at)
                                 : " reaching the knot " + target_knot);
  };
  out.seconds = 0;
  if (is_goal(observed)) {
    finish({}, observed);
    return out;
  }
  struct node {
    pdata p;
    std::vector<replan_move> seq;
  };
  std::vector<node> frontier{{observed, {}}};
  std::map<std::string, bool> seen;
  seen[observed.to_string()] = true;
  const auto elapsed = [&] { return std::chrono::duration<double>(clock::now() - t0).count(); };
  std::string stop;
  for (int depth = 1; depth <= opt.max_depth && stop.empty(); ++depth) {
    std::vector<node> next;
    std::optional<node> best;
    for (const node& nd : frontier) {
      if (out.states >= opt.max_states) {
        stop = "state bound " + std::to_string(opt.max_states) + " reached";
        break;
      }
      if (elapsed() > opt.max_seconds) {
        stop = "time bound " + std::to_string(opt.max_seconds) + " s reached";
        break;
      }
      ++out.states;
      std::vector<std::pair<replan_move, pdata>> succ;
      for (const move& m : legal_moves(nd.p, move_kinds::cross())) {
        pdata q = kpo::apply(nd.p, m);
        succ.push_back({replan_move{m, false, q, std::nullopt}, std::move(q)});
      }
      if (opt.inverse_moves)
        for (auto& x : detail::inverse_cross_moves(nd.p)) succ.push_back(std::move(x));
      for (auto& [rm, q] : succ) {
        const std::string key = q.to_string();
        if (seen.count(key)) continue;
        seen[key] = true;
        node child{q, nd.seq};
        rm.plan_state = plan_index(q);
        child.seq.push_back(rm);
        if (is_goal(q)) {
          if (!best || remaining(q) < remaining(best->p)) best = child;
          continue;
        }
        next.push_back(std::move(child));
      }
    }
    if (best) {
      finish(best->seq, best->p);
      out.seconds = elapsed();
      out.message += " (" + std::to_string(out.states) + " states searched)";
      return out;
    }
    frontier = std::move(next);
    if (frontier.empty() && stop.empty()) stop = "no more states";
  }
  if (stop.empty()) stop = "depth bound " + std::to_string(opt.max_depth) + " reached";
  out.seconds = elapsed();
  out.message = "no sequence of executable moves found: " + stop + " after " +
                std::to_string(out.states) + " states";
  return out;
}

}  // namespace kpo
