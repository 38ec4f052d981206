/// @file
/// Stage 9 of the vision pipeline (docs/vision.md, thesis §5.2.2 "vertical position extraction"):
/// which strand of each crossing is on top, from the height image.
#pragma once

#include <Eigen/Core>
#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "kpo/core/error.hpp"
#include "kpo/vision/image.hpp"
#include "kpo/vision/reorder.hpp"

namespace kpo {

/// Sampling of stage 9, as multiples of the rope width w.
struct vertical_options {
  /// Gap between the other strand's edge and the first sample: samples start at
  /// (w/2)/|sin θ| + gap·w from the crossing's centre along each strand (θ the crossing angle),
  /// i.e. just outside the patch where the two strands overlap.
  double gap = 0.25;
  /// Length of the stretch sampled on each side of the crossing.
  double stretch = 1.5;
  /// Radius of the disc of height pixels read around each chain point.
  double radius = 0.25;
  /// The smallest difference between the two strands' median heights, in height-image units,
  /// that decides which is on top; a smaller one is rejected by name ("cannot tell which strand
  /// is on top") rather than guessed — noise decides a near-tie, and a near-tie is what two
  /// strands lying side by side give where a contact band was taken for a shallow crossing.
  /// `vertical_positions` reads only this; `extract_kdata` raises it to `min_lift` rope widths.
  double min_difference = 0;
  /// The same as a fraction of the rope width (a strand lying over another is lifted by about
  /// its thickness), turned into height units by `extract_kdata` through the camera. The
  /// acceptance counts' smallest differences at correctly read crossings and at misread ones are
  /// in docs/vision.md (stage 9).
  double min_lift = 0.1;
};

/// The heights stage 9 compared at one crossing.
struct crossing_heights {
  std::array<double, 2> median{0,
                               0};   ///< median height (image units) of passage 0's and 1's strand
  std::array<int, 2> samples{0, 0};  ///< valid samples (nonzero heights) behind each median
  friend bool operator==(const crossing_heights&, const crossing_heights&) = default;
};

namespace detail {

template <class = void>
inline double median_in_place(std::vector<std::uint16_t>& v) {
  const auto mid = v.begin() + static_cast<std::ptrdiff_t>(v.size() / 2);
  std::nth_element(v.begin(), mid, v.end());
  if (v.size() % 2 == 1) return *mid;
  const auto lo = *std::max_element(v.begin(), mid);
  return 0.5 * (static_cast<double>(*mid) + static_cast<double>(lo));
}

}  // namespace detail

/// Stage 9: for every crossing, the strand that is higher just outside the overlap patch is the
/// upper one (docs/vision.md; a rope lies lifted where it passes over another). Along each of the
/// two strands, on both sides of the crossing, the height image is read in small discs around the
/// chain points over a stretch starting just outside the overlap; zeros (no data) are ignored,
/// samples close to another crossing too, and the median of the rest is the strand's height —
/// robust to noise and to holes. Returns, for every passage p = 1..n, whether it is upper
/// (`result[p-1]`), and the heights compared if `heights` is given.
/// Complexity O(crossings · stretch · radius²).
/// @throws invalid_image naming the crossing's pixel if a strand has no height data there
/// (even over a doubled stretch), or the two strands' median heights differ by no more than
/// `opt.min_difference` (at least: they are equal).
template <class = void>
[[nodiscard]] inline std::vector<bool> vertical_positions(
    const traced_rope& rope, const view_u16& height, double rope_width,
    const vertical_options& opt = {}, std::vector<crossing_heights>* heights = nullptr) {
  if (height.channels() != 1)
    detail::raise<invalid_image>("vertical_positions: the height image has " +
                                 std::to_string(height.channels()) + " channels (expected 1)");
  if (!(rope_width > 0) || !std::isfinite(rope_width))
    detail::raise<invalid_image>("vertical_positions: the rope width must be positive");
  const double w = rope_width;
  const std::size_t n = rope.crossing_of.size();
  std::vector<bool> upper(n, false);
  if (heights) heights->assign(rope.crossings.size(), {});
  const auto& poly = rope.polyline;
  const double r = std::max(1.0, opt.radius * w);
  const int ri = static_cast<int>(std::ceil(r));
  std::vector<std::uint16_t> samples;

  auto sample_strand = [&](const traced_crossing& c, int passage, double scale) {
    samples.clear();
    const double exclude = std::min(3.0 * w, 0.5 * w / std::max(c.sin_angle, 0.2)) + opt.gap * w;
    const double from = exclude;
    const double to = exclude + scale * opt.stretch * w;
    const std::size_t at = rope.point_index[static_cast<std::size_t>(passage)];
    for (const int dir : {-1, 1}) {
      double s = 0;
      std::size_t i = at;
      while (true) {
        const bool can = dir < 0 ? i > 0 : i + 1 < poly.size();
        if (!can) break;
        const std::size_t j = dir < 0 ? i - 1 : i + 1;
        s += (poly[j] - poly[i]).norm();
        i = j;
        if (s > to) break;
        if (s < from) continue;
        // Not near another crossing.
        bool near_other = false;
        for (const auto& o : rope.crossings) {
          if (&o == &c) continue;
          const double ex = std::min(3.0 * w, 0.5 * w / std::max(o.sin_angle, 0.2)) + opt.gap * w;
          if ((poly[i] - o.centre).norm() < ex) near_other = true;
        }
        if (near_other) continue;
        const int cx = static_cast<int>(std::lround(poly[i].x()));
        const int cy = static_cast<int>(std::lround(poly[i].y()));
        for (int dy = -ri; dy <= ri; ++dy)
          for (int dx = -ri; dx <= ri; ++dx) {
            if (dx * dx + dy * dy > r * r) continue;
            if (!height.contains(cx + dx, cy + dy)) continue;
            const std::uint16_t v = height(cx + dx, cy + dy);
            if (v != 0) samples.push_back(v);
          }
      }
    }
    return samples.size();
  };

  for (std::size_t k = 0; k < rope.crossings.size(); ++k) {
    const traced_crossing& c = rope.crossings[k];
    crossing_heights ch;
    for (int s = 0; s < 2; ++s) {
      const int passage = c.passages[static_cast<std::size_t>(s)];
      if (sample_strand(c, passage, 1.0) == 0 && sample_strand(c, passage, 2.0) == 0)
        detail::raise<invalid_image>("no height data along a strand near the crossing at pixel " +
                                     detail::pixel_text(c.centre.x(), c.centre.y()));
      ch.samples[static_cast<std::size_t>(s)] = static_cast<int>(samples.size());
      ch.median[static_cast<std::size_t>(s)] = detail::median_in_place(samples);
    }
    if (ch.median[0] == ch.median[1])
      detail::raise<invalid_image>("cannot tell which strand is on top at the crossing at pixel " +
                                   detail::pixel_text(c.centre.x(), c.centre.y()) +
                                   ": both have median height " + std::to_string(ch.median[0]));
    if (!(std::abs(ch.median[0] - ch.median[1]) > opt.min_difference)) {
      if (heights) (*heights)[k] = ch;
      detail::raise<invalid_image>("cannot tell which strand is on top at the crossing at pixel " +
                                   detail::pixel_text(c.centre.x(), c.centre.y()) +
                                   ": median heights " + std::to_string(ch.median[0]) + " and " +
                                   std::to_string(ch.median[1]) + " differ by less than " +
                                   std::to_string(opt.min_difference) +
                                   " (a strand over another lies higher by about its thickness)");
    }
    const int top = ch.median[0] > ch.median[1] ? 0 : 1;
    upper[static_cast<std::size_t>(c.passages[static_cast<std::size_t>(top)] - 1)] = true;
    if (heights) (*heights)[k] = ch;
  }
  return upper;
}

}  // namespace kpo
