/// @file
/// All invariants of a rope's state at once: crossings, writhe, realisability, the virtual
/// closure's normalised bracket and the over/under closures' Jones and Alexander polynomials,
/// determinants and knot names (docs/invariants.md, docs/cli.md `kpo invariants`).
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "kpo/topology/alexander.hpp"
#include "kpo/topology/closed_diagram.hpp"
#include "kpo/topology/closure.hpp"
#include "kpo/topology/jones.hpp"
#include "kpo/topology/knot_table.hpp"
#include "kpo/topology/laurent.hpp"
#include "kpo/topology/pdata.hpp"
#include "kpo/topology/planar_map.hpp"
#include "kpo/topology/simplify.hpp"

namespace kpo {

/// The invariants of one classical closed diagram.
struct knot_invariants {
  /// Crossings of the closed diagram (the rope's plus the closing arc's).
  int crossings = 0;
  /// The Jones polynomial V(t).
  laurent jones;
  /// The Conway-normalised Alexander polynomial Δ(t).
  laurent alexander;
  /// |Δ(−1)|.
  std::int64_t determinant = 1;
  /// Every table knot with these Jones and Alexander polynomials (see `lookup_knot`).
  std::vector<knot_match> candidates;

  /// The knot's name when the table determines it (exactly one candidate), else nullopt.
  [[nodiscard]] std::optional<knot_match> knot() const {
    if (candidates.size() == 1) return candidates.front();
    return std::nullopt;
  }
};

/// The most crossings a diagram may keep after its curls are removed for `invariants_of` to
/// compute its polynomials. The Alexander determinant costs O(M⁵): 0.6 s at 100 crossings, 2.6 s
/// at 130 (the dev build, -O1), so larger diagrams — far beyond any knot tied by hand and the
/// knot table's 10 crossings — are refused by name (docs/limits.md).
inline constexpr int invariants_max_crossings = 100;

namespace detail {
/// `remove_curls(d)`, refused by name if more than `invariants_max_crossings` remain.
template <class = void>
[[nodiscard]] inline closed_diagram simplified_for_invariants(const closed_diagram& d,
                                                              const char* what) {
  closed_diagram s = remove_curls(d);
  if (s.crossings() > invariants_max_crossings)
    raise<invalid_input>(std::string("invariants: the ") + what + " has " +
                         std::to_string(s.crossings()) + " crossings after removing curls (" +
                         std::to_string(d.crossings()) + " before), more than the limit of " +
                         std::to_string(invariants_max_crossings) + " (docs/limits.md)");
  return s;
}

template <class = void>
[[nodiscard]] inline knot_invariants closure_invariants(const closed_diagram& d,
                                                        const char* what) {
  knot_invariants k;
  k.crossings = d.crossings();
  const closed_diagram s = simplified_for_invariants(d, what);
  k.jones = jones(s);
  k.alexander = alexander(s);
  const std::int64_t v = k.alexander.value_at(-1);
  k.determinant = v < 0 ? -v : v;
  k.candidates = lookup_knot(k.jones, k.alexander);
  return k;
}
}  // namespace detail

/// Invariants of a classical closed diagram: production Jones, Alexander, determinant and
/// table lookup, computed on the diagram with its curls removed (`remove_curls`; a curl
/// changes neither polynomial). `crossings` is that of `d` itself. Complexity: O(N) plus that
/// of `jones` and O(M⁵) for the Alexander polynomial of the simplified diagram.
/// @throws invalid_input if the diagram is virtual, or keeps more than
/// `invariants_max_crossings` crossings once simplified.
template <class = void>
[[nodiscard]] inline knot_invariants invariants_of(const closed_diagram& d) {
  return detail::closure_invariants(d, "closed diagram");
}

/// Everything `kpo invariants` reports about a rope's state (docs/invariants.md#command-line).
struct rope_invariants {
  /// m, the rope's crossings.
  int crossings = 0;
  /// The writhe (sum of the crossing signs).
  int writhe = 0;
  /// True if the P-data can be laid out on a table (docs/invariants.md#planar-map: m+1 faces).
  bool realisable = true;
  /// The virtual closure's normalised bracket f(A) = (−A³)^(−w)⟨D⟩ (always defined).
  laurent bracket_virtual;
  /// Over-closure invariants; only for realisable input.
  std::optional<knot_invariants> over;
  /// Under-closure invariants; only for realisable input.
  std::optional<knot_invariants> under;
};

/// Computes `rope_invariants` of a P-data with the production algorithms, each closure with
/// its curls removed first (a rope of 1000 curls is the unknot, and quick).
/// @throws invalid_input if a closure keeps more than `invariants_max_crossings` crossings
/// once its curls are removed; std::overflow_error / std::length_error only for diagrams far
/// beyond practical sizes (see `kauffman_bracket`).
template <class = void>
[[nodiscard]] inline rope_invariants invariants_of(const pdata& rope) {
  rope_invariants r;
  r.crossings = rope.crossings();
  r.writhe = rope.writhe();
  r.realisable = is_realisable(rope);
  r.bracket_virtual = normalised_bracket(
      detail::simplified_for_invariants(virtual_closure(rope), "virtual closure"));
  if (r.realisable) {
    r.over = detail::closure_invariants(over_closure(rope), "over closure");
    r.under = detail::closure_invariants(under_closure(rope), "under closure");
  }
  return r;
}

}  // namespace kpo
