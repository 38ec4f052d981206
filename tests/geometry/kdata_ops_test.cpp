// K-data operations (docs/vision-data.md#k-data): validation, arc lengths, fractions, projection,
// reversal.
#include "kpo/geometry/kdata_ops.hpp"

#include <catch2/catch.hpp>
#include <cmath>
#include <cstdint>
#include <limits>
#include <sstream>

#include "kpo/core/format.hpp"
#include "kpo/core/random.hpp"

#include "kdata_fixtures.hpp"

using Catch::Matchers::Contains;
using V = Eigen::Vector2d;

TEST_CASE("the hand-made K-data are valid", "[geometry][kdata][example]") {
  CHECK_NOTHROW(kpo::validate_kdata(kpo_test::curl(true)));
  CHECK_NOTHROW(kpo::validate_kdata(kpo_test::curl(false)));
  CHECK_NOTHROW(kpo::validate_kdata(kpo_test::arc(16)));
  CHECK(kpo::passage_count(kpo_test::curl(true)) == 2);
  CHECK(kpo::passage_count(kpo_test::arc(4)) == 0);
}

TEST_CASE("arc lengths of segments and of the rope", "[geometry][kdata][example]") {
  const kpo::kdata k = kpo_test::curl(true);
  CHECK(kpo::segment_length(kpo::segment(k, 1)) == Approx(2.0));
  CHECK(kpo::segment_length(kpo::segment(k, 2)) == Approx(4.0));
  CHECK(kpo::segment_length(kpo::segment(k, 3)) == Approx(1.0));
  CHECK(kpo::rope_length(k) == Approx(7.0));
  CHECK(kpo::arc_length_to_point(k, 0) == 0.0);
  CHECK(kpo::arc_length_to_point(k, 1) == Approx(2.0));
  CHECK(kpo::arc_length_to_point(k, 2) == Approx(6.0));
  CHECK(kpo::arc_length_to_point(k, 3) == Approx(7.0));
  const std::vector<double> a = kpo::chain_arc_lengths(kpo::segment(k, 2));
  REQUIRE(a.size() == 5);
  CHECK(a[0] == 0.0);
  CHECK(a[2] == Approx(2.0));
  CHECK(a[4] == Approx(4.0));
  // A fine polyline of a quarter circle approaches π/2.
  CHECK(kpo::rope_length(kpo_test::arc(2000)) == Approx(M_PI / 2).epsilon(1e-6));
}

TEST_CASE("points and directions at arc-length fractions", "[geometry][kdata][example]") {
  const kpo::kdata k = kpo_test::curl(true);
  const kpo::ksegment& loop = kpo::segment(k, 2);
  CHECK(kpo::point_at_fraction(loop, 0.0).isApprox(V(2, 0)));
  CHECK(kpo::point_at_fraction(loop, 1.0).isApprox(V(2, 0)));
  CHECK(kpo::point_at_fraction(loop, 0.5).isApprox(V(3, 1)));
  CHECK(kpo::point_at_fraction(loop, 0.375).isApprox(V(3, 0.5)));
  CHECK(kpo::point_at_fraction(loop, 0.625).isApprox(V(2.5, 1)));
  // halfway along a chord the directions of its two chain points are averaged
  CHECK(kpo::direction_at_fraction(loop, 0.125).isApprox(V(1, 1).normalized()));
  CHECK(kpo::direction_at_fraction(loop, 0.375).isApprox(V(-1, 1).normalized()));
  CHECK(kpo::direction_at_fraction(loop, 0.25).isApprox(V(0, 1)));
  CHECK(kpo::direction_at(loop, 1).isApprox(V(0, 1)));
  CHECK_THROWS_WITH(kpo::direction_at(loop, 5), Contains("chain point 5"));
  CHECK_THROWS_WITH(kpo::point_at_fraction(loop, 1.5), Contains("fraction"));
  CHECK_THROWS_WITH(kpo::point_at_fraction(loop, -0.1), Contains("fraction"));
  CHECK_THROWS_WITH(kpo::point_at_fraction(loop, std::nan("")), Contains("fraction"));
  CHECK_THROWS_WITH(kpo::segment(k, 0), Contains("segment 0"));
  CHECK_THROWS_WITH(kpo::segment(k, 4), Contains("segment 4"));
  // On a circle, the direction at a fraction is the tangent there.
  const kpo::kdata circle = kpo_test::arc(400);
  const kpo::ksegment& q = kpo::segment(circle, 1);
  for (double f : {0.0, 0.1, 0.33, 0.5, 0.9, 1.0}) {
    CAPTURE(f);
    const double t = f * M_PI / 2;
    CHECK((kpo::point_at_fraction(q, f) - V(std::cos(t), std::sin(t))).norm() < 1e-5);
    CHECK((kpo::direction_at_fraction(q, f) - V(-std::sin(t), std::cos(t))).norm() < 1e-5);
  }
}

TEST_CASE("passage directions average the chains on both sides", "[geometry][kdata][example]") {
  const kpo::kdata k = kpo_test::curl(true);
  CHECK(kpo::passage_direction(k, 1).isApprox(V(1, 0)));
  CHECK(kpo::passage_direction(k, 2).isApprox(V(0, -1)));
  CHECK_THROWS_AS(kpo::passage_direction(k, 0), kpo::invalid_input);
  CHECK_THROWS_AS(kpo::passage_direction(k, 3), kpo::invalid_input);
}

TEST_CASE("projection onto a segment", "[geometry][kdata][example]") {
  const kpo::kdata k = kpo_test::curl(true);
  const kpo::ksegment& loop = kpo::segment(k, 2);
  const kpo::segment_projection p = kpo::project_onto_segment(loop, V(3.5, 0.25));
  CHECK(p.point.isApprox(V(3, 0.25)));
  CHECK(p.distance == Approx(0.5));
  CHECK(p.arc_length == Approx(1.25));
  CHECK(p.fraction == Approx(1.25 / 4));
  CHECK(p.chord == 1);
  const kpo::segment_projection e = kpo::project_onto_segment(loop, V(2.5, -3));
  CHECK(e.point.isApprox(V(2.5, 0)));
  CHECK(e.fraction == Approx(0.125));
  // point_at_fraction inverts the fraction of a point on the chain
  for (double f : {0.05, 0.3, 0.6, 0.95}) {
    CAPTURE(f);
    CHECK(kpo::project_onto_segment(loop, kpo::point_at_fraction(loop, f)).fraction == Approx(f));
  }
}

TEST_CASE("reversal is an involution and swaps terminals and partners",
          "[geometry][kdata][property]") {
  for (bool first_upper : {true, false}) {
    const kpo::kdata k = kpo_test::curl(first_upper);
    const kpo::kdata r = kpo::reversed(k);
    CHECK_NOTHROW(kpo::validate_kdata(r));
    CHECK(kpo::reversed(r) == k);
    CHECK(r.points.front().kind == kpo::point_kind::start);
    CHECK(r.points.front().table.isApprox(V(2, -1)));
    CHECK(r.points[1].partner == 2);
    CHECK(r.points[1].kind == k.points[2].kind);
    CHECK(kpo::rope_length(r) == Approx(kpo::rope_length(k)));
    CHECK(kpo::segment(r, 1).direction.front().isApprox(V(0, 1)));
  }
}

namespace {
void expect_invalid(const kpo::kdata& k, const std::string& what) {
  CAPTURE(what);
  CHECK_THROWS_AS(kpo::validate_kdata(k), kpo::invalid_input);
  CHECK_THROWS_WITH(kpo::validate_kdata(k), Contains(what));
}
}  // namespace

TEST_CASE("validation names the offending point or segment", "[geometry][kdata][error]") {
  const kpo::kdata good = kpo_test::curl(true);
  expect_invalid(kpo::kdata{}, "0 point(s)");
  {
    kpo::kdata k = good;
    k.segments.pop_back();
    expect_invalid(k, "4 points but 2 segments");
  }
  {
    kpo::kdata k = good;
    k.points[0].kind = kpo::point_kind::upper;
    expect_invalid(k, "point 0: kind is upper");
  }
  {
    kpo::kdata k = good;
    k.points[3].kind = kpo::point_kind::start;
    expect_invalid(k, "point 3: kind is start");
  }
  {
    kpo::kdata k = good;
    k.points[3].partner = 1;
    expect_invalid(k, "point 3: a terminal has partner 1");
  }
  {
    kpo::kdata k = good;
    k.points[1].kind = kpo::point_kind::end;
    expect_invalid(k, "point 1: kind is end");
  }
  {
    kpo::kdata k = good;
    k.points[1].partner = 1;
    expect_invalid(k, "point 1: partner 1 is not another passage");
  }
  {
    kpo::kdata k = good;
    k.points[1].partner = 3;
    expect_invalid(k, "point 1: partner 3 is not another passage");
  }
  {
    kpo::kdata k = good;
    k.points[2].kind = kpo::point_kind::upper;
    expect_invalid(k, "point 1: it and its partner 2 are both upper");
  }
  {
    kpo::kdata k = good;
    k.points[2].table = V(2, 0.01);
    expect_invalid(k, "point 1: table position");
  }
  {
    kpo::kdata k = good;
    k.points[2].pixel.x() = std::nan("");
    expect_invalid(k, "point 2: non-finite");
  }
  {
    kpo::kdata k = good;
    k.segments[1].direction.pop_back();
    expect_invalid(k, "segment 2: 5 chain points but 4 directions");
  }
  {
    kpo::kdata k = good;
    k.segments[1].direction[2] *= 2.0;
    expect_invalid(k, "segment 2: direction 2");
  }
  {
    kpo::kdata k = good;
    k.segments[2].chain.front() = V(2.1, 0);
    expect_invalid(k, "segment 3: chain starts at");
  }
  {
    kpo::kdata k = good;
    k.segments[0].chain.back() = V(1.9, 0);
    expect_invalid(k, "segment 1: chain ends at");
  }
  {
    kpo::kdata k = good;
    k.segments[0].chain = {V(0, 0)};
    k.segments[0].direction = {V(1, 0)};
    expect_invalid(k, "segment 1: chain has 1 point(s)");
  }
  {
    kpo::kdata k = good;
    k.segments[0].chain[1].y() = std::nan("");
    expect_invalid(k, "segment 1: chain point 1 is not finite");
  }
  // a looser tolerance accepts what the default rejects
  kpo::kdata k = good;
  k.points[2].table = V(2, 1e-4);
  k.segments[1].chain.back() = k.points[2].table;
  k.segments[2].chain.front() = k.points[2].table;
  CHECK_THROWS_AS(kpo::validate_kdata(k), kpo::invalid_input);
  CHECK_NOTHROW(kpo::validate_kdata(k, {.position = 1e-3, .unit = 1e-6}));
}

TEST_CASE("valid_kdata checks once and carries the check", "[geometry][kdata][error]") {
  const kpo::kdata good = kpo_test::curl(true);
  const kpo::valid_kdata v = kpo::valid_kdata::from(good);
  CHECK(v.get() == good);
  const kpo::kdata& as_kdata = v;
  CHECK(&as_kdata == &v.get());
  CHECK(kpo::valid_kdata::from_parts(good.points, good.segments) == v);
  // Reversal of a valid K-data is valid again (and the same as reversing the K-data).
  const kpo::valid_kdata r = kpo::reversed(v);
  CHECK(r.get() == kpo::reversed(good));
  CHECK_NOTHROW(kpo::validate_kdata(r));
  CHECK(kpo::reversed(r) == v);
  // The factory throws the K-data error (an invalid_input) naming the offending part.
  kpo::kdata bad = good;
  bad.points[1].partner = 1;
  CHECK_THROWS_AS(kpo::valid_kdata::from(bad), kpo::invalid_kdata);
  CHECK_THROWS_AS(kpo::valid_kdata::from(bad), kpo::invalid_input);
  CHECK_THROWS_WITH(kpo::valid_kdata::from(bad), Contains("K-data point 1"));
  CHECK_THROWS_AS(kpo::validate_kdata(kpo::kdata{}), kpo::invalid_kdata);
  // A query out of range is a bad argument, not bad K-data.
  CHECK_THROWS_AS(kpo::segment(good, 9), kpo::invalid_input);
  CHECK_THROWS_WITH(kpo::segment(good, 9), Contains("segment 9"));
}

// detail::format_number replaced std::ostringstream in the messages and text forms of kdata_ops,
// serial_chain and object_parameters: it must print exactly what the stream printed.
TEST_CASE("format_number prints what an ostream with that precision prints", "[geometry][format]") {
  const auto stream = [](double v, int precision, bool fixed) {
    std::ostringstream os;
    if (fixed) os.setf(std::ios::fixed);
    os.precision(precision);
    os << v;
    return os.str();
  };
  kpo::random_engine rng(kpo::splitmix64(20261218));
  for (int i = 0; i < 2000; ++i) {
    const double v = rng.uniform(-1.0, 1.0) * std::pow(10.0, rng.uniform(-12.0, 12.0));
    const int precision = rng.integer(0, 17);
    for (const bool fixed : {false, true})
      REQUIRE(kpo::detail::format_number(v, precision, fixed) == stream(v, precision, fixed));
  }
  for (const double v : {0.0, -0.0, 1e300, -1e-300, std::numeric_limits<double>::infinity(),
                         std::numeric_limits<double>::quiet_NaN(), 137.5, 0.25})
    for (const bool fixed : {false, true}) {
      CHECK(kpo::detail::format_number(v, 6, fixed) == stream(v, 6, fixed));
      CHECK(kpo::detail::format_number(v, 3, fixed) == stream(v, 3, fixed));
    }
}
