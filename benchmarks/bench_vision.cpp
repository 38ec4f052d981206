// The vision pipeline (docs/vision.md): frame → K-data on rendered 640×480 and
// 1280×960 frames, its stages, and Hilditch thinning (kpo's fast and reference versions)
// against OpenCV's cv::ximgproc::thinning (Zhang–Suen, Guo–Hall) on the same masks.
// Each benchmark cycles through 9 frames with 0..8 crossings; medians of 5 repetitions.
#include <benchmark/benchmark.h>

#include <cstdint>
#include <vector>

#include "kpo/sim/rope_generator.hpp"
#include "kpo/sim/rope_renderer.hpp"
#include "kpo/vision/pipeline.hpp"

#if defined(KPO_HAVE_OPENCV)
#include <opencv2/core.hpp>
#include <opencv2/ximgproc.hpp>
#endif

namespace {

struct scene_set {
  kpo::camera cam;
  std::vector<kpo::frame> frames;
  std::vector<kpo::image_u8> masks;  // the cleaned stage-1 masks of the frames
  kpo::frame table;
};

// Nine frames (0..8 crossings) of a 12 mm rope at 1 mm/px (640×480) or 0.5 mm/px (1280×960).
const scene_set& scenes(int width) {
  static scene_set small, large;
  scene_set& s = width == 640 ? small : large;
  if (!s.frames.empty()) return s;
  const double mpp = width == 640 ? 0.001 : 0.0005;
  const int height = width * 3 / 4;
  s.cam = kpo::camera(mpp, Eigen::Vector2d(-0.32, 0.24), 0.0001);
  kpo::render_config look;
  look.width = width;
  look.height = height;
  look.height_noise = 0.001;
  look.holes = 12;
  const kpo::rope_renderer renderer(s.cam, look);
  s.table = renderer.render_background(99);
  for (int m = 0; m <= 8; ++m) {
    kpo::rope_generator_config cfg;
    cfg.crossings = m;
    cfg.rope_radius = 0.006;
    const auto g = kpo::generate_rope(s.cam, width, height, cfg, 300 + static_cast<unsigned>(m));
    s.frames.push_back(renderer.render(g.centreline, 7).image);
    const auto st = kpo::extract_kdata_stages(s.frames.back().view(), s.cam);
    s.masks.push_back(st.mask);
  }
  return s;
}

void frame_to_kdata(benchmark::State& state, bool background) {
  const scene_set& s = scenes(static_cast<int>(state.range(0)));
  kpo::pipeline_workspace ws;
  kpo::pipeline_options opt;
  if (background) opt.background = s.table.view();
  std::size_t i = 0;
  for (auto _ : state) {
    kpo::kdata k = kpo::extract_kdata(s.frames[i].view(), s.cam, opt, ws);
    benchmark::DoNotOptimize(k);
    i = (i + 1) % s.frames.size();
  }
  state.SetItemsProcessed(state.iterations());
}

void BM_frame_to_kdata(benchmark::State& state) { frame_to_kdata(state, false); }
void BM_frame_to_kdata_background(benchmark::State& state) { frame_to_kdata(state, true); }

void BM_stage1_table_model(benchmark::State& state) {
  const scene_set& s = scenes(static_cast<int>(state.range(0)));
  std::size_t i = 0;
  for (auto _ : state) {
    kpo::image_u8 m = kpo::segment_by_table_model(s.frames[i].view());
    benchmark::DoNotOptimize(m.data());
    i = (i + 1) % s.frames.size();
  }
}

void BM_distance_and_cleanup(benchmark::State& state) {
  const scene_set& s = scenes(static_cast<int>(state.range(0)));
  kpo::distance_map dm;
  std::size_t i = 0;
  for (auto _ : state) {
    kpo::image_u8 m = s.masks[i];
    kpo::compute_distance_map(m, dm);
    const auto r = kpo::clean_mask(m.view(), kpo::estimate_rope_width(dm));
    benchmark::DoNotOptimize(r);
    i = (i + 1) % s.masks.size();
  }
}

void BM_stages_3_to_8(benchmark::State& state) {
  const scene_set& s = scenes(static_cast<int>(state.range(0)));
  std::vector<kpo::image_u8> skeletons;
  for (const auto& m : s.masks) skeletons.push_back(kpo::hilditch_thin(m));
  std::size_t i = 0;
  const double w = 12.0 * (state.range(0) == 640 ? 1 : 2);
  for (auto _ : state) {
    auto g = kpo::generate_segments(skeletons[i], kpo::extract_points(skeletons[i]));
    g = kpo::merge_points(kpo::remove_double_counts(kpo::remove_spurs(std::move(g), 1.5 * w)),
                          3.0 * w);
    const auto rope = kpo::reorder(g, s.masks[i], w);
    benchmark::DoNotOptimize(rope);
    i = (i + 1) % s.masks.size();
  }
}

void BM_hilditch_fast(benchmark::State& state) {
  const scene_set& s = scenes(static_cast<int>(state.range(0)));
  kpo::hilditch_workspace ws;
  kpo::image_u8 out(s.masks[0].width(), s.masks[0].height());
  std::size_t i = 0;
  for (auto _ : state) {
    kpo::hilditch_thin(s.masks[i], out.view(), ws);
    benchmark::DoNotOptimize(out.data());
    i = (i + 1) % s.masks.size();
  }
}

void BM_hilditch_reference(benchmark::State& state) {
  const scene_set& s = scenes(static_cast<int>(state.range(0)));
  std::size_t i = 0;
  for (auto _ : state) {
    kpo::image_u8 out = kpo::hilditch_thin_reference(s.masks[i]);
    benchmark::DoNotOptimize(out.data());
    i = (i + 1) % s.masks.size();
  }
}

#if defined(KPO_HAVE_OPENCV)
void opencv_thinning(benchmark::State& state, int type) {
  const scene_set& s = scenes(static_cast<int>(state.range(0)));
  std::vector<cv::Mat> in;
  for (const auto& m : s.masks)
    in.emplace_back(m.height(), m.width(), CV_8UC1, const_cast<std::uint8_t*>(m.data()));
  cv::Mat out;
  std::size_t i = 0;
  for (auto _ : state) {
    cv::ximgproc::thinning(in[i], out, type);
    benchmark::DoNotOptimize(out.data);
    i = (i + 1) % in.size();
  }
}
void BM_opencv_thinning_zhangsuen(benchmark::State& state) {
  opencv_thinning(state, cv::ximgproc::THINNING_ZHANGSUEN);
}
void BM_opencv_thinning_guohall(benchmark::State& state) {
  opencv_thinning(state, cv::ximgproc::THINNING_GUOHALL);
}
#endif

#define KPO_VISION_BENCH(fn)          \
  BENCHMARK(fn)                       \
      ->Arg(640)                      \
      ->Arg(1280)                     \
      ->Unit(benchmark::kMicrosecond) \
      ->Repetitions(5)                \
      ->ReportAggregatesOnly(true)

KPO_VISION_BENCH(BM_frame_to_kdata);
KPO_VISION_BENCH(BM_frame_to_kdata_background);
KPO_VISION_BENCH(BM_stage1_table_model);
KPO_VISION_BENCH(BM_distance_and_cleanup);
KPO_VISION_BENCH(BM_stages_3_to_8);
KPO_VISION_BENCH(BM_hilditch_fast);
KPO_VISION_BENCH(BM_hilditch_reference);
#if defined(KPO_HAVE_OPENCV)
KPO_VISION_BENCH(BM_opencv_thinning_zhangsuen);
KPO_VISION_BENCH(BM_opencv_thinning_guohall);
#endif

}  // namespace

BENCHMARK_MAIN();
