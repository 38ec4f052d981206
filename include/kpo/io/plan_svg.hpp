/// @file
/// A plan as a picture (like the thesis' Fig. 5.2): an SVG strip of the demonstration's states,
/// each rope drawn from its K-data with the crossings shown over/under, and between them the
/// step's move and object-level parameters, the crossed segment and the new crossing marked.
/// Standard library only.
#pragma once

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include "kpo/geometry/kdata.hpp"
#include "kpo/io/svg.hpp"
#include "kpo/planning/plan.hpp"

namespace kpo {

/// Options of `plan_svg`.
struct plan_svg_options {
  double panel_width = 360;  ///< width of one state's panel (SVG user units, ~pixels)
  double rope_width = 5;     ///< stroke width of the rope
  double min_spacing = 2.5;  ///< chain points closer than this (SVG units) are merged
  double label_height = 72;  ///< room under the panels for the text
};

namespace detail {

// The whole rope of a K-data as one polyline (table metres) with the index where each K-data
// point lies, thinned to points at least `spacing` apart (K-data points always kept).
struct svg_rope {
  std::vector<Eigen::Vector2d> pts;
  std::vector<std::size_t> point_at;  // index in pts of K-data point i
};

template <class = void>
inline svg_rope svg_rope_of(const kdata& k, double spacing) {
  svg_rope r;
  if (k.points.empty()) return r;
  r.pts.push_back(k.points.front().table);
  r.point_at.push_back(0);
  for (std::size_t s = 0; s < k.segments.size(); ++s) {
    const auto& chain = k.segments[s].chain;
    for (std::size_t i = 1; i + 1 < chain.size(); ++i)
      if ((chain[i] - r.pts.back()).norm() >= spacing) r.pts.push_back(chain[i]);
    r.pts.push_back(s + 1 < k.points.size() ? k.points[s + 1].table : chain.back());
    r.point_at.push_back(r.pts.size() - 1);
  }
  return r;
}

// Maps table metres into a panel: uniform scale, y up on the table, down in SVG.
struct svg_frame {
  Eigen::Vector2d lo, hi;
  double scale = 1, x0 = 0, y0 = 0;
  [[nodiscard]] Eigen::Vector2d map(const Eigen::Vector2d& p) const {
    return {x0 + (p.x() - lo.x()) * scale, y0 + (hi.y() - p.y()) * scale};
  }
};

template <class = void>
inline std::string svg_polyline(const std::vector<Eigen::Vector2d>& pts, std::size_t from,
                                std::size_t to, const svg_frame& f, const std::string& style) {
  std::string out = "<polyline fill=\"none\" " + style + " points=\"";
  for (std::size_t i = from; i <= to && i < pts.size(); ++i) {
    const Eigen::Vector2d q = f.map(pts[i]);
    out += svg_num(q.x(), 1) + "," + svg_num(q.y(), 1) + " ";
  }
  return out + "\"/>\n";
}

// The piece of the thinned rope within arc distance `half` of index i.
template <class = void>
inline std::pair<std::size_t, std::size_t> svg_around(const std::vector<Eigen::Vector2d>& pts,
                                                      std::size_t i, double half) {
  std::size_t a = i, b = i;
  double d = 0;
  while (a > 0 && d < half) d += (pts[a] - pts[a - 1]).norm(), --a;
  d = 0;
  while (b + 1 < pts.size() && d < half) d += (pts[b + 1] - pts[b]).norm(), ++b;
  return {a, b};
}

}  // namespace detail

/// The plan of `result` as an SVG document: one panel per state from left to right (the
/// unexplained state last, marked "?", when there is one), ropes drawn from their K-data with a
/// gap in the lower strand at every crossing, the start terminal green and the end red; for
/// each step the crossed segment is drawn orange in the state before and the new crossing
/// circled in the state after, and the text under the panels gives the move(s) and the Cross
/// move's parameters; the last panel names the over-closure knot. States without K-data are
/// drawn as empty panels. Complexity: O(total chain length).
template <class = void>
[[nodiscard]] inline std::string plan_svg(const planning_result& result,
                                          const plan_svg_options& opt = {}) {
  using detail::svg_num;
  const plan& pl = result.plan;
  std::vector<const kdata*> ks;
  for (const auto& s : pl.states) ks.push_back(&s.k);
  if (result.unexplained) ks.push_back(&result.unexplained->k_after);
  // One scale for every panel: the bounding box of all the ropes.
  Eigen::Vector2d lo = Eigen::Vector2d::Constant(1e300), hi = -lo;
  for (const kdata* k : ks)
    for (const auto& g : k->segments)
      for (const auto& p : g.chain) lo = lo.cwiseMin(p), hi = hi.cwiseMax(p);
  if (!(lo.x() <= hi.x())) lo = Eigen::Vector2d::Zero(), hi = Eigen::Vector2d::Ones();
  const Eigen::Vector2d pad = 0.06 * (hi - lo).cwiseMax(0.05);
  lo -= pad;
  hi += pad;
  const double w = opt.panel_width;
  const double scale = w / (hi.x() - lo.x());
  const double h = (hi.y() - lo.y()) * scale;
  const double gap = 24;
  const std::size_t n = std::max<std::size_t>(ks.size(), 1);
  const double width = static_cast<double>(n) * w + static_cast<double>(n - 1) * gap;
  const double height = h + opt.label_height + 28;
  std::ostringstream svg;
  svg << "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" << svg_num(width, 1) << "\" height=\""
      << svg_num(height, 1) << "\" viewBox=\"0 0 " << svg_num(width, 1) << " " << svg_num(height, 1)
      << "\" font-family=\"sans-serif\" font-size=\"11\">\n";
  svg << "<rect width=\"100%\" height=\"100%\" fill=\"white\"/>\n";
  const std::string rope_style = "stroke=\"#303848\" stroke-width=\"" + svg_num(opt.rope_width, 1) +
                                 "\" stroke-linecap=\"round\" stroke-linejoin=\"round\"";
  const std::string halo_style = "stroke=\"white\" stroke-width=\"" +
                                 svg_num(opt.rope_width * 2.8, 1) + "\" stroke-linecap=\"butt\"";
  for (std::size_t i = 0; i < ks.size(); ++i) {
    const kdata& k = *ks[i];
    detail::svg_frame f{lo, hi, scale, static_cast<double>(i) * (w + gap), 22};
    const bool failed = result.unexplained && i + 1 == ks.size();
    svg << "<g>\n<rect x=\"" << svg_num(f.x0, 1) << "\" y=\"" << svg_num(f.y0, 1) << "\" width=\""
        << svg_num(w, 1) << "\" height=\"" << svg_num(h, 1)
        << "\" fill=\"#f7f7f2\" stroke=\"#c8c8c0\"/>\n";
    svg << "<text x=\"" << svg_num(f.x0 + 4, 1) << "\" y=\"15\" font-weight=\"bold\">"
        << (failed ? "? unexplained" : "state " + std::to_string(i + 1)) << "</text>\n";
    if (k.points.size() < 2) {
      svg << "</g>\n";
      continue;
    }
    const detail::svg_rope r = detail::svg_rope_of(k, opt.min_spacing / scale);
    svg << detail::svg_polyline(r.pts, 0, r.pts.size() - 1, f, rope_style);
    // The crossed segment of the next step, in the state before it.
    if (i < pl.steps.size() && pl.steps[i].cross) {
      const int s = pl.steps[i].cross->segment;
      if (s >= 1 && static_cast<std::size_t>(s) < r.point_at.size())
        svg << detail::svg_polyline(r.pts, r.point_at[static_cast<std::size_t>(s - 1)],
                                    r.point_at[static_cast<std::size_t>(s)], f,
                                    "stroke=\"#f08a24\" stroke-width=\"" +
                                        svg_num(opt.rope_width, 1) +
                                        "\" stroke-linecap=\"round\" stroke-opacity=\"0.9\"");
    }
    // Over/under: the upper strand redrawn over a white halo at each crossing.
    const double half = 3.5 * opt.rope_width / scale;
    for (std::size_t p = 1; p + 1 < k.points.size(); ++p) {
      if (k.points[p].kind != point_kind::upper) continue;
      const auto [a, b] = detail::svg_around(r.pts, r.point_at[p], half);
      const auto [ha, hb] = detail::svg_around(r.pts, r.point_at[p], 0.6 * half);
      svg << detail::svg_polyline(r.pts, ha, hb, f, halo_style);
      svg << detail::svg_polyline(r.pts, a, b, f, rope_style);
    }
    // The new crossing of the step that led here.
    if (i >= 1 && i - 1 < pl.steps.size() && pl.steps[i - 1].cross) {
      const bool start = pl.steps[i - 1].cross->terminal == rope_terminal::start;
      const std::size_t tp = start ? 1 : k.points.size() - 2;
      const Eigen::Vector2d c = f.map(k.points[tp].table);
      svg << "<circle cx=\"" << svg_num(c.x(), 1) << "\" cy=\"" << svg_num(c.y(), 1) << "\" r=\""
          << svg_num(opt.rope_width * 2.6, 1) << "\" fill=\"none\" stroke=\"#d0302a\" "
          << "stroke-width=\"2\"/>\n";
    }
    const Eigen::Vector2d s0 = f.map(k.points.front().table);
    const Eigen::Vector2d e0 = f.map(k.points.back().table);
    svg << "<circle cx=\"" << svg_num(s0.x(), 1) << "\" cy=\"" << svg_num(s0.y(), 1) << "\" r=\""
        << svg_num(opt.rope_width, 1) << "\" fill=\"#2a9d4b\"/>\n";
    svg << "<circle cx=\"" << svg_num(e0.x(), 1) << "\" cy=\"" << svg_num(e0.y(), 1) << "\" r=\""
        << svg_num(opt.rope_width, 1) << "\" fill=\"#d0302a\"/>\n";
    // Text under the panel: the state, then the step that leaves it.
    double ty = f.y0 + h + 16;
    const auto line = [&](const std::string& text, const char* color = "#202020") {
      svg << "<text x=\"" << svg_num(f.x0 + 4, 1) << "\" y=\"" << svg_num(ty, 1) << "\" fill=\""
          << color << "\">" << detail::svg_escape(text) << "</text>\n";
      ty += 14;
    };
    line(std::to_string(passage_count(k) / 2) + " crossing(s)" +
         (i == pl.states.size() - 1 && pl.knot && pl.knot->name && !failed
              ? ", over-closure " + *pl.knot->name
              : std::string()));
    if (i < pl.steps.size()) {
      const plan_step& st = pl.steps[i];
      const auto m = st.cross_move();
      line("\u2192 " + to_string(m ? identified_move{*m, false, false} : st.moves.front()),
           "#b0500e");
      if (st.cross) {
        const cross_parameters& c = *st.cross;
        line(to_string(c.terminal) + " " + over_under(c.direction) + " segment " +
                 std::to_string(c.segment) + ", position " + svg_num(c.position, 2),
             "#b0500e");
        line("argument " + svg_num(c.argument, 1) + "\u00b0, length " + svg_num(c.length, 2),
             "#b0500e");
      }
    } else if (failed) {
      line("no single primitive explains this step", "#d0302a");
    }
    svg << "</g>\n";
  }
  svg << "</svg>\n";
  return svg.str();
}

}  // namespace kpo
