/// @file
/// Movement primitive identification (docs/topology.md#identification-contract, thesis §3.3): which
/// primitive turned one P-data into the next — the step that turns a demonstration into a
/// knot-tying plan.
#pragma once

#include <algorithm>
#include <array>
#include <cstdint>
#include <span>
#include <string>
#include <string_view>
#include <tuple>
#include <vector>

#include "kpo/topology/detail/identify_fast.hpp"
#include "kpo/topology/moves.hpp"
#include "kpo/topology/pdata.hpp"

namespace kpo {

/// One explanation of a transition `before → after`.
/// - `inverse = false`: apply(before', m) == after', `inverse = true`: apply(after', m) == before'
///   (the transition removed crossings: the thesis' transition function applied forwards);
/// - `reversed = false`: before' = before, after' = after; `reversed = true`: after' =
///   after.reversed() (the rope was matched after tracing `after` from its other end).
struct identified_move {
  move m;
  bool inverse = false;
  bool reversed = false;
  friend bool operator==(const identified_move&, const identified_move&) = default;
};

/// The canonical order of identification results: direct answers before reversed ones, then
/// forward before inverse, then by move (kind R1 < R2 < R3 < Cs < Ce, then the parameters in
/// declaration order, e.g. increasing s).
[[nodiscard]] inline bool canonical_less(const identified_move& x,
                                         const identified_move& y) noexcept {
  if (x.reversed != y.reversed) return !x.reversed;
  if (x.inverse != y.inverse) return !x.inverse;
  return x.m < y.m;
}

/// Options of `identify`.
struct identify_options {
  /// Also match `after` traced from its other end (the vision may swap the terminals). A move
  /// is reported `reversed` only when it matched after reversal and not directly — so nothing is
  /// reported twice, and a state equal to its own reversal adds no reversed answers.
  bool either_end = false;
};

/// "reversed inverse R2 s=1 u=3 …": the move's text form (docs/topology.md#move-text-forms)
/// prefixed by `reversed ` and/or `inverse ` (docs/topology.md#move-text-forms).
template <class = void>
[[nodiscard]] inline std::string to_string(const identified_move& x) {
  std::string out;
  if (x.reversed) out += "reversed ";
  if (x.inverse) out += "inverse ";
  return out + to_string(x.m);
}

/// Writes `to_string(x)`.
template <class = void>
inline std::ostream& operator<<(std::ostream& os, const identified_move& x) {
  return os << to_string(x);
}

/// Parses the output of `to_string(identified_move)`.
/// @throws invalid_move if the move part does not parse.
template <class = void>
[[nodiscard]] inline identified_move parse_identified_move(std::string_view text) {
  identified_move out;
  const auto strip = [&](std::string_view word) {
    const std::size_t b = text.find_first_not_of(" \t");
    if (b == std::string_view::npos) return false;
    text.remove_prefix(b);
    if (text.substr(0, word.size()) != word) return false;
    text.remove_prefix(word.size());
    return true;
  };
  out.reversed = strip("reversed ");
  out.inverse = strip("inverse ");
  out.m = parse_move(text);
  return out;
}

namespace detail {

/// Appends the answers for one orientation of `after`; the fast and the reference engines share
/// this frame so that only the core search differs.
template <class Engine>
void identify_oriented(const pdata& before, const pdata& after, bool reversed, Engine&& engine,
                       std::vector<identified_move>& out) {
  const bool inverse = after.size() < before.size();
  // Generic: each call site builds its move in place (one call per answer; a degenerate state
  // has one answer per curl).
  const auto emit = [&](const auto& m) {
    out.push_back(identified_move{move{m}, inverse, reversed});
  };
  if (inverse)
    engine(after, before, emit);
  else
    engine(before, after, emit);
}

template <class Engine>
std::vector<identified_move> identify_with(const pdata& before, const pdata& after,
                                           identify_options opt, Engine&& engine) {
  std::vector<identified_move> out;
  identify_oriented(before, after, false, engine, out);
  if (opt.either_end) {
    const pdata rev = after.reversed();
    if (rev != after) identify_oriented(before, rev, true, engine, out);
  }
  return out;
}

/// The thesis' procedure (§3.3): for every candidate index of every transition function,
/// compute the function on `a` (the row-level column deletion, O(n)) and compare it with `b`;
/// a match counts only where the move's defining changes hold in `a` (σ(i) = i+1 for R_I,
/// σ(1) = i+1 for C_s, …). The candidates: every i for R_I, C_s and C_e; for R_II every i with
/// the j that σ(i) ∈ {j+2, j+3} allows; for R_III every triangle of `b` (from σ, Fig. 3.8),
/// comparing R_III of both states. The thesis checks the changes only implicitly; without them
/// C_s(P|2) of σ = (4 3 2 1) would match the one-crossing state although σ(1) ≠ 3.
/// O(n) per candidate, O(n²) in all.
template <class Out>
void identify_forward_reference(const pdata& b, const pdata& a, Out&& out) {
  const int n = a.size();
  const int delta = n - b.size();
  std::vector<int> sigma;
  std::vector<std::uint8_t> attr;
  const auto leaves_b = [&](const pdata& from, std::span<const int> cols, const pdata& target) {
    delete_columns_into(from, cols, sigma, attr);
    return sigma == target.sigma_row() && attr == target.attr_row();
  };
  if (delta == 2) {
    for (int i = 1; i + 1 <= n; ++i) {  // R_I(P_t|i)
      const std::array cols{i, i + 1};
      if (leaves_b(a, cols, b) && a.sigma(i) == i + 1) out(r1_move{i, a.vertical(i), a.sign(i)});
    }
    for (int i = 1; i + 1 <= n; ++i) {  // C_s(P_t|i)
      const std::array cols{1, i + 1};
      if (leaves_b(a, cols, b) && a.sigma(1) == i + 1) out(cs_move{i, a.vertical(1), a.sign(1)});
    }
    for (int i = 1; i + 1 <= n; ++i) {  // C_e(P_t|i)
      const std::array cols{i, n};
      if (leaves_b(a, cols, b) && a.sigma(n) == i) out(ce_move{i, a.vertical(n), a.sign(n)});
    }
  } else if (delta == 4) {
    for (int i = 1; i + 3 <= n; ++i) {  // R_II(P_t|i,j)
      for (const int j : {a.sigma(i) - 3, a.sigma(i) - 2}) {
        if (j < i || j + 3 > n) continue;
        const std::array cols{i, i + 1, j + 2, j + 3};
        if (leaves_b(a, cols, b) && transition_r2(a, i, j))
          out(r2_move{i, j, a.is_upper(i) ? r2_top::s : r2_top::u,
                      a.sigma(i) == j + 2 ? r2_pairing::parallel : r2_pairing::antiparallel,
                      a.sign(i)});
      }
    }
  } else if (delta == 0 && a != b) {
    for (const r3_move& m : r3_moves(b)) {  // R_III(P_t|i,j,k) vs R_III(P_{t-1}|i,j,k)
      std::array cols{m.i - 1, m.i, m.j - 1, m.j, m.k - 1, m.k};
      std::sort(cols.begin(), cols.end());
      delete_columns_into(b, cols, sigma, attr);
      const pdata rest_b = pdata::from_columns_unchecked(sigma, attr);
      if (!leaves_b(a, cols, rest_b)) continue;
      const auto tb = find_r3_triangle(b, m);
      const auto ta = find_r3_triangle(a, m);
      if (ta && ta->type() == r3_flipped(tb->type()) && ta->sign_tm == tb->sign_tm &&
          ta->sign_tb == tb->sign_tb && ta->sign_mb == tb->sign_mb)
        out(move{m});
    }
  }
}

}  // namespace detail

/// Identifies the movement primitives that explain `before → after` (the contract in
/// docs/topology.md#identification-contract): exactly the moves m with apply(before, m) == after,
/// or — when `after` has fewer crossings — exactly the moves m with apply(after, m) == before,
/// reported `inverse`. With `opt.either_end`, also the moves that match `after.reversed()`,
/// reported `reversed` (see `identify_options`). R3 is its own inverse and is always reported
/// forwards.
///
/// Equal states give an empty result (no move is needed); so does a transition that no single
/// primitive explains — compare `before == after` to tell them apart. `Cs s=1` and `R1 s=1`
/// (and `Ce s=n+1`, `R1 s=n+1`) give the same state and are both reported
/// (docs/topology.md#corrections, item 5). Results are in `canonical_less` order, identical to
/// `identify_reference`.
///
/// Complexity: O(n + answers) time and O(n) scratch memory, in the worst case too (a rope of
/// many identical curls has as many answers as curls; each costs O(1)). See
/// `kpo/topology/detail/identify_fast.hpp` for how.
template <class = void>
[[nodiscard]] inline std::vector<identified_move> identify(const pdata& before, const pdata& after,
                                                           identify_options opt = {}) {
  auto out =
      detail::identify_with(before, after, opt, [](const pdata& b, const pdata& a, auto&& emit) {
        detail::identify_forward_fast(b, a, emit);
      });
  KPO_ASSERT(std::is_sorted(out.begin(), out.end(), canonical_less), "canonical order");
  return out;
}

/// The thesis' try-every-candidate identification (§3.3), kept as the test oracle of
/// `identify`: same contract, same options, same output order; O(n²) time (every candidate
/// index costs one transition function and one comparison).
template <class = void>
[[nodiscard]] inline std::vector<identified_move> identify_reference(const pdata& before,
                                                                     const pdata& after,
                                                                     identify_options opt = {}) {
  auto out =
      detail::identify_with(before, after, opt, [](const pdata& b, const pdata& a, auto&& emit) {
        detail::identify_forward_reference(b, a, emit);
      });
  std::sort(out.begin(), out.end(), canonical_less);
  return out;
}

}  // namespace kpo
