/// @file
/// Production Kauffman bracket and Jones polynomial: a dynamic programme over the crossings
/// whose cost grows with the diagram's width, not with 2^M (docs/invariants.md#jones).
#pragma once

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <limits>
#include <stdexcept>
#include <utility>
#include <vector>

#include "kpo/core/assert.hpp"
#include "kpo/core/error.hpp"
#include "kpo/topology/bracket.hpp"
#include "kpo/topology/closed_diagram.hpp"
#include "kpo/topology/laurent.hpp"

namespace kpo {

namespace detail {

/// 128-bit coefficients for diagrams whose bracket sums outgrow int64 (a GCC/Clang extension).
__extension__ typedef __int128 int128;

// The programme adds the crossings one at a time. After a set S of crossings has been
// smoothed, the arcs with exactly one end in S form the *frontier*; every partial state of S
// leaves closed loops and paths that pair up the frontier arcs' open ends. A *pattern* is that
// pairing (a perfect matching of the frontier, stored as partner indices); the programme keeps
// one Laurent polynomial per pattern: the sum over the partial states with that pattern of
// A^(#A−#B)·d^(closed loops). Adding a crossing joins its four ends by the A or the B
// smoothing (path-end joining, O(1) per join), so each old pattern gives two new ones. Nothing
// assumes planarity, so virtual diagrams work too; for classical ones the patterns are the
// non-crossing matchings (Temperley–Lieb) when S is a disc.

/// One step of the programme: which crossing, and how the frontier changes.
struct bracket_step {
  int crossing = 0;
  int old_width = 0;                      // F
  int new_width = 0;                      // F'
  std::array<int, 4> point{};             // work-array index of each end (CCW from incoming under)
  std::vector<std::pair<int, int>> init;  // work-array pairs set up before the joins
  std::vector<int> layout;                // new frontier position -> work-array index
  std::vector<int> new_pos;               // work-array index -> new frontier position or -1
};

/// A processing order and its frontier layouts. `width` is the largest frontier.
struct bracket_plan {
  std::vector<bracket_step> steps;
  int width = 0;
};

/// where[e] = crossing holding end e (e = 2·arc + is_head).
template <class = void>
[[nodiscard]] inline std::vector<int> end_owner(const std::vector<crossing_ends>& table) {
  std::vector<int> where(4 * table.size(), -1);
  for (std::size_t c = 0; c < table.size(); ++c)
    for (int e : table[c].end) where[static_cast<std::size_t>(e)] = static_cast<int>(c);
  return where;
}

/// Greedy order from `start`: always add the crossing (touching the processed part) that
/// leaves the smallest frontier, ties to the one closing most arcs. Returns the order and
/// its estimated cost Σ_k 2^min(k, F_k)·(k+1). O(M²).
template <class = void>
[[nodiscard]] inline std::pair<std::vector<int>, double> greedy_order(
    const std::vector<crossing_ends>& table, const std::vector<int>& where, int start) {
  const int m = static_cast<int>(table.size());
  std::vector<char> done(static_cast<std::size_t>(m), 0);
  std::vector<int> order;
  order.reserve(static_cast<std::size_t>(m));
  int width = 0;
  double cost = 0;
  const auto effect = [&](int c, int& consumed, int& added) {
    consumed = added = 0;
    for (int e : table[static_cast<std::size_t>(c)].end) {
      const int oc = where[static_cast<std::size_t>(e ^ 1)];
      if (oc == c) continue;
      if (done[static_cast<std::size_t>(oc)])
        ++consumed;
      else
        ++added;
    }
  };
  for (int k = 0; k < m; ++k) {
    int best = -1, best_width = 0, best_consumed = -1;
    if (k == 0) {
      best = start;
      int consumed = 0, added = 0;
      effect(start, consumed, added);
      best_width = added;
    } else {
      for (int c = 0; c < m; ++c) {
        if (done[static_cast<std::size_t>(c)]) continue;
        int consumed = 0, added = 0;
        effect(c, consumed, added);
        if (consumed == 0) continue;  // keep the processed part connected
        const int w = width - consumed + added;
        if (best < 0 || w < best_width || (w == best_width && consumed > best_consumed)) {
          best = c;
          best_width = w;
          best_consumed = consumed;
        }
      }
      KPO_ASSERT(best >= 0, "a knot diagram is connected");
    }
    done[static_cast<std::size_t>(best)] = 1;
    order.push_back(best);
    width = best_width;
    cost += std::exp2(std::min(k + 1, width)) * (k + 2);
  }
  return {std::move(order), cost};
}

/// Builds the plan: the cheapest greedy order over (up to 24 evenly spread) start crossings.
template <class = void>
[[nodiscard]] inline bracket_plan make_bracket_plan(const std::vector<crossing_ends>& table) {
  const int m = static_cast<int>(table.size());
  const std::vector<int> where = end_owner(table);
  std::vector<int> order;
  double best_cost = std::numeric_limits<double>::infinity();
  const int tries = std::min(m, 24);
  for (int t = 0; t < tries; ++t) {
    auto [o, cost] =
        greedy_order(table, where, static_cast<int>((static_cast<long>(t) * m) / tries));
    if (cost < best_cost) {
      best_cost = cost;
      order = std::move(o);
    }
  }
  bracket_plan plan;
  std::vector<char> done(static_cast<std::size_t>(m), 0);
  std::vector<int> frontier;     // position -> arc
  std::vector<int> slot_of_arc;  // arc -> frontier position or -1
  slot_of_arc.assign(2 * static_cast<std::size_t>(m), -1);
  for (int c : order) {
    bracket_step st;
    st.crossing = c;
    const int F = static_cast<int>(frontier.size());
    st.old_width = F;
    const auto& ends = table[static_cast<std::size_t>(c)].end;
    int fresh = 0;
    for (int e : ends) {
      const int oc = where[static_cast<std::size_t>(e ^ 1)];
      if (oc != c && !done[static_cast<std::size_t>(oc)]) ++fresh;
    }
    const int near0 = F + fresh;  // near points: near0 + k for end k
    std::vector<char> consumed(static_cast<std::size_t>(F), 0);
    std::vector<int> fresh_arcs;
    for (int k = 0; k < 4; ++k) {
      const int e = ends[static_cast<std::size_t>(k)];
      const int arc = e / 2;
      const int oc = where[static_cast<std::size_t>(e ^ 1)];
      if (oc == c) {  // an arc from c to c: its two ends are joined by the arc itself
        st.point[static_cast<std::size_t>(k)] = near0 + k;
        for (int j = k + 1; j < 4; ++j)
          if (ends[static_cast<std::size_t>(j)] == (e ^ 1))
            st.init.emplace_back(near0 + k, near0 + j);
      } else if (done[static_cast<std::size_t>(oc)]) {
        const int s = slot_of_arc[static_cast<std::size_t>(arc)];
        KPO_ASSERT(s >= 0 && s < F, "frontier arc has a slot");
        st.point[static_cast<std::size_t>(k)] = s;
        consumed[static_cast<std::size_t>(s)] = 1;
      } else {
        const int far = F + static_cast<int>(fresh_arcs.size());
        fresh_arcs.push_back(arc);
        st.point[static_cast<std::size_t>(k)] = near0 + k;
        st.init.emplace_back(near0 + k, far);
      }
    }
    st.new_pos.assign(static_cast<std::size_t>(near0 + 4), -1);
    std::vector<int> next_frontier;
    for (int s = 0; s < F; ++s) {
      if (consumed[static_cast<std::size_t>(s)]) continue;
      st.new_pos[static_cast<std::size_t>(s)] = static_cast<int>(st.layout.size());
      st.layout.push_back(s);
      next_frontier.push_back(frontier[static_cast<std::size_t>(s)]);
    }
    for (std::size_t j = 0; j < fresh_arcs.size(); ++j) {
      const int idx = F + static_cast<int>(j);
      st.new_pos[static_cast<std::size_t>(idx)] = static_cast<int>(st.layout.size());
      st.layout.push_back(idx);
      next_frontier.push_back(fresh_arcs[j]);
    }
    for (int arc : frontier) slot_of_arc[static_cast<std::size_t>(arc)] = -1;
    frontier.swap(next_frontier);
    for (std::size_t i = 0; i < frontier.size(); ++i)
      slot_of_arc[static_cast<std::size_t>(frontier[i])] = static_cast<int>(i);
    st.new_width = static_cast<int>(frontier.size());
    plan.width = std::max(plan.width, st.new_width);
    done[static_cast<std::size_t>(c)] = 1;
    plan.steps.push_back(std::move(st));
  }
  KPO_ASSERT(frontier.empty(), "every arc is closed at the end");
  return plan;
}

/// Open-addressing set of fixed-width byte keys (the patterns of one step).
class pattern_table {
 public:
  explicit pattern_table(int width) : width_(static_cast<std::size_t>(width)) {
    slots_.assign(64, empty);
  }
  [[nodiscard]] std::uint32_t size() const noexcept { return count_; }
  [[nodiscard]] const std::uint8_t* key(std::uint32_t i) const noexcept {
    return keys_.data() + static_cast<std::size_t>(i) * width_;
  }
  /// Index of `key`, inserting it if new.
  std::uint32_t insert(const std::uint8_t* k) {
    if (2 * (static_cast<std::size_t>(count_) + 1) > slots_.size()) grow();
    const std::size_t mask = slots_.size() - 1;
    for (std::size_t h = hash(k) & mask;; h = (h + 1) & mask) {
      const std::uint32_t s = slots_[h];
      if (s == empty) {
        slots_[h] = count_;
        keys_.insert(keys_.end(), k, k + width_);
        return count_++;
      }
      if (width_ == 0 || std::memcmp(key(s), k, width_) == 0) return s;
    }
  }

 private:
  static constexpr std::uint32_t empty = 0xFFFFFFFFu;
  [[nodiscard]] std::size_t hash(const std::uint8_t* k) const noexcept {
    std::uint64_t h = 0x9E3779B97F4A7C15u;
    std::size_t i = 0;
    for (; i + 8 <= width_; i += 8) {
      std::uint64_t w = 0;
      std::memcpy(&w, k + i, 8);
      h = (h ^ w) * 0xBF58476D1CE4E5B9u;
      h ^= h >> 31;
    }
    std::uint64_t w = 0;
    if (i < width_) std::memcpy(&w, k + i, width_ - i);  // k may be null when width_ is 0
    h = (h ^ w) * 0x94D049BB133111EBu;
    h ^= h >> 29;
    return static_cast<std::size_t>(h);
  }
  void grow() {
    std::vector<std::uint32_t> fresh(slots_.size() * 2, empty);
    const std::size_t mask = fresh.size() - 1;
    for (std::uint32_t i = 0; i < count_; ++i) {
      std::size_t h = hash(key(i)) & mask;
      while (fresh[h] != empty) h = (h + 1) & mask;
      fresh[h] = i;
    }
    slots_ = std::move(fresh);
  }
  std::size_t width_;
  std::uint32_t count_ = 0;
  std::vector<std::uint8_t> keys_;
  std::vector<std::uint32_t> slots_;
};

/// Resource limits of the programme: patterns per step, and bytes of polynomial storage. A
/// diagram that needs more (a wide virtual diagram, say) gets `std::length_error`.
inline constexpr std::uint32_t bracket_max_patterns = 1u << 22;
inline constexpr std::size_t bracket_max_bytes = std::size_t{1} << 29;

template <class = void>
[[noreturn]] inline void bracket_too_wide(const bracket_step& st, std::size_t patterns) {
  raise<std::length_error>("kauffman_bracket: the diagram is too wide for the programme (" +
                           std::to_string(patterns) + " boundary patterns over " +
                           std::to_string(st.new_width) + " open arcs)");
}

/// Runs the programme with coefficient type C. Returns false (nothing written) when the
/// coefficient bound could exceed `limit` (then the caller retries with a wider type).
/// On success `lo` and `coef` hold Σ_states A^(#A−#B) d^loops (exponent lo + 2j at j).
template <class C>
bool run_bracket_plan(const bracket_plan& plan, double limit, int& lo_out,
                      std::vector<C>& coef_out) {
  pattern_table patterns(0);
  {
    const std::uint8_t none = 0;
    patterns.insert(&none);
  }
  std::vector<C> poly{C{1}};
  int lo = 0;
  std::size_t stride = 1;
  double norm1 = 1;  // Σ over patterns of ‖poly‖₁, bounds every coefficient
  std::vector<int> work;
  std::vector<std::uint8_t> key_a, key_b;
  std::vector<std::uint32_t> target;  // 2 per old pattern
  std::vector<std::uint8_t> loops;    // 2 per old pattern
  for (const bracket_step& st : plan.steps) {
    if (norm1 * 8 >= limit) return false;
    const auto F = static_cast<std::size_t>(st.old_width);
    const auto F2 = static_cast<std::size_t>(st.new_width);
    pattern_table next(st.new_width);
    const std::uint32_t count = patterns.size();
    target.assign(2 * static_cast<std::size_t>(count), 0);
    loops.assign(2 * static_cast<std::size_t>(count), 0);
    work.assign(st.new_pos.size(), -1);
    key_a.resize(F2);
    key_b.resize(F2);
    int max_loops[2] = {0, 0};
    for (std::uint32_t idx = 0; idx < count; ++idx) {
      const std::uint8_t* key = patterns.key(idx);
      for (int smoothing = 0; smoothing < 2; ++smoothing) {
        for (std::size_t i = 0; i < F; ++i) work[i] = key[i];
        for (const auto& [x, y] : st.init) {
          work[static_cast<std::size_t>(x)] = y;
          work[static_cast<std::size_t>(y)] = x;
        }
        int closed = 0;
        // A joins ends (0,1),(2,3); B joins (1,2),(3,0).
        for (int k = 0; k < 2; ++k) {
          const int x = st.point[static_cast<std::size_t>((smoothing + 2 * k) % 4)];
          const int y = st.point[static_cast<std::size_t>((smoothing + 2 * k + 1) % 4)];
          const int px = work[static_cast<std::size_t>(x)];
          const int py = work[static_cast<std::size_t>(y)];
          if (px == y) {
            ++closed;
          } else {
            work[static_cast<std::size_t>(px)] = py;
            work[static_cast<std::size_t>(py)] = px;
          }
        }
        std::vector<std::uint8_t>& out = smoothing == 0 ? key_a : key_b;
        for (std::size_t i = 0; i < F2; ++i)
          out[i] = static_cast<std::uint8_t>(
              st.new_pos[static_cast<std::size_t>(work[static_cast<std::size_t>(st.layout[i])])]);
        const std::size_t at =
            2 * static_cast<std::size_t>(idx) + static_cast<std::size_t>(smoothing);
        target[at] = next.insert(out.data());
        if (next.size() > bracket_max_patterns) bracket_too_wide(st, next.size());
        loops[at] = static_cast<std::uint8_t>(closed);
        max_loops[smoothing] = std::max(max_loops[smoothing], closed);
      }
    }
    // Exponent range of the new polynomials (parity flips at every step).
    const int hi = lo + 2 * static_cast<int>(stride - 1);
    const int new_lo = std::min(lo + 1 - 2 * max_loops[0], lo - 1 - 2 * max_loops[1]);
    const int new_hi = std::max(hi + 1 + 2 * max_loops[0], hi - 1 + 2 * max_loops[1]);
    const auto new_stride = static_cast<std::size_t>((new_hi - new_lo) / 2 + 1);
    if (static_cast<double>(next.size()) * static_cast<double>(new_stride * sizeof(C)) >
        static_cast<double>(bracket_max_bytes))
      bracket_too_wide(st, next.size());
    std::vector<C> fresh(static_cast<std::size_t>(next.size()) * new_stride, C{0});
    for (std::uint32_t idx = 0; idx < count; ++idx) {
      const C* src = poly.data() + static_cast<std::size_t>(idx) * stride;
      for (int smoothing = 0; smoothing < 2; ++smoothing) {
        const std::size_t at =
            2 * static_cast<std::size_t>(idx) + static_cast<std::size_t>(smoothing);
        C* dst = fresh.data() + static_cast<std::size_t>(target[at]) * new_stride;
        const int shift = smoothing == 0 ? 1 : -1;
        const auto base = static_cast<std::size_t>((lo + shift - new_lo) / 2);
        switch (loops[at]) {
          case 0:
            for (std::size_t j = 0; j < stride; ++j) dst[base + j] += src[j];
            break;
          case 1:  // d = −A² − A⁻²
            for (std::size_t j = 0; j < stride; ++j) {
              dst[base + 1 + j] -= src[j];
              dst[base - 1 + j] -= src[j];
            }
            break;
          default:  // d² = A⁴ + 2 + A⁻⁴ (a crossing closes at most two loops)
            for (std::size_t j = 0; j < stride; ++j) {
              dst[base + 2 + j] += src[j];
              dst[base + j] += 2 * src[j];
              dst[base - 2 + j] += src[j];
            }
            break;
        }
      }
    }
    // Trim the common exponent range and measure the ℓ1 norm for the next overflow check.
    std::size_t first = new_stride, last = 0;
    norm1 = 0;
    for (std::uint32_t idx = 0; idx < next.size(); ++idx) {
      const C* p = fresh.data() + static_cast<std::size_t>(idx) * new_stride;
      for (std::size_t j = 0; j < new_stride; ++j) {
        if (p[j] == 0) continue;
        first = std::min(first, j);
        last = std::max(last, j);
        norm1 += std::fabs(static_cast<double>(p[j]));
      }
    }
    if (first > last) {  // every partial sum cancelled: the bracket would be 0 (impossible)
      first = last = 0;
    }
    const std::size_t trimmed = last - first + 1;
    if (trimmed < new_stride) {
      for (std::uint32_t idx = 0; idx < next.size(); ++idx)
        std::memmove(fresh.data() + static_cast<std::size_t>(idx) * trimmed,
                     fresh.data() + static_cast<std::size_t>(idx) * new_stride + first,
                     trimmed * sizeof(C));
      fresh.resize(static_cast<std::size_t>(next.size()) * trimmed);
    }
    lo = new_lo + 2 * static_cast<int>(first);
    stride = trimmed;
    poly = std::move(fresh);
    patterns = std::move(next);
  }
  KPO_ASSERT(patterns.size() == 1, "one pattern (the empty matching) at the end");
  lo_out = lo;
  coef_out = std::move(poly);
  return true;
}

/// Divides Σ c_j A^(lo+2j) by d = −A² − A⁻² (exact: every state has a loop) and converts it
/// to a laurent. @throws std::overflow_error if a coefficient does not fit int64.
template <class C>
[[nodiscard]] laurent divide_by_loop(int lo, const std::vector<C>& c) {
  // P = d·Q with d = −A⁻²(1 + A⁴)  ⇔  −A²·P = (1 + A⁴)·Q.
  const std::size_t n = c.size();
  KPO_ASSERT(n >= 3, "the bracket sum has at least the terms of d");
  std::vector<C> q(n - 2, C{0});
  for (std::size_t j = 0; j + 2 < n; ++j) q[j] = -c[j] - (j >= 2 ? q[j - 2] : C{0});
  KPO_ASSERT(
      -c[n - 2] - (n >= 4 ? q[n - 4] : C{0}) == 0 && -c[n - 1] - (n >= 3 ? q[n - 3] : C{0}) == 0,
      "the bracket sum is divisible by d");
  std::vector<std::pair<int, laurent::coefficient>> terms;
  for (std::size_t j = 0; j < q.size(); ++j) {
    if (q[j] == 0) continue;
    if constexpr (sizeof(C) > sizeof(std::int64_t)) {
      if (q[j] > C{std::numeric_limits<std::int64_t>::max()} ||
          q[j] < C{std::numeric_limits<std::int64_t>::min()})
        raise<std::overflow_error>("kauffman_bracket: a coefficient does not fit int64");
    }
    terms.emplace_back(lo + 2 + 2 * static_cast<int>(j), static_cast<std::int64_t>(q[j]));
  }
  return laurent::from_terms(terms);
}

}  // namespace detail

/// The width of the production bracket programme on `d`: the largest frontier (number of
/// open arcs) of its crossing order. The programme keeps at most (width−1)!! patterns
/// (Catalan(width/2) for classical diagrams cut along discs) per step. O(M³).
template <class = void>
[[nodiscard]] inline int bracket_width(const closed_diagram& d) {
  if (d.crossings() == 0) return 0;
  return detail::make_bracket_plan(detail::crossing_table(d)).width;
}

/// The Kauffman bracket ⟨D⟩ (⟨O⟩ = 1) of a closed diagram, classical or virtual, by dynamic
/// programming over the crossings: equal to `kauffman_bracket_state_sum` but in time
/// O(M·P·(M + width)) with P the number of boundary patterns (exponential in the width of
/// the crossing order, not in M). Coefficients are int64 while a proven bound allows and
/// __int128 beyond. Exact.
/// @throws std::overflow_error if a coefficient of the result does not fit int64 (or the
/// 128-bit bound fails); std::length_error if the width exceeds 255 or a step needs more than
/// 2^22 patterns or 512 MiB of polynomials (wide virtual diagrams; classical diagrams of a rope
/// stay far below).
template <class = void>
[[nodiscard]] inline laurent kauffman_bracket(const closed_diagram& d) {
  if (d.crossings() == 0) return laurent::constant(1);
  const detail::bracket_plan plan = detail::make_bracket_plan(detail::crossing_table(d));
  if (plan.width > 255)
    detail::raise<std::length_error>("kauffman_bracket: the diagram is too wide (" +
                                     std::to_string(plan.width) + " open arcs)");
  int lo = 0;
  {
    std::vector<std::int64_t> c;
    if (detail::run_bracket_plan<std::int64_t>(plan, 0x1p62, lo, c))
      return detail::divide_by_loop(lo, c);
  }
  std::vector<detail::int128> c;
  if (!detail::run_bracket_plan<detail::int128>(plan, 0x1p125, lo, c))
    detail::raise<std::overflow_error>("kauffman_bracket: coefficients beyond 128 bits");
  return detail::divide_by_loop(lo, c);
}

/// The normalised bracket f(A) = (−A³)^(−w)⟨D⟩ (docs/invariants.md#jones), any closure, production
/// algorithm.
/// @throws as `kauffman_bracket`.
template <class = void>
[[nodiscard]] inline laurent normalised_bracket(const closed_diagram& d) {
  return detail::writhe_factor(d.writhe()) * kauffman_bracket(d);
}

/// The Jones polynomial V(t) = f(A = t^(−1/4)) of a classical diagram (docs/invariants.md#jones;
/// the right-handed trefoil gives t + t³ − t⁴), production algorithm.
/// @throws invalid_input if the diagram is virtual; as `kauffman_bracket` otherwise.
template <class = void>
[[nodiscard]] inline laurent jones(const closed_diagram& d) {
  if (!d.is_classical()) detail::raise<invalid_input>("jones: the diagram is virtual (not planar)");
  const auto v = normalised_bracket(d).divide_exponents(-4);
  KPO_ASSERT(v.has_value(), "a classical knot's normalised bracket has exponents in 4Z");
  return *v;
}

}  // namespace kpo
