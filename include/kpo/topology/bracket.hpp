/// @file
/// The normalised Kauffman bracket by the 2^M state sum: the exact reference
/// (docs/invariants.md#jones).
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <numeric>
#include <vector>

#include "kpo/core/assert.hpp"
#include "kpo/core/error.hpp"
#include "kpo/topology/closed_diagram.hpp"
#include "kpo/topology/laurent.hpp"

namespace kpo {

namespace detail {

/// The four half-edge ends of every crossing in counter-clockwise order starting with the
/// incoming under end, as arc ids (0-based; arc i is the edge entering passage i+1). The
/// A-smoothing joins ends (0,1) and (2,3), the B-smoothing (1,2) and (3,0) — KnotInfo's
/// convention for a PD entry [a,b,c,d] (README of data/knotinfo). Each end is encoded as
/// 2·arc + (1 if the end is the arc's head, i.e. the arc enters the crossing there).
struct crossing_ends {
  std::array<int, 4> end;  // 2*arc + is_head
};

/// Crossing ends of every crossing of `d`, crossings in order of their upper passage.
template <class = void>
[[nodiscard]] inline std::vector<crossing_ends> crossing_table(const closed_diagram& d) {
  const int n = d.size();
  std::vector<crossing_ends> out;
  out.reserve(static_cast<std::size_t>(d.crossings()));
  const auto head = [](int p) { return 2 * (p - 1) + 1; };  // arc p ends at passage p
  const auto tail = [n](int p) { return 2 * (p % n); };     // arc p+1 starts at passage p
  for (int u = 1; u <= n; ++u) {
    if (!d.is_upper(u)) continue;
    const int l = d.sigma(u);
    const int u_in = head(u), u_out = tail(u), l_in = head(l), l_out = tail(l);
    // CCW from l_in: + : l_in, u_out, l_out, u_in ; − : l_in, u_in, l_out, u_out.
    if (d.sign(u) > 0)
      out.push_back({{l_in, u_out, l_out, u_in}});
    else
      out.push_back({{l_in, u_in, l_out, u_out}});
  }
  return out;
}

/// d^k for the loop value d = −A² − A⁻².
template <class = void>
[[nodiscard]] inline laurent loop_power(unsigned k) {
  return (laurent::monomial(-1, 2) + laurent::monomial(-1, -2)).pow(k);
}

/// (−A³)^(−w): the writhe normalisation of the bracket.
template <class = void>
[[nodiscard]] inline laurent writhe_factor(int w) {
  return laurent::monomial((w % 2 == 0) ? 1 : -1, -3 * w);
}

}  // namespace detail

/// The Kauffman bracket ⟨D⟩ of a closed diagram (classical or virtual) by summing over all
/// 2^M states: ⟨D⟩ = Σ_states A^(#A − #B) d^(loops − 1), d = −A² − A⁻², ⟨O⟩ = 1. The
/// A-smoothing of a crossing joins the incoming under end with the next end counter-clockwise
/// (KnotInfo's PD convention). Exact. Not a knot invariant (R1 changes it).
///
/// This is the reference implementation; `kauffman_bracket` (jones.hpp) is the fast one.
/// Complexity O(2^M · M).
/// @throws invalid_input if M > 40 (the state sum would not finish).
template <class = void>
[[nodiscard]] inline laurent kauffman_bracket_state_sum(const closed_diagram& d) {
  const int m = d.crossings();
  if (m > 40)
    detail::raise<invalid_input>("kauffman_bracket_state_sum: " + std::to_string(m) +
                                 " crossings is too many for the 2^M state sum");
  if (m == 0) return laurent::constant(1);
  const auto table = detail::crossing_table(d);
  const int arcs = d.size();
  // count[a][loops]: states with a A-smoothings and the given number of loops.
  std::vector<std::vector<std::int64_t>> count(
      static_cast<std::size_t>(m + 1),
      std::vector<std::int64_t>(static_cast<std::size_t>(arcs + 2), 0));
  std::vector<int> parent(static_cast<std::size_t>(arcs));
  const auto find = [&](int x) {
    while (parent[static_cast<std::size_t>(x)] != x) {
      parent[static_cast<std::size_t>(x)] =
          parent[static_cast<std::size_t>(parent[static_cast<std::size_t>(x)])];
      x = parent[static_cast<std::size_t>(x)];
    }
    return x;
  };
  const std::uint64_t states = std::uint64_t{1} << m;
  for (std::uint64_t s = 0; s < states; ++s) {
    std::iota(parent.begin(), parent.end(), 0);
    int components = arcs;
    int a_count = 0;
    for (int c = 0; c < m; ++c) {
      const auto& e = table[static_cast<std::size_t>(c)].end;
      const bool a = ((s >> c) & 1u) != 0;
      a_count += a ? 1 : 0;
      const int j0 = a ? 0 : 1;
      for (int k = 0; k < 2; ++k) {  // pairs (j0+2k, j0+2k+1 mod 4)
        const int x = find(e[static_cast<std::size_t>((j0 + 2 * k) % 4)] / 2);
        const int y = find(e[static_cast<std::size_t>((j0 + 2 * k + 1) % 4)] / 2);
        if (x != y) {
          parent[static_cast<std::size_t>(x)] = y;
          --components;
        }
      }
    }
    ++count[static_cast<std::size_t>(a_count)][static_cast<std::size_t>(components)];
  }
  laurent sum;
  for (int a = 0; a <= m; ++a)
    for (int loops = 1; loops <= arcs; ++loops) {
      const std::int64_t c = count[static_cast<std::size_t>(a)][static_cast<std::size_t>(loops)];
      if (c == 0) continue;
      sum += laurent::monomial(c, 2 * a - m) * detail::loop_power(static_cast<unsigned>(loops - 1));
    }
  return sum;
}

/// The normalised bracket f(A) = (−A³)^(−w) ⟨D⟩ by the state sum: invariant under all
/// Reidemeister moves, for classical and virtual diagrams alike (docs/invariants.md#jones). O(2^M ·
/// M).
/// @throws invalid_input if M > 40.
template <class = void>
[[nodiscard]] inline laurent normalised_bracket_state_sum(const closed_diagram& d) {
  return detail::writhe_factor(d.writhe()) * kauffman_bracket_state_sum(d);
}

/// The Jones polynomial V(t) = f(A = t^(−1/4)) of a classical diagram, by the state sum.
/// O(2^M · M).
/// @throws invalid_input if the diagram is not classical or M > 40.
template <class = void>
[[nodiscard]] inline laurent jones_state_sum(const closed_diagram& d) {
  if (!d.is_classical())
    detail::raise<invalid_input>("jones_state_sum: the diagram is virtual (not planar)");
  const auto v = normalised_bracket_state_sum(d).divide_exponents(-4);
  KPO_ASSERT(v.has_value(), "a classical knot's normalised bracket has exponents in 4Z");
  return *v;
}

}  // namespace kpo
