/// @file
/// Planning from a demonstration (thesis §2, §3.3, §4.2; docs/planning.md): a sequence of frames
/// (or of K-data) → P-data → identified movement primitives → a plan with the Cross moves'
/// object-level parameters.
#pragma once

#include <Eigen/Core>
#include <cstddef>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "kpo/core/error.hpp"
#include "kpo/geometry/kdata.hpp"
#include "kpo/geometry/kdata_ops.hpp"
#include "kpo/geometry/kdata_to_pdata.hpp"
#include "kpo/planning/object_parameters.hpp"
#include "kpo/planning/plan.hpp"
#include "kpo/topology/identify.hpp"
#include "kpo/vision/camera.hpp"
#include "kpo/vision/frame.hpp"
#include "kpo/vision/pipeline.hpp"

namespace kpo {

/// Options of planning from a demonstration.
struct planning_options {
  /// The vision pipeline's options for every frame. `vision.start` picks the start terminal of
  /// the first frame (the rope end nearest that table point); later frames follow the tracked
  /// start terminal.
  pipeline_options vision;
  /// How the object-level parameters are measured.
  object_parameter_options parameters;
  /// How consecutive states are identified; `either_end` also accepts a state traced from the
  /// other end (reported as `reversed` moves).
  identify_options identification;
};

namespace detail {

// Orients `k` to continue the previous frame's tracking: of the two ways to assign its ends to
// the previous start and end tips, keep the one whose best-matching end is closest — in a
// single movement primitive one terminal stays put (or slides along its own path), so it
// finds its old place even when the other terminal moved far.
template <class K>
[[nodiscard]] K track_orientation(K k, const Eigen::Vector2d& prev_start,
                                  const Eigen::Vector2d& prev_end) {
  const kdata& g = k;
  const Eigen::Vector2d a = g.points.front().table, b = g.points.back().table;
  const double keep = std::min((a - prev_start).norm(), (b - prev_end).norm());
  const double swap = std::min((b - prev_start).norm(), (a - prev_end).norm());
  return swap < keep ? reversed(k) : k;
}

// Which listed Cross move to execute: the only one, or, when both terminals' Cross moves give
// the same P-data (e.g. the first crossing of a rope, or a crossing between the two terminal
// segments), the one whose terminal moved farther between the two K-data.
template <class = void>
inline std::optional<std::pair<rope_terminal, int>> choose_cross(
    const std::vector<identified_move>& moves, const kdata& before, const kdata& after) {
  std::optional<int> cs, ce;
  for (const identified_move& x : moves) {
    if (x.inverse || x.reversed) continue;
    if (const auto* m = std::get_if<cs_move>(&x.m); m && !cs) cs = m->s;
    if (const auto* m = std::get_if<ce_move>(&x.m); m && !ce) ce = m->s;
  }
  if (!cs && !ce) return std::nullopt;
  if (cs && ce) {
    const double ds = (after.points.front().table - before.points.front().table).norm();
    const double de = (after.points.back().table - before.points.back().table).norm();
    if (ds > de) return std::pair{rope_terminal::start, *cs};
    return std::pair{rope_terminal::end, *ce};
  }
  if (cs) return std::pair{rope_terminal::start, *cs};
  return std::pair{rope_terminal::end, *ce};
}

}  // namespace detail

/// Plans from a demonstration given as K-data, one per frame (docs/planning.md):
/// - each K-data is oriented to follow the start terminal from frame to frame (the first as
///   given; then whichever assignment of its ends puts one of them nearest to where an end
///   was — see `detail::track_orientation`) and converted to P-data;
/// - a frame with the same P-data as the previous one continues the current state (a state
///   keeps the K-data of the last frame of its run: the shape just before the next step);
/// - consecutive states are identified (`identify`): each step lists every primitive that
///   explains it; for a (forward) Cross move the object-level parameters are measured on the
///   two states' K-data (`cross_object_parameters`), with the terminal that moved farther when
///   both terminals' Cross moves explain the step;
/// - the first step no primitive explains ends the plan and is reported with both states;
/// - the plan's knot is the last state's over-closure knot.
/// Complexity: O(total K-data size) plus the invariants of the last state.
/// @throws invalid_kdata naming the frame if a K-data is malformed (`validate_kdata`).
template <class = void>
[[nodiscard]] inline planning_result plan_from_kdata(std::span<const kdata> frames,
                                                     const planning_options& options = {}) {
  planning_result out;
  plan& pl = out.plan;
  // Each frame's K-data is validated once, here; the states' K-data stay `valid_kdata` until
  // the parameters are measured, so neither `kdata_to_pdata` nor `cross_object_parameters`
  // checks them again.
  std::vector<valid_kdata> state_k;
  for (std::size_t f = 0; f < frames.size(); ++f) {
    const int fi = static_cast<int>(f);
    std::optional<valid_kdata> checked;
    try {
      checked = valid_kdata::from(frames[f]);
    } catch (const invalid_kdata& e) {
      detail::raise<invalid_kdata>("frame " + std::to_string(f) + ": " + e.what());
    }
    valid_kdata k = std::move(*checked);
    if (!state_k.empty())
      k = detail::track_orientation(std::move(k), state_k.back().get().points.front().table,
                                    state_k.back().get().points.back().table);
    pdata p = kdata_to_pdata(k);
    if (!pl.states.empty() && p == pl.states.back().p) {
      state_k.back() = std::move(k);
      pl.states.back().frame = fi;
      continue;
    }
    if (!pl.states.empty()) {
      auto moves = identify(pl.states.back().p, p, options.identification);
      if (moves.empty()) {
        unexplained_step u;
        u.step = pl.states.size() - 1;
        u.frame_before = pl.states.back().frame;
        u.frame_after = fi;
        u.before = pl.states.back().p;
        u.after = std::move(p);
        u.k_before = state_k.back().get();
        u.k_after = std::move(k).release();
        out.unexplained = std::move(u);
        break;
      }
      pl.steps.push_back(plan_step{std::move(moves), std::nullopt});
    }
    pl.states.push_back(plan_state{kdata{}, std::move(p), fi});
    state_k.push_back(std::move(k));
  }
  for (std::size_t i = 0; i < pl.steps.size(); ++i) {
    plan_step& st = pl.steps[i];
    const valid_kdata& kb = state_k[i];
    const valid_kdata& ka = state_k[i + 1];
    if (const auto c = detail::choose_cross(st.moves, kb, ka))
      st.cross = cross_object_parameters(kb, ka, c->first, c->second, options.parameters);
  }
  for (std::size_t i = 0; i < pl.states.size(); ++i)
    pl.states[i].k = std::move(state_k[i]).release();
  if (!pl.states.empty()) pl.knot = over_closure_knot(pl.states.back().p);
  return out;
}

/// Plans from a demonstration given as frames (RGB + height, docs/vision-data.md#frames): every
/// frame goes through the vision pipeline (`extract_kdata`), its start terminal the rope end
/// nearest the previous frame's start terminal (the first frame's: `options.vision.start`), then
/// `plan_from_kdata`.
/// @throws invalid_image prefixed with "frame N: " when the vision cannot read frame N (no
/// rope, two ropes, a junction that is not a crossing …), or as `plan_from_kdata`.
template <class = void>
[[nodiscard]] inline planning_result plan_from_frames(std::span<const frame_view> frames,
                                                      const camera& cam,
                                                      const planning_options& options = {}) {
  std::vector<kdata> ks;
  ks.reserve(frames.size());
  pipeline_options vision = options.vision;
  pipeline_workspace ws;
  for (std::size_t f = 0; f < frames.size(); ++f) {
    kdata k;
    try {
      k = extract_kdata(frames[f], cam, vision, ws);
    } catch (const invalid_image& e) {
      detail::raise<invalid_image>("frame " + std::to_string(f) + ": " + e.what());
    }
    if (!ks.empty())
      k = detail::track_orientation(std::move(k), ks.back().points.front().table,
                                    ks.back().points.back().table);
    vision.start = k.points.front().table;
    ks.push_back(std::move(k));
  }
  return plan_from_kdata(ks, options);
}

}  // namespace kpo
