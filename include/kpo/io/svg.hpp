/// @file
/// An SVG picture of a K-data in pixel coordinates, numbered as in the thesis' Fig. 4.1:
/// points 0..n+1 along the rope, segments 1..n+1, the lower strand broken at every crossing.
/// Standard library only.
#pragma once

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <string>
#include <vector>

#include "kpo/core/error.hpp"
#include "kpo/geometry/kdata.hpp"
#include "kpo/geometry/kdata_ops.hpp"
#include "kpo/vision/camera.hpp"

namespace kpo {

/// Options of `kdata_svg`.
struct kdata_svg_options {
  double stroke_px = 0;         ///< rope line width in pixels (0: from the image size)
  bool point_numbers = true;    ///< label points 0..n+1
  bool segment_numbers = true;  ///< label segments 1..n+1 at their arc-length midpoints
  /// An image drawn underneath (e.g. "rgb.png", relative to the SVG file); empty for none.
  std::string background_href;
  double background_opacity = 0.6;  ///< opacity of that image
};

namespace detail {
/// `v` with `decimals` digits after the point; values that would print as −0 print as 0.
template <class = void>
inline std::string svg_num(double v, int decimals = 2) {
  if (std::abs(v) < 0.5 * std::pow(10.0, -decimals)) v = 0.0;
  char buf[48];
  std::snprintf(buf, sizeof buf, "%.*f", decimals, v);
  return buf;
}
template <class = void>
inline std::string svg_escape(const std::string& s) {
  std::string o;
  for (char c : s) {
    if (c == '&')
      o += "&amp;";
    else if (c == '<')
      o += "&lt;";
    else if (c == '>')
      o += "&gt;";
    else if (c == '"')
      o += "&quot;";
    else
      o += c;
  }
  return o;
}
}  // namespace detail

/// The K-data `k` drawn over a `width` × `height` pixel canvas (positions through `cam`), as an
/// SVG document. Segment s is drawn in the s-th colour of a fixed palette; at each crossing the
/// lower strand is broken and the upper one continuous (the usual knot-diagram convention);
/// terminals are squares (start: "S 0", end: "E n+1"), crossings rings. Labels follow Fig. 4.1
/// of the thesis: point numbers beside the points, the upper passage marked ↑ and the lower ↓
/// (the two labels of a crossing sit on different sides), segment numbers in brackets.
/// @throws invalid_input if `k` is not valid K-data (`validate_kdata`), or the size is not
/// positive.
template <class = void>
[[nodiscard]] inline std::string kdata_svg(const kdata& k, const camera& cam, int width, int height,
                                           const kdata_svg_options& opt = {}) {
  validate_kdata(k);
  if (width < 1 || height < 1)
    detail::raise<invalid_input>("kdata_svg: canvas " + std::to_string(width) + "x" +
                                 std::to_string(height) + " is empty");
  using detail::svg_num;
  static const char* palette[] = {"#1f77b4", "#ff7f0e", "#2ca02c", "#d62728", "#9467bd",
                                  "#8c564b", "#e377c2", "#17becf", "#bcbd22", "#7f7f7f"};
  const double stroke =
      opt.stroke_px > 0 ? opt.stroke_px : std::max(2.0, std::min(width, height) / 160.0);
  const double gap = 3.0 * stroke;  // half-length of the break in a lower strand
  const double font = std::max(10.0, 4.5 * stroke);
  const int n = passage_count(k);
  std::string o;
  o += "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n";
  o += "<svg xmlns=\"http://www.w3.org/2000/svg\" xmlns:xlink=\"http://www.w3.org/1999/xlink\" "
       "width=\"" +
       std::to_string(width) + "\" height=\"" + std::to_string(height) + "\" viewBox=\"0 0 " +
       std::to_string(width) + " " + std::to_string(height) + "\">\n";
  o += "<rect width=\"100%\" height=\"100%\" fill=\"white\"/>\n";
  if (!opt.background_href.empty())
    o += "<image xlink:href=\"" + detail::svg_escape(opt.background_href) + "\" href=\"" +
         detail::svg_escape(opt.background_href) + "\" width=\"" + std::to_string(width) +
         "\" height=\"" + std::to_string(height) + "\" opacity=\"" +
         svg_num(opt.background_opacity) + "\"/>\n";
  // Segments, in pixel coordinates, cut back near a lower passage at either end.
  for (int s = 1; s <= n + 1; ++s) {
    const ksegment& g = k.segments[static_cast<std::size_t>(s - 1)];
    std::vector<Eigen::Vector2d> px;
    px.reserve(g.chain.size());
    for (const auto& c : g.chain) px.push_back(cam.to_pixel(c));
    const auto cut = [&](bool at_start) {
      // drop chain points within `gap` of the end, then end exactly at distance `gap`
      std::vector<Eigen::Vector2d> pts = px;
      if (!at_start) std::reverse(pts.begin(), pts.end());
      const Eigen::Vector2d c = pts.front();
      std::size_t i = 1;
      while (i < pts.size() && (pts[i] - c).norm() < gap) ++i;
      std::vector<Eigen::Vector2d> rest;
      if (i < pts.size()) {
        const Eigen::Vector2d a = pts[i - 1], b = pts[i];
        // the point on (a, b) at distance `gap` from c
        const Eigen::Vector2d d = b - a;
        const double A = d.squaredNorm(), B = 2 * d.dot(a - c),
                     C = (a - c).squaredNorm() - gap * gap;
        const double disc = std::max(0.0, B * B - 4 * A * C);
        const double t = A > 0 ? std::clamp((-B + std::sqrt(disc)) / (2 * A), 0.0, 1.0) : 0.0;
        rest.push_back(a + t * d);
        rest.insert(rest.end(), pts.begin() + static_cast<std::ptrdiff_t>(i), pts.end());
      }
      if (!at_start) std::reverse(rest.begin(), rest.end());
      px = rest;
    };
    if (k.points[static_cast<std::size_t>(s - 1)].kind == point_kind::lower) cut(true);
    if (k.points[static_cast<std::size_t>(s)].kind == point_kind::lower && px.size() >= 2)
      cut(false);
    const char* colour = palette[static_cast<std::size_t>(s - 1) % 10];
    if (px.size() >= 2) {
      o += "<polyline fill=\"none\" stroke=\"" + std::string(colour) + "\" stroke-width=\"" +
           svg_num(stroke) + "\" stroke-linecap=\"round\" stroke-linejoin=\"round\" points=\"";
      for (const auto& p : px) o += svg_num(p.x()) + "," + svg_num(p.y()) + " ";
      o += "\"/>\n";
    }
    if (opt.segment_numbers && !g.chain.empty()) {
      const Eigen::Vector2d mid = cam.to_pixel(point_at_fraction(g, 0.5));
      const Eigen::Vector2d dir = direction_at_fraction(g, 0.5);
      // perpendicular in pixel space (v is down): the table direction (dx, dy) is (dx, −dy)
      const Eigen::Vector2d nrm(dir.y(), dir.x());
      const Eigen::Vector2d at = mid + (2.2 * stroke + 0.5 * font) * nrm;
      o += "<text x=\"" + svg_num(at.x()) + "\" y=\"" + svg_num(at.y() + 0.35 * font) +
           "\" font-family=\"sans-serif\" font-size=\"" + svg_num(0.85 * font) +
           "\" font-style=\"italic\" text-anchor=\"middle\" fill=\"" + colour + "\">(" +
           std::to_string(s) + ")</text>\n";
    }
  }
  // Points.
  for (int i = 0; i <= n + 1; ++i) {
    const kpoint& p = k.points[static_cast<std::size_t>(i)];
    const Eigen::Vector2d c = cam.to_pixel(p.table);
    const double r = 1.6 * stroke;
    if (p.kind == point_kind::start || p.kind == point_kind::end) {
      o += "<rect x=\"" + svg_num(c.x() - r) + "\" y=\"" + svg_num(c.y() - r) + "\" width=\"" +
           svg_num(2 * r) + "\" height=\"" + svg_num(2 * r) + "\" fill=\"black\"/>\n";
    } else if (i < p.partner) {  // one ring per crossing, drawn with its first passage
      o += "<circle cx=\"" + svg_num(c.x()) + "\" cy=\"" + svg_num(c.y()) + "\" r=\"" + svg_num(r) +
           "\" fill=\"none\" stroke=\"black\" stroke-width=\"" + svg_num(0.5 * stroke) + "\"/>\n";
    }
    if (!opt.point_numbers) continue;
    Eigen::Vector2d dir(1, 0);
    if (i >= 1 && i <= n) {
      dir = passage_direction(k, i);
    } else if (i == 0) {
      dir = k.segments.front().direction.front();
    } else {
      dir = k.segments.back().direction.back();
    }
    // passages: beside the strand (upper and lower differ in direction, so their labels part);
    // terminals: beyond the tip
    Eigen::Vector2d off(dir.x(), -dir.y());
    if (i >= 1 && i <= n) off = Eigen::Vector2d(-dir.y(), -dir.x());
    if (i == 0) off = -off;
    const Eigen::Vector2d at = c + (2.5 * stroke + 0.6 * font) * off.normalized();
    // over/under marks: ↑ on the upper passage, ↓ on the lower one
    std::string label = std::to_string(i) + (p.kind == point_kind::upper ? "\u2191" : "\u2193");
    if (i == 0) label = "S 0";
    if (i == n + 1) label = "E " + std::to_string(n + 1);
    o += "<text x=\"" + svg_num(at.x()) + "\" y=\"" + svg_num(at.y() + 0.35 * font) +
         "\" font-family=\"sans-serif\" font-size=\"" + svg_num(font) +
         "\" font-weight=\"bold\" text-anchor=\"middle\">" + label + "</text>\n";
  }
  o += "</svg>\n";
  return o;
}

/// Writes `kdata_svg(k, cam, width, height, opt)` to a file.
/// @throws invalid_input naming the file if it cannot be written, or as `kdata_svg`.
template <class = void>
inline void write_kdata_svg(const std::string& path, const kdata& k, const camera& cam, int width,
                            int height, const kdata_svg_options& opt = {}) {
  const std::string svg = kdata_svg(k, cam, width, height, opt);
  std::ofstream f(path, std::ios::binary);
  if (!f) detail::raise<invalid_input>("'" + path + "': cannot create");
  f << svg;
  if (!f) detail::raise<invalid_input>("'" + path + "': write error");
}

}  // namespace kpo
