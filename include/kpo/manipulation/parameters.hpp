/// @file
/// Robot-level parameters of a Cross move (Miyazaki 2005 §4.4; docs/manipulation.md): the grasp
/// point G, the cross point C and the destination D with their directions, and the Bézier path
/// G → C with its via points, from the move's object-level parameters, the present K-data and a
/// height source. Every length is in metres.
#pragma once

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <concepts>
#include <cstdio>
#include <numbers>
#include <span>
#include <string>
#include <vector>

#include "kpo/core/error.hpp"
#include "kpo/geometry/bezier.hpp"
#include "kpo/geometry/kdata.hpp"
#include "kpo/geometry/kdata_ops.hpp"
#include "kpo/planning/object_parameters.hpp"
#include "kpo/planning/plan.hpp"
#include "kpo/vision/camera.hpp"
#include "kpo/vision/frame.hpp"

namespace kpo {

/// A point of the rope on the table with a direction: x, y, z in the table frame [m] and θ
/// [rad], the counter-clockwise angle of the direction from the table's x axis.
struct rope_point {
  Eigen::Vector3d position = Eigen::Vector3d::Zero();
  double theta = 0;
  friend bool operator==(const rope_point&, const rope_point&) = default;
};

// ---------------------------------------------------------------------------------------------
// Height sources

/// Where the heights of the robot-level points come from (docs/manipulation.md).
///
/// Requirement on a model `h`: `h.height_at(xy)` returns the height [m] of the rope's centre
/// line above the table at the table point `xy` (a point on the rope, or for a point beside it
/// the table there plus the rope's radius), and throws a `kpo::invalid_input` naming the point
/// when it cannot tell.
/// Models: `frame_heights` (the present frame), `centreline_heights` (an exact rope state, as a
/// simulator knows it), `flat_heights` (a rope lying flat).
template <class H>
concept HeightSource = requires(const H& h, const Eigen::Vector2d& xy) {
  { h.height_at(xy) } -> std::convertible_to<double>;
};

/// Heights read from the present frame's height image: the median of the nonzero samples in a
/// disc around the point's pixel (radius `sample_radius` metres; twice that when the disc has
/// no data), minus the rope's radius (the image holds the top of the rope), never below the
/// radius itself. Robust to noise and holes, as stage 9 of the vision pipeline (docs/vision.md).
/// The views must outlive the source.
struct frame_heights {
  frame_view frame;
  camera cam;
  double rope_radius = 0.004;
  double sample_radius = 0.004;

  template <class = void>
  [[nodiscard]] double height_at(const Eigen::Vector2d& xy) const {
    const Eigen::Vector2d px = cam.to_pixel(xy);
    const int w = frame.height.width(), h = frame.height.height();
    for (int attempt = 0; attempt < 2; ++attempt) {
      const double rad = std::max(1.0, sample_radius * (1 + attempt) / cam.meters_per_pixel());
      std::vector<std::uint16_t> v;
      const int r = static_cast<int>(std::ceil(rad));
      const int u0 = static_cast<int>(std::lround(px.x())), v0 = static_cast<int>(std::lround(px.y()));
      for (int dv = -r; dv <= r; ++dv)
        for (int du = -r; du <= r; ++du) {
          const int u = u0 + du, vv = v0 + dv;
          if (u < 0 || vv < 0 || u >= w || vv >= h || du * du + dv * dv > rad * rad) continue;
          const std::uint16_t s = frame.height(u, vv);
          if (s != 0) v.push_back(s);
        }
      if (v.empty()) continue;
      auto mid = v.begin() + static_cast<std::ptrdiff_t>(v.size() / 2);
      std::nth_element(v.begin(), mid, v.end());
      return std::max(rope_radius, cam.height_of(*mid) - rope_radius);
    }
    char buf[128];
    std::snprintf(buf, sizeof buf, "no height data around (%.4f, %.4f) m (pixel %.0f, %.0f)",
                  xy.x(), xy.y(), px.x(), px.y());
    detail::raise<invalid_image>(std::string("height source: ") + buf);
  }
};

/// Heights from an exact rope state: the z of the centreline polyline's point nearest to `xy`
/// in the table plane (the highest where two strands are equally near, i.e. at a crossing).
/// The span must outlive the source.
struct centreline_heights {
  std::span<const Eigen::Vector3d> centreline;

  template <class = void>
  [[nodiscard]] double height_at(const Eigen::Vector2d& xy) const {
    if (centreline.empty()) detail::raise<invalid_input>("height source: empty centreline");
    double best = std::numeric_limits<double>::infinity(), z = centreline[0].z();
    const auto consider = [&](double d, double zz) {
      if (d < best - 1e-9 || (d <= best + 1e-9 && zz > z)) {
        best = std::min(best, d);
        z = zz;
      }
    };
    if (centreline.size() == 1) return centreline[0].z();
    for (std::size_t i = 0; i + 1 < centreline.size(); ++i) {
      const Eigen::Vector2d a = centreline[i].head<2>(), b = centreline[i + 1].head<2>();
      const Eigen::Vector2d ab = b - a;
      const double l2 = ab.squaredNorm();
      const double t = l2 > 0 ? std::clamp((xy - a).dot(ab) / l2, 0.0, 1.0) : 0.0;
      consider((a + t * ab - xy).norm(), (1 - t) * centreline[i].z() + t * centreline[i + 1].z());
    }
    return z;
  }
};

/// A rope lying flat on the table: every height is `z` (the rope's radius).
struct flat_heights {
  double z = 0.004;
  [[nodiscard]] double height_at(const Eigen::Vector2d&) const noexcept { return z; }
};

static_assert(HeightSource<frame_heights>);
static_assert(HeightSource<centreline_heights>);
static_assert(HeightSource<flat_heights>);

// ---------------------------------------------------------------------------------------------
// Grasp-point and destination rules

/// The grasp-point rule (Miyazaki 2005 §4.4): the arc length g [m] from the terminal's tip to the
/// grasp point, from the tail length `tail = length·L` the step asks for and the present
/// terminal segment's length `segment`. Requirement: `r.grasp_arc(tail, segment)` → double in
/// (0, segment]. Models: `thesis_grasp_rule`, `minimum_offset_grasp_rule`.
template <class R>
concept GraspRule = requires(const R& r, double tail, double segment) {
  { r.grasp_arc(tail, segment) } -> std::convertible_to<double>;
};

/// The thesis' formula: g = min(tail, segment / 2, offset) (offset 0.05 m: the thesis' 50 chain
/// points, in metres).
struct thesis_grasp_rule {
  double offset = 0.05;
  template <class = void>
  [[nodiscard]] double grasp_arc(double tail, double segment) const noexcept {
    return std::min({tail, 0.5 * segment, offset});
  }
};

/// The thesis' text, which calls the offset the minimum distance of the grasp point from the tip
/// "if possible": g = min(tail, segment / 2), raised to the offset where the terminal segment
/// allows it (at most `max_fraction` of the segment, clear of the next crossing).
struct minimum_offset_grasp_rule {
  double offset = 0.05;
  double max_fraction = 0.8;
  template <class = void>
  [[nodiscard]] double grasp_arc(double tail, double segment) const noexcept {
    return std::max(std::min(tail, 0.5 * segment), std::min(offset, max_fraction * segment));
  }
};

/// The destination rule (Miyazaki 2005 §4.4): the distance d [m] from C to D along θ_C, from the
/// tail length `tail = length·L` and the grasp arc g. Requirement: `r.destination_distance(tail,
/// g)` → double ≥ 0. Models: `thesis_destination_rule`, `minimum_offset_destination_rule`.
template <class R>
concept DestinationRule = requires(const R& r, double tail, double g) {
  { r.destination_distance(tail, g) } -> std::convertible_to<double>;
};

/// The thesis' formula with the unit mix corrected: d = min(tail − g, offset), never negative.
struct thesis_destination_rule {
  double offset = 0.05;
  template <class = void>
  [[nodiscard]] double destination_distance(double tail, double g) const noexcept {
    return std::max(0.0, std::min(tail - g, offset));
  }
};

/// The thesis' text, which calls the offset the minimum distance the rope is moved past C:
/// d = max(tail − g, offset). With this reading the grasp point ends where the step's tail
/// length puts it, but at least `offset` past the crossing.
struct minimum_offset_destination_rule {
  double offset = 0.05;
  template <class = void>
  [[nodiscard]] double destination_distance(double tail, double g) const noexcept {
    return std::max(tail - g, offset);
  }
};

static_assert(GraspRule<thesis_grasp_rule> && GraspRule<minimum_offset_grasp_rule>);
static_assert(DestinationRule<thesis_destination_rule> &&
              DestinationRule<minimum_offset_destination_rule>);

// ---------------------------------------------------------------------------------------------
// Robot-level parameters

/// Options of `robot_parameters_of`.
struct robot_parameter_options {
  bezier_path_options path;
  via_point_options via;
};

/// The robot-level parameters of one Cross move on the present rope.
struct robot_parameters {
  cross_parameters cross_move;  ///< the object-level parameters they came from
  double rope_length = 0;       ///< L, the present rope's length [m]
  double grasp_arc = 0;         ///< g: arc length from the terminal's tip to G [m]
  double destination_distance = 0;  ///< d = |D − C| [m]
  rope_point grasp;        ///< G, θ_G the rope direction at G towards the tip
  rope_point cross;        ///< C, θ_C = the crossed segment's direction there + argument
  rope_point destination;  ///< D = C + d·(cos θ_C, sin θ_C), θ_D = θ_C, z_D = z_C
  cubic_bezier path;       ///< G → C (x, y)
  /// The via points, z = the height at G (the commands lift them), θ the path's tangent.
  std::vector<rope_point> via;
  std::vector<double> via_t;  ///< their Bézier parameters
};

namespace detail {
template <class = void>
inline std::string mm(double m) {
  char b[32];
  std::snprintf(b, sizeof b, "%.1f mm", m * 1000);
  return b;
}
}  // namespace detail

/// The robot-level parameters of the Cross move `c` on the present K-data `present`
/// (Miyazaki 2005 §4.4, with the corrections of docs/manipulation.md):
/// - L = the present rope length; the terminal segment is segment 1 (start) or n+1 (end);
/// - G lies on the terminal segment at arc length g = `grasp.grasp_arc(length·L, segment
///   length)` from the tip; θ_G is the rope direction there pointing towards the tip;
/// - C lies at arc-length fraction `position` along segment `segment`; θ_C is the segment's
///   direction there plus `argument`;
/// - D = C + d·(cos θ_C, sin θ_C), d = `dest.destination_distance(length·L, g)`, θ_D = θ_C;
/// - z of G and C from `heights` at their table points, z_D = z_C (the thesis);
/// - the path is `thesis_bezier(G, θ_G, C, θ_C)` and its `via_points`.
/// Directions come from the K-data's direction chain (`direction_at_fraction`).
/// @throws invalid_command naming the field for a segment outside 1..n+1, a position or length
///   outside [0, 1], a non-finite argument, a grasp arc outside (0, segment length], or a
///   degenerate path (G and C closer than `opt.path.min_distance`); `invalid_input` for a
///   malformed K-data; what `heights` throws.
template <HeightSource H, GraspRule GR = thesis_grasp_rule, DestinationRule DR = thesis_destination_rule>
[[nodiscard]] robot_parameters robot_parameters_of(const cross_parameters& c, const kdata& present,
                                                   const H& heights, const GR& grasp = {},
                                                   const DR& dest = {},
                                                   const robot_parameter_options& opt = {}) {
  validate_kdata(present);
  const int n = passage_count(present);
  if (c.segment < 1 || c.segment > n + 1)
    detail::raise<invalid_command>("Cross move: segment " + std::to_string(c.segment) +
                                   " is not in 1.." + std::to_string(n + 1) +
                                   " of the present rope (" + std::to_string(n) + " passages)");
  if (!(c.position >= 0 && c.position <= 1))
    detail::raise<invalid_command>("Cross move: position " + std::to_string(c.position) +
                                   " is not in [0, 1]");
  if (!(c.length >= 0 && c.length <= 1))
    detail::raise<invalid_command>("Cross move: length " + std::to_string(c.length) +
                                   " is not in [0, 1]");
  if (!std::isfinite(c.argument))
    detail::raise<invalid_command>("Cross move: argument is not finite");
  robot_parameters r;
  r.cross_move = c;
  r.rope_length = rope_length(present);
  const double tail = c.length * r.rope_length;
  const bool start = c.terminal == rope_terminal::start;
  const ksegment& ts = segment(present, start ? 1 : n + 1);
  const double seg_len = segment_length(ts);
  r.grasp_arc = grasp.grasp_arc(tail, seg_len);
  if (!(r.grasp_arc > 0 && r.grasp_arc <= seg_len + 1e-12))
    detail::raise<invalid_command>("Cross move: the grasp point lies " + detail::mm(r.grasp_arc) +
                                   " from the " + to_string(c.terminal) +
                                   " tip, outside its terminal segment of " + detail::mm(seg_len) +
                                   " (length " + std::to_string(c.length) + ")");
  const double fg = std::clamp(start ? r.grasp_arc / seg_len : 1 - r.grasp_arc / seg_len, 0.0, 1.0);
  const Eigen::Vector2d g = point_at_fraction(ts, fg);
  Eigen::Vector2d ug = direction_at_fraction(ts, fg);
  if (start) ug = -ug;  // towards the tip
  const double theta_g = std::atan2(ug.y(), ug.x());

  const ksegment& cs = segment(present, c.segment);
  const Eigen::Vector2d x = point_at_fraction(cs, c.position);
  const Eigen::Vector2d uc = direction_at_fraction(cs, c.position);
  const double theta_c =
      std::remainder(std::atan2(uc.y(), uc.x()) + c.argument * std::numbers::pi / 180.0,
                     2 * std::numbers::pi);
  r.destination_distance = dest.destination_distance(tail, r.grasp_arc);
  if (!(r.destination_distance >= 0) || !std::isfinite(r.destination_distance))
    detail::raise<invalid_command>("Cross move: destination distance " +
                                   std::to_string(r.destination_distance) + " m is not >= 0");
  const Eigen::Vector2d d = x + r.destination_distance * unit_at(theta_c);

  const double zg = heights.height_at(g);
  const double zc = heights.height_at(x);
  r.grasp = {{g.x(), g.y(), zg}, theta_g};
  r.cross = {{x.x(), x.y(), zc}, theta_c};
  r.destination = {{d.x(), d.y(), zc}, theta_c};
  r.path = thesis_bezier(g, theta_g, x, theta_c, opt.path);
  for (const via_point& v : via_points(r.path, opt.via)) {
    r.via.push_back({{v.position.x(), v.position.y(), zg}, v.theta});
    r.via_t.push_back(v.t);
  }
  return r;
}

/// The Cross move of step `step` (1-based) of `p`.
/// @throws invalid_command naming the step when it is out of range or not a Cross move (an R1,
///   R2 or R3 step, or a step without object-level parameters).
template <class = void>
[[nodiscard]] inline const cross_parameters& cross_of_step(const plan& p, int step) {
  if (step < 1 || static_cast<std::size_t>(step) > p.steps.size())
    detail::raise<invalid_command>("plan step " + std::to_string(step) + " is not in 1.." +
                                   std::to_string(p.steps.size()));
  const plan_step& s = p.steps[static_cast<std::size_t>(step - 1)];
  if (!s.cross) {
    std::string what = s.moves.empty() ? std::string("no move") : to_string(s.moves.front().m);
    detail::raise<invalid_command>("plan step " + std::to_string(step) + " (" + what +
                                   ") has no Cross parameters: only Cross moves can be executed");
  }
  return *s.cross;
}

}  // namespace kpo
