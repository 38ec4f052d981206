/// @file
/// The 8-neighbour ring of a skeleton pixel and the tracing step (internal to the vision layer).
#pragma once

#include <bit>
#include <cmath>
#include <cstdint>

#include "kpo/vision/image.hpp"
#include "kpo/vision/skeleton_graph.hpp"

namespace kpo::detail {

// Ring positions in Hilditch's order, y down: 0 E, 1 NE, 2 N, 3 NW, 4 W, 5 SW, 6 S, 7 SE.
inline constexpr int ring_dx[8] = {1, 1, 0, -1, -1, -1, 0, 1};
inline constexpr int ring_dy[8] = {0, -1, -1, -1, 0, 1, 1, 1};

/// Whether (x, y) is a skeleton pixel (outside the image: no).
template <class = void>
[[nodiscard]] inline bool on_skeleton(const view_u8& s, int x, int y) noexcept {
  return x >= 0 && y >= 0 && x < s.width() && y < s.height() && s.row(y)[x] != 0;
}

/// Ring code of (x, y): bit i set when ring position i is a skeleton pixel.
template <class = void>
[[nodiscard]] inline unsigned ring_code(const view_u8& s, int x, int y) noexcept {
  unsigned c = 0;
  for (unsigned i = 0; i < 8; ++i)
    if (on_skeleton(s, x + ring_dx[i], y + ring_dy[i])) c |= 1u << i;
  return c;
}

/// Number of 0→1 transitions in the circular sequence of the ring (= number of runs of
/// neighbours; 0 for an isolated pixel and for a full ring).
[[nodiscard]] constexpr int ring_transitions(unsigned code) noexcept {
  const unsigned rot = ((code << 1) | (code >> 7)) & 0xFFu;  // bit i = position i−1
  return std::popcount(code & ~rot & 0xFFu);
}

/// Splits the ring into its runs of consecutive neighbours; returns how many (≤ 4), each as a
/// bit mask of ring positions. A full ring is one run.
template <class = void>
inline int ring_runs(unsigned code, unsigned (&runs)[4]) noexcept {
  code &= 0xFFu;
  if (code == 0) return 0;
  if (code == 0xFFu) {
    runs[0] = 0xFFu;
    return 1;
  }
  int start = 0;
  while ((code >> start) & 1u) ++start;  // a background position
  int n = 0;
  unsigned cur = 0;
  for (int k = 1; k <= 8; ++k) {
    const int i = (start + k) & 7;
    if ((code >> i) & 1u) {
      cur |= 1u << i;
    } else if (cur != 0) {
      if (n < 4) runs[n] = cur;
      ++n;
      cur = 0;
    }
  }
  if (cur != 0) {
    if (n < 4) runs[n] = cur;
    ++n;
  }
  return n < 4 ? n : 4;
}

/// Ring position of the neighbour (dx, dy), or −1 if it is not a neighbour.
[[nodiscard]] constexpr int ring_index(int dx, int dy) noexcept {
  for (int i = 0; i < 8; ++i)
    if (ring_dx[i] == dx && ring_dy[i] == dy) return i;
  return -1;
}

/// Length of the step between two 8-adjacent pixels (1 or √2).
template <class = void>
[[nodiscard]] inline double step_length(const pixel_pos& a, const pixel_pos& b) noexcept {
  return (a.x != b.x && a.y != b.y) ? 1.4142135623730951 : 1.0;
}

}  // namespace kpo::detail
