/// @file
/// Linear-time identification of the forward movement primitives that turn one P-data into
/// another (the production side of the identification contract in
/// docs/topology.md#identification-contract).
#pragma once

#include <algorithm>
#include <array>
#include <climits>
#include <cstdint>
#include <memory>
#include <span>
#include <vector>

#include "kpo/topology/moves.hpp"
#include "kpo/topology/pdata.hpp"

namespace kpo::detail {

// How it works. A forward R1, R2, Cs or Ce inserts a set N of columns (whole crossings) into
// `before` (B, n columns) and renumbers the rest order-preservingly, so apply(B, m) = A iff the
// columns N of A have the move's pattern and deleting N from A gives B. Deleting N splits the
// columns of B into at most three zones — prefix P (before the first insertion point), middle
// M, suffix S — and B column p is A column x(p) = p + k, with the zone's shift k = 0, 2, 4. So
// A \ N = B iff every column has attr_A(x(p)) = attr_B(p) and σ_A(x(p)) = x(σ_B(p)).
//
// Both σ are involutions and x is a bijection onto A \ N, so σ_A(x(p)) = x(q) for q = σ_B(p)
// implies σ_A(x(q)) = x(p): the σ condition need only be checked at one end of each crossing
// of B, its left end p < q. A left end in the suffix has q in the suffix too, so there the
// condition is σ_A(p+4) = q+4 whatever the cut — one "last bad column" for the whole suffix,
// found by a vectorisable scan from the end. A prefix left end (x(p) = p) needs
// δ = σ_A(p) − q to be the shift of q's zone: δ = 0 ⇒ q < s, δ = 2 ⇒ s ≤ q < u, δ = 4 ⇒ q ≥ u;
// over all left ends p < s that is a running maximum and minimum of q per δ, compared with the
// cut positions in O(1) per candidate. A middle left end (R2 only) needs σ_A(p+2) − q = 2 if
// q < u, else 4: scanned directly while the candidates' middles add up to at most n columns;
// beyond that, O(n) tables answer each candidate in O(1) (see `middle_tables`). Every candidate
// (an R1 curl at c, an R2 pattern at s — which fixes u) is therefore decided in O(1), and a
// whole identification costs one prefix sweep and one suffix scan, however many equal answers
// a degenerate state (a run of identical curls) has. R3 changes exactly six columns and
// renumbers nothing, so it is found by one comparison pass. Cs and Ce have one candidate each
// (σ_A(1), σ_A(n+2)), checked by one pass that stops at the first mismatch.

inline constexpr int big = INT_MAX / 4;

/// True if deleting columns c0 < c1 (one crossing) from `a` gives `b`. Between and around the
/// deleted columns the offset to `b` is constant, so each stretch is compared in branch-free
/// chunks (vectorisable) that stop at the first chunk with a mismatch. Nothing is allocated.
template <class = void>
[[nodiscard]] inline bool equals_after_deleting(const pdata& b, const pdata& a, int c0,
                                                int c1) noexcept {
  const int na = a.size();
  if (na - 2 != b.size()) return false;
  const int* sa = a.sigma_row().data();
  const std::uint8_t* aa = a.attr_row().data();
  const int* sb = b.sigma_row().data();
  const std::uint8_t* ab = b.attr_row().data();
  const std::array<int, 3> from{1, c0 + 1, c1 + 1}, to{c0, c1, na + 1};
  for (int r = 0; r < 3; ++r) {  // A columns [from, to) are B columns shifted down by r
    constexpr int chunk = 64;
    for (int x = from[static_cast<std::size_t>(r)]; x < to[static_cast<std::size_t>(r)];
         x += chunk) {
      const int end = std::min(x + chunk, to[static_cast<std::size_t>(r)]);
      int bad = 0;
      for (int y = x; y < end; ++y) {
        const auto ia = static_cast<std::size_t>(y - 1);
        const auto ib = static_cast<std::size_t>(y - 1 - r);
        const int v = sa[ia];
        bad |= (v - (v > c0 ? 1 : 0) - (v > c1 ? 1 : 0)) ^ sb[ib];
        bad |= aa[ia] ^ ab[ib];
      }
      if (bad != 0) return false;
    }
  }
  return true;
}

/// The first index i < n with x[i] ≠ y[i], or n: branch-free chunks (vectorisable).
template <class = void>
[[nodiscard]] inline int first_attr_mismatch(const std::uint8_t* x, const std::uint8_t* y,
                                             int n) noexcept {
  constexpr int chunk = 64;
  for (int lo = 0; lo < n; lo += chunk) {
    const int hi = std::min(n, lo + chunk);
    unsigned bad = 0;
    for (int i = lo; i < hi; ++i) bad |= static_cast<unsigned>(x[i] ^ y[i]);
    if (bad != 0)
      for (int i = lo; i < hi; ++i)
        if (x[i] != y[i]) return i;
  }
  return n;
}

/// The largest B column p ≥ 1 of the suffix whose A column p + `shift` breaks A \ N = B at a
/// left end or in its attribute — attr_A(p+shift) ≠ attr_B(p), or σ_B(p) > p and
/// σ_A(p+shift) ≠ σ_B(p) + shift — or 0 if none: cuts at or below it fail. Branch-free chunks
/// from the end (vectorisable), stopping at the first chunk with a bad column.
template <class = void>
[[nodiscard]] inline int last_bad_suffix_column(const pdata& b, const pdata& a, int shift) noexcept {
  const int n = b.size();
  const int* sa = a.sigma_row().data() + shift;
  const std::uint8_t* aa = a.attr_row().data() + shift;
  const int* sb = b.sigma_row().data();
  const std::uint8_t* ab = b.attr_row().data();
  constexpr int chunk = 64;
  for (int hi = n; hi >= 1; hi -= chunk) {  // B columns (lo, hi]
    const int lo = std::max(0, hi - chunk);
    // Separate passes over the attribute bytes and the σ ints vectorise better than one.
    int bad = 0;
    for (int i = lo; i < hi; ++i) bad |= aa[i] ^ ab[i];
    for (int i = lo; i < hi; ++i) {  // 0-based B index i = column i+1
      const int q = sb[i];
      bad |= (q > i + 1) & (sa[i] != q + shift);
    }
    if (bad != 0)
      for (int i = hi - 1; i >= lo; --i) {
        const int q = sb[i];
        if ((aa[i] != ab[i]) || (q > i + 1 && sa[i] != q + shift)) return i + 1;
      }
  }
  return 0;
}

/// R1 candidates (Δn = 2): every c with σ_A(c) = c+1 and A \ {c, c+1} = B, in increasing c.
template <class Out>
void find_r1(const pdata& b, const pdata& a, Out&& out) {
  const int n = b.size();
  const int* sa = a.sigma_row().data();
  const std::uint8_t* aa = a.attr_row().data();
  const int* sb = b.sigma_row().data();
  const std::uint8_t* ab = b.attr_row().data();
  // Suffix: B column p ≥ c is A column p+2.
  const int last_bad = last_bad_suffix_column(b, a, 2);
  // Prefix: B column p < c is A column p. A left end (q = σ_B(p) > p) needs δ = σ_A(p) − q to
  // be 0 with q < c (its partner before the cut) or 2 with q ≥ c (after it): max0 and min2 are
  // the largest q over δ = 0 and the smallest over δ = 2. Branch-free updates: δ is
  // data-dependent and would mispredict.
  const int attr_limit = first_attr_mismatch(ab, aa, n) + 1;  // no cut above it works
  int max0 = 0;
  int min2 = big;
  for (int c = 1; c <= n + 1; ++c) {
    const auto ic = static_cast<std::size_t>(c - 1);
    if (sa[ic] == c + 1 && c > last_bad && max0 < c && min2 >= c)
      out(r1_move{c, attr_level(aa[ic]), attr_sign(aa[ic])});
    if (c >= attr_limit) break;  // c > n, or column c's attribute differs
    const int q = sb[ic];
    const bool left = q > c;
    const unsigned dd = left ? static_cast<unsigned>(sa[ic] - q) : 0u;
    if ((dd & ~2u) != 0) break;  // δ of a left end is no zone's shift: no larger cut can work
    const int d = left ? static_cast<int>(dd) : 1;  // δ, or 1 (no shift) for a right end
    max0 = std::max(max0, d == 0 ? q : 0);
    min2 = std::min(min2, d == 2 ? q : big);
    if (min2 <= c) break;  // min2 ≥ cut fails for every cut > c
  }
}

/// Cs and Ce candidates (Δn = 2): the single pairing of the terminal's passage.
template <class Out>
void find_cross(const pdata& b, const pdata& a, Out&& out) {
  const int n = b.size();
  {
    const int t = a.sigma(1);  // the start terminal's crossing pairs 1 with s+1
    if (equals_after_deleting(b, a, 1, t)) out(cs_move{t - 1, a.vertical(1), a.sign(1)});
  }
  {
    const int t = a.sigma(n + 2);  // the end terminal's crossing pairs n+2 with s
    if (equals_after_deleting(b, a, t, n + 2)) out(ce_move{t, a.vertical(n + 2), a.sign(n + 2)});
  }
}

/// The middle-zone test of R2 candidates in O(1) each, from O(n) tables over B (built only
/// when the candidates' middles are long). A middle left end p (s ≤ p < q = σ_B(p)) is right iff
/// f(p) = σ_A(p+2) − q is 2 with q < u, or 4 with q ≥ u. So [s, u) is right iff it holds no
/// column with a wrong attribute or a left end with f ∉ {2, 4} (prefix counts), no left end
/// with f = 2 whose crossing spans the cut u (`span2[u]`: the largest such p with p < u ≤ q),
/// and no left end with f = 4 whose crossing ends before u (`done4[u]`: the largest such p with
/// q < u) — the last two below s.
struct middle_tables {
  std::unique_ptr<int[]> bad_before, span2, done4;
  middle_tables(const pdata& b, const pdata& a) {
    const int n = b.size();
    const int* sa = a.sigma_row().data();
    const std::uint8_t* aa = a.attr_row().data();
    const int* sb = b.sigma_row().data();
    const std::uint8_t* ab = b.attr_row().data();
    const auto size = static_cast<std::size_t>(n + 2);
    bad_before = std::make_unique_for_overwrite<int[]>(size);
    span2 = std::make_unique_for_overwrite<int[]>(size);
    done4 = std::make_unique_for_overwrite<int[]>(size);
    // bad_before[x]: the bad columns < x.
    bad_before[1] = 0;
    for (std::size_t x = 0; x < size; ++x) done4[x] = 0;
    for (int p = 1; p <= n; ++p) {
      const auto ip = static_cast<std::size_t>(p - 1);
      const int q = sb[ip];
      const int f = sa[ip + 2] - q;
      const bool left = q > p;
      bad_before[ip + 2] =
          bad_before[ip + 1] + ((aa[ip + 2] != ab[ip]) | (left & (f != 2) & (f != 4)) ? 1 : 0);
      if (left && f == 4) done4[static_cast<std::size_t>(q)] = p;  // increasing p: the largest
    }
    // done4[q] holds the f = 4 left end ending at q (σ_B is injective); make done4[u] the
    // largest over q < u.
    for (std::size_t x = 0, run = 0, prev = 0; x < size; ++x) {
      const auto here = static_cast<std::size_t>(done4[x]);
      run = std::max(run, prev);
      done4[x] = static_cast<int>(run);
      prev = here;
    }
    // span2[u]: the latest-starting f = 2 crossing still open at the cut u. Crossings start in
    // increasing p, so the latest open one is the top of a stack of started ones once the
    // closed ones (q < u) are popped — each pushed and popped once.
    std::vector<int> stack;
    for (int u = 1; u <= n + 1; ++u) {
      if (u >= 2) {
        const int p = u - 1;  // crossing starting at p opens for cuts p < u ≤ q
        const auto ip = static_cast<std::size_t>(p - 1);
        const int q = sb[ip];
        if (q > p && sa[ip + 2] - q == 2) stack.push_back(p);
      }
      while (!stack.empty() && sb[static_cast<std::size_t>(stack.back() - 1)] < u) stack.pop_back();
      span2[static_cast<std::size_t>(u)] = stack.empty() ? 0 : stack.back();
    }
  }
  [[nodiscard]] bool middle_ok(int s, int u) const {
    const auto is = static_cast<std::size_t>(s), iu = static_cast<std::size_t>(u);
    return bad_before[iu] == bad_before[is] && span2[iu] < s && done4[iu] < s;
  }
};

/// R2 candidates (Δn = 4), in increasing s (each s fixes u).
template <class Out>
void find_r2(const pdata& b, const pdata& a, Out&& out) {
  const int n = b.size();
  const int* sa = a.sigma_row().data();
  const std::uint8_t* aa = a.attr_row().data();
  const int* sb = b.sigma_row().data();
  const std::uint8_t* ab = b.attr_row().data();
  // Zones for cuts (s, u): B columns p < s are A columns p, s ≤ p < u are p+2, p ≥ u are p+4.
  const int last_bad = last_bad_suffix_column(b, a, 4);  // u must lie above it
  // Middle [s, u): scanned directly while the scans add up to at most n columns; after that
  // the tables are built once and every later candidate is an O(1) lookup.
  long budget = n;
  std::unique_ptr<middle_tables> tables;
  const auto middle_ok = [&](int s, int u) {
    if (!tables && u - s <= budget) {
      budget -= u - s;
      for (int p = s; p < u; ++p) {
        const auto ip = static_cast<std::size_t>(p - 1);
        const int q = sb[ip];
        if (aa[ip + 2] != ab[ip]) return false;
        if (q > p && sa[ip + 2] - q != (q < u ? 2 : 4)) return false;
      }
      return true;
    }
    if (!tables) tables = std::make_unique<middle_tables>(b, a);
    return tables->middle_ok(s, u);
  };
  // Prefix sweep over the left ends p < s: the largest q over δ = 0 (must be < s), the
  // smallest and largest over δ = 2 (s ≤ q < u) and the smallest over δ = 4 (q ≥ u), with
  // branch-free updates.
  // The sweep only collects the candidates that pass the O(1) tests, a batch at a time; the
  // middle tests and the output run between batches, so that no call sits in the sweep's loop
  // (it keeps its aggregates in registers).
  std::array<int, 128> batch;
  std::size_t batched = 0;
  const auto flush = [&] {
    for (std::size_t k = 0; k < batched; ++k) {
      const int s = batch[k];
      const auto is = static_cast<std::size_t>(s - 1);
      const bool parallel = sa[is + 1] == sa[is] + 1;
      const int u = parallel ? sa[is] - 2 : sa[is] - 3;
      if (middle_ok(s, u))
        out(r2_move{s, u, attr_level(aa[is]) == level::upper ? r2_top::s : r2_top::u,
                    parallel ? r2_pairing::parallel : r2_pairing::antiparallel,
                    attr_sign(aa[is])});
    }
    batched = 0;
  };
  // The first column whose attribute differs ends the sweep (no cut above it works): found by a
  // vectorised comparison of the attribute rows, so the sweep's loop need not look at them.
  const int attr_limit = first_attr_mismatch(ab, aa, n) + 1;  // a column, or n+1
  int max0 = 0, min2 = big, max2 = 0, min4 = big;
  for (int s = 1; s <= n + 1; ++s) {
    const auto is = static_cast<std::size_t>(s - 1);
    const int v = sa[is];
    const int w = sa[is + 1];
    // w = v ± 1 (w ≠ v: σ is injective) and u ≥ s possible, in one branch
    if ((static_cast<unsigned>(w - v + 1) <= 2u) & (v >= s + 2)) {
      const int u = w == v + 1 ? v - 2 : v - 3;  // σ(s), σ(s+1) = u+2, u+3 or u+3, u+2
      if (u >= s && u <= n + 1 && u > last_bad && attr_level(aa[is]) == attr_level(aa[is + 1]) &&
          attr_sign(aa[is]) != attr_sign(aa[is + 1]) && max0 < s && min2 >= s && max2 < u &&
          min4 >= u) {
        batch[batched++] = s;
        if (batched == batch.size()) [[unlikely]]
          flush();
      }
    }
    if (s >= attr_limit) break;  // s > n, or column s's attribute differs
    const int q = sb[is];
    const bool left = q > s;
    // δ of a left end must be 0, 2 or 4: as unsigned, odd values get bit 31 and fail "≤ 4" too.
    const unsigned dd = left ? static_cast<unsigned>(v - q) : 0u;
    if ((dd | (dd << 31)) > 4u) break;  // no larger s can work: δ is no zone's shift
    const int d = left ? static_cast<int>(dd) : 1;  // δ, or 1 (no shift) for a right end
    max0 = std::max(max0, d == 0 ? q : 0);
    min2 = std::min(min2, d == 2 ? q : big);
    max2 = std::max(max2, d == 2 ? q : 0);
    min4 = std::min(min4, d == 4 ? q : big);
    if (min2 <= s) break;  // min2 ≥ s fails for every larger s
  }
  flush();
}

/// R3 (Δn = 0): exactly the six bounding passages differ; at most one answer.
template <class Out>
void find_r3(const pdata& b, const pdata& a, Out&& out) {
  const int n = b.size();
  const int* sa = a.sigma_row().data();
  const std::uint8_t* aa = a.attr_row().data();
  const int* sb = b.sigma_row().data();
  const std::uint8_t* ab = b.attr_row().data();
  std::array<int, 6> diff{};
  std::size_t count = 0;
  for (int x = 0; x < n; ++x) {
    const auto ix = static_cast<std::size_t>(x);
    if (sa[ix] != sb[ix] || aa[ix] != ab[ix]) {
      if (count == 6) return;
      diff[count++] = x + 1;
    }
  }
  if (count != 6) return;
  std::array<int, 3> segs{};
  for (std::size_t r = 0; r < 3; ++r) {
    if (diff[2 * r + 1] != diff[2 * r] + 1) return;
    segs[r] = diff[2 * r + 1];
  }
  // roles from B's vertical positions: top has two upper passages, bottom two lower
  int top = 0, middle = 0, bottom = 0;
  for (const int g : segs) {
    const int ups = (b.is_upper(g - 1) ? 1 : 0) + (b.is_upper(g) ? 1 : 0);
    (ups == 2 ? top : ups == 0 ? bottom : middle) = g;
  }
  if (top == 0 || middle == 0 || bottom == 0) return;
  const r3_move m{top, middle, bottom};
  const auto t = find_r3_triangle(b, m);
  if (!t || !t->sign_rule_holds()) return;
  const pdata moved = apply_unchecked(b, m);
  for (const int x : diff)
    if (moved.sigma(x) != a.sigma(x) || moved.attr(x) != a.attr(x)) return;
  out(m);
}

/// Every forward move m with apply(b, m) == a, in canonical order, passed to `out`.
/// Complexity: O(n + answers).
template <class Out>
void identify_forward_fast(const pdata& b, const pdata& a, Out&& out) {
  const int delta = a.size() - b.size();
  if (delta == 2) {
    find_r1(b, a, out);
    find_cross(b, a, out);
  } else if (delta == 4) {
    find_r2(b, a, out);
  } else if (delta == 0) {
    find_r3(b, a, out);
  }
}

}  // namespace kpo::detail
