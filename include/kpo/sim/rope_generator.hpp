/// @file
/// The library's one source of random rope centrelines (docs/vision-data.md#synthetic-ropes):
/// a curvature-controlled walk (`detail::synth::rope_walk`) with a pluggable curvature policy
/// and a region to stay in. Two policies: `wandering_curvature` (an Ornstein–Uhlenbeck
/// curvature, steered away from the region's walls and from earlier strands) and `arc_shape`
/// (a J, U, C or S of a few arcs, or a hairpin, placed whole in the region). On it:
/// `generate_rope` — smooth 3-D centrelines with a requested number of transversal crossings,
/// the upper strand lifted over the lower one, and their K-data and P-data
/// (docs/vision-data.md#kdata-to-pdata) from the geometry — and `try_crossing_free_rope`, the
/// crossing-free ropes of a given length that start demonstrations (`sim/demonstration.hpp`)
/// and the MuJoCo world (`sim/mujoco/random_rope.hpp`).
#pragma once

#include <Eigen/Core>
#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <numbers>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "kpo/core/assert.hpp"
#include "kpo/core/error.hpp"
#include "kpo/core/random.hpp"
#include "kpo/geometry/centreline.hpp"
#include "kpo/geometry/curve_kdata.hpp"
#include "kpo/geometry/intersect.hpp"
#include "kpo/geometry/kdata.hpp"
#include "kpo/geometry/kdata_ops.hpp"
#include "kpo/geometry/kdata_to_pdata.hpp"
#include "kpo/geometry/polyline.hpp"
#include "kpo/sim/rope_centreline.hpp"
#include "kpo/topology/pdata.hpp"
#include "kpo/vision/camera.hpp"

namespace kpo {

/// One crossing of a generated rope, straight from the construction.
struct rope_crossing {
  double first_arc = 0;   ///< arc length (m) from the start terminal to the earlier passage
  double second_arc = 0;  ///< arc length (m) to the later passage
  Eigen::Vector2d point = Eigen::Vector2d::Zero();  ///< table position (m)
  double angle = 0;         ///< crossing angle in (0, π/2] (radians) between the strands
  bool first_upper = true;  ///< the earlier passage is the upper one
  /// the sign of docs/topology.md#crossing-sign, from the two strands' tangents
  int sign = 1;
  friend bool operator==(const rope_crossing&, const rope_crossing&) = default;
};

/// A generated rope and its exact ground truth.
struct generated_rope {
  rope_centreline centreline;
  std::vector<rope_crossing> crossings;  ///< by their earlier passage along the rope
  /// K-data from the construction (docs/vision-data.md#k-data), pixels by the camera
  kdata truth_kdata;
  pdata truth_pdata;  ///< `kdata_to_pdata(truth_kdata)`
  friend bool operator==(const generated_rope&, const generated_rope&) = default;
};

/// Parameters of `generate_rope`. Lengths marked "widths" are multiples of the rope width
/// 2·`rope_radius`, so the same settings work for thin and thick ropes.
struct rope_generator_config {
  int crossings = 3;           ///< exact number of crossings (0..)
  double rope_radius = 0.004;  ///< metres (default: 8 mm rope, 8 px at 1 mm/px)
  double min_crossing_angle = 40.0 * std::numbers::pi / 180.0;  ///< radians, in (0, π/2)
  double crossing_separation = 5.0;    ///< widths: arc length between passages of two crossings
  double end_separation = 4.0;         ///< widths: arc length from each end to the nearest passage
  double strand_clearance = 2.0;       ///< widths: centre distance of strands away from crossings
  double end_clearance = 3.0;          ///< widths: distance of each end to any other strand
  double min_bend_radius = 1.5;        ///< widths: smallest radius of curvature
  double curvature_correlation = 4.0;  ///< widths: correlation length of the curvature
  double curvature_spread = 0.6;       ///< stationary std of curvature / max curvature
  double lift_ramp = 1.5;  ///< widths: length over which a lifted strand comes down again
  double margin_px = 6.0;  ///< pixels between the rope's edge and the image border
  int max_attempts = 400;  ///< restarts before giving up
};

/// Curvature policy of the rope walk (`generate_rope`, `try_crossing_free_rope`): curvature an
/// Ornstein–Uhlenbeck process of correlation length `correlation` (metres) and stationary
/// standard deviation `spread`·κ_max, clamped to κ_max = 1/min_bend_radius. Steered: the walk
/// turns away from the region's walls and from earlier strands, backing up when it must.
struct wandering_curvature {
  static constexpr bool steered = true;
  double correlation = 0.032;  ///< metres
  double spread = 0.6;         ///< stationary std of curvature / max curvature

  /// The policy of a generator configuration (its `curvature_*` fields).
  [[nodiscard]] static wandering_curvature of(const rope_generator_config& c) {
    return {c.curvature_correlation * (2 * c.rope_radius), c.curvature_spread};
  }
  /// Draws one attempt's shape (nothing to draw: the curvature is drawn step by step).
  void begin(random_engine& /*rng*/, double /*length*/) {}
  /// The curvature of the step of length `step` after the one of curvature `k_prev`.
  template <class = void>
  [[nodiscard]] double next(double k_prev, double /*s*/, double step, double kmax,
                            random_engine& rng) const {
    const double a = std::exp(-step / correlation);
    const double k = a * k_prev + spread * kmax * std::sqrt(1 - a * a) * rng.normal();
    return std::clamp(k, -kmax, kmax);
  }
};

/// Shape policy of the rope walk for crossing-free starting layouts: per attempt, with chance
/// `hairpin_chance` a hairpin (two legs side by side, joined by a half turn of radius drawn in
/// [`hairpin_radius_min`, `hairpin_radius_max`] metres), else two to four arcs whose turns add
/// up to 60°–250° (a J, U or C; one time in four alternating, an S). Not steered: the shape is
/// drawn whole, placed in the region (centred, shifted by up to a quarter of the free room;
/// it must fit in `fill` of the region's extent) and rejected on any wall or strand conflict.
struct arc_shape {
  static constexpr bool steered = false;
  double hairpin_chance = 0.25;
  double hairpin_radius_min = 0.04;  ///< metres
  double hairpin_radius_max = 0.06;  ///< metres
  double fill = 0.85;                ///< largest share of the region's extent the shape spans

  /// Draws one attempt's shape for a rope of `length` (metres).
  template <class = void>
  void begin(random_engine& rng, double length) {
    const double pi = std::numbers::pi;
    pieces_.clear();
    if (rng.chance(hairpin_chance)) {
      const double rho = rng.uniform(hairpin_radius_min, hairpin_radius_max);
      const double turn = rng.chance(0.5) ? pi : -pi;
      const double legs = std::max(0.0, length - pi * rho);
      const double l1 = legs * rng.uniform(0.35, 0.65);
      const double bend1 = rng.uniform(-0.5, 0.5) / length;  // leg 1, then leg 2: a fixed order
      const double bend2 = rng.uniform(-0.5, 0.5) / length;
      pieces_ = {{l1, bend1}, {pi * rho, turn / (pi * rho)}, {legs - l1, bend2}};
    } else {
      const int k = rng.integer(2, 4);
      std::vector<double> w(static_cast<std::size_t>(k));
      double sw = 0;
      for (double& x : w) sw += (x = rng.uniform(0.5, 1.5));
      const double total = rng.uniform(60.0, 250.0) * pi / 180.0;
      const bool s_shape = rng.chance(0.25);
      for (int i = 0; i < k; ++i) {
        const double l = length * w[static_cast<std::size_t>(i)] / sw;
        const double turn = total * rng.uniform(0.3, 1.7) / k * (s_shape && i % 2 ? -1 : 1);
        pieces_.emplace_back(l, turn / l);
      }
    }
  }
  /// The curvature of the drawn shape over the step [s, s + step] (at its middle), clamped.
  template <class = void>
  [[nodiscard]] double next(double /*k_prev*/, double s, double step, double kmax,
                            random_engine& /*rng*/) const {
    double at = s + 0.5 * step, k = 0;
    for (const auto& [len, kappa] : pieces_) {
      k = kappa;
      if (at < len) break;
      at -= len;
    }
    return std::clamp(k, -kmax, kmax);
  }

 private:
  std::vector<std::pair<double, double>> pieces_;  // (length, curvature)
};

namespace detail::synth {

[[noreturn]] inline void bad_config(const std::string& field, const std::string& why) {
  raise<invalid_input>("rope_generator_config." + field + ": " + why);
}

template <class = void>
inline double lift_plateau(double radius, double angle) { return 2.0 * radius / std::sin(angle); }

// The area the centreline may use, as a convex quadrilateral in table coordinates.
struct region {
  std::array<Eigen::Vector2d, 4> c;
  Eigen::Vector2d centre = Eigen::Vector2d::Zero();
  double orientation = 1;  // sign of the corners' winding
  Eigen::Vector2d lo = Eigen::Vector2d::Zero(), hi = Eigen::Vector2d::Zero();  // bbox

  // The image area under `cam`, `inset_px` inside the image border.
  template <class = void>
  region(const camera& cam, int width, int height, double inset_px) {
    const double x0 = inset_px, y0 = inset_px, x1 = width - 1 - inset_px,
                 y1 = height - 1 - inset_px;
    set({cam.to_table({x0, y0}), cam.to_table({x1, y0}), cam.to_table({x1, y1}),
         cam.to_table({x0, y1})});
  }
  // The table box [box_lo, box_hi].
  template <class = void>
  region(const Eigen::Vector2d& box_lo, const Eigen::Vector2d& box_hi) {
    set({box_lo, Eigen::Vector2d(box_hi.x(), box_lo.y()), box_hi,
         Eigen::Vector2d(box_lo.x(), box_hi.y())});
  }
  template <class = void>
  void set(const std::array<Eigen::Vector2d, 4>& corners) {
    c = corners;
    centre = 0.25 * (c[0] + c[1] + c[2] + c[3]);
    orientation = cross2(c[1] - c[0], c[2] - c[1]) >= 0 ? 1.0 : -1.0;
    lo = hi = c[0];
    for (const auto& p : c) {
      lo = lo.cwiseMin(p);
      hi = hi.cwiseMax(p);
    }
  }
  // Signed distance to the boundary (positive inside) for a convex polygon.
  template <class = void>
  [[nodiscard]] double depth(const Eigen::Vector2d& p) const {
    double d = std::numeric_limits<double>::infinity();
    for (int i = 0; i < 4; ++i) {
      const Eigen::Vector2d a = c[static_cast<std::size_t>(i)],
                            b = c[static_cast<std::size_t>((i + 1) % 4)];
      const Eigen::Vector2d e = b - a;
      d = std::min(d, orientation * cross2(e, p - a) / e.norm());
    }
    return d;
  }
  template <class = void>
  [[nodiscard]] bool inside(const Eigen::Vector2d& p, double inset = 0) const {
    return depth(p) >= inset;
  }
};

struct crossing_rec {
  double s_first, s_second;
  Eigen::Vector2d x;
  double angle;
  double reach;  // arc radius around each passage that explains near pairs
  double a0;     // half-length of the lift plateau
  std::size_t detected_at;
  bool first_upper;
};

// The rope's length: drawn at random (`length` 0: for `generate_rope`), or exactly `length`
// metres in steps of at most `spacing` (0: half the rope radius).
struct walk_length {
  double length = 0;
  double spacing = 0;
};

template <class = void>
[[nodiscard]] inline double walk_step(const rope_generator_config& cfg, const walk_length& n) {
  const double sp = n.spacing > 0 ? n.spacing : cfg.rope_radius / 2;
  return n.length > 0 ? n.length / std::ceil(n.length / sp) : sp;
}

// The library's one random rope walk. One attempt (`run`): a centreline sampled every `step`
// of arc length whose curvature `Policy` draws (`wandering_curvature`, `arc_shape`), that
// accepts approaches to earlier strands only as clean transversal crossings (going straight
// through them; at most `cfg.crossings`), and otherwise, if the policy is steered, backs up
// and turns away, or else abandons the attempt. Returns false if the attempt has to be
// abandoned.
template <class Policy>
class rope_walk {
 public:
  rope_walk(const rope_generator_config& cfg, const region& reg, random_engine& r,
            Policy policy = {}, walk_length length = {})
      : cfg_(cfg),
        reg_(reg),
        rng_(r),
        policy_(std::move(policy)),
        fixed_length_(length.length),
        w_(2 * cfg.rope_radius),
        step_(walk_step(cfg, length)),
        clear_(cfg.strand_clearance * w_),
        end_clear_(cfg.end_clearance * w_),
        sep_(cfg.crossing_separation * w_),
        end_sep_(cfg.end_separation * w_),
        bend_(cfg.min_bend_radius * w_),
        kmax_(1.0 / bend_),
        ramp_(cfg.lift_ramp * w_),
        local_(std::numbers::pi * clear_ / 2),
        local_end_(std::numbers::pi * end_clear_ / 2),
        query_(std::max(clear_, end_clear_)),
        grid_(reg.lo, reg.hi, query_) {  // points appended in index order, removed newest first
    const Eigen::Vector2d ext = reg.hi - reg.lo;
    min_side_ = std::min(ext.x(), ext.y());
    // a rope much longer than area / clearance cannot keep its strands apart
    double area = 0;
    for (int i = 0; i < 4; ++i)
      area +=
          cross2(reg.c[static_cast<std::size_t>(i)], reg.c[static_cast<std::size_t>((i + 1) % 4)]);
    area = std::abs(area) / 2;
    max_len_ = 0.7 * area / clear_;
  }

  bool run() {
    if (!reset()) return false;
    const std::size_t max_steps = static_cast<std::size_t>(max_len_ / step_) + 10;
    const std::size_t last = fixed_steps();
    if (fixed_length_ > 0 && last + 1 >= max_steps) return false;  // cannot keep its clearance
    while (p_.size() < max_steps) {
      const std::size_t i = p_.size() - 1;
      const double s = arc(i);
      if (fixed_length_ > 0 && i == last) {
        if (end_ok(i)) return true;
        if (!conflict(i, std::nullopt)) return false;
        continue;
      }
      if (fixed_length_ <= 0 && static_cast<int>(xs_.size()) == cfg_.crossings &&
          s >= target_end_ && s >= straight_until_ && end_ok(i))
        return true;
      if (!advance()) return false;
    }
    return false;
  }

  template <class F>
  void for_near(const Eigen::Vector2d& p, F&& f) const {
    grid_.for_each_near(p, f);
  }

  // Results.
  const std::vector<Eigen::Vector2d>& points() const { return p_; }
  const std::vector<double>& headings() const { return phi_; }
  const std::vector<crossing_rec>& crossings() const { return xs_; }
  double step() const { return step_; }
  double ramp() const { return ramp_; }

 private:
  double arc(std::size_t i) const { return static_cast<double>(i) * step_; }
  std::size_t fixed_steps() const {
    return static_cast<std::size_t>(std::llround(fixed_length_ / step_));
  }

  // The next point from point p at heading phi along a step of curvature k (an arc's chord).
  Eigen::Vector2d step_from(const Eigen::Vector2d& p, double phi, double k) const {
    return p + step_ * heading(phi + 0.5 * k * step_);
  }

  // A policy that is not steered draws its whole shape first: the start that centres it in the
  // region with a random shift, or nothing when it does not fit.
  std::optional<Eigen::Vector2d> place(double phi0) {
    Eigen::Vector2d p = Eigen::Vector2d::Zero(), lo = p, hi = p;
    double phi = phi0, k = 0;
    for (std::size_t i = 0; i < fixed_steps(); ++i) {
      k = policy_.next(k, arc(i), step_, kmax_, rng_);
      p = step_from(p, phi, k);
      phi += k * step_;
      lo = lo.cwiseMin(p);
      hi = hi.cwiseMax(p);
    }
    const Eigen::Vector2d room = reg_.hi - reg_.lo, size = hi - lo;
    if (((size.array() > policy_.fill * room.array())).any()) return std::nullopt;
    const double jx = rng_.uniform(-0.25, 0.25) * (room.x() - size.x());  // x, then y
    const double jy = rng_.uniform(-0.25, 0.25) * (room.y() - size.y());
    return Eigen::Vector2d(0.5 * (reg_.lo + reg_.hi) - 0.5 * (lo + hi) + Eigen::Vector2d(jx, jy));
  }

  bool reset() {
    p_.clear();
    phi_.clear();
    kappa_.clear();
    xs_.clear();
    grid_.clear();
    fails_ = 0;
    avoid_steps_ = 0;
    straight_until_ = -1;
    target_end_ = std::numeric_limits<double>::infinity();
    Eigen::Vector2d p0;
    double phi0 = 0;
    if constexpr (Policy::steered) {
      // start well inside, so that the first bend fits
      for (int tries = 0;; ++tries) {
        // Two draws in a fixed order (function arguments have none): y, then x.
        const double y = rng_.uniform(reg_.lo.y(), reg_.hi.y());
        const double x = rng_.uniform(reg_.lo.x(), reg_.hi.x());
        p0 = Eigen::Vector2d(x, y);
        if (reg_.inside(p0, std::min(2 * bend_, 0.25 * min_side_)) || tries > 1000) break;
      }
      phi0 = rng_.uniform(0, 2 * std::numbers::pi);
      policy_.begin(rng_, fixed_length_);
    } else {
      phi0 = rng_.uniform(0, 2 * std::numbers::pi);
      policy_.begin(rng_, fixed_length_);
      const auto start = place(phi0);
      if (!start) return false;
      p0 = *start;
    }
    p_.push_back(p0);
    phi_.push_back(phi0);
    kappa_.push_back(0);
    grid_.insert(0, p0);
    if (cfg_.crossings == 0 && fixed_length_ <= 0)
      target_end_ = rng_.uniform(0.7 * min_side_, std::min(2.5 * min_side_, 0.8 * max_len_));
    return true;
  }

  Eigen::Vector2d heading(double phi) const { return {std::cos(phi), std::sin(phi)}; }

  bool advance() {
    const std::size_t i = p_.size() - 1;
    const double s = arc(i);
    const bool straight = s < straight_until_;
    double k;
    if (straight) {
      k = 0;
    } else if (avoid_steps_ > 0) {
      k = avoid_sign_ * kmax_;
      --avoid_steps_;
    } else {
      k = policy_.next(kappa_[i], s, step_, kmax_, rng_);
    }
    // Walls: if the rope would leave the region within a U-turn's reach, turn inwards.
    const Eigen::Vector2d h = heading(phi_[i]);
    const double look = 2 * bend_ + 2 * step_;
    if (Policy::steered &&
        (!reg_.inside(p_[i] + look * h) || !reg_.inside(p_[i] + 0.5 * look * h))) {
      if (straight) return conflict(i, std::nullopt);
      k = (cross2(h, reg_.centre - p_[i]) >= 0 ? 1.0 : -1.0) * kmax_;
      avoid_steps_ = 0;
    }
    const double phi = phi_[i] + k * step_;
    const Eigen::Vector2d pn = step_from(p_[i], phi_[i], k);
    if (!reg_.inside(pn)) return conflict(i, std::nullopt);
    const double sn = arc(i + 1);
    // Near points of earlier strands.
    std::optional<std::size_t> nearest;
    double nearest_d = std::numeric_limits<double>::infinity();
    std::vector<std::size_t>& unexplained = scratch_;
    unexplained.clear();
    bool tip_conflict = false;
    std::size_t tip_j = 0;
    grid_.for_each_near(pn, [&](std::size_t j) {
      const double gap = sn - arc(j);
      if (gap <= local_) return;
      const double d = (pn - p_[j]).norm();
      if (j == 0 && gap > local_end_ && d < end_clear_) {
        tip_conflict = true;
        tip_j = j;
      }
      if (d >= clear_ || explained(sn, arc(j))) return;
      unexplained.push_back(j);
      if (d < nearest_d) {
        nearest_d = d;
        nearest = j;
      }
    });
    if (tip_conflict) return conflict(i, tip_j);
    const bool crossing_now = !unexplained.empty();
    if (crossing_now) {
      if (!try_cross(i, pn, phi, sn, *nearest)) return conflict(i, nearest);
      for (std::size_t j : unexplained)
        if (!explained(sn, arc(j))) {
          xs_.pop_back();
          return conflict(i, j);
        }
      const crossing_rec& x = xs_.back();
      straight_until_ = std::max(straight_until_, x.s_second + x.reach);
      if (static_cast<int>(xs_.size()) == cfg_.crossings)
        target_end_ = x.s_second + std::max(x.reach, end_sep_) + rng_.uniform(0, 0.5 * min_side_);
      k = 0;
    }
    // The new chord may cross an earlier one only at a recorded crossing (a shallow crossing
    // must not turn into two).
    if (const auto j = stray_intersection(i, pn)) {
      if (crossing_now) xs_.pop_back();
      return conflict(i, *j);
    }
    p_.push_back(pn);
    phi_.push_back(phi);
    kappa_.push_back(k);
    grid_.insert(i + 1, pn);
    return true;
  }

  // An earlier chord that the chord (p_i, pn) intersects away from every recorded crossing.
  template <class = void>
  std::optional<std::size_t> stray_intersection(std::size_t i, const Eigen::Vector2d& pn) const {
    const Eigen::Vector2d a = p_[i];
    const double si = arc(i);
    std::optional<std::size_t> hit;
    grid_.for_each_near(pn, [&](std::size_t j) {
      if (hit) return;
      for (std::size_t m : {j > 0 ? j - 1 : j, j}) {
        if (m + 1 >= p_.size() || arc(m + 1) > si - step_) continue;  // not a neighbour
        const auto cut = segment_intersection(a, pn, p_[m], p_[m + 1]);
        if (!cut) continue;
        const double s_cur = si + cut->t * step_;
        const double s_old = (static_cast<double>(m) + cut->s) * step_;
        const double tol = 1e-6 * step_;
        bool known = false;
        for (const crossing_rec& x : xs_)
          if (std::abs(s_cur - x.s_second) <= tol && std::abs(s_old - x.s_first) <= tol)
            known = true;
        if (!known) hit = j;
      }
    });
    return hit;
  }

  template <class = void>
  bool explained(double s_now, double s_old) const {
    for (const crossing_rec& x : xs_)
      if (std::abs(s_now - x.s_second) <= x.reach && std::abs(s_old - x.s_first) <= x.reach)
        return true;
    return false;
  }

  // Tries to turn the approach to point j into a crossing straight ahead.
  template <class = void>
  bool try_cross(std::size_t i, const Eigen::Vector2d& pn, double phi, double sn, std::size_t j) {
    if (static_cast<int>(xs_.size()) >= cfg_.crossings) return false;
    const Eigen::Vector2d h = heading(phi);
    const double max_a = 2.0 * clear_ / std::sin(cfg_.min_crossing_angle);
    const std::size_t span = static_cast<std::size_t>(std::ceil((query_ + max_a) / step_)) + 2;
    const std::size_t m0 = j > span ? j - span : 0;
    const std::size_t m1 = std::min(i, j + span);  // chords m = (m, m+1) with m+1 ≤ i
    double best_a = std::numeric_limits<double>::infinity();
    std::size_t best_m = 0;
    double best_t = 0;
    for (std::size_t m = m0; m < m1; ++m) {
      if (arc(m + 1) > sn - local_) break;
      // The ray pn + a·h against the chord (m, m+1), half-open there.
      const auto ray = line_intersection(pn, h, p_[m], p_[m + 1] - p_[m]);
      if (!ray) continue;
      const double a = ray->t, t = ray->s;
      if (a >= 0 && a <= max_a && t >= 0 && t < 1 && a < best_a) {
        best_a = a;
        best_m = m;
        best_t = t;
      }
    }
    if (!std::isfinite(best_a)) return false;
    const Eigen::Vector2d e = (p_[best_m + 1] - p_[best_m]).normalized();
    const double angle = std::acos(std::min(1.0, std::abs(h.dot(e))));
    if (angle < cfg_.min_crossing_angle) return false;
    crossing_rec x;
    x.s_first = (static_cast<double>(best_m) + best_t) * step_;
    x.s_second = sn + best_a;
    x.x = p_[best_m] + best_t * (p_[best_m + 1] - p_[best_m]);
    x.angle = angle;
    x.reach = 1.5 * clear_ / std::sin(angle);
    x.a0 = lift_plateau(cfg_.rope_radius, angle);
    x.detected_at = i + 1;
    if (x.s_first < end_sep_) return false;
    if (!reg_.inside(x.x, 0)) return false;
    for (const crossing_rec& y : xs_) {
      const double need = std::max(sep_, x.a0 + y.a0 + ramp_);
      for (double a : {x.s_first, x.s_second})
        for (double b : {y.s_first, y.s_second})
          if (std::abs(a - b) < need) return false;
      if ((x.x - y.x).norm() < 2 * clear_) return false;
    }
    x.first_upper = rng_.chance(0.5);
    xs_.push_back(x);
    return true;
  }

  // Back up and steer away from the obstacle (a strand point, or the wall when none); a policy
  // that is not steered abandons the attempt instead.
  bool conflict(std::size_t i, std::optional<std::size_t> obstacle) {
    if (!Policy::steered || ++fails_ > 80) return false;
    const Eigen::Vector2d h = heading(phi_[i]);
    if (obstacle)
      avoid_sign_ = cross2(h, p_[*obstacle] - p_[i]) >= 0 ? -1.0 : 1.0;
    else
      avoid_sign_ = cross2(h, reg_.centre - p_[i]) >= 0 ? 1.0 : -1.0;
    if (rng_.chance(0.2)) avoid_sign_ = -avoid_sign_;
    const std::size_t back =
        static_cast<std::size_t>(std::ceil((2 * bend_ + clear_) / step_ * rng_.uniform(0.5, 1.5)));
    const std::size_t keep = i > back ? i - back : 0;
    while (p_.size() > keep + 1) {
      const std::size_t last = p_.size() - 1;
      grid_.remove_last(last, p_[last]);
      p_.pop_back();
      phi_.pop_back();
      kappa_.pop_back();
    }
    while (!xs_.empty() && xs_.back().detected_at > keep) xs_.pop_back();
    straight_until_ = -1;
    for (const crossing_rec& x : xs_)
      straight_until_ = std::max(straight_until_, x.s_second + x.reach);
    if (static_cast<int>(xs_.size()) < cfg_.crossings)
      target_end_ = std::numeric_limits<double>::infinity();
    avoid_steps_ = static_cast<int>(back);
    return true;
  }

  // The end point i is far enough from every other strand and from the last passage.
  template <class = void>
  bool end_ok(std::size_t i) const {
    const double s = arc(i);
    for (const crossing_rec& x : xs_)
      if (s - x.s_second < end_sep_) return false;
    bool ok = true;
    grid_.for_each_near(p_[i], [&](std::size_t j) {
      if (s - arc(j) > local_end_ && (p_[i] - p_[j]).norm() < end_clear_) ok = false;
    });
    return ok;
  }

  const rope_generator_config& cfg_;
  const region& reg_;
  random_engine& rng_;
  Policy policy_;
  double fixed_length_;
  double w_, step_, clear_, end_clear_, sep_, end_sep_, bend_, kmax_, ramp_, local_, local_end_,
      query_;
  double min_side_ = 0, max_len_ = 0;
  uniform_grid grid_;
  std::vector<Eigen::Vector2d> p_;
  std::vector<double> phi_, kappa_;
  std::vector<crossing_rec> xs_;
  std::vector<std::size_t> scratch_;
  int fails_ = 0, avoid_steps_ = 0;
  double avoid_sign_ = 1, straight_until_ = -1, target_end_ = 0;
};

}  // namespace detail::synth

/// Checks a generator configuration.
/// @throws invalid_input naming the field (e.g. "rope_generator_config.rope_radius: …").
template <class = void>
inline void validate(const rope_generator_config& c) {
  using detail::synth::bad_config;
  const auto positive = [](double v) { return std::isfinite(v) && v > 0; };
  if (c.crossings < 0 || c.crossings > 64) bad_config("crossings", "must be in 0..64");
  if (!positive(c.rope_radius)) bad_config("rope_radius", "must be a positive length (metres)");
  if (!(c.min_crossing_angle > 0.1 && c.min_crossing_angle < 1.5))
    bad_config("min_crossing_angle", "must be in (0.1, 1.5) radians");
  if (!(c.strand_clearance >= 1.0 && c.strand_clearance < 50))
    bad_config("strand_clearance", "must be at least 1 rope width (strands must not touch)");
  if (!(c.end_clearance >= 1.0 && c.end_clearance < 50))
    bad_config("end_clearance", "must be at least 1 rope width");
  // (a relative 1e-9 of slack: limits converted from metres to widths round)
  if (!(c.min_bend_radius >= 0.5 * c.strand_clearance * (1 - 1e-9) && c.min_bend_radius < 50))
    bad_config("min_bend_radius",
               "must be at least strand_clearance / 2 (a U-turn must keep "
               "its strands apart)");
  if (!positive(c.curvature_correlation)) bad_config("curvature_correlation", "must be positive");
  if (!(c.curvature_spread >= 0 && c.curvature_spread <= 2))
    bad_config("curvature_spread", "must be in [0, 2]");
  if (!(c.lift_ramp >= 0.25 && c.lift_ramp < 50)) bad_config("lift_ramp", "must be in [0.25, 50)");
  if (!(c.margin_px >= 0 && c.margin_px < 1e4)) bad_config("margin_px", "must be >= 0");
  if (c.max_attempts < 1) bad_config("max_attempts", "must be at least 1");
  // Lifted strands must be back on the table before the next crossing on the same strand.
  const double need = 2 * detail::synth::lift_plateau(0.5, c.min_crossing_angle) + c.lift_ramp;
  if (!(c.crossing_separation >= need))
    bad_config("crossing_separation", "must be at least " + std::to_string(need) +
                                          " widths for this min_crossing_angle and lift_ramp "
                                          "(two lift zones would overlap)");
  if (!(c.end_separation >= 1.0)) bad_config("end_separation", "must be at least 1 rope width");
}

/// Generator settings for a crossing-free rope given in metres: the rope's `radius`, the
/// `clearance` between its strands and at its ends, its `min_bend_radius`, and `attempts`
/// restarts; the rest default.
template <class = void>
[[nodiscard]] inline rope_generator_config crossing_free_config(double radius, double clearance,
                                                                double min_bend_radius,
                                                                int attempts) {
  const double w = 2 * radius;
  rope_generator_config c;
  c.crossings = 0;
  c.rope_radius = radius;
  c.strand_clearance = clearance / w;
  c.end_clearance = clearance / w;
  c.min_bend_radius = min_bend_radius / w;
  c.max_attempts = attempts;
  return c;
}

/// A random crossing-free rope of exactly `length` metres inside the table box [lo, hi]: the
/// plane points of its centreline from the start terminal, `length / ceil(length / spacing)`
/// apart along it (`spacing` 0: half the rope radius), or `std::nullopt` if `cfg.max_attempts`
/// attempts all failed. The one rope walk of `generate_rope` with `cfg.crossings` = 0 and the
/// curvature `policy` draws (`wandering_curvature`, steered away from walls and strands, or
/// `arc_shape`, a J/U/C/S or hairpin placed whole): the curvature stays within
/// 1/`min_bend_radius`, strands farther apart along the rope than π/2 · `strand_clearance`
/// stay `strand_clearance` apart (so the projection has no crossing) and each end keeps
/// `end_clearance` from every other strand. Reproducible: the same `rng` state, config and
/// policy give the same rope with every standard library; `rng` is advanced.
/// @throws invalid_input for a bad config, a box narrower than four rope radii or a
/// non-positive length (naming what is wrong).
template <class Policy>
[[nodiscard]] std::optional<std::vector<Eigen::Vector2d>> try_crossing_free_rope(
    const rope_generator_config& cfg, const Eigen::Vector2d& lo, const Eigen::Vector2d& hi,
    double length, const Policy& policy, random_engine& rng, double spacing = 0) {
  rope_generator_config c = cfg;
  c.crossings = 0;
  validate(c);
  if (!(std::isfinite(length) && length > 0))
    detail::raise<invalid_input>("try_crossing_free_rope: the length must be positive");
  if (!(std::isfinite(spacing) && spacing >= 0 && spacing <= length / 8))
    detail::raise<invalid_input>("try_crossing_free_rope: spacing must be in [0, length/8]");
  if (!lo.allFinite() || !hi.allFinite() || !((hi - lo).minCoeff() > 4 * c.rope_radius))
    detail::raise<invalid_input>(
        "try_crossing_free_rope: the box must be finite and wider than four rope radii");
  const detail::synth::region reg(lo, hi);
  detail::synth::rope_walk<Policy> walk(c, reg, rng, policy, {length, spacing});
  for (int attempt = 0; attempt < c.max_attempts; ++attempt)
    if (walk.run()) return walk.points();
  return std::nullopt;
}

/// A random rope in a `width` × `height` image under `cam`, with exactly `cfg.crossings`
/// crossings, or `std::nullopt` if `cfg.max_attempts` attempts all failed (too many crossings
/// for the image, or too thick a rope).
///
/// The centreline is a curvature-controlled random walk (curvature an Ornstein–Uhlenbeck
/// process clamped to 1/min_bend_radius), sampled every `rope_radius / 2` of planar arc length,
/// inside the image with `margin_px` to spare. Whenever it comes within `strand_clearance` of an
/// earlier strand it either crosses it — straight through, at ≥ `min_crossing_angle`, at least
/// `crossing_separation` along the rope from every other passage and `end_separation` from the
/// ends — or backs up and turns away. Each crossing's over/under is a fair coin; the upper
/// strand is lifted by one rope diameter (z = 3r, resting on the lower strand) over the
/// lower strand's footprint and comes down to z = r over `lift_ramp` (a C¹ bump); elsewhere
/// z = r. The ends keep `end_clearance` from every other strand.
///
/// Reproducible: the same seed and config give the same rope with every standard library
/// (`random_engine` seeded with `splitmix64(seed)`, core/random.hpp).
/// @throws invalid_input for a bad config or image size. Complexity: O(L/r) per attempt.
template <class = void>
[[nodiscard]] inline std::optional<generated_rope> try_generate_rope(
    const camera& cam, int width, int height, const rope_generator_config& cfg,
    std::uint64_t seed) {
  using namespace detail::synth;
  validate(cfg);
  if (width < 16 || height < 16)
    detail::raise<invalid_input>("generate_rope: image " + std::to_string(width) + "x" +
                                 std::to_string(height) + " is too small");
  const double r = cfg.rope_radius;
  const double r_px = r / cam.meters_per_pixel();
  const region reg(cam, width, height, r_px + cfg.margin_px);
  if (reg.depth(reg.centre) < 4 * r)
    detail::raise<invalid_input>("generate_rope: a rope of radius " + std::to_string(r_px) +
                                 " px does not fit in a " + std::to_string(width) + "x" +
                                 std::to_string(height) + " image");
  random_engine random(splitmix64(seed));  // the seed spread by splitmix64
  rope_walk<wandering_curvature> walk(cfg, reg, random, wandering_curvature::of(cfg));
  generated_rope out;
  rope_centreline& c = out.centreline;
  const auto& p = walk.points();
  const auto& phi = walk.headings();
  const auto& xs = walk.crossings();
  const double step = walk.step();
  bool ok = false;
  for (int attempt = 0; attempt < cfg.max_attempts && !ok; ++attempt) {
    if (!walk.run()) continue;
    const std::size_t np = p.size();
    // Heights: the upper passage of every crossing lifts its strand.
    c.radius = r;
    c.spacing = step;
    c.points.resize(np);
    c.tangents.resize(np);
    for (std::size_t i = 0; i < np; ++i) {
      const double s = static_cast<double>(i) * step;
      double lift = 0;
      for (const crossing_rec& x : xs)
        lift = std::max(lift, detail::lift_profile(s - (x.first_upper ? x.s_first : x.s_second),
                                                   x.a0, walk.ramp()));
      c.points[i] = Eigen::Vector3d(p[i].x(), p[i].y(), r + 2 * r * lift);
      c.tangents[i] = Eigen::Vector2d(std::cos(phi[i]), std::sin(phi[i]));
    }
    // Physical: two pieces of rope never interpenetrate (3-D centre distance >= 2r), and the
    // projection crosses itself exactly at the recorded crossings.
    ok = find_self_crossings(c.points).size() == xs.size();
    const double local = 1.05 * std::numbers::pi * r;
    for (std::size_t i = 0; i < np && ok; ++i)
      walk.for_near(p[i], [&](std::size_t j) {
        if (j >= i || static_cast<double>(i - j) * step <= local) return;
        if ((p[i] - p[j]).norm() < 2 * r && (c.points[i] - c.points[j]).norm() < 2 * r * (1 - 1e-6))
          ok = false;
      });
  }
  if (!ok) return std::nullopt;
  const std::size_t np = p.size();
  // The tangent at arc s, interpolated between samples.
  const auto tangent_at = [&](double s) {
    const double f = std::clamp(s / step, 0.0, static_cast<double>(np - 1));
    const auto m = std::min(static_cast<std::size_t>(f), np - 2);
    const double t = f - static_cast<double>(m);
    const double a = (1 - t) * phi[m] + t * phi[m + 1];
    return Eigen::Vector2d(std::cos(a), std::sin(a));
  };

  // Crossing records, by their earlier passage.
  std::vector<std::size_t> order(xs.size());
  for (std::size_t q = 0; q < order.size(); ++q) order[q] = q;
  std::sort(order.begin(), order.end(),
            [&](std::size_t a, std::size_t b) { return xs[a].s_first < xs[b].s_first; });
  for (std::size_t q : order) {
    const crossing_rec& x = xs[q];
    rope_crossing rc;
    rc.first_arc = x.s_first;
    rc.second_arc = x.s_second;
    rc.point = x.x;
    rc.angle = x.angle;
    rc.first_upper = x.first_upper;
    const Eigen::Vector2d t1 = tangent_at(x.s_first), t2 = tangent_at(x.s_second);
    rc.sign = x.first_upper ? crossing_sign(t1, t2) : crossing_sign(t2, t1);
    KPO_ASSERT(rc.sign != 0, "generated crossing is not transversal");
    out.crossings.push_back(rc);
  }

  // Ground-truth K-data: passages in rope order, at (piece, t) of the uniform sampling.
  const auto location = [&](double s) {
    const double f = std::clamp(s / step, 0.0, static_cast<double>(np - 1));
    const auto m = std::min(static_cast<std::size_t>(f), np - 2);
    return polyline_location{m, f - static_cast<double>(m)};
  };
  std::vector<curve_passage> ps;
  for (std::size_t q = 0; q < out.crossings.size(); ++q) {
    const rope_crossing& x = out.crossings[q];
    ps.push_back({location(x.first_arc), x.point, tangent_at(x.first_arc), x.first_upper, q});
    ps.push_back({location(x.second_arc), x.point, tangent_at(x.second_arc), !x.first_upper, q});
  }
  std::sort(ps.begin(), ps.end(), [](const curve_passage& a, const curve_passage& b) {
    return std::pair{a.at.piece, a.at.t} < std::pair{b.at.piece, b.at.t};
  });
  out.truth_kdata = kdata_from_curve(p, c.tangents, ps,
                                     [&](const Eigen::Vector2d& t) { return cam.to_pixel(t); });
  const kdata& k = out.truth_kdata;
  out.truth_pdata = kdata_to_pdata(k);
  return out;
}

/// `try_generate_rope`, throwing when it fails.
/// @throws invalid_input for a bad config, or naming the crossings, rope width and image size
/// when no rope could be generated within `cfg.max_attempts` attempts.
template <class = void>
[[nodiscard]] inline generated_rope generate_rope(const camera& cam, int width, int height,
                                                  const rope_generator_config& cfg,
                                                  std::uint64_t seed) {
  auto g = try_generate_rope(cam, width, height, cfg, seed);
  if (!g)
    detail::raise<invalid_input>(
        "generate_rope: no rope with " + std::to_string(cfg.crossings) + " crossings and width " +
        std::to_string(2 * cfg.rope_radius / cam.meters_per_pixel()) + " px found in " +
        std::to_string(cfg.max_attempts) + " attempts in a " + std::to_string(width) + "x" +
        std::to_string(height) +
        " image (use fewer crossings, a thinner rope or a larger "
        "image)");
  return std::move(*g);
}

}  // namespace kpo
