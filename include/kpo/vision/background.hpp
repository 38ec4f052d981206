/// @file
/// Stage 1 of the vision pipeline (docs/vision.md, thesis §5.2.2 "background subtraction"): the
/// rope mask of a frame — from a background frame, or from a colour/height model of the table when
/// no background is given — and its cleanup (small blobs removed, pinholes filled).
#pragma once

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <string>
#include <vector>

#include "kpo/core/error.hpp"
#include "kpo/vision/detail/distance.hpp"
#include "kpo/vision/detail/runs.hpp"
#include "kpo/vision/frame.hpp"
#include "kpo/vision/image.hpp"

namespace kpo {

/// Thresholds of the rope/table decision. A zero means "choose automatically from the frame".
struct background_options {
  /// Colour distance (largest per-channel difference, 0..255) above which a pixel is rope.
  /// Automatic: Otsu's threshold of the distances of every other pixel of every fourth row, but
  /// at least 4 × their median + 8 (the table's own noise/texture level), so a frame without a
  /// rope stays empty.
  int colour_threshold = 0;
  /// Height above the background (height-image units) above which a pixel is rope.
  /// Automatic: Otsu's threshold of the heights of every other pixel of every fourth row (0 =
  /// table or no data included), but at least 5σ + 2 with σ the table's height noise estimated
  /// from the same sample (a zero-mean noise clamped at 0 has its 75 % quantile at 0.674σ).
  int height_threshold = 0;
  /// Use the height image at all (a frame whose height image is meaningless can switch it off).
  bool use_height = true;
};

/// The thresholds stage 1 used (after the automatic choice), for debugging.
struct background_thresholds {
  int colour = 0;           ///< colour distance above which a pixel is rope
  int height = 0;           ///< height score above which a pixel is rope (65535: height not used)
  double height_noise = 0;  ///< estimated σ of the table's height noise (image units)
};

namespace detail {

// Largest per-channel difference of two RGB pixels.
template <class = void>
[[nodiscard]] inline int colour_distance(const std::uint8_t* a, const std::uint8_t* b) noexcept {
  const int d0 = std::abs(int{a[0]} - int{b[0]});
  const int d1 = std::abs(int{a[1]} - int{b[1]});
  const int d2 = std::abs(int{a[2]} - int{b[2]});
  return std::max(d0, std::max(d1, d2));
}

template <class = void>
[[nodiscard]] inline int auto_threshold(const std::array<std::int64_t, 256>& hist, int floor_add) {
  const int otsu = otsu_threshold(hist);
  const int median = histogram_quantile(hist, 0.5);
  return std::max(otsu, 4 * median + floor_add);
}

// Height of the rope above the table/background at pixel x of a row (0: no data).
template <class = void>
[[nodiscard]] inline int height_score(const std::uint16_t* h, const std::uint16_t* bg,
                                      int x) noexcept {
  const int v = h[x];
  if (bg == nullptr) return v;
  return static_cast<int>(v != 0) * std::max(0, v - int{bg[x]});  // branch-free
}

// Stage 1 proper. `ref(y)` gives the reference colour row (background frame) or null (then
// `table` is the reference colour); `bg_height` likewise for heights. Thresholds come from a
// subsample (every other pixel of every fourth row): Otsu on the colour distances with a noise
// floor, and Otsu on the heights with a power-of-two binning that spreads [0, 99.9 % quantile]
// over 256 bins. Then one pass classifies every pixel.
template <class = void>
inline image_u8 classify(const frame_view& f, const frame_view* background,
                         const std::uint8_t* table, const background_options& opt,
                         background_thresholds* used) {
  const int w = f.rgb.width();
  const int h = f.rgb.height();
  auto ref_at = [&](int y, int x) { return background ? background->rgb.row(y) + 3 * x : table; };
  auto bg_height = [&](int y) { return background ? background->height.row(y) : nullptr; };
  constexpr int sx = 2, sy = 4;  // the subsample: every other pixel of every fourth row
  std::array<std::int64_t, 256> ch{};
  std::array<std::int64_t, 256> coarse{};
  for (int y = 0; y < h; y += sy) {
    const std::uint8_t* a = f.rgb.row(y);
    const std::uint16_t* hv = f.height.row(y);
    const std::uint16_t* hb = bg_height(y);
    for (int x = 0; x < w; x += sx) {
      ++ch[static_cast<std::size_t>(colour_distance(a + 3 * x, ref_at(y, x)))];
      ++coarse[static_cast<std::size_t>(height_score(hv, hb, x) >> 8)];
    }
  }
  const int tc = opt.colour_threshold > 0 ? opt.colour_threshold : auto_threshold(ch, 8);
  int th = 65535;
  double sigma = 0;
  if (opt.use_height && opt.height_threshold > 0) {
    th = opt.height_threshold;
  } else if (opt.use_height) {
    const int top = (histogram_quantile(coarse, 0.999) + 1) << 8;
    int shift = 0;
    while ((top >> shift) > 256) ++shift;
    std::array<std::int64_t, 256> hh{};
    for (int y = 0; y < h; y += sy) {
      const std::uint16_t* hv = f.height.row(y);
      const std::uint16_t* hb = bg_height(y);
      for (int x = 0; x < w; x += sx)
        ++hh[static_cast<std::size_t>(std::min(255, height_score(hv, hb, x) >> shift))];
    }
    // The table's noise: half its samples are clamped to 0, so (with the rope under a quarter
    // of the frame) the 75 % quantile of all heights is the median of |N(0, σ)| = 0.674 σ.
    const int q75 = histogram_quantile(hh, 0.75);
    sigma = ((q75 << shift) + (shift > 0 ? (1 << (shift - 1)) : 0)) / 0.674;
    const int otsu = ((otsu_threshold(hh) + 1) << shift) - 1;  // heights above its bin
    th = std::max(otsu, static_cast<int>(std::ceil(5 * sigma)) + 2);
  }
  if (used) *used = {tc, opt.use_height ? th : 65535, sigma};
  image_u8 mask(w, h);
  if (!opt.use_height) th = 65535;  // no height is above it
  // Per channel: is this value far from the table's? (Only for a fixed reference colour.)
  std::array<std::array<std::uint8_t, 256>, 3> far{};
  if (!background)
    for (int c = 0; c < 3; ++c)
      for (int v = 0; v < 256; ++v)
        far[static_cast<std::size_t>(c)][static_cast<std::size_t>(v)] =
            std::abs(v - int{table[c]}) > tc ? 255 : 0;
  std::vector<std::uint8_t> far_row(background ? 3 * static_cast<std::size_t>(w) : 0);
  for (int y = 0; y < h; ++y) {
    const std::uint8_t* a = f.rgb.row(y);
    const std::uint16_t* hv = f.height.row(y);
    std::uint8_t* out = mask.data() + static_cast<std::ptrdiff_t>(y) * w;
    if (background) {
      // Per sample first (a plain byte loop the compiler vectorises), then per pixel.
      const std::uint8_t* b = background->rgb.row(y);
      const std::uint16_t* hb = background->height.row(y);
      std::uint8_t* fr = far_row.data();
      for (int i = 0; i < 3 * w; ++i) {
        const int d = a[i] > b[i] ? a[i] - b[i] : b[i] - a[i];
        fr[i] = d > tc ? 255 : 0;
      }
      for (int x = 0; x < w; ++x) {
        // Branch-free: whether a table pixel has height data is as good as random.
        const int v = hv[x];
        const int high = static_cast<int>(v != 0) & static_cast<int>(v - int{hb[x]} > th);
        out[x] =
            static_cast<std::uint8_t>(fr[3 * x] | fr[3 * x + 1] | fr[3 * x + 2] | (high * 255));
      }
    } else {
      const auto& f0 = far[0];
      const auto& f1 = far[1];
      const auto& f2 = far[2];
      for (int x = 0; x < w; ++x)
        out[x] = static_cast<std::uint8_t>(f0[a[3 * x]] | f1[a[3 * x + 1]] | f2[a[3 * x + 2]] |
                                           (hv[x] > th ? 255 : 0));
    }
  }
  return mask;
}

}  // namespace detail

/// Stage 1 with a background frame (the empty table seen by the same camera): a pixel is rope
/// where its colour differs from the background's (largest channel difference above the colour
/// threshold) or where it is higher than the background (height difference above the height
/// threshold; a height of 0 = no data never counts as higher). Returns a mask 255 = rope, 0 =
/// table, not yet cleaned (see `clean_mask`). Complexity O(W·H).
/// @throws invalid_image if either frame is malformed (`validate_frame`) or their sizes differ.
template <class = void>
[[nodiscard]] inline image_u8 subtract_background(const frame_view& frame,
                                                  const frame_view& background,
                                                  const background_options& opt = {},
                                                  background_thresholds* used = nullptr) {
  validate_frame(frame);
  validate_frame(background);
  const int w = frame.rgb.width();
  const int h = frame.rgb.height();
  if (background.rgb.width() != w || background.rgb.height() != h)
    detail::raise<invalid_image>("background: the frame is " + std::to_string(w) + "x" +
                                 std::to_string(h) + " but the background frame is " +
                                 std::to_string(background.rgb.width()) + "x" +
                                 std::to_string(background.rgb.height()));
  return detail::classify(frame, &background, nullptr, opt, used);
}

/// Stage 1 without a background frame: the table's colour is the dominant colour of the frame
/// (the fullest cell of a 16×16×16 RGB histogram of every fourth pixel of every fourth row,
/// refined to the mean colour of that cell); a pixel is rope where its colour is far from the
/// table's (largest channel difference above the colour threshold) or where its height is above
/// the height threshold. Assumes the table covers more of the frame than the rope. Returns a
/// mask 255 = rope, not yet cleaned. Complexity O(W·H).
/// @throws invalid_image if the frame is malformed (`validate_frame`).
template <class = void>
[[nodiscard]] inline image_u8 segment_by_table_model(const frame_view& frame,
                                                     const background_options& opt = {},
                                                     background_thresholds* used = nullptr) {
  validate_frame(frame);
  const int w = frame.rgb.width();
  const int h = frame.rgb.height();
  constexpr int step = 4;
  std::vector<std::int32_t> cells(4096, 0);
  auto cell_of = [](const std::uint8_t* a) {
    return static_cast<std::size_t>(((a[0] >> 4) << 8) | ((a[1] >> 4) << 4) | (a[2] >> 4));
  };
  for (int y = 0; y < h; y += step) {
    const std::uint8_t* a = frame.rgb.row(y);
    for (int x = 0; x < w; x += step) ++cells[cell_of(a + 3 * x)];
  }
  const auto mode =
      static_cast<std::size_t>(std::max_element(cells.begin(), cells.end()) - cells.begin());
  std::int64_t sum[3] = {0, 0, 0};
  std::int64_t count = 0;
  for (int y = 0; y < h; y += step) {
    const std::uint8_t* a = frame.rgb.row(y);
    for (int x = 0; x < w; x += step) {
      if (cell_of(a + 3 * x) != mode) continue;
      for (int c = 0; c < 3; ++c) sum[c] += a[3 * x + c];
      ++count;
    }
  }
  std::uint8_t table[3];
  for (int c = 0; c < 3; ++c) table[c] = static_cast<std::uint8_t>((sum[c] + count / 2) / count);
  return detail::classify(frame, nullptr, table, opt, used);
}

/// Cleanup thresholds, as multiples of the rope width w (docs/vision.md: no fixed pixel counts).
struct cleanup_options {
  /// Foreground blobs (8-connected) smaller than this × w² are noise and are removed; larger
  /// ones are ropes.
  double min_blob_area = 3.0;
  /// Background holes (4-connected, not touching the image border) up to this × w² are
  /// pinholes (sensor noise, glare) and are filled; larger ones are faces of the knot diagram.
  double max_hole_area = 0.3;
};

/// One foreground blob kept by `clean_mask`.
struct mask_blob {
  std::int64_t area = 0;  ///< pixels
  int x = 0;              ///< its first pixel in raster order (for error messages)
  int y = 0;
};

/// What `clean_mask` found and did.
struct mask_report {
  std::vector<mask_blob> blobs;  ///< the blobs kept, largest first
  int removed_blobs = 0;         ///< noise blobs removed
  int filled_holes = 0;          ///< pinholes filled
};

/// Cleans a rope mask in place (nonzero = rope; rewritten as 255/0): fills pinholes, then
/// removes noise blobs, with thresholds scaled by `rope_width` (pixels; see `cleanup_options`).
/// Complexity O(W·H).
/// @throws invalid_image if the mask is not single-channel or rope_width is not positive.
template <class = void>
inline mask_report clean_mask(const image_view<std::uint8_t>& mask, double rope_width,
                              const cleanup_options& opt = {}) {
  if (mask.channels() != 1)
    detail::raise<invalid_image>("clean_mask: the mask has " + std::to_string(mask.channels()) +
                                 " channels (expected 1)");
  if (!(rope_width > 0) || !std::isfinite(rope_width))
    detail::raise<invalid_image>("clean_mask: rope width must be positive");
  mask_report report;
  const int w = mask.width();
  const int h = mask.height();
  const double w2 = rope_width * rope_width;
  std::vector<detail::pixel_run> runs;
  std::vector<int> label;
  // Pinholes: background components (4-connected) that do not reach the border.
  detail::find_runs(mask, false, runs);
  {
    const auto comps = detail::label_runs(runs, false, w, h, label);
    const double max_hole = opt.max_hole_area * w2;
    std::vector<char> fill(comps.size(), 0);
    for (std::size_t c = 0; c < comps.size(); ++c)
      if (!comps[c].touches_border && static_cast<double>(comps[c].area) <= max_hole) {
        fill[c] = 1;
        ++report.filled_holes;
      }
    for (std::size_t k = 0; k < runs.size(); ++k)
      if (fill[static_cast<std::size_t>(label[k])] != 0) {
        std::uint8_t* r = mask.row(runs[k].y);
        for (int x = runs[k].x0; x <= runs[k].x1; ++x) r[x] = 255;
      }
  }
  // Blobs: foreground components (8-connected).
  detail::find_runs(mask, true, runs);
  const auto comps = detail::label_runs(runs, true, w, h, label);
  const double min_blob = opt.min_blob_area * w2;
  std::vector<char> keep(comps.size(), 0);
  for (std::size_t c = 0; c < comps.size(); ++c) {
    if (static_cast<double>(comps[c].area) >= min_blob) {
      keep[c] = 1;
      report.blobs.push_back({comps[c].area, comps[c].x, comps[c].y});
    } else {
      ++report.removed_blobs;
    }
  }
  for (std::size_t k = 0; k < runs.size(); ++k) {
    std::uint8_t* r = mask.row(runs[k].y);
    const std::uint8_t v = keep[static_cast<std::size_t>(label[k])] != 0 ? 255 : 0;
    for (int x = runs[k].x0; x <= runs[k].x1; ++x) r[x] = v;
  }
  std::stable_sort(report.blobs.begin(), report.blobs.end(),
                   [](const mask_blob& a, const mask_blob& b) { return a.area > b.area; });
  return report;
}

}  // namespace kpo
