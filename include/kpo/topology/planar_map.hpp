/// @file
/// The planar map of a rope's P-data (docs/invariants.md#planar-map): rotation system, darts,
/// faces, realisability.
#pragma once

#include <algorithm>
#include <cstddef>
#include <span>
#include <vector>

#include "kpo/core/assert.hpp"
#include "kpo/core/error.hpp"
#include "kpo/topology/detail/rotation.hpp"
#include "kpo/topology/pdata.hpp"

namespace kpo {

/// The map that a P-data's rotation system draws on the sphere (docs/invariants.md#planar-map).
///
/// Vertices: the m crossings and the two terminals (degree 1). Edges: the segments 1..n+1.
/// Every segment s has two *darts* (directed sides): `forward_dart(s)` along the rope's
/// tracing direction and `backward_dart(s)` against it. At a crossing with upper strand
/// direction u and lower l, the counter-clockwise order of the half-edges is
/// `u_out, l_out, u_in, l_in` for sign + and `u_out, l_in, u_in, l_out` for sign −.
/// Faces are traced keeping the face on the left of each dart, so `left_face(s)` is the face
/// of `forward_dart(s)` and `right_face(s)` that of `backward_dart(s)`.
///
/// The P-data is realisable by a rope on a table iff the map has m+1 faces (Euler with
/// V = m+2, E = 2m+1). For non-realisable (virtual) input the faces are those of the
/// rotation system's surface of higher genus: every query still answers, but routes and
/// face-sharing then describe that surface, not a table.
///
/// Construction O(n); every query O(1) or O(size of the answer) unless noted.
class planar_map {
 public:
  /// Builds the map of `p`. O(n).
  explicit planar_map(const pdata& p)
      : crossings_(p.crossings()), fs_(detail::trace_faces(p.sigma_row(), p.attr_row(), false)) {}

  /// Dart id of segment s traversed along the rope. Precondition: 1 ≤ s ≤ n+1.
  [[nodiscard]] static constexpr int forward_dart(int s) noexcept { return 2 * (s - 1); }
  /// Dart id of segment s traversed against the rope. Precondition: 1 ≤ s ≤ n+1.
  [[nodiscard]] static constexpr int backward_dart(int s) noexcept { return 2 * (s - 1) + 1; }
  /// The segment a dart belongs to.
  [[nodiscard]] static constexpr int dart_segment(int d) noexcept { return d / 2 + 1; }
  /// True for a forward dart.
  [[nodiscard]] static constexpr bool is_forward(int d) noexcept { return d % 2 == 0; }
  /// The same segment in the other direction.
  [[nodiscard]] static constexpr int twin(int d) noexcept { return d ^ 1; }

  /// Number of crossings m.
  [[nodiscard]] int crossings() const noexcept { return crossings_; }
  /// Number of segments n+1.
  [[nodiscard]] int segments() const noexcept { return fs_.edges; }
  /// Number of darts 2(n+1).
  [[nodiscard]] int darts() const noexcept { return 2 * fs_.edges; }
  /// Number of faces.
  [[nodiscard]] int faces() const noexcept { return fs_.faces; }
  /// True iff the P-data can be laid out by a rope on a table: exactly m+1 faces.
  [[nodiscard]] bool is_realisable() const noexcept {
    return detail::is_spherical(fs_, crossings_, false);
  }

  /// The face on the left of dart d.
  [[nodiscard]] int face_of(int d) const noexcept {
    KPO_ASSERT(d >= 0 && d < darts(), "dart out of range");
    return fs_.face_of[static_cast<std::size_t>(d)];
  }
  /// The next dart along d's face (face on the left).
  [[nodiscard]] int next_in_face(int d) const noexcept {
    KPO_ASSERT(d >= 0 && d < darts(), "dart out of range");
    return fs_.face_next[static_cast<std::size_t>(d)];
  }
  /// The face on the left of segment s (as the rope runs). Precondition: 1 ≤ s ≤ n+1.
  [[nodiscard]] int left_face(int s) const noexcept { return face_of(forward_dart(s)); }
  /// The face on the right of segment s. Precondition: 1 ≤ s ≤ n+1.
  [[nodiscard]] int right_face(int s) const noexcept { return face_of(backward_dart(s)); }
  /// The face containing the start terminal (the face round the tip of segment 1).
  [[nodiscard]] int start_face() const noexcept { return face_of(forward_dart(1)); }
  /// The face containing the end terminal (the face round the tip of segment n+1).
  [[nodiscard]] int end_face() const noexcept { return face_of(backward_dart(segments())); }

  /// The darts bounding face f, in boundary order (face on their left).
  /// Precondition: 0 ≤ f < faces().
  [[nodiscard]] std::span<const int> face_darts(int f) const noexcept {
    KPO_ASSERT(f >= 0 && f < faces(), "face out of range");
    const auto b = static_cast<std::size_t>(fs_.face_begin[static_cast<std::size_t>(f)]);
    const auto e = static_cast<std::size_t>(fs_.face_begin[static_cast<std::size_t>(f) + 1]);
    return std::span<const int>(fs_.face_darts).subspan(b, e - b);
  }

  /// The distinct segments on face f's boundary, increasing. O(size of the face).
  [[nodiscard]] std::vector<int> face_segments(int f) const {
    std::vector<int> out;
    for (int d : face_darts(f)) out.push_back(dart_segment(d));
    std::sort(out.begin(), out.end());
    out.erase(std::unique(out.begin(), out.end()), out.end());
    return out;
  }

  /// True if segments s and u lie on a common face (a segment always shares a face with
  /// itself). Preconditions: 1 ≤ s, u ≤ n+1. O(1).
  [[nodiscard]] bool share_face(int s, int u) const noexcept {
    const int a1 = left_face(s), a2 = right_face(s);
    const int b1 = left_face(u), b2 = right_face(u);
    return a1 == b1 || a1 == b2 || a2 == b1 || a2 == b2;
  }

  /// A shortest route in the dual graph from face `from` to face `to`: the darts crossed,
  /// in order, each from its left face (the current one) to its right face. Breadth-first
  /// search visiting darts in id order, so the route is deterministic. Empty when
  /// from = to. O(n). Preconditions: 0 ≤ from, to < faces().
  [[nodiscard]] std::vector<int> dual_route(int from, int to) const {
    const auto F = static_cast<std::size_t>(faces());
    std::vector<int> via(F, -1);  // dart crossed to reach the face
    std::vector<char> seen(F, 0);
    std::vector<int> queue{from};
    seen[static_cast<std::size_t>(from)] = 1;
    for (std::size_t qi = 0; qi < queue.size() && !seen[static_cast<std::size_t>(to)]; ++qi) {
      const int f = queue[qi];
      for (int d : face_darts(f)) {
        const int g = face_of(twin(d));
        if (seen[static_cast<std::size_t>(g)]) continue;
        seen[static_cast<std::size_t>(g)] = 1;
        via[static_cast<std::size_t>(g)] = d;
        queue.push_back(g);
      }
    }
    KPO_ASSERT(seen[static_cast<std::size_t>(to)], "dual graph is connected");
    std::vector<int> route;
    for (int f = to; f != from;) {
      const int d = via[static_cast<std::size_t>(f)];
      route.push_back(d);
      f = face_of(d);
    }
    std::reverse(route.begin(), route.end());
    return route;
  }

 private:
  int crossings_;
  detail::face_structure fs_;
};

/// True iff the P-data is realisable by a rope on a table (docs/invariants.md#planar-map: m+1
/// faces). O(n).
template <class = void>
[[nodiscard]] inline bool is_realisable(const pdata& p) {
  const auto fs = detail::trace_faces(p.sigma_row(), p.attr_row(), false);
  return detail::is_spherical(fs, p.crossings(), false);
}

}  // namespace kpo
