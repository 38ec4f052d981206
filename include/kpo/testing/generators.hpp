/// @file
/// Reproducible random ropes and move sequences for property-based tests of knot invariants
/// (plain C++; `kpo/testing/catch2.hpp` wraps them as Catch2 generators).
#pragma once

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <numeric>
#include <optional>
#include <variant>
#include <vector>

#include "kpo/core/assert.hpp"
#include "kpo/core/error.hpp"
#include "kpo/core/random.hpp"
#include "kpo/topology/legal_moves.hpp"
#include "kpo/topology/moves.hpp"
#include "kpo/topology/pdata.hpp"
#include "kpo/topology/planar_map.hpp"

/// Test-support tools: random states and move sequences, reproducible from a seed.
namespace kpo::testing {

/// The random engine of the generators: `kpo::random_engine` (std::mt19937_64 seeded with the
/// seed, core/random.hpp), so a seed means the same sequence on every platform and standard
/// library. The draws use only its bits (`operator()`, `index`), never the
/// implementation-defined standard distributions.
using engine = kpo::random_engine;

namespace detail {
/// A uniform integer in [0, n) (n ≥ 1), by rejection (no modulo bias, platform-independent).
[[nodiscard]] inline std::size_t uniform_index(engine& rng, std::size_t n) { return rng.index(n); }
}  // namespace detail

/// One random Cross move that keeps `state` realisable: a terminal (start or end, 1/2 each)
/// crosses a segment of its own face (uniform among the face's darts), over or under (1/2
/// each), with the sign that crossing direction dictates. Always exists. O(n).
/// Precondition: `state` is realisable (checked by `KPO_ASSERT`).
[[nodiscard]] inline move random_cross_move(const pdata& state, engine& rng) {
  const planar_map map(state);
  KPO_ASSERT(map.is_realisable(), "random_cross_move needs a realisable state");
  const bool start = (rng() & 1u) != 0;
  const auto darts = map.face_darts(start ? map.start_face() : map.end_face());
  const int d = darts[detail::uniform_index(rng, darts.size())];
  const level v = (rng() & 1u) ? level::upper : level::lower;
  const int s = planar_map::dart_segment(d);
  const int sign = cross_move_sign(d, v, start);
  if (start) return cs_move{s, v, sign};
  return ce_move{s, v, sign};
}

/// A random realisable P-data with exactly `crossings` crossings, grown from the rope with no
/// crossings by `random_cross_move`s — every realisable state can come out (retracting the
/// end terminal over its last crossing always leaves a realisable state). Reproducible: the
/// same `rng` state gives the same P-data. O(crossings²).
/// @throws invalid_input if `crossings` < 0.
[[nodiscard]] inline pdata random_realisable_state(int crossings, engine& rng) {
  if (crossings < 0)
    kpo::detail::raise<invalid_input>("random_realisable_state: negative crossing count");
  pdata p;
  while (p.crossings() < crossings) {
    p = kpo::apply(p, random_cross_move(p, rng));
    KPO_ASSERT(is_realisable(p), "a terminal crossing a segment of its face stays realisable");
  }
  return p;
}

/// `random_realisable_state(crossings, rng)` with `rng` seeded by `seed`.
[[nodiscard]] inline pdata random_realisable_state(int crossings, std::uint64_t seed) {
  engine rng(seed);
  return random_realisable_state(crossings, rng);
}

/// Any valid P-data with `crossings` crossings: a uniformly random pairing of the passages,
/// random signs and vertical orders. Usually not realisable (a virtual diagram) once there
/// are a few crossings — the input for tests of the closure-independent algebra (virtual
/// bracket). O(crossings).
/// @throws invalid_input if `crossings` < 0.
[[nodiscard]] inline pdata random_pdata(int crossings, engine& rng) {
  if (crossings < 0) kpo::detail::raise<invalid_input>("random_pdata: negative crossing count");
  const auto n = static_cast<std::size_t>(2 * crossings);
  std::vector<int> order(n);
  std::iota(order.begin(), order.end(), 0);
  for (std::size_t i = n; i > 1; --i) std::swap(order[i - 1], order[detail::uniform_index(rng, i)]);
  std::vector<int> sigma(n), attr(n);
  for (std::size_t c = 0; c + 1 < n; c += 2) {
    const auto a = static_cast<std::size_t>(order[c]), b = static_cast<std::size_t>(order[c + 1]);
    sigma[a] = static_cast<int>(b) + 1;
    sigma[b] = static_cast<int>(a) + 1;
    const int sign = (rng() & 1u) ? 1 : -1;
    const bool a_upper = (rng() & 1u) != 0;
    attr[a] = attr_code(a_upper ? level::upper : level::lower, sign);
    attr[b] = attr_code(a_upper ? level::lower : level::upper, sign);
  }
  return pdata::from_columns(sigma, attr);
}

/// A random legal move of the given kinds from the realisable `state`, uniform over
/// `legal_moves(state, kinds)`; nullopt when there is none (e.g. R3 only, no triangle face).
/// O(c·n), see `legal_moves`.
/// @throws invalid_pdata if `state` is not realisable.
[[nodiscard]] inline std::optional<move> random_legal_move(const pdata& state, engine& rng,
                                                           move_kinds kinds = {}) {
  const std::vector<move> all = legal_moves(state, kinds);
  if (all.empty()) return std::nullopt;
  return all[detail::uniform_index(rng, all.size())];
}

/// A walk of legal moves: the start state, the moves, and every state on the way
/// (`states.front()` is `start`, `states[i+1] = apply(states[i], moves[i])`).
struct move_walk {
  pdata start;
  std::vector<move> moves;
  std::vector<pdata> states;
};

/// Up to `length` random legal moves of the given kinds from the realisable `start` (fewer
/// if a state has no such move), each uniform over the legal moves of the state it applies
/// to, dropping states above `max_crossings` (moves that would exceed it are not drawn).
/// @throws invalid_pdata if `start` is not realisable; invalid_input if `length` < 0.
[[nodiscard]] inline move_walk random_legal_walk(const pdata& start, int length, engine& rng,
                                                 move_kinds kinds = {},
                                                 int max_crossings = 1 << 20) {
  if (length < 0) kpo::detail::raise<invalid_input>("random_legal_walk: negative length");
  move_walk w{start, {}, {start}};
  for (int i = 0; i < length; ++i) {
    std::vector<move> all = legal_moves(w.states.back(), kinds);
    const int m = w.states.back().crossings();
    std::erase_if(all, [&](const move& x) {
      const int added = std::holds_alternative<r2_move>(x)   ? 2
                        : std::holds_alternative<r3_move>(x) ? 0
                                                             : 1;
      return m + added > max_crossings;
    });
    if (all.empty()) break;
    const move x = all[detail::uniform_index(rng, all.size())];
    w.moves.push_back(x);
    w.states.push_back(kpo::apply(w.states.back(), x));
  }
  return w;
}

}  // namespace kpo::testing
