// Robot-level parameters on random rendered ropes in the work area with random Cross
// parameters (Miyazaki 2005 §4.4; docs/manipulation.md): G on the terminal segment at the
// rule's arc length with θ_G towards the tip, C at `position`, D at the rule's distance along
// θ_C, heights from the frame near the exact ones; the rules' two readings; named errors.
#include <catch2/catch.hpp>
#include <cmath>
#include <numbers>
#include <random>

#include "manipulation_fixtures.hpp"

namespace {
constexpr double pi = std::numbers::pi;
double angle_diff(double a, double b) { return std::abs(std::remainder(a - b, 2 * pi)); }

// Arc length from the terminal's tip to the point of the terminal segment nearest to x.
double arc_from_tip(const kpo::kdata& k, kpo::rope_terminal t, const Eigen::Vector2d& x) {
  const int n = kpo::passage_count(k);
  const kpo::ksegment& s = kpo::segment(k, t == kpo::rope_terminal::start ? 1 : n + 1);
  const kpo::segment_projection p = kpo::project_onto_segment(s, x);
  return t == kpo::rope_terminal::start ? p.arc_length : kpo::segment_length(s) - p.arc_length;
}
}  // namespace

TEST_CASE("robot-level parameters: properties on random rendered ropes", "[manipulation]") {
  std::mt19937_64 rng(2026);
  int checked = 0, degenerate = 0;
  for (std::uint64_t seed = 1; seed <= 6; ++seed) {
    const kpo::test::rendered_state st = kpo::test::random_state(seed, static_cast<int>(seed % 4));
    const kpo::kdata& k = st.rope.truth_kdata;
    const int n = kpo::passage_count(k);
    const kpo::frame_heights fh{st.frame.image.view(), st.cam, 0.004, 0.004};
    const kpo::centreline_heights ch{st.rope.centreline.points};
    const double L = kpo::rope_length(k);
    for (int trial = 0; trial < 25; ++trial) {
      const kpo::cross_parameters c = kpo::test::random_cross(rng, n);
      const bool start = c.terminal == kpo::rope_terminal::start;
      const kpo::ksegment& ts = kpo::segment(k, start ? 1 : n + 1);
      const double seg = kpo::segment_length(ts);
      const double g = std::min({c.length * L, seg / 2, 0.05});
      // G and C coincide when C lies on the terminal segment at the grasp point.
      const Eigen::Vector2d cx = kpo::point_at_fraction(kpo::segment(k, c.segment), c.position);
      const Eigen::Vector2d gx = kpo::point_at_fraction(ts, start ? g / seg : 1 - g / seg);
      if ((cx - gx).norm() < 1e-3) {
        CHECK_THROWS_AS(kpo::robot_parameters_of(c, k, fh), kpo::invalid_command);
        ++degenerate;
        continue;
      }
      const kpo::robot_parameters r = kpo::robot_parameters_of(c, k, fh);
      ++checked;
      CAPTURE(seed, trial, kpo::to_string(c));
      // G on the terminal segment at the rule's arc length from the tip.
      CHECK(std::abs(r.grasp_arc - g) < 1e-12);
      CHECK(kpo::project_onto_segment(ts, r.grasp.position.head<2>()).distance < 1e-9);
      CHECK(std::abs(arc_from_tip(k, c.terminal, r.grasp.position.head<2>()) - g) < 1e-6);
      // θ_G points towards the tip: a step along it gets nearer to the tip along the rope.
      const Eigen::Vector2d tip = k.points[start ? 0 : static_cast<std::size_t>(n + 1)].table;
      const Eigen::Vector2d ahead = r.grasp.position.head<2>() + 0.002 * kpo::unit_at(r.grasp.theta);
      CHECK(arc_from_tip(k, c.terminal, ahead) < g);
      (void)tip;
      // C at `position` along the crossed segment; θ_C = segment direction + argument.
      const kpo::ksegment& cs = kpo::segment(k, c.segment);
      const kpo::segment_projection pc = kpo::project_onto_segment(cs, r.cross.position.head<2>());
      CHECK(pc.distance < 1e-9);
      CHECK(std::abs(pc.fraction - c.position) < 1e-6);
      const Eigen::Vector2d uc = kpo::direction_at_fraction(cs, c.position);
      CHECK(angle_diff(r.cross.theta, std::atan2(uc.y(), uc.x()) + c.argument * pi / 180) < 1e-9);
      // D at the rule's distance along θ_C, same direction and height as C.
      const double d = std::max(0.0, std::min(c.length * L - g, 0.05));
      CHECK(std::abs(r.destination_distance - d) < 1e-12);
      CHECK((r.destination.position.head<2>() -
             (r.cross.position.head<2>() + d * kpo::unit_at(r.cross.theta)))
                .norm() < 1e-12);
      CHECK(r.destination.theta == r.cross.theta);
      CHECK(r.destination.position.z() == r.cross.position.z());
      // The path starts at G and ends at C with their directions.
      CHECK((r.path.point(0) - r.grasp.position.head<2>()).norm() < 1e-12);
      CHECK((r.path.point(1) - r.cross.position.head<2>()).norm() < 1e-12);
      CHECK(angle_diff(r.path.tangent_angle(0), r.grasp.theta) < 1e-9);
      CHECK(angle_diff(r.path.tangent_angle(1), r.cross.theta) < 1e-9);
      // Heights from the frame are those of the exact rope within noise and rounding (a
      // grasp point on a lifted strand included).
      CHECK(std::abs(r.grasp.position.z() - ch.height_at(r.grasp.position.head<2>())) < 0.0025);
      CHECK(std::abs(r.cross.position.z() - ch.height_at(r.cross.position.head<2>())) < 0.0025);
    }
  }
  CHECK(checked > 100);
  INFO("degenerate " << degenerate);
}

TEST_CASE("grasp and destination rules: both readings", "[manipulation]") {
  const kpo::thesis_grasp_rule tg;
  const kpo::minimum_offset_grasp_rule mg;
  // tail 0.2 m, terminal segment 0.3 m: thesis min(0.2, 0.15, 0.05) = 0.05.
  CHECK(tg.grasp_arc(0.2, 0.3) == 0.05);
  CHECK(mg.grasp_arc(0.2, 0.3) == 0.15);
  // tail 0.02 m: the thesis grasps 2 cm from the tip, the minimum reading at the offset.
  CHECK(tg.grasp_arc(0.02, 0.3) == 0.02);
  CHECK(mg.grasp_arc(0.02, 0.3) == 0.05);
  // a short terminal segment caps the minimum reading at 80 % of it.
  CHECK(std::abs(mg.grasp_arc(0.02, 0.04) - 0.032) < 1e-15);
  const kpo::thesis_destination_rule td;
  const kpo::minimum_offset_destination_rule md;
  CHECK(td.destination_distance(0.2, 0.05) == 0.05);
  CHECK(std::abs(md.destination_distance(0.2, 0.05) - 0.15) < 1e-15);
  CHECK(td.destination_distance(0.03, 0.05) == 0.0);
  CHECK(md.destination_distance(0.03, 0.05) == 0.05);
}

TEST_CASE("robot-level parameters with the minimum-offset readings", "[manipulation]") {
  const kpo::test::rendered_state st = kpo::test::random_state(5, 2);
  const kpo::kdata& k = st.rope.truth_kdata;
  const kpo::centreline_heights ch{st.rope.centreline.points};
  const kpo::cross_parameters c = kpo::test::end_cross(0.5, 0.3, 60);
  const double L = kpo::rope_length(k);
  const double seg = kpo::segment_length(kpo::segment(k, kpo::passage_count(k) + 1));
  const kpo::robot_parameters r = kpo::robot_parameters_of(
      c, k, ch, kpo::minimum_offset_grasp_rule{}, kpo::minimum_offset_destination_rule{});
  const double g = std::max(std::min(0.3 * L, seg / 2), std::min(0.05, 0.8 * seg));
  CHECK(std::abs(r.grasp_arc - g) < 1e-12);
  CHECK(std::abs(r.destination_distance - std::max(0.3 * L - g, 0.05)) < 1e-12);
}

TEST_CASE("height sources", "[manipulation]") {
  const std::vector<Eigen::Vector3d> line{{0, 0, 0.004}, {0.1, 0, 0.004}, {0.2, 0, 0.012}};
  const kpo::centreline_heights ch{line};
  CHECK(std::abs(ch.height_at({0.05, 0.01}) - 0.004) < 1e-15);
  CHECK(std::abs(ch.height_at({0.15, 0.0}) - 0.008) < 1e-15);
  CHECK(kpo::flat_heights{0.004}.height_at({1, 2}) == 0.004);
  // A frame with no height data around a point is a named error.
  const kpo::frame f = kpo::frame::blank(50, 50);
  const kpo::frame_heights fh{f.view(), kpo::camera(), 0.004, 0.004};
  CHECK_THROWS_WITH(fh.height_at({0.02, -0.02}), Catch::Contains("no height data around (0.0200, -0.0200)"));
}

TEST_CASE("robot-level parameters: malformed inputs are named errors", "[manipulation]") {
  const kpo::test::rendered_state st = kpo::test::random_state(3, 1);
  const kpo::kdata& k = st.rope.truth_kdata;
  const kpo::flat_heights fl;
  kpo::cross_parameters c;
  c.segment = 4;  // 1 crossing: segments 1..3
  CHECK_THROWS_WITH(kpo::robot_parameters_of(c, k, fl),
                    Catch::Contains("segment 4 is not in 1..3"));
  c.segment = 2;
  c.position = 1.5;
  CHECK_THROWS_WITH(kpo::robot_parameters_of(c, k, fl), Catch::Contains("position 1.5"));
  c.position = 0.5;
  c.length = 0;  // grasp at the tip: no grasp point
  CHECK_THROWS_WITH(kpo::robot_parameters_of(c, k, fl), Catch::Contains("grasp point lies 0.0 mm"));
  // plan steps: out of range and not a Cross move
  kpo::plan p;
  p.states.resize(2);
  p.steps.resize(1);
  CHECK_THROWS_WITH(kpo::cross_of_step(p, 2), Catch::Contains("plan step 2 is not in 1..1"));
  CHECK_THROWS_WITH(kpo::cross_of_step(p, 0), Catch::Contains("plan step 0 is not in 1..1"));
  p.steps[0].moves.push_back({kpo::r2_move{1, 3}, false, false});
  CHECK_THROWS_WITH(kpo::cross_of_step(p, 1),
                    Catch::Contains("plan step 1 (R2") && Catch::Contains("has no Cross parameters"));
}
