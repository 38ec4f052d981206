/// @file
/// Stage 8 of the vision pipeline (docs/vision.md, thesis §5.2.2 "reordering"): trace the rope
/// from its start terminal to its end terminal, going straight through every crossing. `reorder`
/// runs seven named phases, each its own function in `kpo::detail` (testable on its own);
/// stage 10, the K-data of the traced rope, is `to_kdata` in `to_kdata.hpp`.
#pragma once

#include <Eigen/Core>
#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <limits>
#include <numbers>
#include <optional>
#include <span>
#include <string>
#include <tuple>
#include <utility>
#include <vector>

#include "kpo/core/assert.hpp"
#include "kpo/core/error.hpp"
#include "kpo/geometry/intersect.hpp"
#include "kpo/vision/image.hpp"
#include "kpo/vision/merge.hpp"
#include "kpo/vision/skeleton_graph.hpp"

namespace kpo {

/// Thresholds of stage 8, as multiples of the rope width w.
struct reorder_options {
  /// A branch's direction at a crossing is measured on its skeleton pixels between these two
  /// distances from the crossing's centre (near the centre thinning bends the branches).
  double direction_near = 0.75;
  double direction_far = 2.0;
  /// Largest turn (degrees) a strand may make through a crossing, between the directions of
  /// its two branches: strands curve (down to the rope's bending radius) and thinning bends
  /// the branches near the junction.
  double max_turn = 90.0;
  /// The rope's tangent at a chain point is the chord over ± this many widths (at least 2
  /// chain points).
  double tangent_window = 0.5;
  /// How far a terminal may be extended beyond the skeleton's end, along the rope, to the tip
  /// of the mask (thinning stops about w/2 short of the tip).
  double tip_extension = 1.5;
  /// Half-width of the moving average that smooths the chain's pixel staircase.
  double smoothing = 0.3;
  /// Three strands through one place: a junction that is not a crossing is reported as such
  /// when the junctions within this distance of it have six branches between them, and three
  /// crossings joined pairwise by segments shorter than this are too.
  double three_strands = 2.5;
  /// Two crossings joined by a segment shorter than this are one place where three strands
  /// meet (two strands crossing a third cannot be closer than a rope width without overlapping).
  double min_crossing_gap = 1.0;
};

/// A crossing found by stage 8.
struct traced_crossing {
  int point = 0;                                     ///< its point in the skeleton graph
  Eigen::Vector2d centre = Eigen::Vector2d::Zero();  ///< pixel coordinates
  std::array<int, 2> passages{0, 0};                 ///< its two passages (1..n), in order
  double sin_angle = 1;                              ///< |sin| of the angle between the two strands
  friend bool operator==(const traced_crossing&, const traced_crossing&) = default;
};

/// The rope traced from the start terminal to the end terminal: one polyline in pixel
/// coordinates, the K-data points on it, and the crossings.
struct traced_rope {
  /// Chain points from the start tip to the end tip (pixel coordinates): the skeleton pixels,
  /// each crossing's centre once per passage, and the tips.
  std::vector<Eigen::Vector2d> polyline;
  /// Unit tangent at every chain point, along the tracing direction.
  std::vector<Eigen::Vector2d> tangent;
  /// Index into `polyline` of K-data point p (0 = start, 1..n passages, n+1 = end).
  std::vector<std::size_t> point_index;
  /// Crossing of passage p (`crossing_of[p-1]`, index into `crossings`).
  std::vector<int> crossing_of;
  std::vector<traced_crossing> crossings;
  /// The skeleton-graph point the trace started at (the start terminal).
  int start_point = 0;
  friend bool operator==(const traced_rope&, const traced_rope&) = default;
};

namespace detail {

template <class = void>
inline std::string pixel_text(double x, double y) {
  return "(" + std::to_string(static_cast<long>(std::lround(x))) + ", " +
         std::to_string(static_cast<long>(std::lround(y))) + ")";
}

// A segment end at a point: the segment and whether the point is its `from` end.
struct port {
  int segment = 0;
  bool at_from = true;
};

// Pixels of a segment leaving its point through port `p`, then the far point's centre.
template <class = void>
inline std::vector<Eigen::Vector2d> outward(const skeleton_graph& g, const port& p) {
  const skeleton_segment& s = g.segments[static_cast<std::size_t>(p.segment)];
  std::vector<Eigen::Vector2d> out;
  out.reserve(s.path.size() + 1);
  if (p.at_from) {
    for (const auto& q : s.path) out.emplace_back(q.x, q.y);
    out.push_back(g.points[static_cast<std::size_t>(s.to)].centre);
  } else {
    for (auto it = s.path.rbegin(); it != s.path.rend(); ++it) out.emplace_back(it->x, it->y);
    out.push_back(g.points[static_cast<std::size_t>(s.from)].centre);
  }
  return out;
}

// The first stretch of a branch leaving centre c: its pixels, in order, up to the first one
// farther than `far` from c (a loop comes back near c; its other end is another branch).
template <class = void>
inline std::vector<Eigen::Vector2d> first_stretch(const std::vector<Eigen::Vector2d>& px,
                                                  const Eigen::Vector2d& c, double far) {
  std::vector<Eigen::Vector2d> out;
  for (const auto& q : px) {
    if ((q - c).norm() > far) break;
    out.push_back(q);
  }
  if (out.empty() && !px.empty()) out.push_back(px.front());
  return out;
}

// Mean of a branch's first-stretch pixels at least `near` from c (falling back to those at
// least half a pixel away, then to the last one).
template <class = void>
inline Eigen::Vector2d stretch_mean(const std::vector<Eigen::Vector2d>& px,
                                    const Eigen::Vector2d& c, double near, double far) {
  const std::vector<Eigen::Vector2d> st = first_stretch(px, c, far);
  for (const double lo : {near, 0.5}) {
    Eigen::Vector2d sum = Eigen::Vector2d::Zero();
    int n = 0;
    for (const auto& q : st)
      if ((q - c).norm() >= lo) {
        sum += q;
        ++n;
      }
    if (n > 0) return sum / n;
  }
  return st.back();
}

// Unit direction in which a branch leaves centre c: towards `stretch_mean`.
template <class = void>
inline Eigen::Vector2d branch_direction(const std::vector<Eigen::Vector2d>& px,
                                        const Eigen::Vector2d& c, double near, double far) {
  const Eigen::Vector2d d = stretch_mean(px, c, near, far) - c;
  const double len = d.norm();
  return len > 0 ? Eigen::Vector2d(d / len) : Eigen::Vector2d(1, 0);
}

// Branches leaving the junctions within `radius` of junction `j` (counting a segment between
// two of them as internal): 6 there means three strands cross at one place.
template <class = void>
inline int branches_near(const skeleton_graph& g, const std::vector<int>& deg, std::size_t j,
                         double radius) {
  std::vector<char> in(g.points.size(), 0);
  int total = 0;
  for (std::size_t i = 0; i < g.points.size(); ++i)
    if (g.points[i].kind == skeleton_point_kind::junction &&
        (g.points[i].centre - g.points[j].centre).norm() <= radius) {
      in[i] = 1;
      total += deg[i];
    }
  for (const auto& s : g.segments)
    if (in[static_cast<std::size_t>(s.from)] && in[static_cast<std::size_t>(s.to)]) total -= 2;
  return total;
}


// The error of a junction with six branches around it, or none.
template <class = void>
[[noreturn]] inline void raise_three_strands(const Eigen::Vector2d& at, const char* why) {
  detail::raise<invalid_image>("a crossing of three strands at pixel " +
                               pixel_text(at.x(), at.y()) + " (" + why + ")");
}

/// Phase 1 of stage 8: the graph is one open rope — no closed loop, every junction a crossing
/// of two strands (four branches), exactly two ends. Returns the two ends (points of `g`, in
/// graph order). `deg` = `g.degrees()`, `w` the rope width.
/// @throws invalid_image as `reorder` (loops, ends, junctions that are not crossings).
template <class = void>
inline std::array<int, 2> rope_ends(const skeleton_graph& g, const std::vector<int>& deg,
                                    double w, const reorder_options& opt) {
  if (!g.loops.empty())
    detail::raise<invalid_image>(
        "the rope has no ends: its skeleton is a closed loop through pixel " +
        pixel_text(g.loops[0].x, g.loops[0].y));
  std::vector<int> ends;
  for (std::size_t i = 0; i < g.points.size(); ++i) {
    const skeleton_point& p = g.points[i];
    if (p.kind == skeleton_point_kind::end) {
      ends.push_back(static_cast<int>(i));
      continue;
    }
    const int d = deg[i];
    if (d == 4) continue;
    if (d == 6 || branches_near(g, deg, i, opt.three_strands * w) == 6)
      raise_three_strands(p.centre, "six branches meet around it");
    detail::raise<invalid_image>("the junction at pixel " + pixel_text(p.centre.x(), p.centre.y()) +
                                 " is not a crossing: " + std::to_string(d) +
                                 " branches meet there (a crossing has 4)");
  }
  if (ends.empty()) {
    if (g.points.empty()) detail::raise<invalid_image>("no rope: the skeleton is empty");
    detail::raise<invalid_image>("the rope has no ends: every branch of the junction at pixel " +
                                 pixel_text(g.points[0].centre.x(), g.points[0].centre.y()) +
                                 " loops back");
  }
  if (ends.size() > 2) {
    std::string list;
    for (std::size_t i = 0; i < ends.size() && i < 4; ++i)
      list += (i ? ", " : "") + pixel_text(g.points[static_cast<std::size_t>(ends[i])].centre.x(),
                                           g.points[static_cast<std::size_t>(ends[i])].centre.y());
    if (ends.size() > 4) list += ", ...";
    detail::raise<invalid_image>("more than two rope ends (" + std::to_string(ends.size()) +
                                 "): at pixels " + list + " — more than one rope, or a branch");
  }
  KPO_ASSERT(ends.size() == 2, "segment ends pair up, so ends come in pairs");
  return {ends[0], ends[1]};
}

/// The segment ends at every point of `g` (`result[i]`: those at point i, in segment order).
template <class = void>
inline std::vector<std::vector<port>> point_ports(const skeleton_graph& g) {
  std::vector<std::vector<port>> ports(g.points.size());
  for (std::size_t k = 0; k < g.segments.size(); ++k) {
    ports[static_cast<std::size_t>(g.segments[k].from)].push_back({static_cast<int>(k), true});
    ports[static_cast<std::size_t>(g.segments[k].to)].push_back({static_cast<int>(k), false});
  }
  return ports;
}

/// The pairing of a crossing's four branches into two strands, as phase 2 of stage 8 finds it.
struct crossing_pairing {
  int crossing = -1;                       ///< index into `traced_rope::crossings` (-1: none)
  std::array<int, 4> partner{0, 1, 2, 3};  ///< partner[b]: the port paired with port b
  std::array<Eigen::Vector2d, 4> dir;      ///< outward unit direction of each branch
  Eigen::Vector2d centre = Eigen::Vector2d::Zero();  ///< where the two strands cross
  double sin_angle = 1;  ///< |sin| of the angle between the two strands
};

/// The pairing of four outward branch directions whose pairs are most nearly opposite (the
/// smallest sum of dot products): `result[b]` is the branch paired with branch b.
template <class = void>
[[nodiscard]] inline std::array<int, 4> pair_branches(const std::array<Eigen::Vector2d, 4>& dir) {
  static constexpr std::array<std::array<int, 4>, 3> pairings = {
      {{{1, 0, 3, 2}}, {{2, 3, 0, 1}}, {{3, 2, 1, 0}}}};
  double best = std::numeric_limits<double>::infinity();
  std::size_t best_k = 0;
  for (std::size_t k = 0; k < 3; ++k) {
    double score = 0;
    for (std::size_t b = 0; b < 4; ++b)
      score += dir[b].dot(dir[static_cast<std::size_t>(pairings[k][b])]);
    if (score < best) {
      best = score;
      best_k = k;
    }
  }
  return pairings[best_k];
}

/// The point of a branch (pixels away from its point) at arc length `reach` along it, or its
/// last pixel if it is shorter.
template <class = void>
[[nodiscard]] inline Eigen::Vector2d point_at_arc(const std::vector<Eigen::Vector2d>& px,
                                                  double reach) {
  double s = 0;
  for (std::size_t k = 1; k < px.size(); ++k) {
    s += (px[k] - px[k - 1]).norm();
    if (s >= reach) return px[k];
  }
  return px.back();
}

/// The pairing of a long crossing point's branches (`px[b]`: pixels away from the point,
/// `dir[b]` their directions): each strand runs straight through, so for the right pairing
/// the chord between the two branches' points at arc `reach` is along both directions. Score:
/// Σ over the pairs (i, j) of (1 + d_i·d_j) + (1 + d_i·ĉ) + (1 − d_j·ĉ), ĉ the unit chord from
/// i's point to j's; the smallest wins. At a 10° crossing the wrong pairings are off by 5–10°
/// in each term, over a chord of more than 10 rope widths.
template <class = void>
[[nodiscard]] inline std::array<int, 4> pair_long_branches(
    const std::array<std::vector<Eigen::Vector2d>, 4>& px,
    const std::array<Eigen::Vector2d, 4>& dir, double reach) {
  std::array<Eigen::Vector2d, 4> far;
  for (std::size_t b = 0; b < 4; ++b) far[b] = point_at_arc(px[b], reach);
  static constexpr std::array<std::array<int, 4>, 3> pairings = {
      {{{1, 0, 3, 2}}, {{2, 3, 0, 1}}, {{3, 2, 1, 0}}}};
  double best = std::numeric_limits<double>::infinity();
  std::size_t best_k = 0;
  for (std::size_t k = 0; k < 3; ++k) {
    double score = 0;
    for (std::size_t a = 0; a < 4; ++a) {
      const auto b = static_cast<std::size_t>(pairings[k][a]);
      if (b < a) continue;
      const Eigen::Vector2d chord = far[b] - far[a];
      const Eigen::Vector2d u = chord.norm() > 0 ? Eigen::Vector2d(chord.normalized()) : dir[b];
      score += (1 + dir[a].dot(dir[b])) + (1 + dir[a].dot(u)) + (1 - dir[b].dot(u));
    }
    if (score < best) {
      best = score;
      best_k = k;
    }
  }
  return pairings[best_k];
}

/// Where the two strands of a paired crossing meet: the intersection of their lines (each
/// through the mean of its two branches' stretch means, along its through-direction) when the
/// strands are not too shallow (|sin| > 0.2) and it lies on the crossing's own junction region —
/// within `w` of its centre `c` or of one of its `pixels` (a merged point's junctions and
/// bridges); else `c`. The mean `c` alone is not where the strands cross when the merged point
/// also holds the junctions of a hole next to the crossing (a ragged mask beside it): the mean
/// then lies a rope width or two along one strand, and stage 9 would read that strand's height
/// inside the overlap. Also returns |sin| of the angle between the strands.
template <class = void>
inline std::pair<Eigen::Vector2d, double> strand_centre(
    const std::array<std::vector<Eigen::Vector2d>, 4>& px, const crossing_pairing& cp,
    const Eigen::Vector2d& c, std::span<const pixel_pos> pixels, double w,
    const reorder_options& opt) {
  const int a0 = 0, a1 = cp.partner[0];
  int b0 = 1;
  while (b0 == a1) ++b0;
  const int b1 = cp.partner[static_cast<std::size_t>(b0)];
  const auto at = [](int b) { return static_cast<std::size_t>(b); };
  const Eigen::Vector2d ua = (cp.dir[at(a0)] - cp.dir[at(a1)]).normalized();
  const Eigen::Vector2d ub = (cp.dir[at(b0)] - cp.dir[at(b1)]).normalized();
  const auto mean = [&](int b) {
    return stretch_mean(px[at(b)], c, opt.direction_near * w, opt.direction_far * w);
  };
  const Eigen::Vector2d pa = 0.5 * (mean(a0) + mean(a1));
  const Eigen::Vector2d pb = 0.5 * (mean(b0) + mean(b1));
  const double sin_angle = std::abs(cross2(ua, ub));
  if (sin_angle > 0.2)
    if (const auto x = line_intersection(pa, ua, pb, ub)) {
      bool on_point = (x->point - c).norm() <= w;
      for (std::size_t k = 0; k < pixels.size() && !on_point; ++k)
        on_point = (x->point - Eigen::Vector2d(pixels[k].x, pixels[k].y)).norm() <= w;
      if (on_point) return {x->point, sin_angle};
    }
  return {c, sin_angle};
}

/// Phase 2 of stage 8 for junction `i` (four branches, `ports` = its ports): measures each
/// branch's outward direction, pairs the branches into two strands (`pair_branches`), checks
/// that each strand turns by at most `max_turn` through the junction, and places the crossing
/// (`strand_centre`). `crossing` is left for the caller.
/// @throws invalid_image naming the pixel when a strand turns too much (or six branches meet
/// around the junction: three strands).
template <class = void>
inline crossing_pairing pair_crossing(const skeleton_graph& g, const std::vector<int>& deg,
                                      std::size_t i, const std::vector<port>& ports, double w,
                                      const reorder_options& opt) {
  crossing_pairing cp;
  const Eigen::Vector2d c = g.points[i].centre;
  std::array<std::vector<Eigen::Vector2d>, 4> px;
  // A long crossing point (the merged X of a shallow crossing, `merge_shallow_crossings`): its
  // branches start far from its centre, so each is measured along itself.
  double extent = 0;
  for (const auto& q : g.points[i].pixels)
    extent = std::max(extent, (Eigen::Vector2d(q.x, q.y) - c).norm());
  const bool long_point = extent > w;
  for (std::size_t b = 0; b < 4; ++b) {
    px[b] = outward(g, ports[b]);
    cp.dir[b] = long_point ? branch_heading(px[b], opt.direction_near * w, 2 * opt.direction_far * w)
                           : branch_direction(px[b], c, opt.direction_near * w, opt.direction_far * w);
  }
  cp.partner = long_point ? pair_long_branches(px, cp.dir, 2 * opt.direction_far * w)
                          : pair_branches(cp.dir);
  if (long_point) {
    // Thinning flares the branches where they leave a Y-junction, so a shallow crossing's
    // branch directions are taken from the centre to each branch's point 4 w beyond its
    // junction: the two points of a strand lie symmetrically about the crossing, and their chord
    // is parallel to the strand's tangent there even when it curves (a circular arc's chord is
    // parallel to the tangent at its middle).
    for (std::size_t b = 0; b < 4; ++b) {
      const Eigen::Vector2d d = point_at_arc(px[b], 2 * opt.direction_far * w) - c;
      if (d.norm() > 0) cp.dir[b] = d.normalized();
    }
  }
  // Each strand must run on through: its branches' directions at most max_turn off opposite.
  const double min_cos = -std::cos(opt.max_turn * std::numbers::pi / 180.0);
  for (std::size_t b = 0; b < 4; ++b)
    if (cp.dir[b].dot(cp.dir[static_cast<std::size_t>(cp.partner[b])]) > min_cos) {
      if (branches_near(g, deg, i, opt.three_strands * w) == 6)
        raise_three_strands(c, "six branches meet around it");
      detail::raise<invalid_image>(
          "the junction at pixel " + pixel_text(c.x(), c.y()) +
          " is not a crossing: its four branches do not continue straight through it");
    }
  std::tie(cp.centre, cp.sin_angle) = strand_centre(px, cp, c, g.points[i].pixels, w, opt);
  return cp;
}

/// Phase 3 of stage 8: three strands through one place. Thinning leaves them as two crossings
/// joined by a segment shorter than `min_crossing_gap`·w (two strands crossing the same strand
/// cannot be closer without overlapping), or as three crossings joined pairwise by segments
/// shorter than `three_strands`·w (a tiny triangle, whose way round is not in the picture).
/// O(Σ degree²) over the short segments.
/// @throws invalid_image naming the place's pixel.
template <class = void>
inline void reject_three_strands(const skeleton_graph& g, double w, const reorder_options& opt) {
  const auto centre = [&](int p) { return g.points[static_cast<std::size_t>(p)].centre; };
  const auto is_junction = [&](int p) {
    return g.points[static_cast<std::size_t>(p)].kind == skeleton_point_kind::junction;
  };
  for (const auto& sg : g.segments)
    if (sg.from != sg.to && sg.length < opt.min_crossing_gap * w && is_junction(sg.from) &&
        is_junction(sg.to))
      raise_three_strands(0.5 * (centre(sg.from) + centre(sg.to)),
                          "two crossings closer than a rope width");
  // Short segments by end point, and the set of point pairs they join: every triangle of
  // short segments is found from its corners.
  const double short_len = opt.three_strands * w;
  std::vector<std::vector<int>> near(g.points.size());
  std::vector<std::pair<int, int>> joined;
  for (const auto& sg : g.segments)
    if (sg.from != sg.to && sg.length < short_len) {
      near[static_cast<std::size_t>(sg.from)].push_back(sg.to);
      near[static_cast<std::size_t>(sg.to)].push_back(sg.from);
      joined.emplace_back(std::min(sg.from, sg.to), std::max(sg.from, sg.to));
    }
  std::sort(joined.begin(), joined.end());
  for (std::size_t c = 0; c < near.size(); ++c) {
    const auto& nb = near[c];
    for (std::size_t x = 0; x < nb.size(); ++x)
      for (std::size_t y = x + 1; y < nb.size(); ++y) {
        const int u = nb[x], v = nb[y];
        if (u == v || u == static_cast<int>(c) || v == static_cast<int>(c)) continue;
        if (!std::binary_search(joined.begin(), joined.end(),
                                std::pair{std::min(u, v), std::max(u, v)}))
          continue;
        raise_three_strands((g.points[c].centre + centre(u) + centre(v)) / 3.0,
                            "three crossings closer than the rope allows");
      }
  }
}

/// Phase 4 of stage 8: of the two rope ends, the start terminal is the one nearest `target`
/// (pixel coordinates; the first end on a tie). Returns {start, end}.
template <class = void>
[[nodiscard]] inline std::array<int, 2> start_and_end(const skeleton_graph& g,
                                                      const std::array<int, 2>& ends,
                                                      const Eigen::Vector2d& target) {
  const auto& e0 = g.points[static_cast<std::size_t>(ends[0])];
  const auto& e1 = g.points[static_cast<std::size_t>(ends[1])];
  const bool first = (e0.centre - target).squaredNorm() <= (e1.centre - target).squaredNorm();
  return first ? ends : std::array<int, 2>{ends[1], ends[0]};
}

/// Appends chain point `q`, first filling a gap wider than 1.5 px with points 1 px apart (the
/// chain jumps where it joins a crossing's centre or a tip), so that chain points measure
/// length.
template <class = void>
inline void append_chain_point(std::vector<Eigen::Vector2d>& poly, const Eigen::Vector2d& q) {
  if (!poly.empty()) {
    const Eigen::Vector2d p0 = poly.back();
    const double gap = (q - p0).norm();
    if (gap > 1.5) {
      const int k = static_cast<int>(std::ceil(gap));
      for (int j = 1; j < k; ++j) poly.push_back(p0 + (q - p0) * (static_cast<double>(j) / k));
    }
  }
  poly.push_back(q);
}

/// The strand's direction through each passage, which overrides the chord tangent there:
/// `dir[k]` at chain point `at[k]`.
struct passage_tangents {
  std::vector<Eigen::Vector2d> dir;
  std::vector<std::size_t> at;
};

/// Phase 5 of stage 8: walks from `start_point` along the segments, through every crossing to
/// its paired port, to `end_point`. Fills `rope.polyline` (skeleton pixels, each crossing's
/// centre once per passage), `point_index`, `crossing_of` and the crossings' `passages`
/// (`rope.crossings` holds one entry per paired junction); returns the through-directions.
/// @throws invalid_image naming the pixel if the walk closes on itself or leaves a segment
/// unwalked (a closed strand that crosses the rope).
template <class = void>
inline passage_tangents walk_rope(const skeleton_graph& g,
                                  const std::vector<std::vector<port>>& ports,
                                  const std::vector<crossing_pairing>& pairing, int start_point,
                                  int end_point, traced_rope& rope) {
  passage_tangents through;
  std::vector<char> used(g.segments.size(), 0);
  std::vector<Eigen::Vector2d>& poly = rope.polyline;
  poly.push_back(g.points[static_cast<std::size_t>(start_point)].centre);
  rope.point_index.push_back(0);
  port cur = ports[static_cast<std::size_t>(start_point)][0];
  for (;;) {
    const skeleton_segment& s = g.segments[static_cast<std::size_t>(cur.segment)];
    KPO_ASSERT(!used[static_cast<std::size_t>(cur.segment)], "each segment is walked once");
    used[static_cast<std::size_t>(cur.segment)] = 1;
    if (cur.at_from)
      for (const auto& q : s.path) append_chain_point(poly, Eigen::Vector2d(q.x, q.y));
    else
      for (auto it = s.path.rbegin(); it != s.path.rend(); ++it)
        append_chain_point(poly, Eigen::Vector2d(it->x, it->y));
    const int node = cur.at_from ? s.to : s.from;
    if (node == end_point) {
      append_chain_point(poly, g.points[static_cast<std::size_t>(node)].centre);
      rope.point_index.push_back(poly.size() - 1);
      break;
    }
    const crossing_pairing& cp = pairing[static_cast<std::size_t>(node)];
    KPO_ASSERT(cp.crossing >= 0, "an inner point of the walk is a crossing");
    // Which port of the node did we arrive through?
    const auto& np = ports[static_cast<std::size_t>(node)];
    int in = -1;
    for (int b = 0; b < 4; ++b)
      if (np[static_cast<std::size_t>(b)].segment == cur.segment &&
          np[static_cast<std::size_t>(b)].at_from == !cur.at_from)
        in = b;
    KPO_ASSERT(in >= 0, "arrival port found");
    const int out = cp.partner[static_cast<std::size_t>(in)];
    append_chain_point(poly, cp.centre);
    rope.point_index.push_back(poly.size() - 1);
    const int passage = static_cast<int>(rope.point_index.size()) - 1;
    rope.crossing_of.push_back(cp.crossing);
    traced_crossing& tc = rope.crossings[static_cast<std::size_t>(cp.crossing)];
    KPO_ASSERT(tc.passages[1] == 0, "a crossing is passed twice");
    tc.passages[tc.passages[0] == 0 ? 0 : 1] = passage;
    through.dir.push_back(
        (cp.dir[static_cast<std::size_t>(out)] - cp.dir[static_cast<std::size_t>(in)])
            .normalized());
    through.at.push_back(poly.size() - 1);
    cur = np[static_cast<std::size_t>(out)];
    if (used[static_cast<std::size_t>(cur.segment)]) {
      // Only possible if the walk closes on itself, i.e. the strands form a closed curve.
      detail::raise<invalid_image>("the rope's strands through the crossing at pixel " +
                                   pixel_text(cp.centre.x(), cp.centre.y()) +
                                   " close on themselves");
    }
  }
  for (std::size_t k = 0; k < g.segments.size(); ++k) {
    if (used[k]) continue;
    const skeleton_segment& s = g.segments[k];
    const Eigen::Vector2d at =
        s.path.empty() ? g.points[static_cast<std::size_t>(s.from)].centre
                       : Eigen::Vector2d(s.path[s.path.size() / 2].x, s.path[s.path.size() / 2].y);
    detail::raise<invalid_image>("more than one rope: a closed strand through pixel " +
                                 pixel_text(at.x(), at.y()) +
                                 " crosses the rope but is not part of it");
  }
  return through;
}

/// Half-width (in chain points) of the chords that give the tangents: `tangent_window`·w,
/// at least 2.
template <class = void>
[[nodiscard]] inline int tangent_half_window(double w, const reorder_options& opt) {
  return std::max(2, static_cast<int>(std::lround(opt.tangent_window * w)));
}

/// Unit tangent at chain point `i`: the chord from point i − h to point i + h (clamped to the
/// chain); (1, 0) when the chord is degenerate.
template <class = void>
[[nodiscard]] inline Eigen::Vector2d chord_tangent(const std::vector<Eigen::Vector2d>& poly,
                                                   std::size_t i, int h) {
  const std::size_t hh = static_cast<std::size_t>(h);
  const std::size_t lo = i >= hh ? i - hh : 0;
  const std::size_t hi = std::min(poly.size() - 1, i + hh);
  const Eigen::Vector2d d = poly[hi] - poly[lo];
  const double len = d.norm();
  return len > 0 ? Eigen::Vector2d(d / len) : Eigen::Vector2d(1, 0);
}

/// `chord_tangent` at every chain point.
template <class = void>
[[nodiscard]] inline std::vector<Eigen::Vector2d> chord_tangents(
    const std::vector<Eigen::Vector2d>& poly, int h) {
  std::vector<Eigen::Vector2d> t(poly.size());
  for (std::size_t i = 0; i < poly.size(); ++i) t[i] = chord_tangent(poly, i, h);
  return t;
}

/// The tip of the mask from `from` along unit `dir`: the farthest point, in steps of half a
/// pixel up to `max_len`, before the first step off the mask.
template <class = void>
[[nodiscard]] inline Eigen::Vector2d mask_tip(const view_u8& mask, const Eigen::Vector2d& from,
                                              const Eigen::Vector2d& dir, double max_len) {
  Eigen::Vector2d tip = from;
  for (double t = 0.5; t <= max_len; t += 0.5) {
    const Eigen::Vector2d q = from + t * dir;
    const int x = static_cast<int>(std::lround(q.x()));
    const int y = static_cast<int>(std::lround(q.y()));
    if (!mask.contains(x, y) || mask(x, y) == 0) break;
    tip = q;
  }
  return tip;
}

/// Phase 6 of stage 8: thinning stops about w/2 short of the rope's tips, so each terminal is
/// moved along the rope (its chord tangent, half-window `h`) to the mask's tip, at most
/// `tip_extension`·w, with chain points 1 px apart in between. Shifts `rope.point_index` and
/// `through.at` by what is put in front.
template <class = void>
inline void extend_terminals(traced_rope& rope, passage_tangents& through, const view_u8& mask,
                             double w, int h, const reorder_options& opt) {
  std::vector<Eigen::Vector2d>& poly = rope.polyline;
  const std::size_t m = poly.size();
  if (m < 2) return;
  const double max_len = opt.tip_extension * w;
  const Eigen::Vector2d tip0 = mask_tip(mask, poly.front(), -chord_tangent(poly, 0, h), max_len);
  const Eigen::Vector2d tip1 = mask_tip(mask, poly.back(), chord_tangent(poly, m - 1, h), max_len);
  if ((tip0 - poly.front()).norm() >= 0.5) {
    // Points from the tip to the old first point, 1 px apart.
    const Eigen::Vector2d p0 = poly.front();
    const int k = std::max(1, static_cast<int>(std::ceil((p0 - tip0).norm() - 0.5)));
    std::vector<Eigen::Vector2d> head;
    for (int j = 0; j < k; ++j) head.push_back(tip0 + (p0 - tip0) * (static_cast<double>(j) / k));
    poly.insert(poly.begin(), head.begin(), head.end());
    const auto shift = head.size();
    for (std::size_t i = 1; i < rope.point_index.size(); ++i) rope.point_index[i] += shift;
    for (auto& f : through.at) f += shift;
  }
  if ((tip1 - poly.back()).norm() >= 0.5) {
    append_chain_point(poly, tip1);
    rope.point_index.back() = poly.size() - 1;
  }
}

/// Phase 7 of stage 8: smooths the pixel staircase (an 8-connected chain is ~8 % longer than
/// the curve it follows) by a centred moving average over ± `k` chain points, narrowed near the
/// `fixed` chain points (sorted: the K-data points, tips and crossing centres), which stay
/// where they are. Nothing happens for k < 1 or fewer than 3 points.
template <class = void>
inline void smooth_chain(std::vector<Eigen::Vector2d>& poly, const std::vector<std::size_t>& fixed,
                         int k) {
  if (k < 1 || poly.size() <= 2) return;
  std::vector<Eigen::Vector2d> out = poly;
  std::size_t next_fixed = 0;
  for (std::size_t i = 0; i < poly.size(); ++i) {
    while (next_fixed < fixed.size() && fixed[next_fixed] < i) ++next_fixed;
    const std::size_t after = next_fixed < fixed.size() ? fixed[next_fixed] : poly.size() - 1;
    const std::size_t before = next_fixed > 0 ? fixed[next_fixed - 1] : 0;
    const std::size_t room = std::min({static_cast<std::size_t>(k), i - before, after - i});
    if (room == 0) continue;
    Eigen::Vector2d sum = Eigen::Vector2d::Zero();
    for (std::size_t j = i - room; j <= i + room; ++j) sum += poly[j];
    out[i] = sum / static_cast<double>(2 * room + 1);
  }
  poly.swap(out);
}

}  // namespace detail

/// Stage 8: orders the rope, in named phases (each a function in `kpo::detail`):
/// 1. `rope_ends` checks that the graph (after stage 7) is one open rope — exactly two ends,
///    every junction a crossing of two strands (four branches), no closed curve;
/// 2. `pair_crossing` pairs the four branches of every crossing into two strands by direction
///    continuity (the pairing whose pairs are most nearly opposite; no strand may turn by more
///    than `max_turn`) and places the crossing where the two strands' lines meet;
/// 3. `reject_three_strands` rejects three strands through one place;
/// 4. `start_and_end`: the start terminal is the end nearest `start` (pixel coordinates;
///    default: pixel (0, 0), the image's top-left corner);
/// 5. `walk_rope` walks from the start terminal along the segments, straight through every
///    crossing, to the end terminal;
/// 6. `extend_terminals` extends each terminal along the rope to the mask's tip;
/// 7. `smooth_chain` smooths the chain by a moving average over ±`smoothing`·w points (the
///    K-data points stay put); then the tangents are chords over ±`tangent_window`·w chain
///    points (`chord_tangents`), at a crossing the strand's direction through it.
/// `mask` is the cleaned mask, `rope_width` the measured width in pixels.
/// Complexity O(points · segments + chain length).
/// @throws invalid_image naming the pixel: no rope ends (a closed loop), more than two ends, a
/// junction that is not a crossing (three, five or more branches, or four that do not pair
/// into two straight strands), a crossing of three strands (six branches, two crossings closer
/// than `min_crossing_gap`·w, or three joined pairwise closer than `three_strands`·w), or
/// strands that the trace from the start never reaches (a second, closed rope through the
/// crossings).
template <class = void>
[[nodiscard]] inline traced_rope reorder(const skeleton_graph& g, const view_u8& mask,
                                         double rope_width, const reorder_options& opt = {},
                                         std::optional<Eigen::Vector2d> start = std::nullopt) {
  if (!(rope_width > 0) || !std::isfinite(rope_width))
    detail::raise<invalid_image>("reorder: the rope width must be positive");
  const double w = rope_width;
  const std::vector<int> deg = g.degrees();
  const std::array<int, 2> ends = detail::rope_ends(g, deg, w, opt);
  const std::vector<std::vector<detail::port>> ports = detail::point_ports(g);
  traced_rope rope;
  std::vector<detail::crossing_pairing> pairing(g.points.size());
  for (std::size_t i = 0; i < g.points.size(); ++i) {
    if (g.points[i].kind != skeleton_point_kind::junction) continue;
    detail::crossing_pairing& cp = pairing[i];
    cp = detail::pair_crossing(g, deg, i, ports[i], w, opt);
    cp.crossing = static_cast<int>(rope.crossings.size());
    traced_crossing tc;
    tc.point = static_cast<int>(i);
    tc.centre = cp.centre;
    tc.sin_angle = cp.sin_angle;
    rope.crossings.push_back(tc);
  }
  detail::reject_three_strands(g, w, opt);
  const auto [start_point, end_point] =
      detail::start_and_end(g, ends, start.value_or(Eigen::Vector2d::Zero()));
  rope.start_point = start_point;
  detail::passage_tangents through =
      detail::walk_rope(g, ports, pairing, start_point, end_point, rope);
  const int h = detail::tangent_half_window(w, opt);
  detail::extend_terminals(rope, through, mask, w, h, opt);
  detail::smooth_chain(rope.polyline, rope.point_index,
                       static_cast<int>(std::lround(opt.smoothing * w)));
  rope.tangent = detail::chord_tangents(rope.polyline, h);
  for (std::size_t k = 0; k < through.dir.size(); ++k) rope.tangent[through.at[k]] = through.dir[k];
  return rope;
}

}  // namespace kpo
