// One plan step to both arms' full joint trajectories (docs/manipulation.md): robot-level
// parameters on the present K-data (heights from the present frame), the Bézier path and via
// points, the commands, both arms' joint paths (closed-form IK, branch and yaw chosen once),
// the cut into actions, the capsule clearance check and, for under-crossings whose arms come too
// close, the search over the helper's grasps and both arms' elbows. Inputs: random ropes
// generated in the default work area with 0–3 crossings and rendered, with random Cross
// parameters (over and under), set up outside the timed region; the steps the default workcell
// can execute, and separately the under-crossings it reports as arms_too_close.
//
// Each case runs with the fast joint-path search and with the reference one (argument 0 / 1,
// `joint_path_algorithm`), on the same inputs.
// Counters: median_us (median of one step over the inputs, wall time [µs]), p90_us, cpu_median_us
// and cpu_p90_us (the same in the thread's CPU time: on a shared machine the wall time also
// counts the other processes' time slices), samples (mean joint
// samples per step, both arms), solves (mean closed-form solves per step), under_pct (share of
// under-crossings, which plan both arms).
#include <benchmark/benchmark.h>

#include <algorithm>
#include <chrono>
#include <ctime>
#include <cstdint>
#include <variant>
#include <random>
#include <vector>

#include "kpo/manipulation.hpp"
#include "kpo/sim.hpp"

namespace {

struct input {
  kpo::plan pl;
  kpo::kdata present;
  kpo::rendered_frame frame;
};

const kpo::camera& cam() {
  static const kpo::camera c(0.001, Eigen::Vector2d(0.35, 0.35), 0.0001);
  return c;
}

enum class kind { executable, under_executable, under_too_close };

std::vector<input> make_inputs(kind k) {
  const kpo::workcell cell = kpo::default_workcell();
  std::vector<input> out;
  std::mt19937_64 rng(99);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  kpo::render_config rc;
  rc.width = 500;
  rc.height = 700;
  const kpo::rope_renderer ren(cam(), rc);
  const bool under_only = k != kind::executable;
  for (std::uint64_t seed = 1; out.size() < 40 && seed < 800; ++seed) {
    kpo::rope_generator_config g;
    g.crossings = static_cast<int>(seed % 4);
    const auto rope = kpo::try_generate_rope(cam(), 500, 700, g, seed);
    if (!rope) continue;
    const int n = kpo::passage_count(rope->truth_kdata);
    kpo::cross_parameters c;
    c.terminal = u(rng) < 0.5 ? kpo::rope_terminal::start : kpo::rope_terminal::end;
    c.segment = 1 + static_cast<int>(u(rng) * (n + 1)) % (n + 1);
    c.position = 0.1 + 0.8 * u(rng);
    c.direction = under_only || u(rng) < 0.5 ? kpo::level::lower : kpo::level::upper;
    c.argument = -179 + 358 * u(rng);
    c.length = 0.05 + 0.3 * u(rng);
    input in;
    in.present = rope->truth_kdata;
    in.frame = ren.render(rope->centreline, seed);
    in.pl.states.resize(2);
    in.pl.steps.push_back({{}, c});
    const kpo::frame_heights fh{in.frame.image.view(), cam(), 0.004, 0.004};
    try {
      const kpo::step_status st =
          kpo::plan_step_motion(in.pl, 1, in.present, fh, cell, cell.main.home, cell.helper.home).status;
      if (st != (k == kind::under_too_close ? kpo::step_status::arms_too_close : kpo::step_status::ok))
        continue;
    } catch (const kpo::invalid_command&) {
      continue;
    }
    out.push_back(std::move(in));
  }
  return out;
}

void step(benchmark::State& state, kind k) {
  const kpo::workcell cell = kpo::default_workcell();
  static std::vector<input> cache[3];
  std::vector<input>& inputs = cache[static_cast<int>(k)];
  if (inputs.empty()) inputs = make_inputs(k);
  if (inputs.empty()) {
    state.SkipWithError("no inputs");
    return;
  }
  kpo::step_options so;
  so.motion.path.algorithm =
      state.range(0) == 0 ? kpo::joint_path_algorithm::fast : kpo::joint_path_algorithm::reference;
  std::vector<double> us, cpu;
  const auto cpu_now = [] {
    timespec ts{};
    clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
    return static_cast<double>(ts.tv_sec) * 1e6 + static_cast<double>(ts.tv_nsec) * 1e-3;
  };
  double samples = 0, under = 0, solves = 0;
  std::size_t i = 0;
  for (auto _ : state) {
    const input& in = inputs[i++ % inputs.size()];
    const kpo::frame_heights fh{in.frame.image.view(), cam(), 0.004, 0.004};
    const double c0 = cpu_now();
    const auto t0 = std::chrono::steady_clock::now();
    const kpo::step_plan sp =
        kpo::plan_step_motion(in.pl, 1, in.present, fh, cell, cell.main.home, cell.helper.home, so);
    benchmark::DoNotOptimize(sp);
    us.push_back(std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - t0).count());
    cpu.push_back(cpu_now() - c0);
    for (const auto& a : sp.motion.actions)
      if (const auto* t = std::get_if<kpo::joint_trajectory>(&a.what)) samples += static_cast<double>(t->q.size());
    for (const auto& p : sp.motion.paths) solves += static_cast<double>(p.exact_solves);
    under += sp.parameters.cross_move.direction == kpo::level::lower;
  }
  std::sort(us.begin(), us.end());
  std::sort(cpu.begin(), cpu.end());
  state.counters["cpu_median_us"] = cpu[cpu.size() / 2];
  state.counters["cpu_p90_us"] = cpu[cpu.size() * 9 / 10];
  state.counters["median_us"] = us[us.size() / 2];
  state.counters["p90_us"] = us[us.size() * 9 / 10];
  state.counters["samples"] = samples / static_cast<double>(us.size());
  state.counters["solves"] = solves / static_cast<double>(us.size());
  state.counters["under_pct"] = 100 * under / static_cast<double>(us.size());
  state.counters["inputs"] = static_cast<double>(inputs.size());
}

void BM_step_to_trajectories(benchmark::State& s) { step(s, kind::executable); }
void BM_under_crossing_step(benchmark::State& s) { step(s, kind::under_executable); }
void BM_under_crossing_too_close(benchmark::State& s) { step(s, kind::under_too_close); }

}  // namespace

BENCHMARK(BM_step_to_trajectories)->Arg(0)->Arg(1)->Unit(benchmark::kMicrosecond)->Iterations(200);
BENCHMARK(BM_under_crossing_step)->Arg(0)->Arg(1)->Unit(benchmark::kMicrosecond)->Iterations(200);
BENCHMARK(BM_under_crossing_too_close)->Arg(0)->Unit(benchmark::kMicrosecond)->Iterations(80);
BENCHMARK_MAIN();
