/// @file
/// Pictures of the pipeline's stages (`kpo kdata --debug`, docs/vision.md): the mask, the
/// skeleton with its points, the skeleton graph, and the traced rope with its crossings.
/// Plain RGB images (3 channels), the same size as the frame; write them with `kpo/io/png.hpp`.
#pragma once

#include <Eigen/Core>
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <vector>

#include "kpo/vision/image.hpp"
#include "kpo/vision/reorder.hpp"
#include "kpo/vision/skeleton_graph.hpp"

namespace kpo {

namespace detail {

using rgb8 = std::array<std::uint8_t, 3>;

inline constexpr rgb8 picture_palette[10] = {
    {{31, 119, 180}}, {{255, 127, 14}},  {{44, 160, 44}},  {{214, 39, 40}},  {{148, 103, 189}},
    {{140, 86, 75}},  {{227, 119, 194}}, {{23, 190, 207}}, {{188, 189, 34}}, {{127, 127, 127}}};

template <class = void>
inline void put(image_u8& img, int x, int y, const rgb8& c) {
  if (!img.contains(x, y)) return;
  for (int k = 0; k < 3; ++k) img(x, y, k) = c[static_cast<std::size_t>(k)];
}

template <class = void>
inline void disc(image_u8& img, double cx, double cy, double r, const rgb8& c) {
  for (int y = static_cast<int>(std::floor(cy - r)); y <= static_cast<int>(std::ceil(cy + r)); ++y)
    for (int x = static_cast<int>(std::floor(cx - r)); x <= static_cast<int>(std::ceil(cx + r));
         ++x)
      if ((x - cx) * (x - cx) + (y - cy) * (y - cy) <= r * r) put(img, x, y, c);
}

template <class = void>
inline void ring(image_u8& img, double cx, double cy, double r, const rgb8& c) {
  const int n = std::max(16, static_cast<int>(8 * r));
  for (int i = 0; i < n; ++i) {
    const double a = 6.283185307179586 * i / n;
    put(img, static_cast<int>(std::lround(cx + r * std::cos(a))),
        static_cast<int>(std::lround(cy + r * std::sin(a))), c);
  }
}

template <class = void>
inline void line(image_u8& img, const Eigen::Vector2d& a, const Eigen::Vector2d& b, double r,
                 const rgb8& c) {
  const double len = (b - a).norm();
  const int n = std::max(1, static_cast<int>(std::ceil(2 * len)));
  for (int i = 0; i <= n; ++i) {
    const Eigen::Vector2d p = a + (b - a) * (static_cast<double>(i) / n);
    if (r <= 0.5)
      put(img, static_cast<int>(std::lround(p.x())), static_cast<int>(std::lround(p.y())), c);
    else
      disc(img, p.x(), p.y(), r, c);
  }
}

// The mask as a dark grey background (or black where there is no rope).
template <class = void>
inline image_u8 mask_backdrop(const view_u8& mask, std::uint8_t level) {
  image_u8 img(mask.width(), mask.height(), 3);
  for (int y = 0; y < mask.height(); ++y)
    for (int x = 0; x < mask.width(); ++x)
      if (mask(x, y) != 0)
        for (int k = 0; k < 3; ++k) img(x, y, k) = level;
  return img;
}

}  // namespace detail

/// Stage 1: the frame's colours dimmed to a third, the rope mask tinted over them.
/// `rgb` may be empty (then the mask alone, white on black). Sizes must match.
template <class = void>
[[nodiscard]] inline image_u8 picture_mask(const view_u8& rgb, const view_u8& mask) {
  image_u8 img(mask.width(), mask.height(), 3);
  const bool colour = !rgb.empty() && rgb.channels() == 3 && rgb.width() == mask.width() &&
                      rgb.height() == mask.height();
  for (int y = 0; y < mask.height(); ++y)
    for (int x = 0; x < mask.width(); ++x)
      for (int k = 0; k < 3; ++k) {
        const int base = colour ? rgb(x, y, k) / 3 : 0;
        const int tint = k == 1 ? 200 : 120;
        img(x, y, k) =
            static_cast<std::uint8_t>(mask(x, y) != 0 ? std::min(255, base + tint) : base);
      }
  return img;
}

/// Stages 2–3: the mask grey, the skeleton white, the points of stage 3 on it — ends green,
/// junction pixels red (each a small disc so that it shows).
template <class = void>
[[nodiscard]] inline image_u8 picture_points(const view_u8& mask, const view_u8& skeleton,
                                             const skeleton_graph& points) {
  image_u8 img = detail::mask_backdrop(mask, 70);
  for (int y = 0; y < skeleton.height(); ++y)
    for (int x = 0; x < skeleton.width(); ++x)
      if (skeleton(x, y) != 0) detail::put(img, x, y, {{255, 255, 255}});
  for (const auto& p : points.points)
    detail::disc(img, p.pixel.x, p.pixel.y, 1.5,
                 p.kind == skeleton_point_kind::end ? detail::rgb8{{40, 220, 40}}
                                                    : detail::rgb8{{230, 30, 30}});
  return img;
}

/// Stages 4–7: every segment of a skeleton graph in its own colour over the grey mask; ends as
/// green discs, junctions as red rings around all the pixels merged into them.
template <class = void>
[[nodiscard]] inline image_u8 picture_graph(const view_u8& mask, const skeleton_graph& g) {
  image_u8 img = detail::mask_backdrop(mask, 60);
  for (std::size_t k = 0; k < g.segments.size(); ++k) {
    const auto& c = detail::picture_palette[k % 10];
    for (const auto& p : g.segments[k].path) detail::put(img, p.x, p.y, c);
  }
  for (const auto& p : g.points) {
    if (p.kind == skeleton_point_kind::end) {
      detail::disc(img, p.centre.x(), p.centre.y(), 2.0, {{40, 220, 40}});
      continue;
    }
    double r = 2.5;
    for (const auto& q : p.pixels)
      r = std::max(r, 2.0 + (Eigen::Vector2d(q.x, q.y) - p.centre).norm());
    for (const auto& q : p.pixels) detail::put(img, q.x, q.y, {{255, 255, 255}});
    detail::ring(img, p.centre.x(), p.centre.y(), r, {{230, 30, 30}});
  }
  for (const auto& l : g.loops) detail::ring(img, l.x, l.y, 4.0, {{255, 0, 255}});
  return img;
}

/// Stages 8–9: the traced rope, K-data segment s in the s-th colour, drawn as a knot diagram
/// (each crossing's lower strand broken, the upper continuous; without vertical positions every
/// crossing is drawn as a plain ring); the start terminal a white disc, the end a black one.
/// `upper` may be empty.
template <class = void>
[[nodiscard]] inline image_u8 picture_trace(const view_u8& mask, const traced_rope& rope,
                                            const std::vector<bool>& upper, double stroke = 1.5) {
  image_u8 img = detail::mask_backdrop(mask, 50);
  const auto& poly = rope.polyline;
  if (poly.size() < 2 || rope.point_index.size() < 2) return img;
  const std::size_t n = rope.point_index.size() - 2;
  const double gap = 4.0 * stroke + 2.0;
  auto is_lower = [&](std::size_t p) {  // passage p (1..n)
    return !upper.empty() && p >= 1 && p <= n && !upper[p - 1];
  };
  // Lower strands first, then upper ones over them.
  for (const bool pass_upper : {false, true}) {
    for (std::size_t s = 0; s <= n; ++s) {
      const auto& c = detail::picture_palette[s % 10];
      const std::size_t lo = rope.point_index[s], hi = rope.point_index[s + 1];
      for (std::size_t i = lo; i < hi; ++i) {
        const Eigen::Vector2d a = poly[i], b = poly[i + 1];
        // Near a crossing: which strand is this piece of?
        bool near_lower = false, near_any = false;
        for (const std::size_t p : {s, s + 1}) {
          if (p < 1 || p > n) continue;
          const Eigen::Vector2d& x = poly[rope.point_index[p]];
          if ((a - x).norm() < gap || (b - x).norm() < gap) {
            near_any = true;
            near_lower = near_lower || is_lower(p);
          }
        }
        if (near_lower) continue;  // the break in a lower strand
        if (near_any != pass_upper) continue;
        detail::line(img, a, b, stroke, c);
      }
    }
  }
  for (std::size_t p = 1; p <= n; ++p) {
    const Eigen::Vector2d& x = poly[rope.point_index[p]];
    if (upper.empty()) detail::ring(img, x.x(), x.y(), gap, {{255, 255, 255}});
  }
  detail::disc(img, poly.front().x(), poly.front().y(), 3.0 + stroke, {{255, 255, 255}});
  detail::disc(img, poly.back().x(), poly.back().y(), 3.0 + stroke, {{0, 0, 0}});
  detail::ring(img, poly.back().x(), poly.back().y(), 3.0 + stroke, {{255, 255, 255}});
  return img;
}

}  // namespace kpo
