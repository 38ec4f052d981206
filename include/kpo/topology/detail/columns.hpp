/// @file
/// Order-preserving column deletion and insertion on P-data: the one primitive every movement
/// primitive and every transition function of the thesis is derived from (docs/topology.md#moves).
#pragma once

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

#include "kpo/core/assert.hpp"
#include "kpo/topology/pdata.hpp"

namespace kpo::detail {

/// Number of entries of the sorted `cols` that are < v. `cols` is tiny (≤ 6 entries for every
/// move), so a linear count beats a binary search; larger spans fall back to one.
template <class = void>
[[nodiscard]] inline int count_below(std::span<const int> cols, int v) noexcept {
  if (cols.size() > 8)
    return static_cast<int>(std::lower_bound(cols.begin(), cols.end(), v) - cols.begin());
  int c = 0;
  for (const int x : cols) c += x < v ? 1 : 0;
  return c;
}

/// True if `cols` is strictly increasing, lies in 1..n and is closed under σ of `p`, i.e. it is
/// a union of whole crossings — the only column sets whose deletion leaves a valid P-data.
template <class = void>
[[nodiscard]] inline bool is_crossing_set(const pdata& p, std::span<const int> cols) noexcept {
  for (std::size_t r = 0; r < cols.size(); ++r) {
    if (cols[r] < 1 || cols[r] > p.size()) return false;
    if (r > 0 && cols[r] <= cols[r - 1]) return false;
  }
  for (const int c : cols)
    if (!std::binary_search(cols.begin(), cols.end(), p.sigma(c))) return false;
  return true;
}

/// The column deletion itself, on rows: writes into `sigma`/`attr` the rows of `p` without the
/// columns `cols` (strictly increasing, in 1..n), renumbering the remaining ids and σ values
/// order-preservingly (a σ value v becomes v − #{c ∈ cols : c < v}). This is the thesis'
/// transition function as written; when `cols` is not a union of whole crossings the rows are
/// not a valid P-data (the reference identification relies on such rows never comparing equal
/// to a valid one: two survivors would share a σ value). Reuses the capacity of the outputs.
/// Complexity: O(n·min(k, log k)) for k deleted columns.
template <class = void>
inline void delete_columns_into(const pdata& p, std::span<const int> cols, std::vector<int>& sigma,
                                std::vector<std::uint8_t>& attr) {
  const int n = p.size();
  sigma.clear();
  attr.clear();
  sigma.reserve(static_cast<std::size_t>(n));
  attr.reserve(static_cast<std::size_t>(n));
  const int* sp = p.sigma_row().data();
  const std::uint8_t* ap = p.attr_row().data();
  std::size_t r = 0;
  for (int x = 1; x <= n; ++x) {
    if (r < cols.size() && cols[r] == x) {
      ++r;
      continue;
    }
    const int v = sp[x - 1];
    sigma.push_back(v - count_below(cols, v));
    attr.push_back(ap[x - 1]);
  }
}

/// Removes the columns `cols` from `p` and renumbers the remaining ids and σ values
/// order-preservingly: the inverse of every movement primitive (the thesis' transition
/// functions R_I, R_II, R_III, C_s, C_e, corrected as in docs/topology.md#corrections, items 1 and
/// 4). Precondition: `is_crossing_set(p, cols)` (asserted). Complexity: O(n·min(k, log k)).
template <class = void>
[[nodiscard]] inline pdata delete_columns(const pdata& p, std::span<const int> cols) {
  KPO_ASSERT(is_crossing_set(p, cols), "deleted columns must be whole crossings");
  std::vector<int> sigma;
  std::vector<std::uint8_t> attr;
  delete_columns_into(p, cols, sigma, attr);
  return pdata::from_columns_unchecked(std::move(sigma), std::move(attr));
}

/// Inserts new columns into `p`: `cols` are their ids in the result (strictly increasing),
/// `sigma[r]` the partner of `cols[r]` (also in the result numbering, one of `cols`) and
/// `attr[r]` its cross attribute. Old passages keep their order and are renumbered around the
/// new ones. The forward direction of R1, R2 and the Cross moves (docs/topology.md#moves).
/// Precondition: the new columns form valid crossings among themselves (asserted by the
/// P-data invariant check in dev builds). Complexity: O(n·k).
template <class = void>
[[nodiscard]] inline pdata insert_columns(const pdata& p, std::span<const int> cols,
                                          std::span<const int> sigma,
                                          std::span<const std::uint8_t> attr) {
  KPO_ASSERT(cols.size() == sigma.size() && cols.size() == attr.size(), "one entry per column");
  const int k = static_cast<int>(cols.size());
  const int n = p.size() + k;
  // Old passage y lands at y + #{r : cols[r] - r ≤ y} (r counted from 0): cols[r] - r old
  // passages precede the r-th new column.
  int gaps[8] = {};
  KPO_ASSERT(k <= 8, "moves insert at most four columns");
  for (int r = 0; r < k; ++r) gaps[r] = cols[static_cast<std::size_t>(r)] - r;
  const auto lift = [&](int y) {
    int t = 0;
    for (int r = 0; r < k; ++r) t += gaps[r] <= y ? 1 : 0;
    return y + t;
  };
  std::vector<int> out_sigma(static_cast<std::size_t>(n));
  std::vector<std::uint8_t> out_attr(static_cast<std::size_t>(n));
  std::size_t r = 0;
  for (int x = 1; x <= n; ++x) {
    const auto dst = static_cast<std::size_t>(x - 1);
    if (r < cols.size() && cols[r] == x) {
      out_sigma[dst] = sigma[r];
      out_attr[dst] = attr[r];
      ++r;
      continue;
    }
    const int y = x - static_cast<int>(r);  // the old passage now at x
    out_sigma[dst] = lift(p.sigma(y));
    out_attr[dst] = static_cast<std::uint8_t>(p.attr(y));
  }
  return pdata::from_columns_unchecked(std::move(out_sigma), std::move(out_attr));
}

}  // namespace kpo::detail
