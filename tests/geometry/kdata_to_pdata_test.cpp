// K-data → P-data (docs/vision-data.md#kdata-to-pdata): pairing, vertical positions, signs per the
// crossing-sign convention (docs/topology.md#crossing-sign).
#include "kpo/geometry/kdata_to_pdata.hpp"

#include <catch2/catch.hpp>
#include <cmath>

#include "kdata_fixtures.hpp"
#include "kpo/geometry/centreline.hpp"

using Catch::Matchers::Contains;
using V = Eigen::Vector2d;

TEST_CASE("crossing_sign follows the crossing-sign convention", "[geometry][kdata][example]") {
  // the standard positive crossing: over strand bottom-left → top-right, under bottom-right →
  // top-left
  CHECK(kpo::crossing_sign(V(1, 1), V(-1, 1)) == 1);
  CHECK(kpo::crossing_sign(V(-1, 1), V(1, 1)) == -1);
  CHECK(kpo::crossing_sign(V(1, 0), V(0, 1)) == 1);
  CHECK(kpo::crossing_sign(V(1, 0), V(0, -1)) == -1);
  CHECK(kpo::crossing_sign(V(1, 0), V(-2, 0)) == 0);
  CHECK(kpo::crossing_sign(V(1, 0), V(1, 1e-12)) == 0);
}

TEST_CASE("a curl gives one crossing of each sign by its over/under",
          "[geometry][kdata][example]") {
  // first passage heads (1,0), second (0,-1): first upper → (1,0)×(0,-1) = −1
  const kpo::pdata neg = kpo::kdata_to_pdata(kpo_test::curl(true));
  CHECK(neg == kpo::pdata::from_columns(std::vector{2, 1}, std::vector{1, 2}));
  CHECK(neg.writhe() == -1);
  // second upper → (0,-1)×(1,0) = +1
  const kpo::pdata pos = kpo::kdata_to_pdata(kpo_test::curl(false));
  CHECK(pos == kpo::pdata::from_columns(std::vector{2, 1}, std::vector{4, 3}));
  CHECK(pos.writhe() == 1);
  CHECK(kpo::kdata_to_pdata(kpo_test::arc(8)).empty());
}

TEST_CASE("reversing the K-data reverses the P-data", "[geometry][kdata][property]") {
  for (bool first_upper : {true, false}) {
    const kpo::kdata k = kpo_test::curl(first_upper);
    CHECK(kpo::kdata_to_pdata(kpo::reversed(k)) == kpo::kdata_to_pdata(k).reversed());
  }
}

namespace {
// The trefoil (sin t + 2 sin 2t, cos t − 2 cos 2t, −sin 3t), cut open near t = 0.
std::vector<Eigen::Vector3d> open_trefoil(double zsign, int samples = 600) {
  std::vector<Eigen::Vector3d> p;
  for (int i = 0; i <= samples; ++i) {
    const double t = 0.2 + (2 * M_PI - 0.4) * i / samples;
    p.emplace_back(std::sin(t) + 2 * std::sin(2 * t), std::cos(t) - 2 * std::cos(2 * t),
                   zsign * -std::sin(3 * t));
  }
  return p;
}
}  // namespace

TEST_CASE("an open trefoil: alternating, three crossings of one sign, mirror flips them",
          "[geometry][kdata][example]") {
  const kpo::kdata k = kpo::kdata_from_centreline(open_trefoil(1.0));
  REQUIRE(kpo::passage_count(k) == 6);
  const kpo::pdata p = kpo::kdata_to_pdata(k);
  CHECK(p.sigma_row() == std::vector{4, 5, 6, 1, 2, 3});
  for (int q = 1; q < 6; ++q) CHECK(p.is_upper(q) != p.is_upper(q + 1));
  CHECK(std::abs(p.writhe()) == 3);
  const kpo::pdata m = kpo::kdata_to_pdata(kpo::kdata_from_centreline(open_trefoil(-1.0)));
  CHECK(m.writhe() == -p.writhe());
  for (int q = 1; q <= 6; ++q) {
    CHECK(m.is_upper(q) != p.is_upper(q));
    CHECK(m.sign(q) == -p.sign(q));
  }
  CHECK(kpo::kdata_to_pdata(kpo::reversed(k)) == p.reversed());
}

TEST_CASE("K-data → P-data rejects invalid K-data and parallel strands",
          "[geometry][kdata][error]") {
  kpo::kdata k = kpo_test::curl(true);
  k.points[2].partner = 2;
  CHECK_THROWS_WITH(kpo::kdata_to_pdata(k), Contains("point 2's partner is 2"));
  // make the second passage run parallel to the first at X
  kpo::kdata par = kpo_test::curl(true);
  par.segments[1].direction.back() = V(1, 0);
  par.segments[2].direction.front() = V(1, 0);
  CHECK_THROWS_WITH(kpo::kdata_to_pdata(par), Contains("points 1 and 2") && Contains("parallel"));
}

TEST_CASE("K-data to P-data of a valid_kdata equals that of the K-data",
          "[geometry][kdata][example]") {
  for (bool first_upper : {true, false}) {
    const kpo::kdata k = kpo_test::curl(first_upper);
    CHECK(kpo::kdata_to_pdata(kpo::valid_kdata::from(k)) == kpo::kdata_to_pdata(k));
  }
  kpo::kdata bad = kpo_test::curl(true);
  bad.segments[0].direction[0] = Eigen::Vector2d(2, 0);
  CHECK_THROWS_AS(kpo::kdata_to_pdata(bad), kpo::invalid_kdata);
}
