/// @file
/// Stage 8 of the vision pipeline (SPEC §7, thesis §5.2.2 "reordering"): trace the rope from
/// its start terminal to its end terminal, going straight through every crossing.
#pragma once

#include <Eigen/Core>
#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <limits>
#include <optional>
#include <string>
#include <vector>

#include "kpo/core/error.hpp"
#include "kpo/geometry/kdata.hpp"
#include "kpo/vision/camera.hpp"
#include "kpo/vision/image.hpp"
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
inline Eigen::Vector2d branch_direction(const std::vector<Eigen::Vector2d>& px,
                                        const Eigen::Vector2d& c, double near, double far) {
  const Eigen::Vector2d d = stretch_mean(px, c, near, far) - c;
  const double len = d.norm();
  return len > 0 ? Eigen::Vector2d(d / len) : Eigen::Vector2d(1, 0);
}

// Least-squares intersection of two lines (point a + t·u, point b + s·v); nullopt if parallel.
inline std::optional<Eigen::Vector2d> intersect(const Eigen::Vector2d& a, const Eigen::Vector2d& u,
                                                const Eigen::Vector2d& b,
                                                const Eigen::Vector2d& v) {
  const double den = u.x() * v.y() - u.y() * v.x();
  if (std::abs(den) < 1e-9) return std::nullopt;
  const Eigen::Vector2d d = b - a;
  const double t = (d.x() * v.y() - d.y() * v.x()) / den;
  return Eigen::Vector2d(a + t * u);
}

// Branches leaving the junctions within `radius` of junction `j` (counting a segment between
// two of them as internal): 6 there means three strands cross at one place.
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

}  // namespace detail

/// Stage 8: orders the rope. Checks that the graph (after stage 7) is one open rope — exactly
/// two ends, every junction a crossing of two strands (four branches), no closed curve — then
/// pairs the four branches of every crossing into two strands by direction continuity (the
/// pairing whose pairs are most nearly opposite; no strand may turn by more than
/// `max_turn`), and
/// walks from the start terminal along the segments, straight through every crossing, to the
/// end terminal. The start terminal is the end nearest `start` (pixel coordinates; default:
/// pixel (0, 0), the image's top-left corner). Each terminal is extended along the rope to the
/// mask's tip, and each crossing's centre is the intersection of its two strands' lines.
/// The chain is smoothed by a moving average over ±`smoothing`·w points (the K-data points stay
/// put); tangents come from chords over ±`tangent_window`·w chain points; at a crossing, the
/// strand's direction through it.
/// `mask` is the cleaned mask, `rope_width` the measured width in pixels.
/// Complexity O(points · segments + chain length).
/// @throws invalid_image naming the pixel: no rope ends (a closed loop), more than two ends, a
/// junction that is not a crossing (three, five or more branches, or four that do not pair
/// into two straight strands), a crossing of three strands (six branches, two crossings closer
/// than `min_crossing_gap`·w, or three joined pairwise closer than `three_strands`·w), or
/// strands that the
/// trace from the start never reaches (a second, closed rope through the crossings).
[[nodiscard]] inline traced_rope reorder(const skeleton_graph& g, const view_u8& mask,
                                         double rope_width, const reorder_options& opt = {},
                                         std::optional<Eigen::Vector2d> start = std::nullopt) {
  using detail::pixel_text;
  if (!(rope_width > 0) || !std::isfinite(rope_width))
    detail::raise<invalid_image>("reorder: the rope width must be positive");
  const double w = rope_width;
  if (!g.loops.empty())
    detail::raise<invalid_image>(
        "the rope has no ends: its skeleton is a closed loop through pixel " +
        pixel_text(g.loops[0].x, g.loops[0].y));
  const std::vector<int> deg = g.degrees();
  std::vector<int> ends;
  for (std::size_t i = 0; i < g.points.size(); ++i) {
    const skeleton_point& p = g.points[i];
    if (p.kind == skeleton_point_kind::end) {
      ends.push_back(static_cast<int>(i));
      continue;
    }
    const int d = deg[i];
    if (d == 4) continue;
    const std::string at = pixel_text(p.centre.x(), p.centre.y());
    if (d == 6 || detail::branches_near(g, deg, i, opt.three_strands * w) == 6)
      detail::raise<invalid_image>("a crossing of three strands at pixel " + at +
                                   " (six branches meet around it)");
    detail::raise<invalid_image>("the junction at pixel " + at + " is not a crossing: " +
                                 std::to_string(d) + " branches meet there (a crossing has 4)");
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

  // Ports of every point.
  std::vector<std::vector<detail::port>> ports(g.points.size());
  for (std::size_t k = 0; k < g.segments.size(); ++k) {
    ports[static_cast<std::size_t>(g.segments[k].from)].push_back({static_cast<int>(k), true});
    ports[static_cast<std::size_t>(g.segments[k].to)].push_back({static_cast<int>(k), false});
  }
  // Pair the branches of every crossing; refine its centre.
  struct crossing_info {
    int crossing = -1;                       // index into result.crossings
    std::array<int, 4> partner{0, 1, 2, 3};  // partner[i]: the port paired with port i
    std::array<Eigen::Vector2d, 4> dir;      // outward branch directions
    Eigen::Vector2d centre;
  };
  traced_rope rope;
  std::vector<crossing_info> info(g.points.size());
  for (std::size_t i = 0; i < g.points.size(); ++i) {
    if (g.points[i].kind != skeleton_point_kind::junction) continue;
    crossing_info& ci = info[i];
    const Eigen::Vector2d c = g.points[i].centre;
    std::array<std::vector<Eigen::Vector2d>, 4> px;
    for (int b = 0; b < 4; ++b) {
      px[static_cast<std::size_t>(b)] = detail::outward(g, ports[i][static_cast<std::size_t>(b)]);
      ci.dir[static_cast<std::size_t>(b)] = detail::branch_direction(
          px[static_cast<std::size_t>(b)], c, opt.direction_near * w, opt.direction_far * w);
    }
    static constexpr int pairings[3][4] = {{1, 0, 3, 2}, {2, 3, 0, 1}, {3, 2, 1, 0}};
    double best = std::numeric_limits<double>::infinity();
    int best_k = 0;
    for (int k = 0; k < 3; ++k) {
      double score = 0;
      for (int b = 0; b < 4; ++b)
        score += ci.dir[static_cast<std::size_t>(b)].dot(
            ci.dir[static_cast<std::size_t>(pairings[k][b])]);
      if (score < best) {
        best = score;
        best_k = k;
      }
    }
    for (int b = 0; b < 4; ++b) ci.partner[static_cast<std::size_t>(b)] = pairings[best_k][b];
    // Each strand must run on through: its branches' directions at most max_turn off opposite.
    for (int b = 0; b < 4; ++b) {
      const double cosang = ci.dir[static_cast<std::size_t>(b)].dot(
          ci.dir[static_cast<std::size_t>(ci.partner[static_cast<std::size_t>(b)])]);
      if (cosang > -std::cos(opt.max_turn * 3.14159265358979323846 / 180.0)) {
        if (detail::branches_near(g, deg, i, opt.three_strands * w) == 6)
          detail::raise<invalid_image>("a crossing of three strands at pixel " +
                                       pixel_text(c.x(), c.y()) + " (six branches meet around it)");
        detail::raise<invalid_image>(
            "the junction at pixel " + pixel_text(c.x(), c.y()) +
            " is not a crossing: its four branches do not continue straight through it");
      }
    }
    // Centre: where the two strands' lines meet (if well defined and near the junction).
    const int a0 = 0, a1 = ci.partner[0];
    int b0 = 1;
    while (b0 == a1) ++b0;
    const int b1 = ci.partner[static_cast<std::size_t>(b0)];
    Eigen::Vector2d ua =
        ci.dir[static_cast<std::size_t>(a0)] - ci.dir[static_cast<std::size_t>(a1)];
    Eigen::Vector2d ub =
        ci.dir[static_cast<std::size_t>(b0)] - ci.dir[static_cast<std::size_t>(b1)];
    ua.normalize();
    ub.normalize();
    auto mean_points = [&](int b) {
      return detail::stretch_mean(px[static_cast<std::size_t>(b)], c, opt.direction_near * w,
                                  opt.direction_far * w);
    };
    const Eigen::Vector2d pa = 0.5 * (mean_points(a0) + mean_points(a1));
    const Eigen::Vector2d pb = 0.5 * (mean_points(b0) + mean_points(b1));
    const double sin_angle = std::abs(ua.x() * ub.y() - ua.y() * ub.x());
    ci.centre = c;
    if (sin_angle > 0.2)
      if (const auto x = detail::intersect(pa, ua, pb, ub); x && (*x - c).norm() <= w)
        ci.centre = *x;
    ci.crossing = static_cast<int>(rope.crossings.size());
    traced_crossing tc;
    tc.point = static_cast<int>(i);
    tc.centre = ci.centre;
    tc.sin_angle = sin_angle;
    rope.crossings.push_back(tc);
  }

  // Three strands through one place thin into three crossings joined pairwise by short
  // segments (a tiny triangle); which way round the triangle goes is not in the picture.
  {
    // Two crossings closer than a rope width: the strands crossing the same strand there would
    // overlap each other — three strands meet there (thinning splits them into two 4-way points).
    for (const auto& sg : g.segments)
      if (sg.from != sg.to && sg.length < opt.min_crossing_gap * w &&
          g.points[static_cast<std::size_t>(sg.from)].kind == skeleton_point_kind::junction &&
          g.points[static_cast<std::size_t>(sg.to)].kind == skeleton_point_kind::junction) {
        const Eigen::Vector2d at = 0.5 * (g.points[static_cast<std::size_t>(sg.from)].centre +
                                          g.points[static_cast<std::size_t>(sg.to)].centre);
        detail::raise<invalid_image>("a crossing of three strands at pixel " +
                                     pixel_text(at.x(), at.y()) +
                                     " (two crossings closer than a rope width)");
      }
    // Short segments by end point, and the set of point pairs they join: every triangle of
    // short segments is found from its corners in O(Σ degree²).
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
          const Eigen::Vector2d at = (g.points[c].centre +
                                      g.points[static_cast<std::size_t>(u)].centre +
                                      g.points[static_cast<std::size_t>(v)].centre) /
                                     3.0;
          detail::raise<invalid_image>("a crossing of three strands at pixel " +
                                       pixel_text(at.x(), at.y()) +
                                       " (three crossings closer than the rope allows)");
        }
    }
  }

  // The start terminal.
  const Eigen::Vector2d target = start.value_or(Eigen::Vector2d::Zero());
  const auto& e0 = g.points[static_cast<std::size_t>(ends[0])];
  const auto& e1 = g.points[static_cast<std::size_t>(ends[1])];
  const bool first = (e0.centre - target).squaredNorm() <= (e1.centre - target).squaredNorm();
  const int start_point = first ? ends[0] : ends[1];
  const int end_point = first ? ends[1] : ends[0];
  rope.start_point = start_point;

  // Walk.
  std::vector<char> used(g.segments.size(), 0);
  std::vector<Eigen::Vector2d>& poly = rope.polyline;
  std::vector<Eigen::Vector2d> forced;  // tangent override at crossing passages (index-aligned)
  std::vector<std::size_t> forced_at;
  // Appends a chain point, filling a gap wider than 1.5 px with points 1 px apart (the chain
  // jumps where it joins a crossing's centre or a tip), so chain points measure length.
  auto append = [&poly](const Eigen::Vector2d& q) {
    if (!poly.empty()) {
      const Eigen::Vector2d p0 = poly.back();
      const double gap = (q - p0).norm();
      if (gap > 1.5) {
        const int k = static_cast<int>(std::ceil(gap));
        for (int j = 1; j < k; ++j) poly.push_back(p0 + (q - p0) * (static_cast<double>(j) / k));
      }
    }
    poly.push_back(q);
  };
  poly.push_back(g.points[static_cast<std::size_t>(start_point)].centre);
  rope.point_index.push_back(0);
  detail::port cur = ports[static_cast<std::size_t>(start_point)][0];
  for (;;) {
    const skeleton_segment& s = g.segments[static_cast<std::size_t>(cur.segment)];
    KPO_ASSERT(!used[static_cast<std::size_t>(cur.segment)], "each segment is walked once");
    used[static_cast<std::size_t>(cur.segment)] = 1;
    if (cur.at_from)
      for (const auto& q : s.path) append(Eigen::Vector2d(q.x, q.y));
    else
      for (auto it = s.path.rbegin(); it != s.path.rend(); ++it)
        append(Eigen::Vector2d(it->x, it->y));
    const int node = cur.at_from ? s.to : s.from;
    if (node == end_point) {
      append(g.points[static_cast<std::size_t>(node)].centre);
      rope.point_index.push_back(poly.size() - 1);
      break;
    }
    const crossing_info& ci = info[static_cast<std::size_t>(node)];
    KPO_ASSERT(ci.crossing >= 0, "an inner point of the walk is a crossing");
    // Which port of the node did we arrive through?
    const auto& np = ports[static_cast<std::size_t>(node)];
    int in = -1;
    for (int b = 0; b < 4; ++b)
      if (np[static_cast<std::size_t>(b)].segment == cur.segment &&
          np[static_cast<std::size_t>(b)].at_from == !cur.at_from)
        in = b;
    KPO_ASSERT(in >= 0, "arrival port found");
    const int out = ci.partner[static_cast<std::size_t>(in)];
    append(ci.centre);
    rope.point_index.push_back(poly.size() - 1);
    const int passage = static_cast<int>(rope.point_index.size()) - 1;
    rope.crossing_of.push_back(ci.crossing);
    traced_crossing& tc = rope.crossings[static_cast<std::size_t>(ci.crossing)];
    KPO_ASSERT(tc.passages[1] == 0, "a crossing is passed twice");
    tc.passages[tc.passages[0] == 0 ? 0 : 1] = passage;
    Eigen::Vector2d through =
        ci.dir[static_cast<std::size_t>(out)] - ci.dir[static_cast<std::size_t>(in)];
    through.normalize();
    forced.push_back(through);
    forced_at.push_back(poly.size() - 1);
    cur = np[static_cast<std::size_t>(out)];
    if (used[static_cast<std::size_t>(cur.segment)]) {
      // Only possible if the walk closes on itself, i.e. the strands form a closed curve.
      detail::raise<invalid_image>("the rope's strands through the crossing at pixel " +
                                   pixel_text(ci.centre.x(), ci.centre.y()) +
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

  // Tangents: chords over ± h chain points.
  const int h = std::max(2, static_cast<int>(std::lround(opt.tangent_window * w)));
  const std::size_t m = poly.size();
  auto chord = [&](std::size_t i) {
    const std::size_t lo = i >= static_cast<std::size_t>(h) ? i - static_cast<std::size_t>(h) : 0;
    const std::size_t hi = std::min(m - 1, i + static_cast<std::size_t>(h));
    Eigen::Vector2d d = poly[hi] - poly[lo];
    const double len = d.norm();
    return len > 0 ? Eigen::Vector2d(d / len) : Eigen::Vector2d(1, 0);
  };
  // Terminal tips: extend along the rope while the mask continues (at most tip_extension·w).
  auto extend = [&](const Eigen::Vector2d& from, const Eigen::Vector2d& dir) {
    Eigen::Vector2d tip = from;
    const double max_len = opt.tip_extension * w;
    for (double t = 0.5; t <= max_len; t += 0.5) {
      const Eigen::Vector2d q = from + t * dir;
      const int x = static_cast<int>(std::lround(q.x()));
      const int y = static_cast<int>(std::lround(q.y()));
      if (!mask.contains(x, y) || mask(x, y) == 0) break;
      tip = q;
    }
    return tip;
  };
  if (m >= 2) {
    const Eigen::Vector2d d0 = -chord(0);
    const Eigen::Vector2d d1 = chord(m - 1);
    const Eigen::Vector2d tip0 = extend(poly.front(), d0);
    const Eigen::Vector2d tip1 = extend(poly.back(), d1);
    if ((tip0 - poly.front()).norm() >= 0.5) {
      // Points from the tip to the old first point, 1 px apart.
      const Eigen::Vector2d p0 = poly.front();
      const int k = std::max(1, static_cast<int>(std::ceil((p0 - tip0).norm() - 0.5)));
      std::vector<Eigen::Vector2d> head;
      for (int j = 0; j < k; ++j) head.push_back(tip0 + (p0 - tip0) * (static_cast<double>(j) / k));
      poly.insert(poly.begin(), head.begin(), head.end());
      const auto shift = head.size();
      for (std::size_t i = 1; i < rope.point_index.size(); ++i) rope.point_index[i] += shift;
      for (auto& f : forced_at) f += shift;
    }
    if ((tip1 - poly.back()).norm() >= 0.5) {
      append(tip1);
      rope.point_index.back() = poly.size() - 1;
    }
  }
  // Smooth the pixel staircase (an 8-connected chain is ~8 % longer than the curve it follows):
  // a centred moving average over ± `smoothing`·w chain points, narrowed near the K-data points
  // (tips and crossing centres), which stay where they are.
  if (const int k = static_cast<int>(std::lround(opt.smoothing * w)); k >= 1 && poly.size() > 2) {
    std::vector<std::size_t> fixed(rope.point_index.begin(), rope.point_index.end());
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
  const std::size_t m2 = poly.size();
  rope.tangent.resize(m2);
  for (std::size_t i = 0; i < m2; ++i) {
    const std::size_t lo = i >= static_cast<std::size_t>(h) ? i - static_cast<std::size_t>(h) : 0;
    const std::size_t hi = std::min(m2 - 1, i + static_cast<std::size_t>(h));
    Eigen::Vector2d d = poly[hi] - poly[lo];
    const double len = d.norm();
    rope.tangent[i] = len > 0 ? Eigen::Vector2d(d / len) : Eigen::Vector2d(1, 0);
  }
  for (std::size_t k = 0; k < forced.size(); ++k) rope.tangent[forced_at[k]] = forced[k];
  return rope;
}

/// The K-data of a traced rope (SPEC §6): point 0 the start terminal, points 1..n the passages
/// in tracing order (`upper[p-1]`: passage p is the upper one of its crossing; partner = the
/// other passage of the crossing), point n+1 the end terminal; segment s the chain of table
/// positions from point s−1 to point s with the unit tangent at each chain point, all mapped
/// through `cam`. A crossing's two passages share its centre.
/// Complexity O(chain length).
/// @throws invalid_image if `upper` does not have one entry per passage, or marks both or
/// neither passage of a crossing upper.
[[nodiscard]] inline kdata to_kdata(const traced_rope& rope, const std::vector<bool>& upper,
                                    const camera& cam) {
  const std::size_t n = rope.crossing_of.size();
  if (upper.size() != n)
    detail::raise<invalid_image>("to_kdata: " + std::to_string(upper.size()) +
                                 " vertical positions for " + std::to_string(n) + " passages");
  kdata k;
  k.points.resize(n + 2);
  auto place = [&](kpoint& p, std::size_t poly_index) {
    const Eigen::Vector2d& px = rope.polyline[poly_index];
    p.pixel = px;
    p.table = cam.to_table(px);
  };
  k.points[0].kind = point_kind::start;
  place(k.points[0], rope.point_index[0]);
  for (const auto& c : rope.crossings) {
    const int a = c.passages[0];
    const int b = c.passages[1];
    const bool ua = upper[static_cast<std::size_t>(a - 1)];
    const bool ub = upper[static_cast<std::size_t>(b - 1)];
    if (ua == ub)
      detail::raise<invalid_image>("to_kdata: the crossing at pixel " +
                                   detail::pixel_text(c.centre.x(), c.centre.y()) + " has " +
                                   (ua ? "two upper passages" : "no upper passage"));
    for (const int p : {a, b}) {
      kpoint& kp = k.points[static_cast<std::size_t>(p)];
      kp.kind = upper[static_cast<std::size_t>(p - 1)] ? point_kind::upper : point_kind::lower;
      kp.partner = p == a ? b : a;
      place(kp, rope.point_index[static_cast<std::size_t>(p)]);
    }
  }
  k.points[n + 1].kind = point_kind::end;
  place(k.points[n + 1], rope.point_index[n + 1]);
  k.segments.resize(n + 1);
  for (std::size_t s = 0; s <= n; ++s) {
    ksegment& seg = k.segments[s];
    const std::size_t lo = rope.point_index[s];
    const std::size_t hi = rope.point_index[s + 1];
    seg.chain.reserve(hi - lo + 1);
    seg.direction.reserve(hi - lo + 1);
    for (std::size_t i = lo; i <= hi; ++i) {
      const Eigen::Vector2d& p = rope.polyline[i];
      const Eigen::Vector2d& t = rope.tangent[i];
      seg.chain.push_back(cam.to_table(p));
      Eigen::Vector2d d = cam.to_table(p + 0.5 * t) - cam.to_table(p - 0.5 * t);
      const double len = d.norm();
      seg.direction.push_back(len > 0 ? Eigen::Vector2d(d / len) : Eigen::Vector2d(1, 0));
    }
  }
  return k;
}

}  // namespace kpo
