/// @file
/// The vision pipeline (docs/vision.md, thesis §5.2.2): one RGB + height frame → K-data, through
/// its stages, each its own function (background.hpp … to_kdata.hpp); every threshold is a
/// multiple of the rope width measured in the frame. A `pipeline_visitor` sees each stage's
/// result as it comes into existence; `stages_collector` keeps them all (`pipeline_stages`).
#pragma once

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <concepts>
#include <cstdint>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "kpo/core/error.hpp"
#include "kpo/geometry/kdata.hpp"
#include "kpo/vision/background.hpp"
#include "kpo/vision/camera.hpp"
#include "kpo/vision/double_counts.hpp"
#include "kpo/vision/frame.hpp"
#include "kpo/vision/hilditch.hpp"
#include "kpo/vision/image.hpp"
#include "kpo/vision/merge.hpp"
#include "kpo/vision/points.hpp"
#include "kpo/vision/reorder.hpp"
#include "kpo/vision/rope_width.hpp"
#include "kpo/vision/segments.hpp"
#include "kpo/vision/skeleton_graph.hpp"
#include "kpo/vision/spurs.hpp"
#include "kpo/vision/to_kdata.hpp"
#include "kpo/vision/vertical.hpp"

namespace kpo {

/// Options of `extract_kdata`. Lengths are multiples of the measured rope width w, areas of w².
struct pipeline_options {
  /// Stage 1 input: a frame of the empty table (same camera), or a ready mask (nonzero = rope;
  /// stage 1 is then skipped; cleanup still runs). Neither: the table colour/height model.
  /// The views must outlive the call.
  std::optional<frame_view> background;
  std::optional<view_u8> mask;
  /// The start terminal is the rope end nearest this table point (across a sequence pass the
  /// previous start). Default: the end nearest the table position of pixel (0, 0),
  /// the image's top-left corner.
  std::optional<Eigen::Vector2d> start;
  background_options segmentation;  ///< stage 1 thresholds (automatic by default)
  cleanup_options cleanup;          ///< stage 1 cleanup
  /// Stage 5: end–junction segments shorter than this are spurs.
  double spur_length = 1.5;
  /// Stage 7: junctions joined by a bridge shorter than this are one crossing.
  double merge_distance = 3.0;
  /// Stage 7: the longest bridge between two Y-junctions that may still be the X of a shallow
  /// crossing (`merge_shallow_crossings` decides by geometry; 11.5 w at 10°).
  double shallow_merge_distance = 14.0;
  reorder_options reorder;    ///< stage 8
  vertical_options vertical;  ///< stage 9
};

/// Hooks the pipeline calls with each stage's result as soon as it exists, in this order; every
/// hook does nothing. Derive from it and declare the hooks you want (the pipeline is a template
/// on the visitor, so hooks left alone cost nothing): a user logs, times or draws a stage without
/// touching the pipeline. Arguments live only for the call; copy what you keep. When a stage
/// throws, the hooks of the stages before it have been called (the pictures of
/// `kpo kdata --debug` up to a failing stage). `stages_collector` keeps everything.
struct pipeline_visitor {
  /// Stage 1: the thresholds chosen (not called when `pipeline_options::mask` is given).
  void on_thresholds(const background_thresholds&) {}
  /// Stage 1: the mask (255 = rope) before cleanup.
  void on_mask(const image_u8&) {}
  /// Stage 1 cleanup: the cleaned mask, what cleanup found, and the rope width estimated from
  /// the mask alone (in pixels; it sets the cleanup's thresholds).
  void on_cleanup(const image_u8&, const mask_report&, double) {}
  /// Stage 2: the skeleton (255 = skeleton) and the rope width measured along it (pixels; every
  /// later threshold is a multiple of it).
  void on_skeleton(const image_u8&, double) {}
  void on_points(const skeleton_graph&) {}         ///< stage 3
  void on_segments(const skeleton_graph&) {}       ///< stage 4 (each segment twice)
  void on_spurs_removed(const skeleton_graph&) {}  ///< stage 5
  void on_single(const skeleton_graph&) {}         ///< stage 6
  void on_merged(const skeleton_graph&) {}         ///< stage 7 (after the 5–7 repeats)
  void on_rope(const traced_rope&) {}              ///< stage 8
  /// Stage 9: the heights compared, one entry per crossing — also when stage 9 throws (then the
  /// entries from the failing crossing on are zero).
  void on_heights(const std::vector<crossing_heights>&) {}
  void on_upper(const std::vector<bool>&) {}  ///< stage 9: passage p upper ⇔ upper[p-1]
  void on_kdata(const kdata&) {}              ///< stage 10: the K-data
};

/// A type whose hooks the pipeline can call: `pipeline_visitor` or a class derived from it.
template <class V>
concept PipelineVisitor = std::derived_from<V, pipeline_visitor>;

/// Every intermediate result of the pipeline, for debugging and pictures (`kpo kdata --debug`),
/// as `stages_collector` keeps them.
struct pipeline_stages {
  background_thresholds thresholds;  ///< stage 1's thresholds (not set for a given mask)
  image_u8 mask;                     ///< stage 1 after cleanup (255 = rope)
  mask_report cleanup;               ///< what the cleanup found
  double width_estimate = 0;         ///< rope width from the mask alone (cleanup thresholds)
  image_u8 skeleton;                 ///< stage 2 (255 = skeleton)
  double rope_width = 0;             ///< rope width measured along the skeleton (later thresholds)
  skeleton_graph points;             ///< stage 3
  skeleton_graph segments;           ///< stage 4 (each segment twice)
  skeleton_graph spurs_removed;      ///< stage 5
  skeleton_graph single;             ///< stage 6
  skeleton_graph merged;             ///< stage 7 (after the 5–7 repeats)
  traced_rope rope;                  ///< stage 8
  std::vector<bool> upper;           ///< stage 9: passage p upper ⇔ upper[p-1]
  std::vector<crossing_heights> heights;  ///< stage 9: what was compared
  kdata result;                           ///< the K-data
};

/// The ready-made visitor that copies every stage's result into a `pipeline_stages`.
struct stages_collector : pipeline_visitor {
  pipeline_stages& stages;
  explicit stages_collector(pipeline_stages& s) : stages(s) {}
  void on_thresholds(const background_thresholds& t) { stages.thresholds = t; }
  void on_mask(const image_u8& m) { stages.mask = m; }
  template <class = void>
  void on_cleanup(const image_u8& m, const mask_report& r, double width_estimate) {
    stages.mask = m;
    stages.cleanup = r;
    stages.width_estimate = width_estimate;
  }
  template <class = void>
  void on_skeleton(const image_u8& s, double rope_width) {
    stages.skeleton = s;
    stages.rope_width = rope_width;
  }
  void on_points(const skeleton_graph& g) { stages.points = g; }
  void on_segments(const skeleton_graph& g) { stages.segments = g; }
  void on_spurs_removed(const skeleton_graph& g) { stages.spurs_removed = g; }
  void on_single(const skeleton_graph& g) { stages.single = g; }
  void on_merged(const skeleton_graph& g) { stages.merged = g; }
  void on_rope(const traced_rope& r) { stages.rope = r; }
  void on_heights(const std::vector<crossing_heights>& h) { stages.heights = h; }
  void on_upper(const std::vector<bool>& u) { stages.upper = u; }
  void on_kdata(const kdata& k) { stages.result = k; }
};

/// Scratch buffers of the pipeline; reuse one per thread so repeated frames do not allocate
/// the large buffers again.
struct pipeline_workspace {
  hilditch_workspace thinning;
  distance_map distance;
  image_u8 skeleton;
};

namespace detail {

// Stages 1 (cleanup) to 8 on a mask, each result shown to `vis` as soon as it exists.
template <PipelineVisitor V>
traced_rope trace_rope_mask(image_u8& mask, const pipeline_options& opt,
                            std::optional<Eigen::Vector2d> start_pixel, pipeline_workspace& ws,
                            V& vis, double& rope_width) {
  compute_distance_map(mask, ws.distance);
  const double w0 = estimate_rope_width(ws.distance);
  vis.on_mask(mask);
  if (!(w0 > 0)) detail::raise<invalid_image>("no rope: the mask is empty");
  mask_report report = clean_mask(mask.view(), w0, opt.cleanup);
  vis.on_cleanup(mask, report, w0);
  if (report.blobs.empty())
    detail::raise<invalid_image>(
        "no rope: no blob in the mask is as large as a piece of rope (" +
        std::to_string(static_cast<long>(opt.cleanup.min_blob_area * w0 * w0)) +
        " px for the estimated width of " + std::to_string(static_cast<int>(std::lround(w0))) +
        " px)");
  if (report.blobs.size() > 1)
    detail::raise<invalid_image>("more than one rope: separate blobs at pixels " +
                                 pixel_text(report.blobs[0].x, report.blobs[0].y) + " (" +
                                 std::to_string(report.blobs[0].area) + " px) and " +
                                 pixel_text(report.blobs[1].x, report.blobs[1].y) + " (" +
                                 std::to_string(report.blobs[1].area) + " px)");
  if (report.filled_holes > 0) compute_distance_map(mask, ws.distance);
  if (ws.skeleton.width() != mask.width() || ws.skeleton.height() != mask.height())
    ws.skeleton = image_u8(mask.width(), mask.height());
  hilditch_thin(mask, ws.skeleton.view(), ws.thinning);
  double w = measure_rope_width(ws.distance, ws.skeleton);
  if (!(w > 0)) w = w0;
  rope_width = w;
  vis.on_skeleton(ws.skeleton, w);
  skeleton_graph g = extract_points(ws.skeleton);
  vis.on_points(g);
  g = generate_segments(ws.skeleton, std::move(g));
  vis.on_segments(g);
  g = remove_spurs(std::move(g), opt.spur_length * w);
  vis.on_spurs_removed(g);
  g = remove_double_counts(std::move(g));
  vis.on_single(g);
  g = merge_points(std::move(g), opt.merge_distance * w);
  // Merging can expose new spurs (a junction turned into an end) and new bridges: repeat.
  for (int round = 0; round < 4; ++round) {
    skeleton_graph h = merge_points(remove_spurs(g, opt.spur_length * w), opt.merge_distance * w);
    if (h == g) break;
    g = std::move(h);
  }
  g = merge_shallow_crossings(std::move(g), ws.distance, w, opt.shallow_merge_distance * w);
  vis.on_merged(g);
  traced_rope rope = reorder(g, mask, w, opt.reorder, start_pixel);
  vis.on_rope(rope);
  return rope;
}

template <class = void>
inline image_u8 stage_one(const frame_view& frame, const pipeline_options& opt,
                          background_thresholds* used) {
  if (opt.mask) {
    const view_u8& m = *opt.mask;
    if (m.channels() != 1)
      detail::raise<invalid_image>("mask: " + std::to_string(m.channels()) +
                                   " channels (expected 1)");
    if (m.width() != frame.rgb.width() || m.height() != frame.rgb.height())
      detail::raise<invalid_image>("mask: " + std::to_string(m.width()) + "x" +
                                   std::to_string(m.height()) + " but the frame is " +
                                   std::to_string(frame.rgb.width()) + "x" +
                                   std::to_string(frame.rgb.height()));
    image_u8 out(m.width(), m.height());
    for (int y = 0; y < m.height(); ++y) {
      const std::uint8_t* s = m.row(y);
      std::uint8_t* d = out.data() + static_cast<std::ptrdiff_t>(y) * m.width();
      for (int x = 0; x < m.width(); ++x) d[x] = s[x] != 0 ? 255 : 0;
    }
    return out;
  }
  if (opt.background) return subtract_background(frame, *opt.background, opt.segmentation, used);
  return segment_by_table_model(frame, opt.segmentation, used);
}

}  // namespace detail

/// One frame → K-data (docs/vision.md): stage 1 (the mask: from `opt.background`, `opt.mask`, or the
/// table model) and its cleanup, Hilditch thinning, the rope width, point extraction, segment
/// generation, spur removal, double-count removal, point merging (stages 5–7 repeated until
/// stable), reordering from the start terminal straight through every crossing, and the
/// vertical positions from the height image, and the K-data (stage 10). Table positions
/// through `cam`.
/// Complexity O(W·H) plus small terms in the skeleton's size; see docs/vision.md for timings.
/// @throws invalid_image naming the pixel when the frame holds no rope, more than one rope,
/// more than two rope ends, a junction that is not a crossing, a crossing of three strands, or
/// a crossing without height data; or when the frame, background or mask is malformed.
/// `vis` sees every stage's result as soon as it exists (`pipeline_visitor`).
template <PipelineVisitor V>
[[nodiscard]] kdata extract_kdata(const frame_view& frame, const camera& cam,
                                  const pipeline_options& opt, pipeline_workspace& ws, V& vis) {
  validate_frame(frame);
  background_thresholds thresholds;
  image_u8 mask = detail::stage_one(frame, opt, &thresholds);
  if (!opt.mask) vis.on_thresholds(thresholds);
  const Eigen::Vector2d start_pixel =
      opt.start ? cam.to_pixel(*opt.start) : Eigen::Vector2d(Eigen::Vector2d::Zero());
  double w = 0;
  const traced_rope rope = detail::trace_rope_mask(mask, opt, start_pixel, ws, vis, w);
  std::vector<crossing_heights> heights;
  std::vector<bool> upper;
  try {
    vertical_options vo = opt.vertical;
    vo.min_difference =
        std::max(vo.min_difference, vo.min_lift * w * cam.meters_per_pixel() / cam.height_scale());
    upper = vertical_positions(rope, frame.height, w, vo, &heights);
  } catch (...) {
    vis.on_heights(heights);
    throw;
  }
  vis.on_heights(heights);
  vis.on_upper(upper);
  kdata k = to_kdata(rope, upper, cam);
  vis.on_kdata(k);
  return k;
}

/// `extract_kdata` with no visitor.
template <class = void>
[[nodiscard]] inline kdata extract_kdata(const frame_view& frame, const camera& cam,
                                         const pipeline_options& opt, pipeline_workspace& ws) {
  pipeline_visitor none;
  return extract_kdata(frame, cam, opt, ws, none);
}

/// `extract_kdata` with a fresh workspace.
template <class = void>
[[nodiscard]] inline kdata extract_kdata(const frame_view& frame, const camera& cam,
                                         const pipeline_options& opt = {}) {
  pipeline_workspace ws;
  return extract_kdata(frame, cam, opt, ws);
}

/// `extract_kdata`, keeping every intermediate stage in `stages` (a `stages_collector`: copies,
/// slower; for debugging). Each stage's result is stored as soon as it exists, so when a stage
/// throws, `stages` still holds everything before it (the pictures of `kpo kdata --debug`).
/// @throws invalid_image as `extract_kdata`.
template <class = void>
inline void extract_kdata_stages(const frame_view& frame, const camera& cam,
                                 const pipeline_options& opt, pipeline_stages& stages) {
  pipeline_workspace ws;
  stages = pipeline_stages{};
  stages_collector keep(stages);
  (void)extract_kdata(frame, cam, opt, ws, keep);
}

/// `extract_kdata`, returning every intermediate stage.
/// @throws invalid_image as `extract_kdata`.
template <class = void>
[[nodiscard]] inline pipeline_stages extract_kdata_stages(const frame_view& frame,
                                                          const camera& cam,
                                                          const pipeline_options& opt = {}) {
  pipeline_stages st;
  extract_kdata_stages(frame, cam, opt, st);
  return st;
}

/// Stages 1 (cleanup only) to 8 on a mask (nonzero = rope) without a frame: for masks from
/// elsewhere (a segmentation network, hand labels) and for counting crossings where there is no
/// height image. `start_pixel`: the start terminal is the end nearest it (default (0, 0)).
/// Fills `rope` and everything before it in the result; `upper`, `heights`, `result` stay empty.
/// @throws invalid_image as `extract_kdata` (except for height data).
template <class = void>
[[nodiscard]] inline pipeline_stages trace_mask(
    const view_u8& mask, const pipeline_options& opt = {},
    std::optional<Eigen::Vector2d> start_pixel = std::nullopt) {
  if (mask.channels() != 1)
    detail::raise<invalid_image>("mask: " + std::to_string(mask.channels()) +
                                 " channels (expected 1)");
  image_u8 m(mask.width(), mask.height());
  for (int y = 0; y < mask.height(); ++y)
    for (int x = 0; x < mask.width(); ++x) m(x, y) = mask(x, y) != 0 ? 255 : 0;
  pipeline_workspace ws;
  pipeline_stages st;
  stages_collector keep(st);
  double w = 0;
  (void)detail::trace_rope_mask(m, opt, start_pixel, ws, keep, w);
  return st;
}

}  // namespace kpo
