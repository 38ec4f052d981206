/// @file
/// The measured rope width in pixels, from which every threshold of the vision pipeline is
/// derived (docs/vision.md: thresholds scale with the rope width, never fixed pixel counts).
#pragma once

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <string>
#include <vector>

#include "kpo/core/error.hpp"
#include "kpo/vision/detail/distance.hpp"
#include "kpo/vision/detail/scan.hpp"
#include "kpo/vision/image.hpp"

namespace kpo {

/// A distance map of a mask: the 5-7-11 chamfer distance of every pixel to the nearest
/// background pixel, which the width estimates read. Reusable across frames.
struct distance_map {
  int width = 0;
  int height = 0;
  /// Fifths of a pixel, with a two-pixel frame: pixel (x, y) at (y+2)·(width+4) + x+2.
  std::vector<std::uint16_t> dist;
  std::vector<detail::pixel_run> runs;  ///< scratch: the mask's foreground runs

  /// Index of pixel (x, y) in `dist`.
  template <class = void>
  [[nodiscard]] std::size_t index(int x, int y) const noexcept {
    return static_cast<std::size_t>(y + detail::chamfer_frame) *
               static_cast<std::size_t>(width + 2 * detail::chamfer_frame) +
           static_cast<std::size_t>(x + detail::chamfer_frame);
  }
  /// Distance (pixels) of pixel (x, y) to the nearest background pixel; 0 on background.
  /// Precondition: (x, y) in the image.
  template <class = void>
  [[nodiscard]] double at(int x, int y) const noexcept {
    return dist[index(x, y)] / static_cast<double>(detail::chamfer_unit);
  }
};

/// Computes the distance map of `mask` (nonzero = rope). Complexity O(W·H/8 + rope pixels).
/// @throws invalid_image if the mask is not single-channel.
template <class = void>
inline void compute_distance_map(const view_u8& mask, distance_map& out) {
  if (mask.channels() != 1)
    detail::raise<invalid_image>("distance map: the mask has " + std::to_string(mask.channels()) +
                                 " channels (expected 1)");
  out.width = mask.width();
  out.height = mask.height();
  detail::chamfer_distance(mask, out.dist, out.runs);
}

namespace detail {
// Width of a band whose centre line lies `d` pixels from the background: the nearest
// background pixel centre is between w/2 and w/2 + 1 away, on average w/2 + 1/2 for a band
// at a random angle — and a band drawn as every pixel centre within r of a curve (w = 2r + 1
// pixels across when axis-aligned) has it at r + 1/2 on average.
template <class = void>
[[nodiscard]] inline double width_from_centre_distance(double d) noexcept { return 2.0 * d; }

template <class = void>
[[nodiscard]] inline double median_of(std::vector<std::uint16_t>& v) {
  const auto mid = v.begin() + static_cast<std::ptrdiff_t>(v.size() / 2);
  std::nth_element(v.begin(), mid, v.end());
  return *mid / static_cast<double>(chamfer_unit);
}
}  // namespace detail

/// Rope width (pixels) estimated from the mask alone: twice the median distance of the ridge
/// pixels (pixels at least as far from the background as their four neighbours) — the centre
/// line of every band. Returns 0 for an empty mask. Robust to noise blobs and pinholes as long
/// as the rope has most of the ridge. Complexity O(W·H/4 + rope pixels).
template <class = void>
[[nodiscard]] inline double estimate_rope_width(const distance_map& dm) {
  std::vector<std::uint16_t> ridge;
  const std::ptrdiff_t W = dm.width + 2 * detail::chamfer_frame;
  for (int y = 0; y < dm.height; ++y) {
    const std::uint16_t* d = dm.dist.data() + dm.index(0, y);
    for (int x = 0; x < dm.width; ++x) {
      if (x + 4 <= dm.width) {
        std::uint64_t word;
        std::memcpy(&word, d + x, sizeof word);
        if (word == 0) {
          x += 3;
          continue;
        }
      }
      const std::uint16_t v = d[x];
      if (v == 0) continue;
      if (v >= d[x - 1] && v >= d[x + 1] && v >= d[x - W] && v >= d[x + W]) ridge.push_back(v);
    }
  }
  if (ridge.empty()) return 0.0;
  return detail::width_from_centre_distance(detail::median_of(ridge));
}

/// Rope width (pixels) measured along a skeleton of the mask: twice the median, over skeleton
/// pixels, of the largest distance to the background in the pixel's 3×3 neighbourhood (a
/// skeleton may run a pixel off the exact centre line). Returns 0 if the skeleton is empty.
/// Complexity O(W·H/8 + skeleton pixels).
/// @throws invalid_image if the skeleton's size differs from the distance map's.
template <class = void>
[[nodiscard]] inline double measure_rope_width(const distance_map& dm, const view_u8& skeleton) {
  if (skeleton.width() != dm.width || skeleton.height() != dm.height)
    detail::raise<invalid_image>("rope width: skeleton and distance map sizes differ");
  std::vector<std::uint16_t> on;
  const std::ptrdiff_t W = dm.width + 2 * detail::chamfer_frame;
  detail::for_each_nonzero(skeleton, [&](int x, int y) {
    const std::uint16_t* c = dm.dist.data() + dm.index(x, y);
    std::uint16_t best = 0;
    for (const std::uint16_t* r : {c - W, c, c + W}) best = std::max({best, r[-1], r[0], r[1]});
    on.push_back(best);
  });
  if (on.empty()) return 0.0;
  return detail::width_from_centre_distance(detail::median_of(on));
}

}  // namespace kpo
