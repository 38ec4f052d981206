/// @file
/// Geometrically legal movement primitives: the moves whose result is still a rope on a table
/// (docs/invariants.md#legal-moves: a move applied to a realisable state is legal iff the result is
/// realisable).
#pragma once

#include <algorithm>
#include <cstddef>
#include <vector>

#include "kpo/core/error.hpp"
#include "kpo/topology/moves.hpp"
#include "kpo/topology/pdata.hpp"
#include "kpo/topology/planar_map.hpp"

namespace kpo {

/// Which kinds of movement primitive `legal_moves` lists (all by default).
struct move_kinds {
  bool r1 = true;  ///< Reidemeister I (a curl)
  bool r2 = true;  ///< Reidemeister II (one strand pushed over another)
  bool r3 = true;  ///< Reidemeister III (a strand moved over a crossing)
  bool cs = true;  ///< Cross move of the start terminal
  bool ce = true;  ///< Cross move of the end terminal
  /// Only the Reidemeister moves (they keep every closure's knot type).
  [[nodiscard]] static constexpr move_kinds reidemeister() noexcept {
    return {true, true, true, false, false};
  }
  /// Only the Cross moves (the terminals crossing a segment).
  [[nodiscard]] static constexpr move_kinds cross() noexcept {
    return {false, false, false, true, true};
  }
};

/// The sign a Cross move gets when the terminal leaves the face on the left of dart `d`
/// (its own face) across d's segment, passing over (`terminal = upper`) or under. For the end
/// terminal the rope runs in the direction of motion: crossing a segment from its left to its
/// right over it makes a `+` crossing (docs/topology.md#crossing-sign, docs/invariants.md). The
/// start terminal's rope runs against its motion, which flips the sign.
[[nodiscard]] constexpr int cross_move_sign(int d, level terminal, bool start) noexcept {
  const int side = planar_map::is_forward(d) ? 1 : -1;  // left→right of the segment
  return side * (terminal == level::upper ? 1 : -1) * (start ? -1 : 1);
}

/// True if `m` applies to the realisable state `p` and its result is realisable. O(n).
/// @throws invalid_pdata if `p` is not realisable.
template <class = void>
[[nodiscard]] inline bool is_legal(const pdata& p, const move& m) {
  if (!is_realisable(p))
    detail::raise<invalid_pdata>("is_legal: the state is not realisable (a virtual diagram)");
  return applicable(p, m) && is_realisable(detail::apply_unchecked(p, m));
}

/// Every geometrically legal move from the realisable state `p` of the requested kinds, in
/// the canonical order of `move` (R1 < R2 < R3 < Cs < Ce, then by parameters), without
/// duplicates. A move is legal iff its result is realisable (docs/invariants.md#legal-moves).
///
/// Candidates come from the planar map, then each is confirmed by tracing the result's faces:
/// R1 on every segment with both vertical orders and signs; R2 on segments s ≤ u that share a
/// face (a bigon can only be pushed across a common face), all top/pairing/sign choices; R3
/// on the triangles with the sign rule (`r3_moves`); Cs/Ce across the segments bounding the
/// start/end terminal's face, over or under, with the sign the crossing direction dictates.
/// Complexity: O(c·n) for c candidates (c = O(n) plus the face-sharing segment pairs).
/// @throws invalid_pdata if `p` is not realisable.
template <class = void>
[[nodiscard]] inline std::vector<move> legal_moves(const pdata& p, move_kinds kinds = {}) {
  const planar_map map(p);
  if (!map.is_realisable())
    detail::raise<invalid_pdata>("legal_moves: the state is not realisable (" +
                                 std::to_string(map.faces()) + " faces, expected " +
                                 std::to_string(p.crossings() + 1) + ")");
  std::vector<move> out;
  const int segs = p.size() + 1;
  const auto keep = [&](const move& m) {
    if (applicable(p, m) && is_realisable(detail::apply_unchecked(p, m))) out.push_back(m);
  };
  constexpr level levels[2] = {level::upper, level::lower};
  if (kinds.r1)
    for (int s = 1; s <= segs; ++s)
      for (level v : levels)
        for (int sign : {1, -1}) keep(r1_move{s, v, sign});
  if (kinds.r2)
    for (int s = 1; s <= segs; ++s)
      for (int u = s; u <= segs; ++u) {
        if (!map.share_face(s, u)) continue;
        for (r2_top top : {r2_top::s, r2_top::u})
          for (r2_pairing pairing : {r2_pairing::parallel, r2_pairing::antiparallel})
            for (int sign : {1, -1}) keep(r2_move{s, u, top, pairing, sign});
      }
  if (kinds.r3)
    for (const r3_move& m : r3_moves(p)) keep(m);
  for (const bool start : {true, false}) {
    if (start ? !kinds.cs : !kinds.ce) continue;
    const int face = start ? map.start_face() : map.end_face();
    for (int d : map.face_darts(face))
      for (level v : levels) {
        const int s = planar_map::dart_segment(d);
        const int sign = cross_move_sign(d, v, start);
        if (start)
          keep(cs_move{s, v, sign});
        else
          keep(ce_move{s, v, sign});
      }
  }
  std::sort(out.begin(), out.end());
  out.erase(std::unique(out.begin(), out.end()), out.end());
  return out;
}

}  // namespace kpo
