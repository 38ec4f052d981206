/// @file
/// Fast scans of sparse byte images (internal to the vision layer): zero words are skipped
/// eight pixels at a time, since a rope covers a small part of a frame.
#pragma once

#include <cstdint>
#include <cstring>

#include "kpo/vision/image.hpp"

namespace kpo::detail {

/// Calls f(x, y) for every nonzero pixel of `m` (single channel), in raster order.
template <class F>
inline void for_each_nonzero(const view_u8& m, F&& f) {
  const int w = m.width();
  for (int y = 0; y < m.height(); ++y) {
    const std::uint8_t* r = m.row(y);
    int x = 0;
    while (x < w) {
      if (x + 8 <= w) {
        std::uint64_t word;
        std::memcpy(&word, r + x, sizeof word);
        if (word == 0) {
          x += 8;
          continue;
        }
      }
      if (r[x] != 0) f(x, y);
      ++x;
    }
  }
}

/// The first x ≥ x0 in row `r` (length w) whose pixel is zero (`zero` = true) or nonzero
/// (`zero` = false); w if none. Whole words are skipped where possible.
template <class = void>
[[nodiscard]] inline int find_in_row(const std::uint8_t* r, int x0, int w, bool zero) noexcept {
  int x = x0;
  while (x < w) {
    if (x + 8 <= w) {
      std::uint64_t word;
      std::memcpy(&word, r + x, sizeof word);
      // Skip words that cannot contain what we look for.
      if (!zero && word == 0) {
        x += 8;
        continue;
      }
      if (zero) {
        constexpr std::uint64_t low7 = 0x7F7F7F7F7F7F7F7FULL;
        const std::uint64_t nonzero_bits = (((word & low7) + low7) | word) & ~low7;
        if (nonzero_bits == ~low7) {  // all eight bytes nonzero
          x += 8;
          continue;
        }
      }
    }
    if ((r[x] == 0) == zero) return x;
    ++x;
  }
  return w;
}

}  // namespace kpo::detail
