/// @file
/// Demonstrations with known steps (thesis §2, §5.3): sequences of simulated rope states whose
/// transitions are chosen movement primitives — Cross moves of either terminal, over and under,
/// R1 curls and R2 tongues — with the ground-truth moves and object-level parameters, for tests,
/// examples and benchmarks of planning from observation.
#pragma once

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <numbers>
#include <optional>
#include <string>
#include <vector>

#include "kpo/core/error.hpp"
#include "kpo/core/random.hpp"
#include "kpo/geometry/centreline.hpp"
#include "kpo/geometry/kdata.hpp"
#include "kpo/geometry/kdata_to_pdata.hpp"
#include "kpo/planning/object_parameters.hpp"
#include "kpo/sim/detail/layout_steps.hpp"
#include "kpo/sim/detail/layout_truth.hpp"
#include "kpo/sim/rope_renderer.hpp"
#include "kpo/topology/identify.hpp"
#include "kpo/topology/moves.hpp"
#include "kpo/topology/pdata.hpp"
#include "kpo/vision/camera.hpp"
#include "kpo/vision/frame.hpp"

namespace kpo {

/// What a demonstration step did.
enum class demo_step_kind : std::uint8_t {
  cross,  ///< a Cross move: a terminal re-routed over or under a segment
  r1,     ///< a curl on a segment (Reidemeister I)
  r2,     ///< a tongue of a segment pushed over or under a neighbouring strand (Reidemeister II)
  idle    ///< the terminal part moved without crossing anything: same topology
};

/// "cross", "R1", "R2" or "idle".
template <class = void>
[[nodiscard]] inline std::string to_string(demo_step_kind k) {
  switch (k) {
    case demo_step_kind::cross:
      return "cross";
    case demo_step_kind::r1:
      return "R1";
    case demo_step_kind::r2:
      return "R2";
    case demo_step_kind::idle:
      return "idle";
  }
  return "?";
}

/// Options of the demonstration generator. Lengths in metres
/// (docs/conventions.md#frames-and-units).
struct demonstration_options {
  /// The camera the states are seen with; with `width` × `height` it fixes the table area
  /// the rope must stay in (with a margin of a few rope radii).
  camera cam = camera(0.001, Eigen::Vector2d(0.0, 0.0), 0.0001);
  int width = 1000;
  int height = 750;
  /// The rope: its length and radius.
  double rope_length = 1.6;
  double rope_radius = 0.004;
  /// Random shapes tried for one requested step before giving up on it.
  int tries = 40;
  /// Tail lengths (past the new crossing, over the rope's length) of random Cross moves.
  double min_length = 0.05;
  double max_length = 0.5;
  /// Random steps leave both terminal segments at least this fraction of the rope (random
  /// demonstrations let it shrink to zero over their steps).
  double reserve = 0.12;
  /// Random demonstrations: relative weights of Cross, R1 and R2 steps, and the chance of an
  /// idle frame (same topology, the terminal part moved) after a step.
  double cross_weight = 0.7;
  double r1_weight = 0.1;
  double r2_weight = 0.2;
  double idle_probability = 0.15;
};

/// One state of a demonstration: the rope's 3-D centreline (table frame, z up, every crossing's
/// upper strand lifted over the lower one), its exact K-data (pixels from the camera) and P-data.
struct demonstration_state {
  std::vector<Eigen::Vector3d> centreline;
  kdata k;
  pdata p;
};

/// One step of a demonstration, from `states[i]` to `states[i+1]`: its kind, the ground-truth
/// moves (`identify` of the two exact P-data: every primitive explaining it; empty for an idle
/// step) and, for a Cross step, the object-level parameters measured on the construction
/// itself (not with `cross_object_parameters`, so that the two can be compared).
struct demonstration_step {
  demo_step_kind kind = demo_step_kind::cross;
  std::vector<identified_move> moves;
  std::optional<cross_parameters> cross;
};

/// A demonstration: states and the steps between them.
struct demonstration {
  double rope_radius = 0.004;
  std::vector<demonstration_state> states;
  std::vector<demonstration_step> steps;
};

/// Builds a demonstration step by step. Each step is a real geometric construction on the
/// current rope: the rest of the rope stays where it is, the rope keeps its length, every
/// crossing stays transversal and apart from the others, strands keep a clearance of five
/// radii except at crossings — so that the vision pipeline can read every state — and the step
/// is verified: the exact P-data of the 3-D centreline (`kdata_from_centreline`, i.e. the
/// heights) must be the layout's, and `identify` must find the intended move. A step that
/// cannot be built returns false and leaves the demonstration unchanged.
///
/// - Cross move: the terminal part is re-routed from a pivot on the terminal segment along a
///   Bézier curve and a straight run through the chosen point of the crossed segment at the
///   chosen argument, then along a gentle arc, so that the tail past the crossing has the chosen
///   length; the terminal is lifted over the crossed strand (`over`) or the crossed strand over
///   it (`under`).
/// - R1: an alpha-shaped curl inserted at a point of a segment; the rope past it slides along
///   its own path (the terminal on that side retracts by the curl's extra length).
/// - R2: a finger-shaped tongue of a segment pushed across the nearest strand beside it, over or
///   under it; the rope slides as for R1.
class demonstration_builder {
 public:
  /// Starts from the rope whose centreline is the polyline `path` on the table (start tip
  /// first), resampled every half radius; `seed` seeds the random shape draws.
  /// @throws invalid_input if the path leaves the table, crosses itself, bends too tightly or
  /// comes too close to itself for the vision pipeline.
  template <class = void>
  demonstration_builder(const std::vector<Eigen::Vector2d>& path,
                        const demonstration_options& options, random_seed seed)
      : opt_(options), lim_(limits_of(options)), rng_(seed) {
    if (path.size() < 2)
      detail::raise<invalid_input>("demonstration: the initial path needs at least 2 points");
    detail::demo::rope_layout l{detail::demo::path_through(resample(path, lim_.spacing)), {}};
    if (!detail::demo::self_intersections(l.path, lim_.clearance).empty())
      detail::raise<invalid_input>("demonstration: the initial path crosses itself");
    if (auto why = detail::demo::check_layout(l, lim_))
      detail::raise<invalid_input>("demonstration: the initial path is not readable: " + *why);
    demo_.rope_radius = options.rope_radius;
    push(std::move(l));
  }

  /// A builder starting from a random smooth rope of `options.rope_length` with no crossing,
  /// or nothing if none fits the table.
  template <class = void>
  [[nodiscard]] static std::optional<demonstration_builder> random_start(
      const demonstration_options& options, random_seed seed) {
    random_engine rng(seed);
    const auto l = detail::demo::random_rope(options.rope_length, limits_of(options), rng, 200);
    if (!l) return std::nullopt;
    return demonstration_builder(l->path.points(), options, rng.bits());
  }

  /// The demonstration so far.
  [[nodiscard]] const demonstration& result() const noexcept { return demo_; }
  /// The current (last) state.
  [[nodiscard]] const demonstration_state& current() const noexcept { return demo_.states.back(); }

  /// A Cross move of terminal `t` over (`direction = upper`) or under (`lower`) segment
  /// `segment` of the current state, crossing it at arc-length fraction `position` with the
  /// terminal heading `argument` degrees from the segment's direction, the tail past the
  /// crossing `length` of the rope (docs/planning.md#object-level-parameters). `pivot`: where the
  /// re-routed part of the terminal segment starts, as a fraction of that segment from its inner
  /// end (drawn when not given; it sets how much rope goes into the route, e.g. the size of a
  /// loop). False if no route was found.
  /// @throws invalid_input if `segment` is not in 1..n+1 or a parameter is out of range.
  template <class = void>
  bool cross(rope_terminal t, int segment, double position, level direction, double argument,
             double length, std::optional<double> pivot = std::nullopt) {
    const int n = current().p.size();
    check_segment(segment, n);
    if (!(position > 0 && position < 1) || !(length > 0 && length < 1) ||
        !(argument > -180 && argument <= 180))
      detail::raise<invalid_input>(
          "demonstration: Cross move needs position and length in (0, 1) and argument in "
          "(-180, 180]");
    const bool start = t == rope_terminal::start;
    detail::demo::cross_request q;
    q.segment = start ? n + 2 - segment : segment;
    q.position = start ? 1 - position : position;
    q.over = direction == level::upper;
    q.argument = start ? detail::demo::wrap_degrees(argument + 180) : argument;
    q.length = length;
    if (pivot && !(*pivot > 0 && *pivot < 1))
      detail::raise<invalid_input>("demonstration: pivot must be in (0, 1)");
    q.pivot = pivot;
    auto r = detail::demo::cross_end(oriented(start), q, lim_, rng_, opt_.tries);
    return r && accept_cross(*r, start);
  }

  /// A Cross move drawn by hand: terminal `t`'s part leaves the rope at the point of its
  /// terminal segment nearest `waypoints[0]` and is laid along a smooth curve through the
  /// other waypoints (table positions), then straight on past the last one — or it stops
  /// before it — so that the rope keeps its length. The terminal passes over
  /// (`direction = upper`) or under the one strand the curve crosses; the crossed segment and
  /// the parameters follow from the drawing. False if the curve does not cross the rope exactly
  /// once or the result is not readable.
  /// @throws invalid_input for fewer than two waypoints.
  template <class = void>
  bool lay(rope_terminal t, const std::vector<Eigen::Vector2d>& waypoints, level direction) {
    if (waypoints.size() < 2)
      detail::raise<invalid_input>("demonstration: lay needs at least two waypoints");
    const bool start = t == rope_terminal::start;
    auto r = detail::demo::lay_end(oriented(start), waypoints, direction == level::upper, lim_);
    return r && accept_cross(*r, start);
  }

  /// A random Cross move of terminal `t` (tail length in [min_length, max_length]), leaving
  /// both terminal segments at least `reserve` of the rope (default: the options' `reserve`).
  template <class = void>
  bool random_cross(rope_terminal t, std::optional<double> reserve = std::nullopt) {
    const bool start = t == rope_terminal::start;
    auto r = detail::demo::random_cross_end(oriented(start), lim_, rng_, opt_.tries,
                                            opt_.min_length, opt_.max_length, reserve_of(reserve));
    return r && accept_cross(*r, start);
  }

  /// An R1 step: a curl on segment `segment` at arc-length fraction `position`, on the left
  /// (`side` = +1) or the right (−1) of the rope's direction, its first passage (along the
  /// tracing direction) `first`; the rope past the curl slides towards terminal `slide`.
  /// @throws invalid_input if `segment` is not in 1..n+1 or `side` is not ±1.
  template <class = void>
  bool curl(int segment, double position, int side, level first, rope_terminal slide) {
    const int n = current().p.size();
    check_segment(segment, n);
    if (side != 1 && side != -1)
      detail::raise<invalid_input>("demonstration: side must be +1 or -1");
    const bool start = slide == rope_terminal::start;
    detail::demo::curl_request q;
    q.segment = start ? n + 2 - segment : segment;
    q.position = start ? 1 - position : position;
    q.side = start ? -side : side;
    q.upper = (first == level::upper) != start;
    auto r = detail::demo::curl_end(oriented(start), q, lim_, rng_, opt_.tries);
    return r && accept(std::move(*r), start, demo_step_kind::r1);
  }

  /// A random R1 step sliding towards terminal `slide`, leaving both terminal segments at
  /// least `reserve` of the rope.
  template <class = void>
  bool random_curl(rope_terminal slide, std::optional<double> reserve = std::nullopt) {
    const bool start = slide == rope_terminal::start;
    auto r =
        detail::demo::random_curl_end(oriented(start), lim_, rng_, opt_.tries, reserve_of(reserve));
    return r && accept(std::move(*r), start, demo_step_kind::r1);
  }

  /// An R2 step: a tongue of segment `segment` at `position`, pushed to the left (+1) or right
  /// (−1) across the nearest strand there, over it (`tongue = upper`) or under it; the rope past
  /// the tongue slides towards terminal `slide`. False if there is no strand within reach.
  /// @throws invalid_input if `segment` is not in 1..n+1 or `side` is not ±1.
  template <class = void>
  bool tongue(int segment, double position, int side, level tongue_level, rope_terminal slide) {
    const int n = current().p.size();
    check_segment(segment, n);
    if (side != 1 && side != -1)
      detail::raise<invalid_input>("demonstration: side must be +1 or -1");
    const bool start = slide == rope_terminal::start;
    detail::demo::tongue_request q;
    q.segment = start ? n + 2 - segment : segment;
    q.position = start ? 1 - position : position;
    q.side = start ? -side : side;
    q.upper = tongue_level == level::upper;
    auto r = detail::demo::tongue_end(oriented(start), q, lim_, rng_, opt_.tries);
    return r && accept(std::move(*r), start, demo_step_kind::r2);
  }

  /// A random R2 step sliding towards terminal `slide`, leaving both terminal segments at
  /// least `reserve` of the rope.
  template <class = void>
  bool random_tongue(rope_terminal slide, std::optional<double> reserve = std::nullopt) {
    const bool start = slide == rope_terminal::start;
    auto r = detail::demo::random_tongue_end(oriented(start), lim_, rng_, opt_.tries,
                                             reserve_of(reserve));
    return r && accept(std::move(*r), start, demo_step_kind::r2);
  }

  /// An idle step: terminal `t`'s part moves to a new place without crossing anything.
  template <class = void>
  bool idle(rope_terminal t) {
    const bool start = t == rope_terminal::start;
    auto r = detail::demo::wiggle_end(oriented(start), lim_, rng_, opt_.tries);
    return r && accept(std::move(*r), start, demo_step_kind::idle);
  }

  /// The terminal with the longer terminal segment, drawn with probability proportional to
  /// the two segments' lengths (random steps use the terminal that has rope to spare).
  template <class = void>
  [[nodiscard]] rope_terminal pick_terminal() {
    const std::vector<double> b = layout_.breakpoints();
    const double ls = b[1], le = b.back() - b[b.size() - 2];
    return detail::demo::uniform(rng_, 0, ls + le) < ls ? rope_terminal::start : rope_terminal::end;
  }

  /// The random engine of the shape draws (for callers choosing random steps).
  [[nodiscard]] random_engine& rng() noexcept { return rng_; }

  /// The layout limits derived from the options.
  template <class = void>
  [[nodiscard]] static detail::demo::layout_limits limits_of(const demonstration_options& o) {
    const Eigen::Vector2d a = o.cam.to_table(Eigen::Vector2d(0, 0));
    const Eigen::Vector2d b = o.cam.to_table(Eigen::Vector2d(o.width - 1, o.height - 1));
    return detail::demo::layout_limits::for_radius(o.rope_radius, a.cwiseMin(b), a.cwiseMax(b));
  }

 private:
  // Rope both terminal segments keep after a random step, so that later steps have some.
  [[nodiscard]] double reserve_of(std::optional<double> fraction) const noexcept {
    return std::max(fraction.value_or(opt_.reserve) * layout_.path.length(), lim_.separation);
  }

  template <class = void>
  static void check_segment(int segment, int n) {
    if (segment < 1 || segment > n + 1)
      detail::raise<invalid_input>("demonstration: segment " + std::to_string(segment) +
                                   " is not in 1.." + std::to_string(n + 1));
  }

  template <class = void>
  [[nodiscard]] detail::demo::rope_layout oriented(bool start) const {
    return start ? layout_.reversed() : layout_;
  }

  // Maps the construction's ground truth (measured on the end-terminal orientation) back to
  // the rope's own tracing direction: reversal flips positions and the crossed segment's
  // direction, not the terminal's heading towards its tip.
  template <class = void>
  bool accept_cross(const detail::demo::layout_step& r, bool start) {
    const int n = current().p.size();
    const detail::demo::cross_truth t = *r.cross;
    const detail::demo::layout_crossing& nc = r.after.crossings.back();
    const double crossed = std::min(nc.upper, nc.lower);  // the terminal's passage is later
    const std::vector<double> b = oriented(start).breakpoints();
    const int seg = static_cast<int>(std::upper_bound(b.begin(), b.end(), crossed) - b.begin());
    cross_parameters c;
    c.terminal = start ? rope_terminal::start : rope_terminal::end;
    c.segment = start ? n + 2 - seg : seg;
    c.position = start ? 1 - t.position : t.position;
    c.direction = nc.upper > nc.lower ? level::upper : level::lower;
    c.argument = start ? detail::demo::wrap_degrees(t.argument + 180) : t.argument;
    c.length = t.length;
    return accept(r, start, demo_step_kind::cross, c);
  }

  template <class = void>
  bool accept(detail::demo::layout_step r, bool start, demo_step_kind kind,
              std::optional<cross_parameters> cross = std::nullopt) {
    detail::demo::rope_layout l = start ? r.after.reversed() : std::move(r.after);
    const pdata before = current().p;
    demonstration_state st = state_of(l);
    // The heights must tell the same story as the layout: the geometry layer's ground truth of
    // the 3-D centreline is the layout's P-data.
    const auto to_pixel = [this](const Eigen::Vector2d& x) { return opt_.cam.to_pixel(x); };
    if (kdata_to_pdata(kdata_from_centreline(st.centreline, to_pixel)) != st.p) return false;
    demonstration_step step;
    step.kind = kind;
    step.cross = cross;
    if (kind == demo_step_kind::idle) {
      if (st.p != before) return false;
    } else {
      step.moves = identify(before, st.p);
      if (!intended(step)) return false;
    }
    demo_.steps.push_back(std::move(step));
    demo_.states.push_back(std::move(st));
    layout_ = std::move(l);
    return true;
  }

  // The step's moves must include the move it was built as.
  template <class = void>
  [[nodiscard]] static bool intended(const demonstration_step& s) {
    for (const identified_move& x : s.moves) {
      if (x.inverse || x.reversed) continue;
      switch (s.kind) {
        case demo_step_kind::cross:
          if (const auto* cs = std::get_if<cs_move>(&x.m);
              cs && s.cross->terminal == rope_terminal::start && cs->s == s.cross->segment &&
              cs->terminal == s.cross->direction)
            return true;
          if (const auto* ce = std::get_if<ce_move>(&x.m);
              ce && s.cross->terminal == rope_terminal::end && ce->s == s.cross->segment &&
              ce->terminal == s.cross->direction)
            return true;
          break;
        case demo_step_kind::r1:
          if (std::holds_alternative<r1_move>(x.m)) return true;
          break;
        case demo_step_kind::r2:
          if (std::holds_alternative<r2_move>(x.m)) return true;
          break;
        case demo_step_kind::idle:
          break;
      }
    }
    return false;
  }

  template <class = void>
  [[nodiscard]] demonstration_state state_of(const detail::demo::rope_layout& l) const {
    const double h = 2 * lim_.radius;
    demonstration_state st;
    const double sin_min = std::sin(lim_.min_angle_deg * std::numbers::pi / 180.0);
    st.centreline = detail::demo::layout_centreline(l, lim_.radius, sin_min);
    st.k = detail::demo::layout_kdata(
        l, h, [this](const Eigen::Vector2d& x) { return opt_.cam.to_pixel(x); });
    st.p = detail::demo::layout_pdata(l, h);
    return st;
  }

  template <class = void>
  void push(detail::demo::rope_layout l) {
    demo_.states.push_back(state_of(l));
    layout_ = std::move(l);
  }

  demonstration_options opt_;
  detail::demo::layout_limits lim_;
  random_engine rng_;
  detail::demo::rope_layout layout_;
  demonstration demo_;
};

/// A random demonstration of `steps` topological steps (Cross moves of a terminal drawn by
/// `pick_terminal`, R1 and R2 steps, weighted as the options say), with idle frames sprinkled
/// in. Deterministic in `seed` with every standard library and compiler (`random_engine`, no
/// standard distributions). When the rope runs out of room before `steps` steps, it starts
/// again from another random rope.
/// Nothing when no demonstration was found in 200 restarts (long demonstrations on a short rope:
/// docs/planning.md#known-limits); `random_demonstration` reports that by name instead.
/// @throws invalid_input if `steps` < 0.
template <class = void>
[[nodiscard]] inline std::optional<demonstration> try_random_demonstration(
    int steps, const demonstration_options& options, random_seed seed) {
  if (steps < 0) detail::raise<invalid_input>("random_demonstration: negative step count");
  random_engine outer(seed);
  for (int restart = 0; restart < 200; ++restart) {
    auto b = demonstration_builder::random_start(options, outer.bits());
    if (!b) continue;
    int done = 0;
    const double total = options.cross_weight + options.r1_weight + options.r2_weight;
    while (done < steps) {
      bool ok = false;
      // The reserve shrinks as the steps run out: the last step may use all the rope.
      const double reserve = options.reserve * (steps - done - 1) / std::max(1, steps - 1);
      // A kind drawn by weight, tried a few times before another is drawn: the mix of
      // kinds follows the weights even though some kinds fit less often than others. Curls
      // and tongues slide the rope towards a terminal: they get half the reserve.
      for (int round = 0; round < 6 && !ok; ++round) {
        const double w = detail::demo::uniform(b->rng(), 0, total);
        for (int attempt = 0; attempt < 4 && !ok; ++attempt) {
          const rope_terminal t = b->pick_terminal();
          if (w < options.cross_weight)
            ok = b->random_cross(t, reserve);
          else if (w < options.cross_weight + options.r1_weight)
            ok = b->random_curl(t, reserve / 2);
          else
            ok = b->random_tongue(t, reserve / 2);
        }
      }
      if (!ok) break;
      ++done;
      if (detail::demo::uniform(b->rng(), 0, 1) < options.idle_probability)
        (void)b->idle(b->pick_terminal());
    }
    if (done == steps) return b->result();
  }
  return std::nullopt;
}

/// `try_random_demonstration`, with no demonstration found an error.
/// @throws invalid_input if `steps` < 0, or no demonstration was found in 200 restarts.
template <class = void>
[[nodiscard]] inline demonstration random_demonstration(int steps,
                                                        const demonstration_options& options,
                                                        random_seed seed) {
  if (auto d = try_random_demonstration(steps, options, seed)) return *std::move(d);
  detail::raise<invalid_input>("random_demonstration: no demonstration of " +
                               std::to_string(steps) + " steps fits the table");
}

/// The 3-D centreline of a demonstration state in the renderer's form.
template <class = void>
[[nodiscard]] inline rope_centreline centreline_of(const demonstration& d, std::size_t state) {
  KPO_ASSERT(state < d.states.size(), "state out of range");
  rope_centreline c;
  c.points = d.states[state].centreline;
  c.radius = d.rope_radius;
  return c;
}

/// Renders every state of a demonstration (RGB + height frames, docs/vision-data.md#frames) with
/// `renderer`; frame i's sensor noise is drawn from `seed + i`.
/// @throws invalid_input as `rope_renderer::render`.
template <class = void>
[[nodiscard]] inline std::vector<frame> render_demonstration(const demonstration& d,
                                                             const rope_renderer& renderer,
                                                             std::uint64_t seed = 1) {
  std::vector<frame> out;
  out.reserve(d.states.size());
  rendered_frame buf;
  render_workspace ws;
  for (std::size_t i = 0; i < d.states.size(); ++i) {
    renderer.render(centreline_of(d, i), seed + i, buf, ws);
    out.push_back(buf.image);
  }
  return out;
}

}  // namespace kpo
