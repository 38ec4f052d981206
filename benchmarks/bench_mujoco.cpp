// Speed of the MuJoCo world (docs/simulation.md): simulated seconds per CPU second for the rope
// alone versus its link count, for the default world with the rope dragged by the main arm
// while the helper moves, and the cost of one camera frame. Built only with kpo::mujoco.
#include <benchmark/benchmark.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>

#include "kpo/robot/joint_path.hpp"
#include "kpo/sim/mujoco/camera.hpp"
#include "kpo/sim/mujoco/random_rope.hpp"
#include "kpo/sim/mujoco/world.hpp"

namespace {

using namespace kpo;

Eigen::Isometry3d hand_down(const Eigen::Vector3d& p, double yaw) {
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  const Eigen::Vector3d x(std::cos(yaw), std::sin(yaw), 0), z(0, 0, -1);
  t.linear().col(0) = x;
  t.linear().col(1) = z.cross(x);
  t.linear().col(2) = z;
  t.translation() = p;
  return t;
}

// A trajectory through hand positions `pts` (hand down, yaw 0), `dt` seconds apart, starting
// at the arm's joints.
joint_trajectory through(const mujoco_world& w, arm_id a, const std::vector<Eigen::Vector3d>& pts,
                         double dt) {
  joint_trajectory t;
  pa10::joint_vector q = w.joints(a);
  t.time.push_back(0);
  t.q.push_back(q);
  for (const auto& p : pts) {
    const srs_ik_result r = w.kinematics(a).solve(hand_down(p, 0.0), q);
    if (!r.ok()) throw std::runtime_error("bench_mujoco: IK failed");
    q = r.q;
    t.time.push_back(t.time.back() + dt);
    t.q.push_back(q);
  }
  return t;
}

// Joint move to q over `T` seconds in 20 steps.
joint_trajectory to_joints(const mujoco_world& w, arm_id a, const pa10::joint_vector& q, double T) {
  joint_trajectory t;
  const pa10::joint_vector q0 = w.joints(a);
  const auto vmax = w.kinematics(a).max_speeds();
  for (int j = 0; j < 7; ++j) T = std::max(T, 1.6 * std::abs(q(j) - q0(j)) / vmax(j));
  for (int i = 0; i <= 20; ++i) {
    const double u = i / 20.0, s = u * u * (3 - 2 * u);
    t.time.push_back(T * u);
    t.q.push_back(q0 + s * (q - q0));
  }
  return t;
}

void rope_alone(benchmark::State& state) {
  mujoco_world_config c;
  c.with_arms = false;
  c.rope.links = static_cast<int>(state.range(0));
  mujoco_world w(c);
  w.place_rope(random_rope({}, 1));
  const double chunk = 0.5;
  for (auto _ : state) w.advance(chunk);
  state.counters["sim_s_per_cpu_s"] = benchmark::Counter(
      chunk * static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
  state.counters["min_gap_radii"] = w.run_integrity().min_gap_radii;
}
BENCHMARK(rope_alone)->Arg(25)->Arg(32)->Arg(50)->Arg(64)->Arg(100)->Unit(benchmark::kMillisecond);

// The default world: the main arm holds the rope's start end and sweeps it in a 6 cm circle
// 2 cm above the table (dragging the rest), then the helper swings over the far side.
void rope_and_arms(benchmark::State& state) {
  mujoco_world_config c;
  c.rope.links = static_cast<int>(state.range(0));
  mujoco_world w(c);
  std::vector<Eigen::Vector3d> straight;
  for (int i = 0; i <= 80; ++i)
    straight.emplace_back(0.40 + 0.8 * i / 80.0 * 0.5, -0.2 + 0.8 * i / 80.0 * std::sqrt(0.75),
                          0.004);
  w.place_rope(straight);
  const Eigen::Vector3d g = w.centreline()[1];
  const arm_id m = arm_id::main, h = arm_id::helper;
  const srs_ik_result up = w.kinematics(m).solve(hand_down(g + Eigen::Vector3d(0, 0, 0.2), 0.0));
  if (!w.execute(m, to_joints(w, m, up.q, 2.0)).ok() ||
      !w.execute(m, through(w, m, {g + Eigen::Vector3d(0, 0, 0.1), g}, 1.0)).ok())
    state.SkipWithError("cannot reach the rope");
  if (!w.gripper(m, gripper_action::close).holding) state.SkipWithError("no grasp");
  std::vector<Eigen::Vector3d> circle;
  for (int i = 0; i <= 50; ++i) {
    const double t = 2 * std::numbers::pi * i / 50;
    circle.push_back(
        g + Eigen::Vector3d(0.06 * std::sin(t), 0.06 * (1 - std::cos(t)), 0.02 * std::sin(t / 2)));
  }
  const srs_ik_result hq = w.kinematics(h).solve(hand_down({0.75, 0.25, 0.3}, 0.0));
  const srs_ik_result hq2 = w.kinematics(h).solve(hand_down({0.75, -0.25, 0.3}, 0.0));
  double sim = 0;
  bool flip = false;
  for (auto _ : state) {
    const joint_trajectory t = through(w, m, circle, 0.04);
    const motion_result rm = w.execute(m, t);
    if (!rm.ok()) state.SkipWithError(rm.message.c_str());
    const joint_trajectory th = to_joints(w, h, flip ? hq2.q : hq.q, 1.0);
    const motion_result rh = w.execute(h, th);
    if (!rh.ok()) state.SkipWithError(rh.message.c_str());
    flip = !flip;
    sim += t.time.back() + th.time.back();
  }
  state.counters["sim_s_per_cpu_s"] = benchmark::Counter(sim, benchmark::Counter::kIsRate);
  state.counters["min_gap_radii"] = w.run_integrity().min_gap_radii;
}
BENCHMARK(rope_and_arms)->Arg(32)->Arg(64)->Unit(benchmark::kMillisecond);

void camera_frame(benchmark::State& state) {
  mujoco_world_config c;
  c.with_arms = false;
  mujoco_world w(c);
  w.place_rope(random_rope({}, 2));
  mujoco_top_camera cam(w);
  for (auto _ : state) benchmark::DoNotOptimize(cam.render_now());
}
BENCHMARK(camera_frame)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
