/// @file
/// Knot names from invariants: a table of the prime knots up to 10 crossings derived from
/// KnotInfo (C. Livingston and A. H. Moore, KnotInfo: Table of Knot Invariants, knotinfo.org).
#pragma once

#include <cstddef>
#include <cstdint>
#include <optional>
#include <span>
#include <string_view>
#include <vector>

#include "kpo/core/error.hpp"
#include "kpo/topology/closed_diagram.hpp"
#include "kpo/topology/detail/knot_table_data.hpp"
#include "kpo/topology/laurent.hpp"

namespace kpo {

/// One knot of the shipped table: the unknot `0_1` and the 249 prime knots `3_1` … `10_165`
/// of KnotInfo. Its chirality is that of KnotInfo's PD code: `jones()` is V(t) of the knot
/// that `diagram()` draws (e.g. 3_1 is the right-handed trefoil, V = t + t³ − t⁴).
/// A cheap view into static data.
class knot_table_entry {
 public:
  /// Wraps one row of the generated data.
  explicit constexpr knot_table_entry(const detail::knot_table_row& row) noexcept : row_(&row) {}

  /// KnotInfo/Rolfsen name, e.g. "3_1", "10_165"; "0_1" for the unknot.
  [[nodiscard]] constexpr std::string_view name() const noexcept { return row_->name; }
  /// The crossing number (0 for the unknot).
  [[nodiscard]] constexpr int crossing_number() const noexcept { return row_->crossing_number; }
  /// KnotInfo's PD code (empty for the unknot); see `closed_diagram::from_pd`.
  [[nodiscard]] constexpr std::string_view pd_code() const noexcept { return row_->pd; }
  /// The knot drawn by KnotInfo's PD code. O(crossings).
  [[nodiscard]] closed_diagram diagram() const { return closed_diagram::parse_pd(row_->pd); }
  /// The Jones polynomial V(t) of `diagram()`'s knot, as KnotInfo lists it.
  [[nodiscard]] laurent jones() const {
    return build(row_->jones_low, row_->jones_begin, row_->jones_size);
  }
  /// The Conway-normalised Alexander polynomial (symmetric, Δ(1) = 1).
  [[nodiscard]] laurent alexander() const {
    return build(-(row_->alexander_size / 2), row_->alexander_begin, row_->alexander_size);
  }
  /// The determinant |Δ(−1)|.
  [[nodiscard]] std::int64_t determinant() const {
    const std::int64_t v = alexander().value_at(-1);
    return v < 0 ? -v : v;
  }

  /// True if the stored Jones polynomial equals `v(t)` (`inverted`: equals v(1/t)). No
  /// allocation.
  [[nodiscard]] bool jones_equals(const laurent& v, bool inverted) const noexcept {
    return equals(v, row_->jones_low, row_->jones_begin, row_->jones_size, inverted);
  }
  /// True if the stored Alexander polynomial equals `a` (Conway-normalised). No allocation.
  [[nodiscard]] bool alexander_equals(const laurent& a) const noexcept {
    return equals(a, -(row_->alexander_size / 2), row_->alexander_begin, row_->alexander_size,
                  false);
  }

 private:
  static laurent build(int low, std::size_t begin, std::size_t size) {
    std::vector<laurent::coefficient> c(size);
    for (std::size_t i = 0; i < size; ++i) c[i] = detail::knot_table_coefficients[begin + i];
    return laurent::from_coefficients(low, std::move(c));
  }
  static bool equals(const laurent& p, int low, std::size_t begin, std::size_t size,
                     bool inverted) noexcept {
    if (p.is_zero() || p.coefficients().size() != size) return false;
    const int p_low = inverted ? -p.high_exponent() : p.low_exponent();
    if (p_low != low) return false;
    const auto& c = p.coefficients();
    for (std::size_t i = 0; i < size; ++i)
      if (c[inverted ? size - 1 - i : i] != detail::knot_table_coefficients[begin + i])
        return false;
    return true;
  }
  const detail::knot_table_row* row_;
};

/// The whole table, the unknot first, then KnotInfo's order (3_1, 4_1, 5_1, …, 10_165).
template <class = void>
[[nodiscard]] inline std::vector<knot_table_entry> knot_table() {
  std::vector<knot_table_entry> out;
  for (const auto& row : detail::knot_table_rows) out.emplace_back(row);
  return out;
}

/// The table entry named `name` ("3_1", "0_1"), or nullopt. O(table).
template <class = void>
[[nodiscard]] inline std::optional<knot_table_entry> find_knot(std::string_view name) {
  for (const auto& row : detail::knot_table_rows)
    if (row.name == name) return knot_table_entry(row);
  return std::nullopt;
}

/// A table knot whose invariants match.
struct knot_match {
  /// The table name, e.g. "3_1".
  std::string_view name;
  /// false: the knot is the table's knot (KnotInfo's chirality); true: it is its mirror image
  /// (its Jones polynomial is the table's V(1/t)); nullopt: the table knot's V is symmetric,
  /// so these invariants cannot tell the knot from its mirror (the amphichiral knots such as
  /// 4_1, and chiral ones such as 9_42 whose V happens to be symmetric).
  std::optional<bool> mirror;
  friend bool operator==(const knot_match&, const knot_match&) = default;
};

/// Every table knot whose Jones polynomial equals `jones` (V(t)) or `jones`(1/t) (mirror)
/// and whose Conway-normalised Alexander polynomial equals `alexander`, in table order.
///
/// Empty when the knot is not in the table (more than 10 crossings, composite, or not a knot
/// invariant pair at all). More than one entry when the pair does not determine the knot
/// within the table; this happens for {8_16, 10_156}, {10_25, 10_56}, {10_40, 10_103} and for
/// mirror pairs such as 5_1 mirrored / 10_132 and 8_8 mirrored / 10_129 — every candidate is
/// reported, none is preferred. O(table).
template <class = void>
[[nodiscard]] inline std::vector<knot_match> lookup_knot(const laurent& jones,
                                                         const laurent& alexander) {
  std::vector<knot_match> out;
  for (const auto& row : detail::knot_table_rows) {
    const knot_table_entry e(row);
    if (!e.alexander_equals(alexander)) continue;
    const bool direct = e.jones_equals(jones, false);
    const bool inverted = e.jones_equals(jones, true);
    if (!direct && !inverted) continue;
    if (direct && inverted)
      out.push_back({e.name(), std::nullopt});
    else
      out.push_back({e.name(), inverted});
  }
  return out;
}

}  // namespace kpo
