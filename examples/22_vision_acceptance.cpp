// The acceptance count of the vision pipeline (issue 4, docs/vision.md): N rendered frames —
// frame i has i mod 9 crossings, a rope 6–20 px wide, σ = 1 mm height noise and missing-depth
// holes — go through frame → K-data → P-data and are compared with the generator's exact
// ground truth. Prints the success rate, every failure with its reason, and the pipeline's CPU
// time per frame; exits 0 when at least 99 % of the frames give exactly the truth and no frame
// crashed (an exception other than kpo::invalid_input).
//
//   example_22_vision_acceptance [N]     (default 40, 18 under ASan; docs/vision.md records
//                                        N = 1000)
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <ctime>
#include <iostream>
#include <kpo/kpo.hpp>
#include <kpo/sim/rope_generator.hpp>
#include <kpo/sim/rope_renderer.hpp>
#include <kpo/vision/pipeline.hpp>
#include <vector>

namespace {

double cpu_seconds() {
  timespec ts{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

// Stage 9's heights and the rope width, for the lift statistics (docs/vision.md, stage 9's
// `min_lift`).
struct lift_keeper : kpo::pipeline_visitor {
  std::vector<kpo::crossing_heights> heights;
  double width = 0;
  void on_skeleton(const kpo::image_u8&, double w) { width = w; }
  void on_heights(const std::vector<kpo::crossing_heights>& h) { heights = h; }
};

}  // namespace

int main(int argc, char** argv) {
#if defined(__SANITIZE_ADDRESS__)
  const int default_n = 18;  // the sanitizer build runs every example as a test, 10x slower
#else
  const int default_n = 40;
#endif
  const int n = argc > 1 ? std::atoi(argv[1]) : default_n;
  const kpo::camera cam(0.001, Eigen::Vector2d(-0.32, 0.24), 0.0001);
  kpo::render_config look;  // 640 × 480
  look.height_noise = 0.001;
  look.holes = 12;
  const kpo::rope_renderer renderer(cam, look);
  kpo::pipeline_workspace ws;
  kpo::rendered_frame f;
  kpo::render_workspace rws;
  int exact = 0, wrong = 0, rejected = 0, crashed = 0, not_generated = 0;
  std::vector<int> per_count(9, 0), per_count_ok(9, 0);
  std::vector<double> times;
  std::vector<double> lifts;  // every crossing's height difference (rope widths)
  for (int i = 0; i < n; ++i) {
    kpo::rope_generator_config cfg;
    cfg.crossings = i % 9;
    const double width_px = 6 + (i * 7919) % 15;
    cfg.rope_radius = width_px / 2 * cam.meters_per_pixel();
    const auto g = kpo::try_generate_rope(cam, 640, 480, cfg, 1000 + static_cast<unsigned>(i));
    if (!g) {
      ++not_generated;
      continue;
    }
    renderer.render(g->centreline, 77 + static_cast<unsigned>(i), f, rws);
    kpo::pipeline_options opt;
    opt.start = g->truth_kdata.points.front().table;
    ++per_count[static_cast<std::size_t>(cfg.crossings)];
    const std::string what = "frame " + std::to_string(i) + " (" + std::to_string(cfg.crossings) +
                             " crossings, " + std::to_string(static_cast<int>(width_px)) + " px)";
    try {
      const double t0 = cpu_seconds();
      lift_keeper lk;
      const kpo::kdata k = kpo::extract_kdata(f.image.view(), cam, opt, ws, lk);
      for (const auto& h : lk.heights)
        lifts.push_back(std::abs(h.median[0] - h.median[1]) * cam.height_scale() /
                        (lk.width * cam.meters_per_pixel()));
      times.push_back(cpu_seconds() - t0);
      if (kpo::kdata_to_pdata(k) == g->truth_pdata) {
        ++exact;
        ++per_count_ok[static_cast<std::size_t>(cfg.crossings)];
      } else {
        ++wrong;
        std::cout << what << ": wrong P-data\n"
                  << kpo::kdata_to_pdata(k) << "truth:\n"
                  << g->truth_pdata;
      }
    } catch (const kpo::invalid_input& e) {
      ++rejected;
      std::cout << what << ": rejected: " << e.what() << "\n";
    } catch (const std::exception& e) {
      ++crashed;
      std::cout << what << ": CRASH: " << e.what() << "\n";
    }
  }
  const int tried = exact + wrong + rejected + crashed;
  std::sort(times.begin(), times.end());
  const double median_ms = times.empty() ? 0 : 1000 * times[times.size() / 2];
  std::cout << "frames " << tried << " (" << not_generated
            << " configurations the generator could not fit): exact " << exact << " ("
            << (tried ? 100.0 * exact / tried : 0) << " %), wrong " << wrong << ", rejected "
            << rejected << ", crashed " << crashed << "; median pipeline CPU time " << median_ms
            << " ms\nby crossings:";
  for (int m = 0; m < 9; ++m)
    std::cout << ' ' << m << ':' << per_count_ok[static_cast<std::size_t>(m)] << '/'
              << per_count[static_cast<std::size_t>(m)];
  std::sort(lifts.begin(), lifts.end());
  if (!lifts.empty())
    std::cout << "\nheight difference at the crossings (rope widths): min " << lifts.front()
              << ", 1 % " << lifts[lifts.size() / 100] << ", median " << lifts[lifts.size() / 2];
  std::cout << '\n';
  return (crashed == 0 && tried > 0 && 100 * exact >= 99 * tried) ? 0 : 1;
}
