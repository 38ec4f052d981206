/// @file
/// Simplifying a closed diagram before its invariants are computed: removing curls
/// (Reidemeister I loops) changes neither the Jones nor the Alexander polynomial nor the
/// normalised bracket, and makes ropes of many curls cheap (docs/invariants.md).
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

#include "kpo/topology/closed_diagram.hpp"
#include "kpo/topology/pdata.hpp"

namespace kpo {

/// The diagram with every curl removed: while two passages met one right after the other
/// along the knot (cyclically) belong to one crossing, that crossing is a kink whose loop holds
/// no other crossing, and a Reidemeister I move deletes it. Removing one curl can expose
/// another (a curl inside a curl), so the reduction runs to the end, in one pass with a stack
/// plus a final look at the seam between passage N and passage 1. The result has no curl
/// left; the other passages keep their order (renumbered 1..N'), signs and over/under.
///
/// The normalised bracket f(A), hence V(t), and the Alexander polynomial are unchanged, for
/// classical and virtual diagrams alike; a classical diagram stays classical. O(N).
template <class = void>
[[nodiscard]] inline closed_diagram remove_curls(const closed_diagram& d) {
  const int n = d.size();
  if (n == 0) return d;
  // Linear pass: a stack of kept passages; a passage whose partner is on top closes a curl.
  std::vector<int> kept;
  kept.reserve(static_cast<std::size_t>(n));
  for (int p = 1; p <= n; ++p) {
    if (!kept.empty() && kept.back() == d.sigma(p))
      kept.pop_back();
    else
      kept.push_back(p);
  }
  // The seam: the first and last kept passages are neighbours along the closed knot. No curl
  // is left inside the stack, and removing the two ends creates none there.
  std::size_t lo = 0, hi = kept.size();
  while (hi - lo >= 2 && d.sigma(kept[lo]) == kept[hi - 1]) {
    ++lo;
    --hi;
  }
  if (lo == 0 && hi == static_cast<std::size_t>(n)) return d;
  std::vector<int> index(static_cast<std::size_t>(n) + 1, 0);  // old passage → new
  for (std::size_t i = lo; i < hi; ++i)
    index[static_cast<std::size_t>(kept[i])] = static_cast<int>(i - lo) + 1;
  std::vector<int> sigma;
  std::vector<std::uint8_t> attr;
  sigma.reserve(hi - lo);
  attr.reserve(hi - lo);
  for (std::size_t i = lo; i < hi; ++i) {
    sigma.push_back(index[static_cast<std::size_t>(d.sigma(kept[i]))]);
    attr.push_back(static_cast<std::uint8_t>(d.attr(kept[i])));
  }
  return closed_diagram::join_ends(
      pdata::from_columns_unchecked(std::move(sigma), std::move(attr)));
}

}  // namespace kpo
