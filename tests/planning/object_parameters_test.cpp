// Object-level parameters of Cross moves (docs/planning.md#object-level-parameters): hand-made
// K-data with known answers, the start-terminal case as the reversal of the end-terminal case, and
// bad input.
#include "kpo/planning/object_parameters.hpp"

#include <catch2/catch.hpp>
#include <cmath>
#include <vector>

#include "kpo/geometry/kdata_ops.hpp"

namespace {

using Eigen::Vector2d;
using kpo::kdata;
using kpo::point_kind;

// K-data from segment chains (corner points; densified so that chains look like vision output)
// and the kinds/partners of the passages.
kdata make_kdata(const std::vector<std::vector<Vector2d>>& corners,
                 const std::vector<std::pair<point_kind, int>>& passages) {
  kdata k;
  k.points.push_back({point_kind::start, corners.front().front(), Vector2d::Zero(), 0});
  for (const auto& [kind, partner] : passages)
    k.points.push_back({kind, Vector2d::Zero(), Vector2d::Zero(), partner});
  k.points.push_back({point_kind::end, corners.back().back(), Vector2d::Zero(), 0});
  for (std::size_t s = 0; s < corners.size(); ++s) {
    kpo::ksegment seg;
    for (std::size_t i = 0; i + 1 < corners[s].size(); ++i) {
      const Vector2d a = corners[s][i];
      const Vector2d b = corners[s][i + 1];
      const int steps = std::max(1, static_cast<int>((b - a).norm() / 0.005));
      for (int j = 0; j < steps; ++j) {
        seg.chain.push_back(a + (b - a) * (j / static_cast<double>(steps)));
        seg.direction.push_back((b - a).normalized());
      }
    }
    seg.chain.push_back(corners[s].back());
    seg.direction.push_back(seg.direction.back());
    if (s + 1 < corners.size()) k.points[s + 1].table = corners[s].back();
    k.segments.push_back(std::move(seg));
  }
  return k;
}

// The rope of Fig. 4.2's kind: straight along +x, then the end part loops back and crosses
// *under* the rope's first part at x = 0.25, heading −y, 0.1 m past the crossing.
struct fig42 {
  kdata before = make_kdata({{{0, 0}, {1.45, 0}}}, {});
  kdata after = make_kdata({{{0, 0}, {0.25, 0}},
                            {{0.25, 0}, {0.6, 0}, {0.6, 0.2}, {0.25, 0.2}, {0.25, 0}},
                            {{0.25, 0}, {0.25, -0.1}}},
                           {{point_kind::upper, 2}, {point_kind::lower, 1}});
};

}  // namespace

TEST_CASE("End-terminal Cross move under segment 1: known parameters", "[planning][example]") {
  const fig42 f;
  const kpo::cross_parameters c =
      kpo::cross_object_parameters(f.before, f.after, kpo::rope_terminal::end, 1);
  CHECK(c.terminal == kpo::rope_terminal::end);
  CHECK(c.segment == 1);
  CHECK(c.direction == kpo::level::lower);
  CHECK(c.position == Approx(0.25 / 1.45).margin(1e-9));
  CHECK(c.argument == Approx(-90.0).margin(1e-6));
  CHECK(c.length == Approx(0.1 / 1.45).margin(1e-9));
  CHECK(kpo::to_string(c) ==
        "terminal=end segment=1 position=0.172 direction=under argument=-90.0 length=0.069");
}

TEST_CASE("Start-terminal Cross move: the reversed rope gives the mirrored parameters",
          "[planning][property]") {
  const fig42 f;
  const kdata before = kpo::reversed(f.before);
  const kdata after = kpo::reversed(f.after);
  CHECK(kpo::reversed(after) == f.after);
  const kpo::cross_parameters c =
      kpo::cross_object_parameters(before, after, kpo::rope_terminal::start, 1);
  CHECK(c.terminal == kpo::rope_terminal::start);
  CHECK(c.direction == kpo::level::lower);
  CHECK(c.position == Approx(1.2 / 1.45).margin(1e-9));
  // Crossed strand now runs −x, the terminal still heads −y towards its tip.
  CHECK(c.argument == Approx(90.0).margin(1e-6));
  CHECK(c.length == Approx(0.1 / 1.45).margin(1e-9));
}

TEST_CASE("Argument is over -180 and at most 180 and follows the terminal's heading", "[planning][property]") {
  // The end terminal crosses segment 1 (along +x) at x = 0.5 heading at angle `a`.
  for (int a : {-179, -135, -90, -30, 30, 90, 135, 180}) {
    const double r = a * M_PI / 180.0;
    const Vector2d h(std::cos(r), std::sin(r));
    const Vector2d x(0.5, 0);
    // Approach from the far side of the crossing through a detour that stays clear of y = 0.
    const Vector2d side = h.y() > 0 ? Vector2d(0, -0.3) : Vector2d(0, 0.3);
    const kdata after = make_kdata(
        {{{0, 0}, x}, {x, {1.0, 0}, Vector2d(1.0, 0) + side, x - 0.2 * h, x}, {x, x + 0.1 * h}},
        {{point_kind::lower, 2}, {point_kind::upper, 1}});
    const kdata before = make_kdata({{{0, 0}, {1.8, 0}}}, {});
    CAPTURE(a);
    const auto c = kpo::cross_object_parameters(before, after, kpo::rope_terminal::end, 1);
    CHECK(c.argument == Approx(static_cast<double>(a)).margin(1e-6));
    CHECK(c.argument > -180.0);
    CHECK(c.argument <= 180.0);
    CHECK(c.direction == kpo::level::upper);
  }
}

// A second crossing: after the Fig. 4.2-like loop (end under the base at x = 0.2), the tail runs
// below the base and comes up *over* it at x = 0.6, 0.1 m past it: Ce s=2 over, +90°.
struct two_crossings {
  kdata before = make_kdata({{{0, 0}, {0.2, 0}},
                             {{0.2, 0}, {1, 0}, {1, 0.3}, {0.2, 0.3}, {0.2, 0}},
                             {{0.2, 0}, {0.2, -0.1}, {0.5, -0.1}}},
                            {{point_kind::upper, 2}, {point_kind::lower, 1}});
  kdata after = make_kdata({{{0, 0}, {0.2, 0}},
                            {{0.2, 0}, {0.6, 0}},
                            {{0.6, 0}, {1, 0}, {1, 0.3}, {0.2, 0.3}, {0.2, 0}},
                            {{0.2, 0}, {0.2, -0.1}, {0.6, -0.1}, {0.6, 0}},
                            {{0.6, 0}, {0.6, 0.1}}},
                           {{point_kind::upper, 3},
                            {point_kind::lower, 4},
                            {point_kind::lower, 1},
                            {point_kind::upper, 2}});
};

TEST_CASE("End-terminal Cross move over segment 2 of a one-crossing rope", "[planning][example]") {
  const two_crossings f;
  const auto c = kpo::cross_object_parameters(f.before, f.after, kpo::rope_terminal::end, 2);
  CHECK(c.direction == kpo::level::upper);
  CHECK(c.position == Approx(0.4 / 2.2).margin(1e-9));
  CHECK(c.argument == Approx(90.0).margin(1e-6));
  CHECK(c.length == Approx(0.1 / 3.1).margin(1e-9));
}

TEST_CASE("Cross move parameters reject K-data that do not fit the move", "[planning][error]") {
  const fig42 f;
  using kpo::rope_terminal;
  CHECK_THROWS_WITH(kpo::cross_object_parameters(f.after, f.before, rope_terminal::end, 1),
                    Catch::Contains("the state after has 0 passages, the state before 2"));
  CHECK_THROWS_WITH(kpo::cross_object_parameters(f.before, f.after, rope_terminal::end, 2),
                    Catch::Contains("segment 2 is not in 1..1"));
  const two_crossings g;
  CHECK_THROWS_WITH(kpo::cross_object_parameters(g.before, g.after, rope_terminal::end, 1),
                    Catch::Contains("passage 4 is paired with 2, but a Ce move across segment 1 "
                                    "pairs it with 1"));
  CHECK_THROWS_WITH(
      kpo::cross_object_parameters(g.before, g.after, rope_terminal::start, 1),
      Catch::Contains(
          "passage 1 is paired with 3, but a Cs move across segment 1 pairs it with 2"));
  // Malformed K-data (a passage paired with itself) is caught by the K-data validation.
  kdata bad = f.after;
  bad.points[2].partner = 2;
  CHECK_THROWS_AS(kpo::cross_object_parameters(f.before, bad, rope_terminal::end, 1),
                  kpo::invalid_input);
  CHECK_THROWS_AS(kpo::cross_object_parameters(kdata{}, f.after, rope_terminal::end, 1),
                  kpo::invalid_input);
}
