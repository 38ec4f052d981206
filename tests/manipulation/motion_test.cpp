// Commands → hand poses → both arms' joint trajectories (docs/manipulation.md), on random
// rendered ropes and random Cross parameters: consecutive yaws differ by less than π/2, every
// trajectory sample within limits and speeds, continuous from the present joints, forward
// kinematics through every commanded pose within 1 mm; the command sequences over and under;
// clearance of the two arms; execution on backends; named errors.
#include <catch2/catch.hpp>
#include <algorithm>
#include <array>
#include <string>
#include <vector>
#include <cmath>
#include <limits>
#include <numbers>
#include <random>
#include <sstream>

#include "manipulation_fixtures.hpp"

namespace {
constexpr double pi = std::numbers::pi;

// Every property of one planned step.
void check_motion(const kpo::workcell& cell, const kpo::step_motion& m,
                  const Eigen::VectorXd& main_q, const Eigen::VectorXd& helper_q) {
  REQUIRE(m.ok());
  for (std::size_t a = 0; a < 2; ++a) {
    const kpo::arm_id arm = a == 0 ? kpo::arm_id::main : kpo::arm_id::helper;
    const kpo::hand_path& h = m.hands[a];
    for (std::size_t k = 1; k < h.yaw.size(); ++k) CHECK(std::abs(h.yaw[k] - h.yaw[k - 1]) < pi / 2);
    for (std::size_t k = 0; k < h.poses.size(); ++k) {
      // hand down, tool x along the yaw
      CHECK(h.poses[k].linear().col(2).z() < -1 + 1e-12);
      CHECK(std::abs(std::remainder(std::atan2(h.poses[k].linear()(1, 0), h.poses[k].linear()(0, 0)) -
                                        h.yaw[k], 2 * pi)) < 1e-12);
    }
    if (h.poses.empty()) continue;
    const kpo::joint_trajectory& t = m.paths[a].trajectory;
    const kpo::trajectory_check c = kpo::check_trajectory(cell.arm(arm).model, t, h.poses, true);
    CHECK(c.within_limits);
    CHECK(c.within_speeds);
    CHECK(c.max_position_error < 1e-3);
    CHECK(c.max_rotation_error < 1e-3);
    const kpo::joint_path_report rep = kpo::check_joint_path(cell.arm(arm).model, t, h.poses);
    CHECK(rep.branch_switches.empty());
    CHECK(rep.max_rotation_error < 1e-6);
  }
  // The actions: each arm's trajectories chain from its present joints, within limits/speeds.
  std::array<Eigen::VectorXd, 2> q{main_q, helper_q};
  std::array<int, 2> closes{0, 0}, opens{0, 0};
  for (const kpo::motion_action& a : m.actions) {
    const std::size_t i = a.arm == kpo::arm_id::main ? 0 : 1;
    if (const auto* t = std::get_if<kpo::joint_trajectory>(&a.what)) {
      REQUIRE(t->q.size() >= 2);
      CHECK((t->q.front() - q[i]).norm() < 1e-12);
      CHECK(t->time.front() == 0.0);
      const kpo::trajectory_check c = kpo::check_trajectory(cell.arm(a.arm).model, *t);
      CHECK(c.within_limits);
      CHECK(c.within_speeds);
      CHECK(c.max_joint_step <= 5 * pi / 180 + 1e-12);
      q[i] = t->q.back();
    } else {
      (std::get<kpo::gripper_action>(a.what) == kpo::gripper_action::close ? closes : opens)[i]++;
    }
  }
  CHECK(closes == opens);
  CHECK(m.clearance.ok(m.min_clearance));
}

// The smallest capsule gap along a motion, by brute force over every sample of every action and
// every pair of capsules (no pruning): the check the planner's clearance must agree with.
double brute_force_gap(const kpo::workcell& cell, const kpo::step_motion& m) {
  Eigen::VectorXd qm = cell.main.home, qh = cell.helper.home;
  double g = std::numeric_limits<double>::infinity();
  const auto measure = [&] {
    const auto a = kpo::arm_capsules(cell.main.model, qm), b = kpo::arm_capsules(cell.helper.model, qh);
    for (const auto& x : a)
      for (const auto& y : b)
        g = std::min(g, kpo::segment_distance(x.a, x.b, y.a, y.b) - x.radius - y.radius);
  };
  measure();
  for (const kpo::motion_action& a : m.actions)
    if (const auto* t = std::get_if<kpo::joint_trajectory>(&a.what))
      for (const Eigen::VectorXd& q : t->q) {
        (a.arm == kpo::arm_id::main ? qm : qh) = q;
        measure();
      }
  return g;
}

// An under-crossing on a random rendered rope.
kpo::step_plan under_step(const kpo::test::rendered_state& st, const kpo::cross_parameters& c,
                          const kpo::step_options& so = {}) {
  const kpo::workcell cell = kpo::default_workcell();
  const kpo::frame_heights fh{st.frame.image.view(), st.cam, 0.004, 0.004};
  kpo::plan pl;
  pl.states.resize(2);
  pl.steps.push_back({{}, c});
  return kpo::plan_step_motion(pl, 1, st.rope.truth_kdata, fh, cell, cell.main.home,
                               cell.helper.home, so);
}
}  // namespace

TEST_CASE("plan_motion: properties on random rendered ropes and Cross parameters",
          "[manipulation]") {
  const kpo::workcell cell = kpo::default_workcell();
  std::mt19937_64 rng(7);
  int planned = 0, unreachable = 0, under = 0, too_close = 0;
  for (std::uint64_t seed = 21; seed <= 25; ++seed) {
    const kpo::test::rendered_state st = kpo::test::random_state(seed, static_cast<int>(seed % 3));
    const kpo::kdata& k = st.rope.truth_kdata;
    const kpo::frame_heights fh{st.frame.image.view(), st.cam, 0.004, 0.004};
    for (int trial = 0; trial < 6; ++trial) {
      const kpo::cross_parameters c = kpo::test::random_cross(rng, kpo::passage_count(k));
      kpo::plan pl;
      pl.states.resize(2);
      pl.steps.push_back({{}, c});
      kpo::step_plan sp;
      try {
        sp = kpo::plan_step_motion(pl, 1, k, fh, cell, cell.main.home, cell.helper.home);
      } catch (const kpo::invalid_command&) {
        continue;  // a degenerate path: checked in parameters_test
      }
      if (!sp.reach.ok()) {
        ++unreachable;
        continue;
      }
      CAPTURE(seed, trial, kpo::to_string(c));
      INFO(sp.failure());
      if (sp.status == kpo::step_status::arms_too_close) {
        ++too_close;
        CHECK(c.direction == kpo::level::lower);  // only two arms can touch
        CHECK_THAT(sp.failure(), Catch::Contains("the arms come within") &&
                                     Catch::Contains("less than the 0.020 m margin"));
        continue;
      }
      REQUIRE(sp.ok());
      check_motion(cell, sp.motion, cell.main.home, cell.helper.home);
      CHECK(brute_force_gap(cell, sp.motion) >= 0.02);
      ++planned;
      under += c.direction == kpo::level::lower;
    }
  }
  INFO("planned " << planned << ", unreachable " << unreachable << ", arms too close " << too_close);
  // Over-crossings always plan clear of the helper; under-crossings clear of it where the
  // crossed segment lets the helper stand off the main arm's path, the others are reported.
  CHECK(planned >= 15);
  CHECK(planned + too_close >= 25);
}

TEST_CASE("under-crossings: the arms keep the margin along both trajectories, or the step says why",
          "[manipulation][clearance]") {
  const kpo::workcell cell = kpo::default_workcell();
  std::mt19937_64 rng(7);
  int clear = 0, blocked = 0;
  for (const std::uint64_t seed : {24u, 27u}) {
    const kpo::test::rendered_state st = kpo::test::random_state(seed, static_cast<int>(seed % 3));
    for (int trial = 0; trial < 3; ++trial) {
      kpo::cross_parameters c = kpo::test::random_cross(rng, kpo::passage_count(st.rope.truth_kdata));
      c.direction = kpo::level::lower;
      CAPTURE(seed, trial, kpo::to_string(c));
      kpo::step_plan sp;
      try {
        sp = under_step(st, c);
      } catch (const kpo::invalid_command&) {
        continue;
      }
      INFO(sp.failure());
      if (sp.status == kpo::step_status::unreachable) {
        // no park point clear of the terminal's way within the helper's reach: the rule's named
        CHECK_THAT(sp.failure(), Catch::StartsWith("helper arm cannot reach command 3 (move_rope)"));
        ++blocked;
        continue;
      }
      if (sp.status == kpo::step_status::arms_too_close) {
        ++blocked;
        CHECK(!sp.motion.ok());
        kpo::robot_backend_archetype a{cell.main.home}, b{cell.helper.home};
        const kpo::execution_result e = kpo::execute_motion(sp.motion, a, b);
        CHECK(!e.ok);
        CHECK_THAT(e.message, Catch::StartsWith("not executed: the arms come within"));
        continue;
      }
      REQUIRE(sp.ok());
      check_motion(cell, sp.motion, cell.main.home, cell.helper.home);
      const double g = brute_force_gap(cell, sp.motion);
      CHECK(g >= 0.02);
      CHECK(std::min(sp.motion.clearance.min_link, sp.motion.clearance.min_hand) == Approx(g));
      ++clear;
    }
  }
  INFO("clear " << clear << ", blocked " << blocked);
  CHECK(clear >= 3);
}

TEST_CASE("regression: an under-crossing whose forearms overlapped by 11 cm no longer overlaps",
          "[manipulation][clearance]") {
  const kpo::workcell cell = kpo::default_workcell();
  const kpo::test::rendered_state st = kpo::test::random_state(24, 0);
  kpo::cross_parameters c;
  c.terminal = kpo::rope_terminal::start;
  c.segment = 1;
  c.position = 0.89;
  c.direction = kpo::level::lower;
  c.argument = 52.8;
  c.length = 0.223;
  // Under the old arch choreography (the helper holding the segment up 0.10 m from C while the
  // main arm passed under it) the forearms overlapped by 11 cm. Lifted and carried aside, the
  // strand keeps the helper's forearm off the main arm's; here still 7 mm short of the margin
  // (the main arm's way to G passes the parked helper), so the step is reported, never run.
  const kpo::step_plan sp = under_step(st, c);
  REQUIRE(sp.motion.planned());
  CHECK(sp.status == kpo::step_status::arms_too_close);
  const double g = std::min(sp.motion.clearance.min_link, sp.motion.clearance.min_hand);
  CHECK(g > 0);
  CHECK(g == Approx(brute_force_gap(cell, sp.motion)));
  kpo::robot_backend_archetype a{cell.main.home}, b{cell.helper.home};
  CHECK(!kpo::execute_motion(sp.motion, a, b).ok);
}

TEST_CASE("cross_commands: the sequences over and under", "[manipulation]") {
  const kpo::test::rendered_state st = kpo::test::random_state(8, 1);
  const kpo::kdata& k = st.rope.truth_kdata;
  const kpo::centreline_heights ch{st.rope.centreline.points};
  kpo::cross_parameters c = kpo::test::end_cross(0.5, 0.2, 90);
  const kpo::robot_parameters r = kpo::robot_parameters_of(c, k, ch);
  const auto over = kpo::cross_commands(r, k, ch);
  // grasp, lift, via…, C, D, release — all main
  REQUIRE(over.size() == r.via.size() + 5);
  for (const auto& x : over) CHECK(kpo::arm_of(x) == kpo::arm_id::main);
  CHECK(std::get<kpo::grasp_rope>(over[0]).at == r.grasp);
  CHECK(std::get<kpo::lift_rope>(over[1]).dz == Approx(0.10));
  const double lift_z = r.grasp.position.z() + 0.10;
  for (std::size_t i = 0; i < r.via.size(); ++i) {
    const auto& m = std::get<kpo::move_rope>(over[2 + i]);
    CHECK(m.to.position.z() == Approx(lift_z));
    CHECK(m.to.theta == r.via[i].theta);
  }
  CHECK(std::get<kpo::move_rope>(over[over.size() - 3]).to.position.head<2>() ==
        r.cross.position.head<2>());
  CHECK(std::get<kpo::move_rope>(over[over.size() - 2]).to == r.destination);
  CHECK(std::holds_alternative<kpo::release_rope>(over.back()));
  std::ostringstream os;
  os << over[0];
  CHECK(os.str().rfind("main grasp_rope x=", 0) == 0);
  CHECK(kpo::to_string(over[1]) == "main lift_rope dz=0.1000");

  c.direction = kpo::level::lower;
  const kpo::robot_parameters ru = kpo::robot_parameters_of(c, k, ch);
  const auto u = kpo::cross_commands(ru, k, ch);
  // helper grasp, lift, carry aside; main grasp, lift, via…, C, D, release; helper back over H,
  // down, release
  REQUIRE(u.size() == ru.via.size() + 11);
  const auto& hg = std::get<kpo::grasp_rope>(u[0]);
  CHECK(hg.arm == kpo::arm_id::helper);
  // the helper grasps the crossed segment at C
  const kpo::ksegment& s1 = kpo::segment(k, 1);
  const auto proj = kpo::project_onto_segment(s1, hg.at.position.head<2>());
  CHECK(proj.distance < 1e-9);
  CHECK((hg.at.position.head<2>() - ru.cross.position.head<2>()).norm() < 1e-9);
  CHECK(std::get<kpo::lift_rope>(u[1]).dz == Approx(0.10));
  // carried 0.20 m aside at the lift height, the hand's yaw kept
  const auto& park = std::get<kpo::move_rope>(u[2]);
  CHECK(park.arm == kpo::arm_id::helper);
  CHECK((park.to.position.head<2>() - hg.at.position.head<2>()).norm() == Approx(0.20));
  CHECK(park.to.position.z() == Approx(hg.at.position.z() + 0.10));
  CHECK(park.to.theta == hg.at.theta);
  // on the side of the strand where D lies, unless no direction there keeps the strand off the
  // hand's trace: the rule's strand keeps clear of the trace where any direction does
  const kpo::strand_park sp = kpo::strand_park_point(ru, k, hg.at);
  CHECK(sp.point == park.to.position.head<2>());
  bool any_clear = false;
  for (const double a : kpo::strand_park_angles())
    any_clear = any_clear || kpo::strand_park_at(ru, k, hg.at, a).clear(kpo::command_options{});
  CHECK(sp.clear(kpo::command_options{}) == any_clear);
  CHECK(std::get<kpo::grasp_rope>(u[3]).arm == kpo::arm_id::main);
  const double low = std::max(ru.grasp.position.z(), ru.cross.position.z()) + 0.015;
  CHECK(std::get<kpo::move_rope>(u[5]).to.position.z() == Approx(low));
  CHECK(kpo::to_string(u[u.size() - 4]) == "main release_rope");
  // the helper lays the strand back over C, 1.5 cm above its height, on the terminal
  const auto& back = std::get<kpo::move_rope>(u[u.size() - 3]);
  const auto& down = std::get<kpo::move_rope>(u[u.size() - 2]);
  CHECK(back.arm == kpo::arm_id::helper);
  CHECK(back.to.position.head<2>() == hg.at.position.head<2>());
  CHECK(back.to.position.z() == Approx(hg.at.position.z() + 0.10));
  CHECK(down.to.position.head<2>() == hg.at.position.head<2>());
  CHECK(down.to.position.z() == Approx(hg.at.position.z() + 0.015));
  CHECK(kpo::to_string(u.back()) == "helper release_rope");
}

TEST_CASE("hand poses: yaw is θ mod π, unwrapped", "[manipulation]") {
  using kpo::arm_id;
  // θ turning through a full circle in 40° steps: the yaw keeps turning (no jump back by π).
  std::vector<kpo::robot_command> cmds{kpo::grasp_rope{arm_id::main, {{0.6, 0, 0.004}, 3.0}}};
  for (int i = 1; i <= 9; ++i)
    cmds.push_back(kpo::move_rope{arm_id::main, {{0.6, 0, 0.1}, std::remainder(3.0 + 0.7 * i, 2 * pi)}});
  const kpo::hand_path h = kpo::hand_poses(cmds, arm_id::main);
  REQUIRE(h.yaw.size() == 11);
  CHECK(std::abs(h.yaw[0] - std::remainder(3.0, pi)) < 1e-12);
  for (std::size_t k = 2; k < h.yaw.size(); ++k) CHECK(h.yaw[k] - h.yaw[k - 1] == Approx(0.7));
  // a command list whose arm starts without grasping is a named error
  CHECK_THROWS_WITH(kpo::hand_poses({kpo::lift_rope{arm_id::helper, 0.1}}, arm_id::helper),
                    Catch::Contains("command 1 (helper lift_rope dz=0.1000)") &&
                        Catch::Contains("first command must be grasp_rope"));
  CHECK_THROWS_WITH(
      kpo::hand_poses({kpo::grasp_rope{arm_id::main, {{0.6, NAN, 0}, 0}}}, arm_id::main),
      Catch::Contains("command 1 (grasp_rope): a coordinate is not finite"));
  CHECK_THROWS_WITH(kpo::hand_poses({kpo::grasp_rope{arm_id::main, {{0.6, 0, 0}, 0}},
                                     kpo::lift_rope{arm_id::main, -0.1}},
                                    arm_id::main),
                    Catch::Contains("command 2 (lift_rope): dz = -0.1"));
}

TEST_CASE("unreachable points are named, by the reach check and by the planner",
          "[manipulation]") {
  const kpo::workcell cell = kpo::default_workcell();
  using kpo::arm_id;
  std::vector<kpo::robot_command> cmds{kpo::grasp_rope{arm_id::main, {{0.6, 0.0, 0.004}, 0}},
                                       kpo::lift_rope{arm_id::main, 0.1},
                                       kpo::move_rope{arm_id::main, {{1.5, 0.2, 0.104}, 0}},
                                       kpo::release_rope{arm_id::main}};
  const kpo::reach_report rr = kpo::check_reach(cell, arm_id::main, kpo::command_points(cmds, arm_id::main));
  REQUIRE(!rr.ok());
  CHECK(*rr.failed == 3);
  CHECK(rr.message == "main arm cannot reach command 3 (move_rope) at (1.500, 0.200, 0.104) m: unreachable");
  const kpo::step_motion m = kpo::plan_motion(cell, cmds, cell.main.home, cell.helper.home);
  CHECK(!m.ok());
  // regression: the planner named the pose after the one it could not reach
  CHECK_THAT(m.failure, Catch::Contains("main arm: command 3 (main move_rope x=1.5000") &&
                            Catch::Contains("at (1.500, 0.200, 0.104) m"));
}

namespace {
// The sample-by-sample clearance with no pruning at all: every pair at every sample, in order,
// the place of the first smallest gap (the later kind's first when both minima are equal).
kpo::clearance_report brute_force_clearance(const kpo::workcell& cell,
                                            const std::vector<kpo::motion_action>& actions,
                                            Eigen::VectorXd qm, Eigen::VectorXd qh) {
  kpo::clearance_report r;
  struct place {
    std::size_t action = 0, sample = 0, i = 0, j = 0;
  };
  place first_link, first_hand;
  const auto measure = [&](std::size_t ai, std::size_t k) {
    const auto a = kpo::arm_capsules(cell.main.model, qm), b = kpo::arm_capsules(cell.helper.model, qh);
    for (std::size_t i = 0; i < 8; ++i)
      for (std::size_t j = 0; j < 8; ++j) {
        const double g = kpo::segment_distance(a[i].a, a[i].b, b[j].a, b[j].b) - a[i].radius - b[j].radius;
        const bool hand = i == 7 && j == 7;
        double& slot = hand ? r.min_hand : r.min_link;
        if (g < slot) {
          slot = g;
          (hand ? first_hand : first_link) = {ai, k, i, j};
        }
      }
  };
  measure(0, 0);
  std::size_t order_link = 0, order_hand = 0, order = 0;
  double seen_link = r.min_link, seen_hand = r.min_hand;
  for (std::size_t ai = 0; ai < actions.size(); ++ai)
    if (const auto* t = std::get_if<kpo::joint_trajectory>(&actions[ai].what))
      for (std::size_t k = 0; k < t->q.size(); ++k) {
        (actions[ai].arm == kpo::arm_id::main ? qm : qh) = t->q[k];
        measure(ai, k);
        ++order;
        if (r.min_link < seen_link) order_link = order;
        if (r.min_hand < seen_hand) order_hand = order;
        seen_link = r.min_link;
        seen_hand = r.min_hand;
      }
  const bool hand = r.min_hand < r.min_link || (r.min_hand == r.min_link && order_hand > order_link);
  const place& p = hand ? first_hand : first_link;
  r.action = p.action;
  r.sample = p.sample;
  const auto name = [](std::size_t x) { return x == 7 ? std::string("hand") : "link " + std::to_string(x + 1); };
  r.where = "main " + name(p.i) + " - helper " + name(p.j);
  return r;
}

// Random joints of a PA10 within its limits, within `spread` of `q0` in every joint.
Eigen::VectorXd random_joints(std::mt19937_64& rng, const kpo::pa10& arm, const Eigen::VectorXd& q0,
                              double spread) {
  std::uniform_real_distribution<double> u(-spread, spread);
  Eigen::VectorXd q = q0;
  for (Eigen::Index j = 0; j < q.size(); ++j)
    q(j) = std::clamp(q0(j) + u(rng), arm.lower_limits()(j), arm.upper_limits()(j));
  return q;
}
}  // namespace

TEST_CASE("clearance: the pruned check equals the brute-force one on random two-arm trajectories",
          "[manipulation][clearance]") {
  // Random joint-space moves of both arms, one at a time, from configurations near the home
  // joints (far apart) to ones reaching into the middle (overlapping): the smallest link and
  // hand gaps, where they occur, and the verdict at any margin are those of measuring every
  // pair at every sample; `comes_below` (the search's cheap test) agrees at any threshold.
  const kpo::workcell cell = kpo::default_workcell();
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  int overlapping = 0, clear = 0;
  for (int trial = 0; trial < 60; ++trial) {
    const double spread = 0.2 + 1.4 * u(rng);
    std::array<Eigen::VectorXd, 2> q{cell.main.home, cell.helper.home};
    const Eigen::VectorXd qm0 = q[0], qh0 = q[1];
    std::vector<kpo::motion_action> actions;
    const int moves = 1 + static_cast<int>(u(rng) * 5);
    for (int m = 0; m < moves; ++m) {
      const std::size_t a = u(rng) < 0.5 ? 0 : 1;
      const kpo::pa10& arm = a == 0 ? cell.main.model : cell.helper.model;
      Eigen::VectorXd to = random_joints(rng, arm, a == 0 ? cell.main.home : cell.helper.home, spread);
      if (u(rng) < 0.6) {  // the hand down somewhere in the middle, where the other may be
        const Eigen::Vector3d p(0.45 + 0.3 * u(rng), -0.2 + 0.4 * u(rng), 0.3 * u(rng));
        kpo::srs_ik_options io;
        io.symmetric_yaw = true;
        const kpo::srs_ik_result r = arm.solve(kpo::hand_down_pose(p, 3 * u(rng)), q[a], io);
        if (r.ok()) to = r.q;
      }
      kpo::joint_trajectory t;
      const int n = 2 + static_cast<int>(u(rng) * 120);
      for (int k = 0; k <= n; ++k) t.q.push_back(q[a] + (to - q[a]) * (static_cast<double>(k) / n));
      t.time.assign(t.q.size(), 0.0);
      if (u(rng) < 0.3) actions.push_back({a == 0 ? kpo::arm_id::main : kpo::arm_id::helper, 0, kpo::gripper_action::close});
      actions.push_back({a == 0 ? kpo::arm_id::main : kpo::arm_id::helper, 0, std::move(t)});
      q[a] = to;
    }
    CAPTURE(trial, spread, moves);
    const kpo::clearance_report want = brute_force_clearance(cell, actions, qm0, qh0);
    const kpo::clearance_report got = kpo::check_clearance(cell, actions, qm0, qh0);
    CHECK(got.min_link == want.min_link);
    CHECK(got.min_hand == want.min_hand);
    CHECK(got.action == want.action);
    CHECK(got.sample == want.sample);
    CHECK(got.where == want.where);
    const double g = std::min(want.min_link, want.min_hand);
    (g < 0 ? overlapping : clear)++;
    for (const double margin : {-0.1, 0.0, 0.02, 0.05, g - 1e-6, g, g + 1e-6})
      CHECK(got.ok(margin) == want.ok(margin));
    // with a stop: the first sample below the bound ends the check, with a gap below it
    const kpo::clearance_report stopped = kpo::check_clearance(cell, actions, qm0, qh0, {}, g + 0.01);
    CHECK(std::min(stopped.min_link, stopped.min_hand) < g + 0.01);
    CHECK(std::min(stopped.min_link, stopped.min_hand) >= g);
    // the search's test: some gap below t, exactly when the smallest is
    std::vector<kpo::detail::pose_cache> caches;
    caches.reserve(actions.size());
    std::vector<kpo::detail::clearance_run> runs;
    for (std::size_t ai = 0; ai < actions.size(); ++ai)
      if (const auto* t = std::get_if<kpo::joint_trajectory>(&actions[ai].what)) {
        const bool main = actions[ai].arm == kpo::arm_id::main;
        caches.emplace_back(main ? cell.main.model : cell.helper.model, t->q, kpo::capsule_model{});
        runs.push_back({main, ai, &caches.back(), 0, t->q.size() - 1});
      }
    kpo::detail::posed_arm pm, ph;
    kpo::detail::pose_arm(cell.main.model, qm0, {}, pm);
    kpo::detail::pose_arm(cell.helper.model, qh0, {}, ph);
    const auto rm = kpo::detail::joint_reach(cell.main.model), rh = kpo::detail::joint_reach(cell.helper.model);
    for (const double t : {g - 0.05, g - 1e-9, g, g + 1e-9, g + 0.003, g + 0.05, g + 0.3})
      for (const std::size_t hint : {std::size_t{0}, runs.size() / 2, runs.size()})
        CHECK(kpo::detail::comes_below(rm, rh, pm, ph, runs, t, hint, 7) == (g < t));
  }
  INFO("overlapping " << overlapping << ", clear " << clear);
  CHECK(overlapping >= 10);
  CHECK(clear >= 10);
}

TEST_CASE("clearance: the capsule distance and a collision of the two hands", "[manipulation]") {
  CHECK(kpo::segment_distance({0, 0, 0}, {1, 0, 0}, {0.5, 1, 0}, {0.5, 2, 0}) == Approx(1.0));
  CHECK(kpo::segment_distance({0, 0, 0}, {1, 0, 0}, {0.5, -1, 1}, {0.5, 1, 1}) == Approx(1.0));
  CHECK(kpo::segment_distance({0, 0, 0}, {0, 0, 0}, {2, 0, 0}, {3, 0, 0}) == Approx(2.0));
  CHECK(kpo::segment_distance({0, 0, 0}, {1, 0, 0}, {2, 0, 0}, {3, 0, 0}) == Approx(1.0));
  CHECK(kpo::segment_distance({0, 0, 0}, {1, 0, 0}, {0, 0.5, 0}, {1, 0.5, 0}) == Approx(0.5));
  // Both hands sent to the same point: the planner reports the hands touching.
  const kpo::workcell cell = kpo::default_workcell();
  using kpo::arm_id;
  std::vector<kpo::robot_command> cmds{kpo::grasp_rope{arm_id::helper, {{0.6, 0.0, 0.004}, 0}},
                                       kpo::grasp_rope{arm_id::main, {{0.6, 0.01, 0.004}, 0}},
                                       kpo::release_rope{arm_id::helper}};
  const kpo::step_motion m = kpo::plan_motion(cell, cmds, cell.main.home, cell.helper.home);
  REQUIRE(m.planned());
  CHECK(!m.ok());
  CHECK(!m.clearance.ok());
  CHECK(m.clearance.min_hand < 0);
  CHECK_THAT(m.failure, Catch::StartsWith("the arms come within -0.1"));
}

TEST_CASE("execute_motion on two archetype backends", "[manipulation]") {
  const kpo::workcell cell = kpo::default_workcell();
  const kpo::test::rendered_state st = kpo::test::random_state(8, 1);
  const kpo::centreline_heights ch{st.rope.centreline.points};
  const kpo::cross_parameters c = kpo::test::end_cross(0.5, 0.2, -70, kpo::level::lower);
  kpo::plan pl;
  pl.states.resize(2);
  pl.steps.push_back({{}, c});
  kpo::step_options so;
  so.motion.min_clearance = -1;  // the gripper's answer is what this test is about
  const kpo::step_motion m =
      kpo::plan_step_motion(pl, 1, st.rope.truth_kdata, ch, cell, cell.main.home, cell.helper.home, so)
          .motion;
  REQUIRE(m.ok());
  // The archetype grips nothing: execution stops at the first grasp and names it.
  kpo::robot_backend_archetype a{cell.main.home}, b{cell.helper.home};
  const kpo::execution_result e = kpo::execute_motion(m, a, b);
  CHECK(!e.ok);
  CHECK_THAT(e.message, Catch::StartsWith("helper arm, command 1 (helper grasp_rope") &&
                            Catch::Contains("nothing grasped"));
}
