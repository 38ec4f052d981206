// The thesis' Bézier path (Miyazaki 2005 §4.4): control points, ends and end tangents, via
// points, cusps without NaN, degenerate paths rejected.
#include <catch2/catch.hpp>
#include <cmath>
#include <numbers>
#include <random>

#include "kpo/geometry/bezier.hpp"

namespace {
constexpr double pi = std::numbers::pi;
double angle_diff(double a, double b) { return std::abs(std::remainder(a - b, 2 * pi)); }
}  // namespace

TEST_CASE("thesis Bezier: control points of a worked example", "[manipulation][bezier]") {
  // G = (0, 0) heading +y, C = (0.1, 0) heading -y: dis = 0.1, handles of 0.05.
  const kpo::cubic_bezier b = kpo::thesis_bezier({0, 0}, pi / 2, {0.1, 0}, -pi / 2);
  CHECK((b.p[1] - Eigen::Vector2d(0, 0.05)).norm() < 1e-15);
  CHECK((b.p[2] - Eigen::Vector2d(0.1, 0.05)).norm() < 1e-15);
  // B(0.5) = (p0 + 3p1 + 3p2 + p3) / 8 = (0.05, 0.0375)
  CHECK((b.point(0.5) - Eigen::Vector2d(0.05, 0.0375)).norm() < 1e-15);
  CHECK(std::abs(b.tangent_angle(0.5)) < 1e-12);
  const auto pts = kpo::bezier_points(b.p[0], b.p[1], b.p[2], b.p[3], 4);
  REQUIRE(pts.size() == 5);
  CHECK((pts[2] - b.point(0.5)).norm() < 1e-15);
}

TEST_CASE("thesis Bezier: ends and end tangents on random inputs", "[manipulation][bezier]") {
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (int i = 0; i < 500; ++i) {
    const Eigen::Vector2d g(0.6 + 0.2 * u(rng), 0.3 * u(rng)), c(0.6 + 0.2 * u(rng), 0.3 * u(rng));
    const double tg = pi * u(rng), tc = pi * u(rng);
    if ((c - g).norm() < 1e-3) continue;
    const kpo::cubic_bezier b = kpo::thesis_bezier(g, tg, c, tc);
    CHECK((b.point(0) - g).norm() < 1e-12);
    CHECK((b.point(1) - c).norm() < 1e-12);
    CHECK(angle_diff(b.tangent_angle(0), tg) < 1e-9);
    CHECK(angle_diff(b.tangent_angle(1), tc) < 1e-9);
    const double dis = (c - g).norm();
    CHECK(std::abs((b.p[1] - g).norm() - 0.5 * dis) < 1e-12);
    CHECK(std::abs((b.p[2] - c).norm() - 0.5 * dis) < 1e-12);
    const auto via = kpo::via_points(b);
    REQUIRE(via.size() >= 2);
    bool has03 = false, has07 = false;
    for (std::size_t k = 0; k < via.size(); ++k) {
      CHECK(via[k].t > 0);
      CHECK(via[k].t < 1);
      if (k) CHECK(via[k].t > via[k - 1].t);
      CHECK(std::isfinite(via[k].theta));
      CHECK((via[k].position - b.point(via[k].t)).norm() < 1e-15);
      CHECK(angle_diff(via[k].theta, b.tangent_angle(via[k].t)) < 1e-12);
      has03 = has03 || via[k].t == 0.3;
      has07 = has07 || via[k].t == 0.7;
    }
    CHECK(has03);
    CHECK(has07);
  }
}

TEST_CASE("via points: turning sections add points, a straight path has only the fixed ones",
          "[manipulation][bezier]") {
  // Straight: G heading at C, C heading onwards.
  const kpo::cubic_bezier s = kpo::thesis_bezier({0, 0}, 0, {0.2, 0}, 0);
  CHECK(kpo::via_points(s).size() == 2);
  // A U-turn turns by π: more than 2 via points, each section start that turns > 10°.
  const kpo::cubic_bezier u = kpo::thesis_bezier({0, 0}, pi / 2, {0.1, 0}, -pi / 2);
  const auto v = kpo::via_points(u);
  CHECK(v.size() > 2);
  kpo::via_point_options none;
  none.fixed.clear();
  none.turn_threshold = pi;  // nothing turns by more than π
  CHECK(kpo::via_points(u, none).empty());
}

TEST_CASE("Bezier with a cusp gives finite directions", "[manipulation][bezier]") {
  // G heading away from C and C arriving from behind: p1 and p2 swap sides, a cusp-like turn.
  const kpo::cubic_bezier b{{Eigen::Vector2d(0, 0), Eigen::Vector2d(1, 0), Eigen::Vector2d(0, 0),
                             Eigen::Vector2d(1, 0)}};
  // B'(t) = 3(1-t)^2 (1,0) - 6t(1-t)(1,0) + 3t^2 (1,0) vanishes nowhere in x? At t where
  // 3(1-t)^2 - 6t(1-t) + 3t^2 = 3(1 - 4t + 4t^2) = 3(1-2t)^2: zero at t = 0.5.
  CHECK(b.derivative(0.5).norm() < 1e-15);
  const Eigen::Vector2d t = b.tangent(0.5);
  CHECK(t.allFinite());
  CHECK(std::abs(t.norm() - 1) < 1e-12);
  for (const auto& v : kpo::via_points(b)) CHECK(std::isfinite(v.theta));
  // A one-point curve has the zero tangent, angle 0.
  const kpo::cubic_bezier pt{};
  CHECK(pt.tangent(0.3).isZero());
  CHECK(pt.tangent_angle(0.3) == 0.0);
}

TEST_CASE("degenerate Bezier paths and bad options are named errors", "[manipulation][bezier]") {
  CHECK_THROWS_AS(kpo::thesis_bezier({0.5, 0.1}, 0, {0.5, 0.1}, 1), kpo::invalid_command);
  CHECK_THROWS_WITH(kpo::thesis_bezier({0.5, 0.1}, 0, {0.5004, 0.1}, 1),
                    Catch::Contains("degenerate Bezier path") && Catch::Contains("0.4"));
  CHECK_THROWS_AS(kpo::thesis_bezier({NAN, 0}, 0, {0.5, 0.1}, 1), kpo::invalid_command);
  CHECK_THROWS_AS(kpo::cubic_bezier{}.sample(0), kpo::invalid_input);
  kpo::via_point_options bad;
  bad.fixed = {1.2};
  CHECK_THROWS_WITH(kpo::via_points(kpo::thesis_bezier({0, 0}, 0, {1, 0}, 0), bad),
                    Catch::Contains("fixed parameter 1.2"));
}
