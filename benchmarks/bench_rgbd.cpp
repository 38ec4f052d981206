// The RGB-D front end (docs/vision.md#rgbd) at 640×480 and 1280×720: the table plane fit, the
// whole front end (depth → points, plane, smoothing, splatting onto a 1 mm table grid, the
// no-data fill), and, for comparison, the existing pipeline on the resampled top-down frame and
// the whole chain. Simulated frames of a 12 mm rope with three crossings from a camera tilted
// 20° at 0.8 m, σ = 2 mm at 1 m, 2 % missing depth; medians of 5 repetitions.
#include <benchmark/benchmark.h>

#include <numbers>
#include <vector>

#include "kpo/sim/rgbd_renderer.hpp"
#include "kpo/sim/rope_generator.hpp"
#include "kpo/vision/pipeline.hpp"
#include "kpo/vision/rgbd_frame.hpp"

namespace {

struct scene {
  kpo::pinhole_camera cam;
  kpo::table_grid grid;
  kpo::rgbd_rendered frame;
  kpo::rgbd_result top;
  std::vector<Eigen::Vector3d> points;
  std::vector<double> depths;
};

const scene& get(int width) {
  static scene small, large;
  scene& s = width == 640 ? small : large;
  if (s.grid.width != 0) return s;
  const int height = width == 640 ? 480 : 720;
  kpo::pinhole_intrinsics k;
  k.width = width;
  k.height = height;
  k.fx = k.fy = width == 640 ? 615 : 920;  // about 55° across, both sizes
  k.cx = 0.5 * (width - 1);
  k.cy = 0.5 * (height - 1);
  k.k1 = -0.05;
  const double tilt = 20 * std::numbers::pi / 180;
  const Eigen::Vector3d eye(0.8 * std::sin(tilt), 0, 0.8 * std::cos(tilt));
  s.cam = kpo::pinhole_camera(k, kpo::pinhole_camera::look_at(eye, Eigen::Vector3d::Zero()));
  s.grid = kpo::rgbd_work_area(s.cam, Eigen::Vector2d::Zero(), 4.0 / 3.0, 0.5, 0.001);
  kpo::rope_generator_config cfg;
  cfg.crossings = 3;
  cfg.rope_radius = 0.006;
  const auto g = kpo::generate_rope(s.grid.cam, s.grid.width, s.grid.height, cfg, 11);
  kpo::rgbd_render_config look;
  s.frame = kpo::rgbd_renderer(s.cam, look).render(g.centreline, 3);
  s.top = kpo::rgbd_to_frame(s.frame.view(), s.cam, s.grid);
  const kpo::pinhole_ray_map rays(s.cam);
  for (int v = 0; v < height; v += 2)
    for (int u = 0; u < width; u += 2) {
      const double z = s.cam.depth_of(s.frame.depth_u16(u, v));
      if (z == 0) continue;
      const Eigen::Vector2d q = rays.at(u, v);
      s.points.push_back(s.cam.pose() * Eigen::Vector3d(q.x() * z, q.y() * z, z));
      s.depths.push_back(z);
    }
  return s;
}

void plane_fit(benchmark::State& state) {
  const scene& s = get(static_cast<int>(state.range(0)));
  for (auto _ : state) benchmark::DoNotOptimize(kpo::fit_table_plane(s.points, s.depths));
  state.counters["points"] = static_cast<double>(s.points.size());
}

void front_end(benchmark::State& state) {
  const scene& s = get(static_cast<int>(state.range(0)));
  kpo::rgbd_workspace ws;
  for (auto _ : state)
    benchmark::DoNotOptimize(kpo::rgbd_to_frame(s.frame.view(), s.cam, s.grid, {}, ws));
  state.counters["grid_cells"] = static_cast<double>(s.grid.width) * s.grid.height;
}

void pipeline_on_top_down(benchmark::State& state) {
  const scene& s = get(static_cast<int>(state.range(0)));
  kpo::pipeline_workspace ws;
  for (auto _ : state)
    benchmark::DoNotOptimize(kpo::extract_kdata(s.top.top_down.view(), s.grid.cam, {}, ws));
}

void rgbd_to_kdata(benchmark::State& state) {
  const scene& s = get(static_cast<int>(state.range(0)));
  kpo::rgbd_workspace ws;
  kpo::pipeline_workspace pws;
  for (auto _ : state) {
    const kpo::rgbd_result r = kpo::rgbd_to_frame(s.frame.view(), s.cam, s.grid, {}, ws);
    benchmark::DoNotOptimize(kpo::extract_kdata(r.top_down.view(), s.grid.cam, {}, pws));
  }
}

}  // namespace

BENCHMARK(plane_fit)->Arg(640)->Arg(1280)->Unit(benchmark::kMillisecond)->Repetitions(5)
    ->ReportAggregatesOnly(true);
BENCHMARK(front_end)->Arg(640)->Arg(1280)->Unit(benchmark::kMillisecond)->Repetitions(5)
    ->ReportAggregatesOnly(true);
BENCHMARK(pipeline_on_top_down)->Arg(640)->Arg(1280)->Unit(benchmark::kMillisecond)
    ->Repetitions(5)->ReportAggregatesOnly(true);
BENCHMARK(rgbd_to_kdata)->Arg(640)->Arg(1280)->Unit(benchmark::kMillisecond)->Repetitions(5)
    ->ReportAggregatesOnly(true);
BENCHMARK_MAIN();
