/// @file
/// Chamfer distance transform and small histogram helpers (internal to the vision layer).
#pragma once

#include <algorithm>
#include <array>
#include <cstddef>
#include <cstdint>
#include <vector>

#include "kpo/vision/detail/runs.hpp"
#include "kpo/vision/image.hpp"

namespace kpo::detail {

/// Unit and frame of `chamfer_distance`: distances are in fifths of a pixel, stored with a
/// two-pixel frame of background around the image.
inline constexpr int chamfer_unit = 5;
inline constexpr int chamfer_frame = 2;

/// 5-7-11 chamfer distance (Borgefors) of every pixel to the nearest background pixel (pixels
/// outside the image count as background), in fifths of a pixel: d/5 is within 2 % of the
/// Euclidean distance to the nearest background pixel centre. Stored with a two-pixel frame:
/// `dist[(y+2)·(W+4) + x+2]`. Only the foreground runs are swept, forwards then backwards.
/// Complexity O(W·H / 8 + foreground pixels).
template <class = void>
inline void chamfer_distance(const view_u8& m, std::vector<std::uint16_t>& dist,
                             std::vector<pixel_run>& runs) {
  const int w = m.width();
  const int h = m.height();
  constexpr int f = chamfer_frame;
  const std::ptrdiff_t W = w + 2 * f;
  dist.assign(static_cast<std::size_t>(W) * static_cast<std::size_t>(h + 2 * f), 0);
  find_runs(m, true, runs);
  std::uint16_t* const base = dist.data();
  auto row = [&](int y) { return base + (y + f) * W + f; };
  for (const pixel_run& r : runs)
    std::fill(row(r.y) + r.x0, row(r.y) + r.x1 + 1, std::uint16_t{60000});
  auto relax = [](std::uint16_t& a, int b) {
    if (b < a) a = static_cast<std::uint16_t>(b);
  };
  for (const pixel_run& r : runs) {
    std::uint16_t* d = row(r.y);
    const std::uint16_t* u = d - W;
    const std::uint16_t* uu = u - W;
    for (int x = r.x0; x <= r.x1; ++x) {
      std::uint16_t v = d[x];
      relax(v, d[x - 1] + 5);
      relax(v, u[x - 1] + 7);
      relax(v, u[x] + 5);
      relax(v, u[x + 1] + 7);
      relax(v, u[x - 2] + 11);
      relax(v, u[x + 2] + 11);
      relax(v, uu[x - 1] + 11);
      relax(v, uu[x + 1] + 11);
      d[x] = v;
    }
  }
  for (auto it = runs.rbegin(); it != runs.rend(); ++it) {
    std::uint16_t* d = row(it->y);
    const std::uint16_t* s = d + W;
    const std::uint16_t* ss = s + W;
    for (int x = it->x1; x >= it->x0; --x) {
      std::uint16_t v = d[x];
      relax(v, d[x + 1] + 5);
      relax(v, s[x + 1] + 7);
      relax(v, s[x] + 5);
      relax(v, s[x - 1] + 7);
      relax(v, s[x + 2] + 11);
      relax(v, s[x - 2] + 11);
      relax(v, ss[x + 1] + 11);
      relax(v, ss[x - 1] + 11);
      d[x] = v;
    }
  }
}

/// Otsu's threshold of a histogram: the bin t maximising the between-class variance of
/// {bins ≤ t} and {bins > t}; values strictly above t are foreground. Returns 0 for an empty or
/// single-valued histogram. Complexity O(bins).
template <std::size_t N>
[[nodiscard]] inline int otsu_threshold(const std::array<std::int64_t, N>& hist) {
  double total = 0, sum = 0;
  for (std::size_t i = 0; i < N; ++i) {
    total += static_cast<double>(hist[i]);
    sum += static_cast<double>(i) * static_cast<double>(hist[i]);
  }
  if (total <= 0) return 0;
  double w0 = 0, sum0 = 0, best = -1;
  int t_best = 0;
  for (std::size_t t = 0; t + 1 < N; ++t) {
    w0 += static_cast<double>(hist[t]);
    sum0 += static_cast<double>(t) * static_cast<double>(hist[t]);
    const double w1 = total - w0;
    if (w0 <= 0 || w1 <= 0) continue;
    const double m0 = sum0 / w0;
    const double m1 = (sum - sum0) / w1;
    const double between = w0 * w1 * (m0 - m1) * (m0 - m1);
    if (between > best) {
      best = between;
      t_best = static_cast<int>(t);
    }
  }
  return t_best;
}

/// The value below which at least fraction q of a histogram's mass lies (q in [0, 1]).
template <std::size_t N>
[[nodiscard]] inline int histogram_quantile(const std::array<std::int64_t, N>& hist, double q) {
  std::int64_t total = 0;
  for (const auto c : hist) total += c;
  if (total == 0) return 0;
  const double target = q * static_cast<double>(total);
  std::int64_t acc = 0;
  for (std::size_t i = 0; i < N; ++i) {
    acc += hist[i];
    if (static_cast<double>(acc) >= target) return static_cast<int>(i);
  }
  return static_cast<int>(N) - 1;
}

}  // namespace kpo::detail
