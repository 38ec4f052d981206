/// @file
/// Closures of an open rope into a closed knot diagram: virtual, over, under
/// (docs/invariants.md#closures).
#pragma once

#include <cstddef>
#include <cstdint>
#include <string_view>
#include <vector>

#include "kpo/core/assert.hpp"
#include "kpo/core/error.hpp"
#include "kpo/topology/closed_diagram.hpp"
#include "kpo/topology/pdata.hpp"
#include "kpo/topology/planar_map.hpp"

namespace kpo {

/// How the two ends of a rope are joined (docs/invariants.md).
enum class closure_kind {
  /// Join the ends with no new crossings; the result may be a virtual knot diagram.
  virtual_join,
  /// Lift the ends high and join them: the closing arc passes over every edge it crosses.
  over,
  /// Push the ends down and join them: the closing arc passes under every edge it crosses.
  under,
};

/// "virtual", "over" or "under".
[[nodiscard]] constexpr std::string_view to_string(closure_kind k) noexcept {
  switch (k) {
    case closure_kind::virtual_join:
      return "virtual";
    case closure_kind::over:
      return "over";
    case closure_kind::under:
      return "under";
  }
  return "?";
}

/// The virtual closure: the rope's Gauss code read cyclically (no new crossings). Rope
/// passage p is diagram passage p. O(n).
template <class = void>
[[nodiscard]] inline closed_diagram virtual_closure(const pdata& rope) {
  return closed_diagram::join_ends(rope);
}

/// The over (`kind` = over) or under closure of a realisable rope (docs/invariants.md): a closing
/// arc runs from the end terminal's face to the start terminal's face through the fewest edges
/// (`planar_map::dual_route`) and passes over (under) every segment it crosses. Crossing a
/// segment from the face on its left to the face on its right makes a `+` crossing for the
/// over-closure and a `−` crossing for the under-closure. The knot type does not depend on
/// the route. The result is classical (planar).
///
/// Numbering: the diagram's passages are the rope's, in rope order, with one new passage
/// inserted in each crossed segment, followed by the closing arc's passages from the end
/// terminal to the start terminal. O(n).
/// @throws invalid_pdata if the rope is not realisable (the over/under closure is defined
/// for ropes on a table only); invalid_input if `kind` is virtual_join.
template <class = void>
[[nodiscard]] inline closed_diagram close(const pdata& rope, closure_kind kind) {
  if (kind == closure_kind::virtual_join) return virtual_closure(rope);
  const planar_map map(rope);
  if (!map.is_realisable())
    detail::raise<invalid_pdata>("P-data is not realisable (" + std::to_string(map.faces()) +
                                 " faces, a rope with " + std::to_string(rope.crossings()) +
                                 " crossings on a table has " +
                                 std::to_string(rope.crossings() + 1) + "): its " +
                                 std::string(to_string(kind)) + " closure is undefined");
  const std::vector<int> route = map.dual_route(map.end_face(), map.start_face());
  const int n = rope.size();
  const int r = static_cast<int>(route.size());
  const bool over = kind == closure_kind::over;
  // crossed[s] = index (0-based along the closing arc) of the crossing on segment s, or -1.
  std::vector<int> crossed(static_cast<std::size_t>(n + 2), -1);
  for (int i = 0; i < r; ++i) {
    const int s = planar_map::dart_segment(route[static_cast<std::size_t>(i)]);
    KPO_ASSERT(crossed[static_cast<std::size_t>(s)] < 0, "a shortest route crosses a segment once");
    crossed[static_cast<std::size_t>(s)] = i;
  }
  const int total = n + 2 * r;
  std::vector<int> new_id(static_cast<std::size_t>(n + 1), 0);  // rope passage -> diagram passage
  std::vector<int> rope_pos(static_cast<std::size_t>(r), 0);    // closing crossing -> rope passage
  int next = 1;
  for (int s = 1; s <= n + 1; ++s) {
    if (const int i = crossed[static_cast<std::size_t>(s)]; i >= 0)
      rope_pos[static_cast<std::size_t>(i)] = next++;
    if (s <= n) new_id[static_cast<std::size_t>(s)] = next++;
  }
  KPO_ASSERT(next == n + r + 1, "every closing crossing sits on one segment");
  std::vector<int> sigma(static_cast<std::size_t>(total));
  std::vector<std::uint8_t> attr(static_cast<std::size_t>(total));
  for (int p = 1; p <= n; ++p) {
    const auto q = static_cast<std::size_t>(new_id[static_cast<std::size_t>(p)] - 1);
    sigma[q] = new_id[static_cast<std::size_t>(rope.sigma(p))];
    attr[q] = static_cast<std::uint8_t>(rope.attr(p));
  }
  for (int i = 0; i < r; ++i) {
    const int d = route[static_cast<std::size_t>(i)];
    const int sign = (planar_map::is_forward(d) ? 1 : -1) * (over ? 1 : -1);
    const int on_rope = rope_pos[static_cast<std::size_t>(i)];
    const int on_arc = n + r + 1 + i;
    sigma[static_cast<std::size_t>(on_rope - 1)] = on_arc;
    sigma[static_cast<std::size_t>(on_arc - 1)] = on_rope;
    attr[static_cast<std::size_t>(on_arc - 1)] =
        static_cast<std::uint8_t>(attr_code(over ? level::upper : level::lower, sign));
    attr[static_cast<std::size_t>(on_rope - 1)] =
        static_cast<std::uint8_t>(attr_code(over ? level::lower : level::upper, sign));
  }
  const closed_diagram out =
      closed_diagram::join_ends(pdata::from_columns_unchecked(std::move(sigma), std::move(attr)));
  KPO_ASSERT(out.is_classical(), "an over/under closure is planar");
  return out;
}

/// The over closure of a realisable rope: `close(rope, closure_kind::over)`.
/// @throws invalid_pdata if the rope is not realisable.
template <class = void>
[[nodiscard]] inline closed_diagram over_closure(const pdata& rope) {
  return close(rope, closure_kind::over);
}

/// The under closure of a realisable rope: `close(rope, closure_kind::under)`.
/// @throws invalid_pdata if the rope is not realisable.
template <class = void>
[[nodiscard]] inline closed_diagram under_closure(const pdata& rope) {
  return close(rope, closure_kind::under);
}

/// The mirror image of a rope: every sign flips and over/under swap (attr 1↔4, 2↔3). A
/// realisable rope stays realisable; its over closure is the mirror of the original's under
/// closure, so V_over(mirror)(t) = V_under(1/t). O(n).
template <class = void>
[[nodiscard]] inline pdata mirror(const pdata& rope) {
  return virtual_closure(rope).mirror().code();
}

}  // namespace kpo
