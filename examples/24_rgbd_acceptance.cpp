// The acceptance count of the RGB-D front end (issue 15, docs/vision.md#rgbd): N frames of a
// simulated pinhole RGB-D camera — tilted 0–35° from vertical, 0.5–1.2 m from the table,
// random azimuth, intrinsics and Brown–Conrady distortion, depth noise σ = 1–3 mm at 1 m
// growing with the square of the distance, 2 % of the depth missing at random plus the steep
// and edge drop-outs, 16-bit millimetre or float metre depth — of a rope with (seed mod 6)
// crossings, 10–16 mm thick. The camera file handed to the front end is off by up to 1° and
// 5 mm (a drifted mount), so every frame needs its table plane. Each frame goes through
// plane fit → top-down frame → the vision pipeline → P-data and is compared with the
// generator's exact ground truth. With N given (the acceptance count), exits 0 when at least
// 99 % of the frames are exact and none crashed (an exception other than kpo::invalid_input).
// The default smoke run (CTest) exits 0 when no frame is misread (a wrong P-data) and none
// crashed; rejections are printed and counted but allowed there, because the front end still
// rejects some steep frames (docs/vision.md#rgbd records how many).
//
//   example_24_rgbd_acceptance [N] [first-seed] [DIR]   (default 6, 2 under ASan;
//                          docs/vision.md records N = 500). With DIR, the first frame's
//                          pictures go there: rgbd_oblique.png (colour), rgbd_depth.png,
//                          rgbd_inliers.png (plane inliers white, other depth grey),
//                          rgbd_top_down.png and rgbd_top_down_height.png.
#include <algorithm>
#include <chrono>
#include <cstdlib>
#include <ctime>
#include <iostream>
#include <kpo/io/png.hpp>
#include <kpo/io/rgbd_camera_json.hpp>
#include <fstream>
#include <cstdio>
#include <cstring>
#include <kpo/kpo.hpp>
#include <kpo/sim/rgbd_renderer.hpp>
#include <kpo/sim/rope_generator.hpp>
#include <kpo/vision/pipeline.hpp>
#include <kpo/vision/rgbd_frame.hpp>
#include <numbers>
#include <vector>

namespace {

double cpu_seconds() {
  timespec ts{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

double median(std::vector<double> v) {
  if (v.empty()) return 0;
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}

// The pictures of docs/vision.md#rgbd: depth and heights drawn as grey levels.
void write_pictures(const std::string& dir, const kpo::rgbd_rendered& f, const kpo::rgbd_result& r) {
  kpo::write_png(dir + "/rgbd_oblique.png", f.rgb.view());
  const int w = f.rgb.width(), h = f.rgb.height();
  kpo::image_u8 depth(w, h), in(w, h, 3);
  float lo = 1e9f, hi = 0;
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x)
      if (const float z = f.depth_exact(x, y); z > 0) lo = std::min(lo, z), hi = std::max(hi, z);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      const bool has = f.missing_mask(x, y) == 0 && f.depth_exact(x, y) > 0;
      depth(x, y) = has ? static_cast<std::uint8_t>(
                              30 + 225 * (hi - f.depth_exact(x, y)) / std::max(1e-6f, hi - lo))
                        : 0;
      const std::uint8_t v = r.inliers(x, y);
      // inliers light grey, other depth (the rope) red, no depth black
      in(x, y, 0) = v == 255 ? 200 : (v == 128 ? 230 : 0);
      in(x, y, 1) = v == 255 ? 200 : (v == 128 ? 40 : 0);
      in(x, y, 2) = v == 255 ? 200 : (v == 128 ? 40 : 0);
    }
  kpo::write_png(dir + "/rgbd_depth.png", depth.view());
  kpo::write_png(dir + "/rgbd_inliers.png", in.view());
  kpo::write_png(dir + "/rgbd_top_down.png", r.top_down.rgb.view());
  const int gw = r.top_down.height.width(), gh = r.top_down.height.height();
  kpo::image_u8 hv(gw, gh, 3);
  for (int y = 0; y < gh; ++y)
    for (int x = 0; x < gw; ++x) {
      const int v = std::min(255, r.top_down.height(x, y) / 2);  // 0.2 mm per level
      const bool seen = r.coverage(x, y) != 0;
      hv(x, y, 0) = static_cast<std::uint8_t>(seen ? v : 0);
      hv(x, y, 1) = static_cast<std::uint8_t>(seen ? v : 0);
      hv(x, y, 2) = static_cast<std::uint8_t>(seen ? v : 90);  // no data: dark blue
    }
  kpo::write_png(dir + "/rgbd_top_down_height.png", hv.view());
}

// tests/data/rgbd/: a 320x240 frame of a rope with two crossings from a camera tilted 25°,
// 0.6 m away, σ = 2 mm, 2 % missing depth, as 16-bit millimetres and as float metres, its
// camera files (the grid included), a frame of the table alone, depth noise without a table,
// and the truth.
int write_test_data(const std::string& dir) {
  kpo::pinhole_intrinsics k;
  k.width = 320, k.height = 240, k.fx = 300, k.fy = 300, k.cx = 159.5, k.cy = 119.5, k.k1 = -0.05;
  constexpr double deg = std::numbers::pi / 180;
  const Eigen::Vector3d eye(0.6 * std::sin(25 * deg), 0, 0.6 * std::cos(25 * deg));
  const auto pose = kpo::pinhole_camera::look_at(eye, Eigen::Vector3d::Zero());
  const kpo::pinhole_camera cam(k, pose), cam_f(k, pose, kpo::depth_format::float32);
  const kpo::table_grid grid =
      kpo::rgbd_work_area(cam, Eigen::Vector2d::Zero(), 4.0 / 3.0, 0.4, 0.001);
  kpo::rope_generator_config cfg;
  cfg.crossings = 2;
  cfg.rope_radius = 0.006;
  const auto g = kpo::generate_rope(grid.cam, grid.width, grid.height, cfg, 5);
  kpo::rgbd_render_config look;
  look.depth_noise = 0.002;
  const kpo::rgbd_rendered f = kpo::rgbd_renderer(cam, look).render(g.centreline, 7);
  const kpo::rgbd_rendered ff = kpo::rgbd_renderer(cam_f, look).render(g.centreline, 7);
  kpo::write_png(dir + "/rgbd_colour.png", f.rgb.view());
  kpo::write_png(dir + "/rgbd_depth.png", f.depth_u16.view());
  kpo::write_pfm(dir + "/rgbd_depth.pfm", ff.depth_f32.view());
  kpo::write_rgbd_camera(dir + "/rgbd_camera.json", {cam, grid});
  kpo::write_rgbd_camera(dir + "/rgbd_camera_f32.json", {cam_f, grid});
  const kpo::rgbd_rendered empty = kpo::rgbd_renderer(cam, look).render({}, 9);
  kpo::image_u16 clutter(k.width, k.height);
  kpo::random_engine rng(3);
  for (int y = 0; y < k.height; ++y)
    for (int x = 0; x < k.width; ++x)
      clutter(x, y) = static_cast<std::uint16_t>(rng.integer(300, 3000));
  kpo::write_png(dir + "/rgbd_clutter_depth.png", clutter.view());
  kpo::write_png(dir + "/rgbd_table_depth.png", empty.depth_u16.view());
  std::ofstream(dir + "/rgbd_truth.pdata") << g.truth_pdata.to_string();
  std::cout << "wrote " << dir << "; truth:\n" << g.truth_pdata;
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc > 2 && std::strcmp(argv[1], "--test-data") == 0) return write_test_data(argv[2]);
#if defined(__SANITIZE_ADDRESS__)
  const int default_n = 2;
#else
  const int default_n = 6;
#endif
  const int n = argc > 1 ? std::atoi(argv[1]) : default_n;
  const unsigned first = argc > 2 ? static_cast<unsigned>(std::atoi(argv[2])) : 0u;
  constexpr double deg = std::numbers::pi / 180;
  int exact = 0, wrong = 0, rejected = 0, crashed = 0, not_generated = 0;
  std::vector<double> rms, normal_err, offset_err, t_front, t_pipe;
  kpo::rgbd_workspace ws;
  kpo::pipeline_workspace pws;
  for (int i = 0; i < n; ++i) {
    const unsigned seed = first + static_cast<unsigned>(i);
    const auto format = i % 2 == 0 ? kpo::depth_format::uint16 : kpo::depth_format::float32;
    const kpo::rgbd_acceptance_frame setup = kpo::rgbd_acceptance_setup(seed, format);
    const kpo::pinhole_camera& truth = setup.truth;
    const kpo::pinhole_camera& nominal = setup.nominal;
    const kpo::rgbd_render_config& look = setup.look;
    const kpo::table_grid& grid = setup.grid;
    kpo::rope_generator_config cfg;
    cfg.crossings = setup.crossings;
    cfg.rope_radius = setup.rope_radius;
    const double tilt = std::acos(std::clamp(-truth.pose().linear().col(2).z(), -1.0, 1.0));
    const double dist = truth.pose().translation().norm();
    const auto g = kpo::try_generate_rope(grid.cam, grid.width, grid.height, cfg, seed);
    if (!g) {
      ++not_generated;
      continue;
    }
    const std::string what = "frame " + std::to_string(seed) + " (" +
                             std::to_string(cfg.crossings) + " crossings, tilt " +
                             std::to_string(tilt / deg) + "°, " + std::to_string(dist) + " m)";
    try {
      const kpo::rgbd_renderer renderer(truth, look, &ws.rays);
      const kpo::rgbd_rendered f = renderer.render(g->centreline, 99 + seed);
      double t0 = cpu_seconds();
      kpo::rgbd_options ro;
      // KPO_RGBD_FILL overrides rgbd_options::fill_fraction (how its default was chosen).
      if (const char* e = std::getenv("KPO_RGBD_FILL")) ro.fill_fraction = std::atof(e);
      // KPO_RGBD_FLANK overrides rgbd_options::flank_incidence (degrees).
      if (const char* e = std::getenv("KPO_RGBD_FLANK")) ro.flank_incidence = std::atof(e) * deg;
      // KPO_RGBD_ALONG: bit 0 continues hidden strands along their direction (step 5 d), bit 1
      // along the viewing direction (step 5 c); 2 is the fill before step d, 3 the default.
      if (const char* e = std::getenv("KPO_RGBD_ALONG")) {
        ro.continue_along_strands = (std::atoi(e) & 1) != 0;
        ro.continue_along_view = (std::atoi(e) & 2) != 0;
      }
      // KPO_RGBD_HIDDEN="run min_run gap offset radius rise towards" (how they were chosen).
      if (const char* e = std::getenv("KPO_RGBD_HIDDEN"))
        std::sscanf(e, "%lf %lf %lf %lf %lf %lf %lf", &ro.hidden_run, &ro.hidden_min_run,
                    &ro.hidden_gap, &ro.hidden_offset, &ro.hidden_radius, &ro.hidden_rise,
                    &ro.hidden_towards);
      const kpo::rgbd_result r = kpo::rgbd_to_frame(f.view(), nominal, grid, ro, ws);
      t_front.push_back(cpu_seconds() - t0);
      if (argc > 3 && i == 0) write_pictures(argv[3], f, r);
      // The true table in the camera file's frame: normal and offset.
      const Eigen::Isometry3d m = nominal.pose() * truth.pose().inverse();
      const Eigen::Vector3d tn = m.linear() * Eigen::Vector3d::UnitZ();
      normal_err.push_back(std::acos(std::clamp(tn.dot(r.plane.normal), -1.0, 1.0)) / deg);
      offset_err.push_back(std::abs(tn.dot(m.translation()) - r.plane.offset));
      rms.push_back(r.plane.rms);
      kpo::pipeline_options opt;
      opt.start = g->truth_kdata.points.front().table;
      t0 = cpu_seconds();
      const kpo::kdata kd = kpo::extract_kdata(r.top_down.view(), grid.cam, opt, pws);
      t_pipe.push_back(cpu_seconds() - t0);
      if (kpo::kdata_to_pdata(kd) == g->truth_pdata) {
        ++exact;
      } else {
        ++wrong;
        std::cout << what << ": wrong P-data\n"
                  << kpo::kdata_to_pdata(kd) << "truth:\n"
                  << g->truth_pdata;
      }
    } catch (const kpo::invalid_input& e) {
      ++rejected;
      std::cout << what << ": rejected: " << e.what() << std::endl;
    } catch (const std::exception& e) {
      ++crashed;
      std::cout << what << ": CRASH: " << e.what() << "\n";
    }
  }
  const int tried = exact + wrong + rejected + crashed;
  std::cout << "frames " << tried << " (" << not_generated
            << " configurations the generator could not fit): exact " << exact << " ("
            << (tried ? 100.0 * exact / tried : 0) << " %), wrong " << wrong << ", rejected "
            << rejected << ", crashed " << crashed << "\nplane: median RMS residual "
            << 1000 * median(rms) << " mm, median normal error " << median(normal_err)
            << "°, median offset error " << 1000 * median(offset_err) << " mm (max "
            << (normal_err.empty() ? 0 : *std::max_element(normal_err.begin(), normal_err.end()))
            << "°, "
            << 1000 * (offset_err.empty() ? 0
                                          : *std::max_element(offset_err.begin(), offset_err.end()))
            << " mm)\nmedian CPU time: front end " << 1000 * median(t_front) << " ms, pipeline "
            << 1000 * median(t_pipe) << " ms\n";
  if (argc > 1) return (crashed == 0 && tried > 0 && 100 * exact >= 99 * tried) ? 0 : 1;
  return (crashed == 0 && wrong == 0 && tried > 0) ? 0 : 1;
}
