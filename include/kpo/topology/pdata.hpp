/// @file
/// P-data: the topological state of an open rope, a signed Gauss code (docs/topology.md#p-data,
/// thesis §3.1).
#pragma once

#include <algorithm>
#include <charconv>
#include <cstddef>
#include <cstdint>
#include <functional>
#include <ostream>
#include <span>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "kpo/core/assert.hpp"
#include "kpo/core/error.hpp"
#include "kpo/topology/detail/printable.hpp"

namespace kpo {

/// Vertical position of a passage: the rope passes over (`upper`) or under (`lower`).
enum class level : std::uint8_t { upper = 0, lower = 1 };

/// The other vertical position.
[[nodiscard]] constexpr level opposite(level v) noexcept {
  return v == level::upper ? level::lower : level::upper;
}

/// Cross attribute (docs/topology.md#p-data): 1 = upper/−, 2 = lower/−, 3 = upper/+, 4 = lower/+.
[[nodiscard]] constexpr int attr_code(level v, int sign) noexcept {
  return (sign > 0 ? 3 : 1) + (v == level::lower ? 1 : 0);
}
/// Vertical position encoded by a cross attribute in 1..4.
[[nodiscard]] constexpr level attr_level(int attr) noexcept {
  return (attr % 2 == 1) ? level::upper : level::lower;
}
/// Sign (+1 or −1) encoded by a cross attribute in 1..4.
[[nodiscard]] constexpr int attr_sign(int attr) noexcept { return attr >= 3 ? 1 : -1; }

/// The most columns (passages) a P-data read from input may have: 2^20, i.e. 524 288
/// crossings — far beyond any rope on a table, small enough that reading, validating and the
/// O(n) algorithms stay quick. `parse` and `from_columns` refuse more by name before
/// allocating for them (docs/limits.md).
inline constexpr int pdata_max_columns = 1 << 20;

/// The P-data of a rope with m crossings: n = 2m passages numbered 1..n from the start
/// terminal; column p holds (p, σ(p), attr(p)).
///
/// Invariants (established once by `from_columns`/`parse`, docs/topology.md#p-data): σ is a
/// fixed-point-free involution of 1..n, exactly one passage of each crossing is upper, and both
/// passages of a crossing carry the same sign. Segment s (1 ≤ s ≤ n+1) runs from passage s−1 to
/// passage s; passage 0 is the start terminal, passage n+1 the end terminal.
///
/// A regular value type: copyable, `==` compares states, `std::hash<pdata>` hashes them.
class pdata {
 public:
  /// The state with no crossings.
  pdata() = default;

  /// Builds and validates a P-data from its σ and attr rows (`sigma[p-1]` = σ(p)).
  /// @throws invalid_pdata naming the first offending column and why.
  /// Complexity: O(n).
  [[nodiscard]] static pdata from_columns(std::span<const int> sigma, std::span<const int> attr) {
    if (sigma.size() != attr.size())
      detail::raise<invalid_pdata>("P-data: sigma row has " + std::to_string(sigma.size()) +
                                   " columns but attr row has " + std::to_string(attr.size()));
    check_size(sigma.size());
    pdata p;
    p.sigma_.assign(sigma.begin(), sigma.end());
    p.attr_.reserve(attr.size());
    for (std::size_t c = 0; c < attr.size(); ++c) {
      if (attr[c] < 1 || attr[c] > 4)
        detail::raise<invalid_pdata>("P-data column " + std::to_string(c + 1) + ": attr " +
                                     std::to_string(attr[c]) + " is not in 1..4");
      p.attr_.push_back(static_cast<std::uint8_t>(attr[c]));
    }
    p.validate();
    return p;
  }

  /// Like `from_columns` but also checks that the id row is exactly 1..n.
  /// @throws invalid_pdata naming the first offending column.
  [[nodiscard]] static pdata from_rows(std::span<const int> ids, std::span<const int> sigma,
                                       std::span<const int> attr) {
    if (ids.size() != sigma.size() || ids.size() != attr.size())
      detail::raise<invalid_pdata>("P-data: rows of different lengths (ids " +
                                   std::to_string(ids.size()) + ", sigma " +
                                   std::to_string(sigma.size()) + ", attr " +
                                   std::to_string(attr.size()) + ")");
    for (std::size_t c = 0; c < ids.size(); ++c)
      if (ids[c] != static_cast<int>(c + 1))
        detail::raise<invalid_pdata>("P-data column " + std::to_string(c + 1) + ": id is " +
                                     std::to_string(ids[c]) + ", expected " +
                                     std::to_string(c + 1) + " (ids must be 1..n in order)");
    return from_columns(sigma, attr);
  }

  /// Parses the three-row text form of the thesis' Fig. 3.3 (ids, σ, attr; integers separated
  /// by blanks). Lines whose first non-blank character is `#` and blank lines are ignored; no
  /// data rows at all is the state with no crossings.
  /// @throws invalid_pdata naming the row and column of the first problem.
  [[nodiscard]] static pdata parse(std::string_view text) {
    std::vector<std::vector<int>> rows;
    std::size_t line_no = 0;
    while (!text.empty()) {
      const std::size_t eol = text.find('\n');
      std::string_view line = text.substr(0, eol);
      text = eol == std::string_view::npos ? std::string_view{} : text.substr(eol + 1);
      ++line_no;
      const std::size_t first = line.find_first_not_of(" \t\r");
      if (first == std::string_view::npos || line[first] == '#') continue;
      if (rows.size() == 3)
        detail::raise<invalid_pdata>("P-data line " + std::to_string(line_no) +
                                     ": more than three data rows");
      std::vector<int>& row = rows.emplace_back();
      std::size_t pos = first;
      while (pos < line.size()) {
        const std::size_t end = std::min(line.find_first_of(" \t\r", pos), line.size());
        const std::string_view tok = line.substr(pos, end - pos);
        int value = 0;
        const auto [ptr, ec] = std::from_chars(tok.data(), tok.data() + tok.size(), value);
        if (ec != std::errc{} || ptr != tok.data() + tok.size())
          detail::raise<invalid_pdata>("P-data row " + std::to_string(rows.size()) +
                                       ", column " + std::to_string(row.size() + 1) + ": '" +
                                       detail::printable(tok) + "' is not an integer");
        if (row.size() == static_cast<std::size_t>(pdata_max_columns)) check_size(row.size() + 1);
        row.push_back(value);
        pos = line.find_first_not_of(" \t\r", end);
        if (pos == std::string_view::npos) break;
      }
    }
    if (rows.empty()) return pdata{};
    if (rows.size() != 3)
      detail::raise<invalid_pdata>("P-data: expected three data rows (ids, sigma, attr), got " +
                                   std::to_string(rows.size()));
    for (int r = 1; r < 3; ++r)
      if (rows[static_cast<std::size_t>(r)].size() != rows[0].size()) {
        const std::size_t shorter =
            std::min(rows[static_cast<std::size_t>(r)].size(), rows[0].size());
        detail::raise<invalid_pdata>(
            "P-data column " + std::to_string(shorter + 1) + ": row " + std::to_string(r + 1) +
            " has " + std::to_string(rows[static_cast<std::size_t>(r)].size()) +
            " columns but row 1 has " + std::to_string(rows[0].size()));
      }
    return from_rows(rows[0], rows[1], rows[2]);
  }

  /// Builds a P-data without validation. Precondition: the invariants hold (checked by
  /// `KPO_ASSERT` in dev builds). For the library's own moves, which preserve them.
  [[nodiscard]] static pdata from_columns_unchecked(std::vector<int> sigma,
                                                    std::vector<std::uint8_t> attr) {
    pdata p;
    p.sigma_ = std::move(sigma);
    p.attr_ = std::move(attr);
#if defined(KPO_ENABLE_ASSERTS) || !defined(NDEBUG)
    p.validate();
#endif
    return p;
  }

  /// The three-row text form, each row ending in a newline (round-trips with `parse`).
  [[nodiscard]] std::string to_string() const {
    std::string out;
    out.reserve(sigma_.size() * 9 + 3);
    for (std::size_t c = 0; c < sigma_.size(); ++c) {
      if (c) out += ' ';
      out += std::to_string(c + 1);
    }
    out += '\n';
    for (std::size_t c = 0; c < sigma_.size(); ++c) {
      if (c) out += ' ';
      out += std::to_string(sigma_[c]);
    }
    out += '\n';
    for (std::size_t c = 0; c < attr_.size(); ++c) {
      if (c) out += ' ';
      out += static_cast<char>('0' + attr_[c]);
    }
    out += '\n';
    return out;
  }

  /// n: the number of passages (columns), twice the number of crossings.
  [[nodiscard]] int size() const noexcept { return static_cast<int>(sigma_.size()); }
  /// m = n/2: the number of crossings.
  [[nodiscard]] int crossings() const noexcept { return size() / 2; }
  /// n+1: the number of segments (segment 1 and n+1 are the terminal segments).
  [[nodiscard]] int segments() const noexcept { return size() + 1; }
  /// True for the state with no crossings.
  [[nodiscard]] bool empty() const noexcept { return sigma_.empty(); }

  /// σ(p): the other passage of p's crossing. Precondition: 1 ≤ p ≤ n.
  [[nodiscard]] int sigma(int p) const noexcept {
    KPO_ASSERT(p >= 1 && p <= size(), "passage out of range");
    return sigma_[static_cast<std::size_t>(p - 1)];
  }
  /// attr(p) in 1..4. Precondition: 1 ≤ p ≤ n.
  [[nodiscard]] int attr(int p) const noexcept {
    KPO_ASSERT(p >= 1 && p <= size(), "passage out of range");
    return attr_[static_cast<std::size_t>(p - 1)];
  }
  /// Vertical position of passage p. Precondition: 1 ≤ p ≤ n.
  [[nodiscard]] level vertical(int p) const noexcept { return attr_level(attr(p)); }
  /// True if passage p is the upper passage of its crossing. Precondition: 1 ≤ p ≤ n.
  [[nodiscard]] bool is_upper(int p) const noexcept { return vertical(p) == level::upper; }
  /// Sign (+1/−1) of passage p's crossing. Precondition: 1 ≤ p ≤ n.
  [[nodiscard]] int sign(int p) const noexcept { return attr_sign(attr(p)); }

  /// The σ row (`sigma_row()[p-1]` = σ(p)).
  [[nodiscard]] const std::vector<int>& sigma_row() const noexcept { return sigma_; }
  /// The attr row (`attr_row()[p-1]` = attr(p)).
  [[nodiscard]] const std::vector<std::uint8_t>& attr_row() const noexcept { return attr_; }

  /// The same rope traced from the other end (docs/topology.md#reversal): σ'(p) = n+1−σ(n+1−p),
  /// attr'(p) = attr(n+1−p). An involution. Complexity: O(n).
  [[nodiscard]] pdata reversed() const {
    const int n = size();
    pdata r;
    r.sigma_.resize(sigma_.size());
    r.attr_.resize(attr_.size());
    for (int p = 1; p <= n; ++p) {
      const auto dst = static_cast<std::size_t>(p - 1);
      const auto src = static_cast<std::size_t>(n - p);
      r.sigma_[dst] = n + 1 - sigma_[src];
      r.attr_[dst] = attr_[src];
    }
    return r;
  }

  /// The writhe: the sum of the crossing signs. Complexity: O(n).
  [[nodiscard]] int writhe() const noexcept {
    int w = 0;
    for (std::uint8_t a : attr_) w += attr_sign(a);
    return w / 2;
  }

  friend bool operator==(const pdata&, const pdata&) = default;

 /// Throws invalid_pdata if n columns are more than `pdata_max_columns`.
  static void check_size(std::size_t n) {
    if (n > static_cast<std::size_t>(pdata_max_columns))
      detail::raise<invalid_pdata>("P-data: " + std::to_string(n) +
                                   " columns are more than the limit of " +
                                   std::to_string(pdata_max_columns) + " (docs/limits.md)");
  }

 private:
  void validate() const {
    const int n = size();
    if (n % 2 != 0)
      detail::raise<invalid_pdata>("P-data column " + std::to_string(n) + ": odd number of " +
                                   "columns (" + std::to_string(n) +
                                   "), but every crossing has two passages");
    for (int p = 1; p <= n; ++p) {
      const int q = sigma_[static_cast<std::size_t>(p - 1)];
      const std::string col = "P-data column " + std::to_string(p) + ": ";
      if (q < 1 || q > n)
        detail::raise<invalid_pdata>(col + "sigma " + std::to_string(q) + " is not in 1.." +
                                     std::to_string(n));
      if (q == p)
        detail::raise<invalid_pdata>(col + "sigma(" + std::to_string(p) + ") = " +
                                     std::to_string(p) + " is a fixed point");
      const int back = sigma_[static_cast<std::size_t>(q - 1)];
      if (back != p)
        detail::raise<invalid_pdata>(col + "sigma(" + std::to_string(p) + ") = " +
                                     std::to_string(q) + " but sigma(" + std::to_string(q) +
                                     ") = " + std::to_string(back) + " (not an involution)");
      const int a = attr_[static_cast<std::size_t>(p - 1)];
      if (a < 1 || a > 4)
        detail::raise<invalid_pdata>(col + "attr " + std::to_string(a) + " is not in 1..4");
      const int b = attr_[static_cast<std::size_t>(q - 1)];
      if (attr_level(a) == attr_level(b))
        detail::raise<invalid_pdata>(col + "passages " + std::to_string(p) + " and " +
                                     std::to_string(q) + " are both " +
                                     (attr_level(a) == level::upper ? "upper" : "lower"));
      if (attr_sign(a) != attr_sign(b))
        detail::raise<invalid_pdata>(col + "passages " + std::to_string(p) + " and " +
                                     std::to_string(q) +
                                     " of one crossing carry different signs");
    }
  }

  std::vector<int> sigma_;
  std::vector<std::uint8_t> attr_;
};

/// Writes the three-row text form.
template <class = void>
inline std::ostream& operator<<(std::ostream& os, const pdata& p) { return os << p.to_string(); }

}  // namespace kpo

/// Hash of a P-data (both rows), for unordered containers of states.
template <>
struct std::hash<kpo::pdata> {
  std::size_t operator()(const kpo::pdata& p) const noexcept {
    std::uint64_t h = 1469598103934665603ull;  // FNV-1a over (σ, attr) pairs
    for (std::size_t c = 0; c < p.sigma_row().size(); ++c) {
      h ^= static_cast<std::uint64_t>(static_cast<std::uint32_t>(p.sigma_row()[c])) << 3 |
           p.attr_row()[c];
      h *= 1099511628211ull;
    }
    return static_cast<std::size_t>(h);
  }
};
