// Success rate of the closed loop in the MuJoCo world (docs/closed-loop.md): for each bundled
// demonstration, N randomised trials of the whole system — plan, drop a rope, execute with
// both simulated PA10s seeing the rope only through the top camera, replan on a mismatch —
// judged from the last observed frame (its over-closure must be the demonstrated knot).
// Randomised per trial (seeded, reproducible): the initial rope (a random smooth rope without
// crossings in the work area, or with --shape demo the demonstration's first state turned and
// placed at random), the camera's noise, and the rope's and table's friction (±20 %). Trials
// run on --threads threads (default 2, one per core). Prints per knot: success rate, median
// executed steps, median replanned moves, median simulated time, CPU time per trial and per
// tied knot, and the failures in categories. A program, not a Google Benchmark: one trial is
// a few simulated minutes, and the figure of merit is a rate.
//
//   bench_closed_loop [--trials N] [--knots overhand,figure-eight,...] [--threads T]
//                     [--seed S] [--shape random|demo] [--verbose]
#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <map>
#include <mutex>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "kpo/core/random.hpp"
#include "kpo/execution.hpp"
#include "kpo/planning/plan_from_frames.hpp"
#include "kpo/sim/knot_demonstrations.hpp"
#include "kpo/sim/mujoco/arm.hpp"
#include "kpo/sim/mujoco/camera.hpp"
#include "kpo/sim/mujoco/random_rope.hpp"
#include "kpo/sim/mujoco/rope_in_state.hpp"
#include "kpo/sim/mujoco/world.hpp"
#include "kpo/testing/closed_loop_setup.hpp"

namespace {

using namespace kpo;

double thread_cpu_seconds() {
  timespec t{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
  return static_cast<double>(t.tv_sec) + 1e-9 * static_cast<double>(t.tv_nsec);
}

struct trial_result {
  bool success = false;
  std::string category;  // empty on success
  std::size_t steps = 0, replans = 0;
  double sim_s = 0, cpu_s = 0;
  std::string detail;
};

// The failure category of a run that did not tie the knot.
std::string category_of(const run_record& r) {
  if (!r.outcome.attempted) return "refused (does not fit the workcell)";
  if (r.steps.empty()) return "no step executed";
  const executed_step& last = r.steps.back();
  switch (last.status) {
    case step_outcome::not_executable: return "not executable (reach, joint path)";
    case step_outcome::failed: {
      const std::string& f = last.failure;
      if (f.find("slipped") != std::string::npos || f.find("grasp") != std::string::npos)
        return "motion stopped: grasp";
      if (f.find("touches") != std::string::npos) return "motion stopped: collision";
      if (f.find("limit") != std::string::npos || f.find("speed") != std::string::npos)
        return "motion stopped: joint limit";
      return "motion stopped: other";
    }
    case step_outcome::vision_failed: return "vision failed";
    case step_outcome::mismatched: return "wrong state, replanning exhausted";
    case step_outcome::matched: return "wrong knot at the end";
  }
  return "other";
}

trial_result run_trial(const bundled_demonstration& b, const plan& pl, std::uint64_t seed,
                       bool random_shape) {
  trial_result out;
  const double cpu0 = thread_cpu_seconds();
  random_engine rng(seed);
  const workcell cell = upright_workcell();
  mujoco_world_config cfg = closed_loop_world_config(cell);
  cfg.rope.friction *= rng.uniform(0.8, 1.2);
  cfg.table_friction *= rng.uniform(0.8, 1.2);
  try {
    mujoco_world world(cfg);
    world.place_rope(random_shape ? random_rope_in_state(cfg, pdata{}, rng.bits())
                                  : place_rope_layout(cfg, b.demo.states.front().centreline, rng.bits()));
    world.advance(1.0);
    mujoco_camera_config cc;
    cc.seed = rng.bits();
    mujoco_top_camera cam(world, cc);
    const frame bg = cam.background(rng.bits());
    mujoco_arm main(world, arm_id::main), helper(world, arm_id::helper);
    const workcell_planner planner = closed_loop_planner(cell);
    executor_options opt;
    opt.vision.background = bg.view();
    opt.clock = [&] { return world.time(); };
    opt.rope_length = cfg.rope.length;
    opt.rope_radius = cfg.rope.radius();
    opt.area = cfg.area;
    opt.keep_images = false;
    const run_record r = execute_plan(pl, cam, cam.camera_model(), main, helper, planner, opt);
    out.success = r.outcome.success;
    out.steps = r.steps.size();
    for (const executed_step& s : r.steps) out.replans += s.replanned ? 1 : 0;
    out.sim_s = world.time();
    if (!out.success) {
      out.category = category_of(r);
      out.detail = r.outcome.message + (r.steps.empty() ? "" : " | " + r.steps.back().failure);
    }
  } catch (const std::exception& e) {
    out.category = "exception";
    out.detail = e.what();
  }
  out.cpu_s = thread_cpu_seconds() - cpu0;
  return out;
}

template <class T>
double median(std::vector<T> v) {
  if (v.empty()) return 0;
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n % 2 ? static_cast<double>(v[n / 2])
               : 0.5 * (static_cast<double>(v[n / 2 - 1]) + static_cast<double>(v[n / 2]));
}

[[noreturn]] void usage(const std::string& why) {
  std::fprintf(stderr,
               "bench_closed_loop: %s\nusage: bench_closed_loop [--trials N] [--knots a,b,...] "
               "[--threads T] [--seed S] [--shape random|demo] [--verbose]\n",
               why.c_str());
  std::exit(2);
}

}  // namespace

int main(int argc, char** argv) {
  int trials = 20, threads = 2;
  std::uint64_t seed = 1;
  bool random_shape = true, verbose = false;
  std::vector<std::string> knots;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    const auto value = [&]() -> std::string {
      if (i + 1 >= argc) usage(a + " needs a value");
      return argv[++i];
    };
    if (a == "--trials") trials = std::atoi(value().c_str());
    else if (a == "--threads") threads = std::atoi(value().c_str());
    else if (a == "--seed") seed = std::strtoull(value().c_str(), nullptr, 10);
    else if (a == "--shape") {
      const std::string s = value();
      if (s != "random" && s != "demo") usage("--shape must be random or demo");
      random_shape = s == "random";
    } else if (a == "--knots") {
      std::stringstream ss(value());
      for (std::string k; std::getline(ss, k, ',');) knots.push_back(k);
    } else if (a == "--verbose") verbose = true;
    else usage("unknown argument '" + a + "'");
  }
  if (trials < 1 || threads < 1) usage("--trials and --threads must be positive");
  std::vector<bundled_demonstration> all = bundled_demonstrations();
  if (!knots.empty()) {
    for (const std::string& k : knots)
      if (std::none_of(all.begin(), all.end(), [&](const auto& b) { return b.name == k; }))
        usage("no bundled demonstration '" + k + "'");
    std::erase_if(all, [&](const auto& b) { return std::find(knots.begin(), knots.end(), b.name) == knots.end(); });
  }
  std::printf("closed loop, %d trials per knot on %d threads, seed %llu, initial rope %s\n", trials,
              threads, static_cast<unsigned long long>(seed),
              random_shape ? "random (no crossings)" : "the demonstration's first state");
  for (const bundled_demonstration& b : all) {
    std::vector<kdata> ks;
    for (const demonstration_state& s : b.demo.states) ks.push_back(s.k);
    const planning_result planned = plan_from_kdata(ks);
    if (!planned.ok()) {
      std::printf("%s: the demonstration does not plan\n", b.name.c_str());
      continue;
    }
    std::vector<trial_result> res(static_cast<std::size_t>(trials));
    std::atomic<int> next{0};
    std::mutex print_mutex;
    std::vector<std::thread> pool;
    const auto wall0 = std::chrono::steady_clock::now();
    for (int t = 0; t < threads; ++t)
      pool.emplace_back([&] {
        for (int i = next++; i < trials; i = next++) {
          res[static_cast<std::size_t>(i)] =
              run_trial(b, planned.plan, seed * 1000003u + static_cast<std::uint64_t>(i), random_shape);
          if (verbose) {
            const std::lock_guard<std::mutex> lock(print_mutex);
            const trial_result& r = res[static_cast<std::size_t>(i)];
            std::printf("  %s trial %d: %s (%zu steps, %.0f s simulated, %.1f s CPU) %s\n", b.name.c_str(), i,
                        r.success ? "tied" : r.category.c_str(), r.steps, r.sim_s, r.cpu_s, r.detail.c_str());
            std::fflush(stdout);
          }
        }
      });
    for (std::thread& t : pool) t.join();
    const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
    int ok = 0;
    double cpu = 0;
    std::vector<std::size_t> steps, replans;
    std::vector<double> sim;
    std::map<std::string, int> causes;
    for (const trial_result& r : res) {
      ok += r.success ? 1 : 0;
      cpu += r.cpu_s;
      steps.push_back(r.steps);
      replans.push_back(r.replans);
      sim.push_back(r.sim_s);
      if (!r.success) ++causes[r.category];
    }
    std::printf("%s (%s): tied %d/%d (%.0f %%); median %.1f steps, %.1f replanned moves, %.0f s "
                "simulated; CPU %.1f s per trial, %s per tied knot; wall %.0f s\n",
                b.name.c_str(), b.knot.c_str(), ok, trials, 100.0 * ok / trials, median(steps),
                median(replans), median(sim), cpu / trials,
                ok ? (std::to_string(static_cast<int>(cpu / ok + 0.5)) + " s").c_str() : "-", wall);
    for (const auto& [cause, n] : causes) std::printf("    failed: %-40s %d\n", cause.c_str(), n);
    std::fflush(stdout);
  }
  return 0;
}
