/// @file
/// Closed knot diagrams: an oriented signed Gauss code read cyclically, PD-code import
/// (KnotInfo's convention) and cutting a closed diagram open into a rope's P-data
/// (docs/invariants.md#knot-names).
#pragma once

#include <algorithm>
#include <array>
#include <charconv>
#include <cstddef>
#include <cstdint>
#include <ostream>
#include <span>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "kpo/core/assert.hpp"
#include "kpo/core/error.hpp"
#include "kpo/topology/detail/rotation.hpp"
#include "kpo/topology/pdata.hpp"

namespace kpo {

/// A closed, oriented knot diagram with N = 2M passages 1..N met in this order along the
/// knot, column p holding (σ(p), attr(p)) exactly as in a P-data (docs/topology.md#p-data) — but
/// read cyclically: arc a (1 ≤ a ≤ N) runs from passage a−1 to passage a, and arc 1 from passage N
/// to passage 1. The diagram with no crossings is a circle (the unknot).
///
/// A diagram need not be planar: a Gauss code that only embeds on a surface of higher genus
/// is a *virtual* knot diagram (the virtual closure of a rope can be one). `is_classical()`
/// tells which. The Kauffman bracket is defined for both; the Jones and Alexander
/// polynomials of kpo need classical diagrams.
///
/// A regular value type; `==` compares the codes (not up to rotation).
class closed_diagram {
 public:
  /// The circle (no crossings).
  closed_diagram() = default;

  /// The cyclic reading of validated P-data rows: passage p of the rope is passage p of the
  /// diagram and the two terminal segments become arc 1. This is the *virtual closure*
  /// (docs/invariants.md#closures; join the ends with no new crossings). O(n).
  [[nodiscard]] static closed_diagram join_ends(const pdata& rope) {
    closed_diagram d;
    d.code_ = rope;
    return d;
  }

  /// Builds a diagram from σ and attr rows (as `pdata::from_columns`).
  /// @throws invalid_pdata naming the first offending column.
  [[nodiscard]] static closed_diagram from_columns(std::span<const int> sigma,
                                                   std::span<const int> attr) {
    return join_ends(pdata::from_columns(sigma, attr));
  }

  /// Imports a planar-diagram (PD) code of a knot in the KnotTheory`/KnotInfo convention: each
  /// crossing `[a,b,c,d]` lists its four edge labels counter-clockwise starting with the
  /// incoming under-edge `a`; the under strand runs a→c; the crossing is positive when the
  /// over strand runs d→b and negative when it runs b→d. Orientations are recovered by
  /// walking the knot (so labels need not be consecutive). Passage 1 is the end of the
  /// edge with the smallest label; the empty code is the circle. O(M) plus a label sort.
  /// @throws invalid_input if a label does not occur exactly twice, the walk enters a
  /// crossing through its outgoing under-edge, or the code has more than one component.
  [[nodiscard]] static closed_diagram from_pd(std::span<const std::array<int, 4>> pd) {
    const std::size_t m = pd.size();
    if (m == 0) return {};
    // Each label's two positions (crossing*4 + slot).
    std::vector<std::pair<int, int>> occ;  // (label, position)
    occ.reserve(4 * m);
    for (std::size_t c = 0; c < m; ++c)
      for (int k = 0; k < 4; ++k)
        occ.emplace_back(pd[c][static_cast<std::size_t>(k)], static_cast<int>(4 * c) + k);
    std::sort(occ.begin(), occ.end());
    std::vector<int> other(4 * m, -1);
    for (std::size_t i = 0; i < occ.size();) {
      std::size_t j = i;
      while (j < occ.size() && occ[j].first == occ[i].first) ++j;
      if (j - i != 2)
        detail::raise<invalid_input>("PD code: edge label " + std::to_string(occ[i].first) +
                                     " occurs " + std::to_string(j - i) +
                                     " times (each edge has two ends)");
      other[static_cast<std::size_t>(occ[i].second)] = occ[i + 1].second;
      other[static_cast<std::size_t>(occ[i + 1].second)] = occ[i].second;
      i = j;
    }
    // Walk from crossing 0's incoming under-edge. At slot a (0) leave by c (2); at b (1) or
    // d (3) leave by the opposite slot; slot c is never an entry.
    struct visit {
      int crossing;
      bool upper;
      int sign;
      int in_label;
    };
    std::vector<visit> walk;
    std::vector<char> entered(4 * m, 0), exited(4 * m, 0);
    int pos = 0;  // entry position
    while (!entered[static_cast<std::size_t>(pos)]) {
      const int c = pos / 4, slot = pos % 4;
      const int label = pd[static_cast<std::size_t>(c)][static_cast<std::size_t>(slot)];
      if (slot == 2 || exited[static_cast<std::size_t>(pos)])
        detail::raise<invalid_input>(
            "PD code: the walk enters crossing " + std::to_string(c + 1) + " through edge " +
            std::to_string(label) + ", which is an outgoing edge there (inconsistent orientation)");
      const int exit = 4 * c + (slot + 2) % 4;
      entered[static_cast<std::size_t>(pos)] = 1;
      exited[static_cast<std::size_t>(exit)] = 1;
      const int sign = slot == 0 ? 0 : (slot == 3 ? +1 : -1);
      walk.push_back({c, slot != 0, sign, label});
      pos = other[static_cast<std::size_t>(exit)];
    }
    if (pos != 0 || walk.size() != 2 * m)
      detail::raise<invalid_input>("PD code: the walk from crossing 1 returns after " +
                                   std::to_string(walk.size()) + " of " + std::to_string(2 * m) +
                                   " passages (a link with several components, not a knot)");
    // Signs live on the over passage; copy them to the under passage. Start at the smallest
    // incoming label.
    std::vector<int> sign_of(m, 0), first(m, -1), second(m, -1);
    std::size_t start = 0;
    for (std::size_t i = 0; i < walk.size(); ++i) {
      if (walk[i].upper) sign_of[static_cast<std::size_t>(walk[i].crossing)] = walk[i].sign;
      if (walk[i].in_label < walk[start].in_label) start = i;
    }
    const int n = static_cast<int>(2 * m);
    std::vector<int> sigma(2 * m), attr(2 * m);
    for (int p = 1; p <= n; ++p) {
      const visit& v = walk[(start + static_cast<std::size_t>(p - 1)) % walk.size()];
      const auto c = static_cast<std::size_t>(v.crossing);
      if (first[c] < 0) {
        first[c] = p;
      } else {
        second[c] = p;
        sigma[static_cast<std::size_t>(p - 1)] = first[c];
        sigma[static_cast<std::size_t>(first[c] - 1)] = p;
      }
      attr[static_cast<std::size_t>(p - 1)] =
          attr_code(v.upper ? level::upper : level::lower, sign_of[c]);
    }
    return from_columns(sigma, attr);
  }

  /// Parses a PD code written as nested lists, e.g. `[[1,5,2,4],[3,1,4,6],[5,3,6,2]]` or
  /// `PD[X[1,5,2,4], …]` (any non-digit, non-minus characters separate numbers; every
  /// group of four numbers is one crossing). See `from_pd` for the convention.
  /// @throws invalid_input if the count of numbers is not a multiple of four or the code is
  /// not a knot's (see `from_pd`).
  [[nodiscard]] static closed_diagram parse_pd(std::string_view text) {
    std::vector<int> nums;
    for (std::size_t i = 0; i < text.size();) {
      const char ch = text[i];
      if ((ch >= '0' && ch <= '9') || ch == '-') {
        int v = 0;
        const auto [ptr, ec] = std::from_chars(text.data() + i, text.data() + text.size(), v);
        if (ec != std::errc{})
          detail::raise<invalid_input>("PD code: bad number at character " + std::to_string(i + 1));
        i = static_cast<std::size_t>(ptr - text.data());
        nums.push_back(v);
      } else {
        ++i;
      }
    }
    if (nums.size() % 4 != 0)
      detail::raise<invalid_input>("PD code: " + std::to_string(nums.size()) +
                                   " labels, not a multiple of four");
    std::vector<std::array<int, 4>> pd(nums.size() / 4);
    for (std::size_t c = 0; c < pd.size(); ++c)
      for (std::size_t k = 0; k < 4; ++k) pd[c][k] = nums[4 * c + k];
    return from_pd(pd);
  }

  /// N: the number of passages (twice the number of crossings).
  [[nodiscard]] int size() const noexcept { return code_.size(); }
  /// M: the number of crossings.
  [[nodiscard]] int crossings() const noexcept { return code_.crossings(); }
  /// True for the circle.
  [[nodiscard]] bool empty() const noexcept { return code_.empty(); }
  /// σ(p): the other passage of p's crossing. Precondition: 1 ≤ p ≤ N.
  [[nodiscard]] int sigma(int p) const noexcept { return code_.sigma(p); }
  /// attr(p) in 1..4 (codes of docs/topology.md#p-data). Precondition: 1 ≤ p ≤ N.
  [[nodiscard]] int attr(int p) const noexcept { return code_.attr(p); }
  /// True if passage p is the over passage. Precondition: 1 ≤ p ≤ N.
  [[nodiscard]] bool is_upper(int p) const noexcept { return code_.is_upper(p); }
  /// Sign of passage p's crossing. Precondition: 1 ≤ p ≤ N.
  [[nodiscard]] int sign(int p) const noexcept { return code_.sign(p); }
  /// The writhe (sum of the crossing signs).
  [[nodiscard]] int writhe() const noexcept { return code_.writhe(); }
  /// The columns as a P-data value (the rope obtained by cutting arc 1).
  [[nodiscard]] const pdata& code() const noexcept { return code_; }

  /// True if the diagram is planar (a classical knot diagram): M+2 faces for M ≥ 1 in the
  /// rotation system (docs/invariants.md#planar-map). O(N).
  [[nodiscard]] bool is_classical() const {
    const auto fs = detail::trace_faces(code_.sigma_row(), code_.attr_row(), true);
    return detail::is_spherical(fs, crossings(), true);
  }

  /// Cuts arc `arc` (1 ≤ arc ≤ N) open: the rope starts just before passage `arc` and runs
  /// round to passage arc−1; rope passage i is diagram passage ((arc−2+i) mod N)+1. The
  /// circle cuts into the rope with no crossings (any `arc` ≥ 1 is accepted then). Cutting a
  /// classical diagram gives a realisable P-data whose over and under closures are the
  /// diagram again (up to the cyclic numbering). O(N).
  /// @throws invalid_input if `arc` is out of range.
  [[nodiscard]] pdata cut_open(int arc = 1) const {
    const int n = size();
    if (n == 0) {
      if (arc < 1) detail::raise<invalid_input>("cut_open: arc must be at least 1");
      return {};
    }
    if (arc < 1 || arc > n)
      detail::raise<invalid_input>("cut_open: arc " + std::to_string(arc) + " is not in 1.." +
                                   std::to_string(n));
    const int shift = arc - 1;  // rope passage i = diagram passage i + shift (cyclic)
    std::vector<int> sigma(static_cast<std::size_t>(n));
    std::vector<std::uint8_t> attr(static_cast<std::size_t>(n));
    for (int i = 1; i <= n; ++i) {
      const int p = (i - 1 + shift) % n + 1;
      sigma[static_cast<std::size_t>(i - 1)] = (code_.sigma(p) - 1 - shift + n) % n + 1;
      attr[static_cast<std::size_t>(i - 1)] = static_cast<std::uint8_t>(code_.attr(p));
    }
    return pdata::from_columns_unchecked(std::move(sigma), std::move(attr));
  }

  /// The mirror image (reflection through the projection plane): every over passage becomes
  /// an under passage and every sign flips; the projection is unchanged. O(N).
  [[nodiscard]] closed_diagram mirror() const {
    std::vector<int> sigma(code_.sigma_row());
    std::vector<std::uint8_t> attr(code_.attr_row());
    for (auto& a : attr) a = static_cast<std::uint8_t>(5 - a);  // 1↔4, 2↔3
    closed_diagram d;
    d.code_ = pdata::from_columns_unchecked(std::move(sigma), std::move(attr));
    return d;
  }

  /// The oriented Gauss code of Regina / Andreeva et al. (`+>1 -<2 …`): for each passage, `+`
  /// over or `-` under, `<` when the other strand passes from right to left and `>` when from
  /// left to right, and the crossing's label (crossings numbered 1..M by first visit). Empty
  /// for the circle. O(N).
  [[nodiscard]] std::string oriented_gauss() const {
    std::string out;
    std::vector<int> label(static_cast<std::size_t>(size() + 1), 0);
    int next = 0;
    for (int p = 1; p <= size(); ++p) {
      int& l = label[static_cast<std::size_t>(std::min(p, sigma(p)))];
      if (l == 0) l = ++next;
      // Over with the other strand right→left is +; under with it left→right is +.
      const bool right_to_left = is_upper(p) == (sign(p) > 0);
      if (p > 1) out += ' ';
      out += is_upper(p) ? '+' : '-';
      out += right_to_left ? '<' : '>';
      out += std::to_string(l);
    }
    return out;
  }

  friend bool operator==(const closed_diagram&, const closed_diagram&) = default;

 private:
  pdata code_;
};

/// Writes the two rows σ and attr (the P-data text form of the cyclic code).
template <class = void>
inline std::ostream& operator<<(std::ostream& os, const closed_diagram& d) {
  return os << d.code();
}

}  // namespace kpo
