// The one random rope generator: requested crossings, transversal and separated crossings, ends
// away from other strands, lifted upper strands, and ground truth cross-checked two ways; its
// crossing-free ropes of a given length (both curvature policies, and the MuJoCo world's).
#include "kpo/sim/rope_generator.hpp"

#include <catch2/catch.hpp>
#include <cmath>
#include <numbers>
#include <span>
#include <vector>

#include "kpo/core/random.hpp"
#include "kpo/geometry/polyline.hpp"
#include "kpo/sim/mujoco/random_rope.hpp"

#include "kpo/geometry/centreline.hpp"
#include "kpo/geometry/kdata_to_pdata.hpp"
#include "sim_checks.hpp"
#if __has_include("kpo/topology/planar_map.hpp")
#include "kpo/topology/planar_map.hpp"
#define KPO_TEST_HAVE_PLANAR_MAP 1
#endif

using Catch::Matchers::Contains;

namespace {

const kpo::camera cam(0.001, Eigen::Vector2d(-0.32, 0.24), 0.0001);

struct setting {
  int crossings;
  double width_px;
  int w, h;
};

kpo::rope_generator_config config_for(const setting& s) {
  kpo::rope_generator_config c;
  c.crossings = s.crossings;
  c.rope_radius = s.width_px / 2 * cam.meters_per_pixel();
  return c;
}

// Every property the generator promises, checked from the centreline alone.
void check_rope(const kpo::generated_rope& g, const kpo::rope_generator_config& c, int w, int h) {
  const auto& pts = g.centreline.points;
  const double r = c.rope_radius, wd = 2 * r, step = g.centreline.spacing;
  REQUIRE(pts.size() >= 2);
  REQUIRE(g.centreline.tangents.size() == pts.size());
  CHECK(step == Approx(r / 2));
  // arc-length parametrised: consecutive points exactly `spacing` apart in the plane
  for (std::size_t i = 0; i + 1 < pts.size(); ++i)
    REQUIRE((pts[i + 1] - pts[i]).head<2>().norm() == Approx(step).epsilon(1e-9));
  // inside the image with the margin
  for (const auto& p : pts) {
    const Eigen::Vector2d px = cam.to_pixel(p.head<2>());
    const double m = r / cam.meters_per_pixel() + c.margin_px - 1e-6;
    REQUIRE(px.x() >= m);
    REQUIRE(px.y() >= m);
    REQUIRE(px.x() <= w - 1 - m);
    REQUIRE(px.y() <= h - 1 - m);
  }
  // exactly the requested crossings, found independently of the construction
  const auto found = kpo::find_self_crossings(pts);
  REQUIRE(static_cast<int>(found.size()) == c.crossings);
  REQUIRE(static_cast<int>(g.crossings.size()) == c.crossings);
  std::vector<double> passages;
  for (const auto& x : found) {
    const Eigen::Vector2d a = (pts[x.first_chord + 1] - pts[x.first_chord]).head<2>().normalized();
    const Eigen::Vector2d b =
        (pts[x.second_chord + 1] - pts[x.second_chord]).head<2>().normalized();
    const double angle = std::acos(std::min(1.0, std::abs(a.dot(b))));
    CHECK(angle >= c.min_crossing_angle - 0.02);  // chord directions vs tangents
    passages.push_back((static_cast<double>(x.first_chord) + x.first_t) * step);
    passages.push_back((static_cast<double>(x.second_chord) + x.second_t) * step);
    // upper strand lifted one diameter over the lower one, which lies on the table
    CHECK(std::max(x.first_z, x.second_z) == Approx(3 * r).epsilon(1e-9));
    CHECK(std::min(x.first_z, x.second_z) == Approx(r).epsilon(1e-9));
  }
  std::sort(passages.begin(), passages.end());
  const double length = static_cast<double>(pts.size() - 1) * step;
  if (!passages.empty()) {
    CHECK(passages.front() >= c.end_separation * wd - 1e-9);
    CHECK(length - passages.back() >= c.end_separation * wd - 1e-9);
  }
  // passages of different crossings are separated along the rope
  for (std::size_t a = 0; a < found.size(); ++a)
    for (std::size_t b = a + 1; b < found.size(); ++b)
      for (double sa : {(static_cast<double>(found[a].first_chord) + found[a].first_t) * step,
                        (static_cast<double>(found[a].second_chord) + found[a].second_t) * step})
        for (double sb : {(static_cast<double>(found[b].first_chord) + found[b].first_t) * step,
                          (static_cast<double>(found[b].second_chord) + found[b].second_t) * step})
          CHECK(std::abs(sa - sb) >= c.crossing_separation * wd - 1e-9);
  // ends away from every other strand
  const double ec = c.end_clearance * wd, local_end = std::numbers::pi * ec / 2;
  for (std::size_t e : {std::size_t{0}, pts.size() - 1})
    for (std::size_t j = 0; j < pts.size(); ++j) {
      const double gap = std::abs(static_cast<double>(e) - static_cast<double>(j)) * step;
      if (gap > local_end) REQUIRE((pts[e] - pts[j]).head<2>().norm() >= ec * (1 - 1e-9));
    }
  // strands keep their clearance except near a crossing, and never interpenetrate in 3-D
  const double cl = c.strand_clearance * wd, local = std::numbers::pi * cl / 2;
  for (std::size_t i = 0; i < pts.size(); ++i)
    for (std::size_t j = 0; j + 1 < i; ++j) {
      const double gap = static_cast<double>(i - j) * step;
      const double d = (pts[i] - pts[j]).head<2>().norm();
      if (gap > 1.05 * std::numbers::pi * r && d < 2 * r)
        REQUIRE((pts[i] - pts[j]).norm() >= 2 * r * (1 - 1e-6));
      if (gap <= local || d >= cl) continue;
      bool near_crossing = false;
      for (const auto& x : g.crossings) {
        const double reach = 1.5 * cl / std::sin(x.angle) + step;
        const double si = static_cast<double>(i) * step, sj = static_cast<double>(j) * step;
        if (std::abs(si - x.second_arc) <= reach && std::abs(sj - x.first_arc) <= reach)
          near_crossing = true;
      }
      REQUIRE(near_crossing);
    }
  // away from every lift zone the rope lies on the table
  for (std::size_t i = 0; i < pts.size(); ++i) {
    const double s = static_cast<double>(i) * step;
    bool lifted = false;
    for (const auto& x : g.crossings) {
      const double su = x.first_upper ? x.first_arc : x.second_arc;
      if (std::abs(s - su) < 2 * r / std::sin(x.angle) + c.lift_ramp * wd + step) lifted = true;
    }
    if (!lifted) REQUIRE(pts[i].z() == r);
    REQUIRE(pts[i].z() >= r);
    REQUIRE(pts[i].z() <= 3 * r * (1 + 1e-12));
    if (i > 0)
      REQUIRE(std::abs(pts[i].z() - pts[i - 1].z()) <=
              std::numbers::pi * r / c.lift_ramp / 2 * step / r + 1e-12);
  }
  // ground truth: valid K-data, pixels from the camera, P-data two independent ways
  REQUIRE_NOTHROW(kpo::validate_kdata(g.truth_kdata));
  CHECK(kpo::passage_count(g.truth_kdata) == 2 * c.crossings);
  for (const auto& p : g.truth_kdata.points) CHECK((p.pixel - cam.to_pixel(p.table)).norm() < 1e-9);
  CHECK(kpo::rope_length(g.truth_kdata) == Approx(length).epsilon(1e-9));
  CHECK(g.truth_pdata == kpo::kdata_to_pdata(g.truth_kdata));
  CHECK(g.truth_pdata.crossings() == c.crossings);
  CHECK(g.truth_pdata == kpo::kdata_to_pdata(kpo::kdata_from_centreline(pts)));
  CHECK(g.truth_pdata == kpo_test::direct_pdata(g));
#ifdef KPO_TEST_HAVE_PLANAR_MAP
  CHECK(kpo::is_realisable(g.truth_pdata));
#endif
  // K-data operations on real data: arc lengths to the points are the passages' arc lengths,
  // points at fractions lie on the centreline, reversal reverses the P-data
  std::vector<double> arcs;
  for (const auto& x : g.crossings) {
    arcs.push_back(x.first_arc);
    arcs.push_back(x.second_arc);
  }
  std::sort(arcs.begin(), arcs.end());
  for (int p = 1; p <= 2 * c.crossings; ++p)
    CHECK(kpo::arc_length_to_point(g.truth_kdata, p) ==
          Approx(arcs[static_cast<std::size_t>(p - 1)]).margin(1e-9));
  for (int s = 1; s <= 2 * c.crossings + 1; ++s) {
    const kpo::ksegment& seg = kpo::segment(g.truth_kdata, s);
    const double s0 = kpo::arc_length_to_point(g.truth_kdata, s - 1);
    for (double f : {0.25, 0.5, 0.75}) {
      const double at = s0 + f * kpo::segment_length(seg);
      const auto i = static_cast<std::size_t>(at / step);
      const double t = at / step - static_cast<double>(i);
      const Eigen::Vector2d on =
          (1 - t) * pts[i].head<2>() + t * pts[std::min(i + 1, pts.size() - 1)].head<2>();
      CHECK((kpo::point_at_fraction(seg, f) - on).norm() < 1e-9);
      const Eigen::Vector2d tan = ((1 - t) * g.centreline.tangents[i] +
                                   t * g.centreline.tangents[std::min(i + 1, pts.size() - 1)])
                                      .normalized();
      CHECK(kpo::direction_at_fraction(seg, f).dot(tan) > 0.9999);
    }
  }
  const kpo::kdata rev = kpo::reversed(g.truth_kdata);
  REQUIRE_NOTHROW(kpo::validate_kdata(rev));
  CHECK(kpo::kdata_to_pdata(rev) == g.truth_pdata.reversed());
}

}  // namespace

TEST_CASE("generated ropes have exactly the requested, well-formed crossings",
          "[sim][generator][property]") {
  const setting s =
      GENERATE(setting{0, 8, 640, 480}, setting{1, 6, 640, 480}, setting{2, 12, 640, 480},
               setting{3, 20, 640, 480}, setting{5, 10, 640, 480}, setting{8, 6, 640, 480},
               setting{8, 10, 640, 480}, setting{6, 20, 1280, 960}, setting{8, 20, 1280, 960});
  const std::uint64_t seed = GENERATE(1u, 2u, 3u);
  CAPTURE(s.crossings, s.width_px, s.w, s.h, seed);
  const kpo::rope_generator_config c = config_for(s);
  const kpo::generated_rope g = kpo::generate_rope(cam, s.w, s.h, c, seed);
  check_rope(g, c, s.w, s.h);
}

TEST_CASE("over/under is random, and both signs occur", "[sim][generator][property]") {
  kpo::rope_generator_config c;
  c.crossings = 4;
  int upper_first = 0, positive = 0, total = 0;
  for (std::uint64_t seed = 10; seed < 25; ++seed) {
    const kpo::generated_rope g = kpo::generate_rope(cam, 640, 480, c, seed);
    for (const auto& x : g.crossings) {
      upper_first += x.first_upper ? 1 : 0;
      positive += x.sign > 0 ? 1 : 0;
      ++total;
    }
  }
  REQUIRE(total == 60);
  CHECK(upper_first > 15);
  CHECK(upper_first < 45);
  CHECK(positive > 15);
  CHECK(positive < 45);
}

TEST_CASE("the same seed gives the same rope", "[sim][generator][example]") {
  kpo::rope_generator_config c;
  c.crossings = 3;
  const auto a = kpo::generate_rope(cam, 640, 480, c, 99);
  const auto b = kpo::generate_rope(cam, 640, 480, c, 99);
  CHECK(a == b);
  const auto d = kpo::generate_rope(cam, 640, 480, c, 100);
  CHECK_FALSE(a.centreline == d.centreline);
}

TEST_CASE("a homography camera keeps the rope inside the image", "[sim][generator][example]") {
  Eigen::Matrix3d hm;
  hm << 0.001, 0.0001, -0.3, 0.00005, -0.0011, 0.25, 0.0000002, 0.0000001, 1.0;
  const kpo::camera hc(0.001, Eigen::Vector2d(-0.3, 0.25), 0.0001, hm);
  kpo::rope_generator_config c;
  c.crossings = 3;
  const auto g = kpo::generate_rope(hc, 640, 480, c, 5);
  for (const auto& p : g.centreline.points) {
    const Eigen::Vector2d px = hc.to_pixel(p.head<2>());
    CHECK(px.x() > 0);
    CHECK(px.y() > 0);
    CHECK(px.x() < 639);
    CHECK(px.y() < 479);
  }
  for (const auto& p : g.truth_kdata.points) CHECK((p.pixel - hc.to_pixel(p.table)).norm() < 1e-9);
  CHECK(g.truth_pdata.crossings() == 3);
}

TEST_CASE("bad generator settings name the field", "[sim][generator][error]") {
  const auto bad = [](auto&& edit, const std::string& what) {
    kpo::rope_generator_config c;
    edit(c);
    CAPTURE(what);
    CHECK_THROWS_AS(kpo::generate_rope(cam, 640, 480, c, 1), kpo::invalid_input);
    CHECK_THROWS_WITH(kpo::generate_rope(cam, 640, 480, c, 1), Contains(what));
  };
  bad([](auto& c) { c.crossings = -1; }, "crossings");
  bad([](auto& c) { c.rope_radius = 0; }, "rope_radius");
  bad([](auto& c) { c.min_crossing_angle = 0; }, "min_crossing_angle");
  bad([](auto& c) { c.strand_clearance = 0.5; }, "strand_clearance");
  bad([](auto& c) { c.crossing_separation = 2; }, "crossing_separation");
  bad([](auto& c) { c.min_bend_radius = 0.2; }, "min_bend_radius");
  bad([](auto& c) { c.max_attempts = 0; }, "max_attempts");
  kpo::rope_generator_config c;
  CHECK_THROWS_WITH(kpo::generate_rope(cam, 8, 8, c, 1), Contains("too small"));
  c.rope_radius = 0.05;  // a 100 px rope in a 160x120 image
  CHECK_THROWS_WITH(kpo::generate_rope(cam, 160, 120, c, 1), Contains("does not fit"));
  // too many crossings for the image: an expected "no" from try_, an error from generate_
  c.rope_radius = 0.008;
  c.crossings = 12;
  c.max_attempts = 3;
  CHECK_FALSE(kpo::try_generate_rope(cam, 200, 150, c, 1).has_value());
  CHECK_THROWS_WITH(kpo::generate_rope(cam, 200, 150, c, 1),
                    Contains("12 crossings") && Contains("200x150"));
}

// The one rope walk's crossing-free ropes (the starts of demonstrations and of the MuJoCo world).
namespace {

struct free_rope_case {
  double length;
  bool arcs;  // arc_shape, else wandering_curvature
};

// Every property `try_crossing_free_rope` promises, from the points alone.
void check_free_rope(const std::vector<Eigen::Vector2d>& p, const kpo::rope_generator_config& c,
                     const Eigen::Vector2d& lo, const Eigen::Vector2d& hi, double length) {
  REQUIRE(p.size() >= 9);
  const double step = length / static_cast<double>(p.size() - 1);
  double total = 0;
  for (std::size_t i = 0; i + 1 < p.size(); ++i) {
    const double d = (p[i + 1] - p[i]).norm();
    REQUIRE(d == Approx(step).epsilon(1e-9));
    total += d;
  }
  CHECK(total == Approx(length).epsilon(1e-9));
  for (const auto& q : p) {
    REQUIRE(q.x() >= lo.x() - 1e-12);
    REQUIRE(q.y() >= lo.y() - 1e-12);
    REQUIRE(q.x() <= hi.x() + 1e-12);
    REQUIRE(q.y() <= hi.y() + 1e-12);
  }
  CHECK(kpo::self_crossings(std::span<const Eigen::Vector2d>(p)).empty());
  // Bends within 1/min_bend_radius: the turn between consecutive chords.
  const double w = 2 * c.rope_radius, kmax = 1 / (c.min_bend_radius * w);
  for (std::size_t i = 1; i + 1 < p.size(); ++i) {
    const Eigen::Vector2d a = p[i] - p[i - 1], b = p[i + 1] - p[i];
    const double turn = std::atan2(std::abs(kpo::cross2(a, b)), a.dot(b));
    REQUIRE(turn <= kmax * step * (1 + 1e-9));
  }
  // Strands apart: points farther apart along the rope than π/2 · clearance keep the clearance.
  const double clear = c.strand_clearance * w;
  const auto near = static_cast<std::size_t>(std::ceil(std::numbers::pi / 2 * clear / step));
  std::size_t close = 0;
  for (std::size_t i = 0; i < p.size(); ++i)
    for (std::size_t j = i + near + 1; j < p.size(); ++j) close += (p[i] - p[j]).norm() < clear;
  CHECK(close == 0);
}

}  // namespace

TEST_CASE("the rope walk's crossing-free ropes keep length, region, bends and clearance",
          "[sim][generator][property]") {
  const free_rope_case k = GENERATE(free_rope_case{0.8, false}, free_rope_case{1.6, false},
                                    free_rope_case{0.8, true}, free_rope_case{1.6, true});
  const std::uint64_t seed = GENERATE(1u, 2u, 3u, 4u);
  CAPTURE(k.length, k.arcs, seed);
  kpo::rope_generator_config c;
  c.strand_clearance = 2.5;
  c.end_clearance = 2.5;
  c.min_bend_radius = 1.25;
  c.max_attempts = 200;
  const Eigen::Vector2d lo(0.0, -0.7), hi(0.9, 0.0);
  kpo::random_engine rng(seed);
  kpo::arc_shape shape;
  const auto p = k.arcs ? kpo::try_crossing_free_rope(c, lo, hi, k.length, shape, rng)
                        : kpo::try_crossing_free_rope(c, lo, hi, k.length,
                                                      kpo::wandering_curvature::of(c), rng);
  REQUIRE(p.has_value());
  check_free_rope(*p, c, lo, hi, k.length);
  // Deterministic in the engine's state, and another seed gives another rope.
  kpo::random_engine again(seed), other(seed + 100);
  const auto q = k.arcs ? kpo::try_crossing_free_rope(c, lo, hi, k.length, shape, again)
                        : kpo::try_crossing_free_rope(c, lo, hi, k.length,
                                                      kpo::wandering_curvature::of(c), again);
  const auto r = k.arcs ? kpo::try_crossing_free_rope(c, lo, hi, k.length, shape, other)
                        : kpo::try_crossing_free_rope(c, lo, hi, k.length,
                                                      kpo::wandering_curvature::of(c), other);
  CHECK(q == p);
  REQUIRE(r.has_value());
  CHECK_FALSE(*r == *p);
}

TEST_CASE("crossing-free ropes: a rope that cannot fit gives nothing, bad input is named",
          "[sim][generator][error]") {
  kpo::rope_generator_config c;
  c.max_attempts = 5;
  kpo::random_engine rng(1);
  const Eigen::Vector2d lo(0, 0), hi(0.1, 0.1);
  // 5 m of 8 mm rope with 16 mm clearance cannot lie in 10 cm x 10 cm.
  CHECK_FALSE(kpo::try_crossing_free_rope(c, lo, hi, 5.0, kpo::arc_shape{}, rng).has_value());
  CHECK_FALSE(kpo::try_crossing_free_rope(c, lo, hi, 5.0, kpo::wandering_curvature::of(c), rng)
                  .has_value());
  CHECK_THROWS_WITH(kpo::try_crossing_free_rope(c, lo, hi, -1.0, kpo::arc_shape{}, rng),
                    Contains("length"));
  CHECK_THROWS_WITH(kpo::try_crossing_free_rope(c, lo, Eigen::Vector2d(0.01, 0.1), 0.5,
                                                kpo::arc_shape{}, rng),
                    Contains("box"));
  c.rope_radius = 0;
  CHECK_THROWS_WITH(kpo::try_crossing_free_rope(c, lo, hi, 0.5, kpo::arc_shape{}, rng),
                    Contains("rope_radius"));
}

TEST_CASE("the MuJoCo world's random rope is the rope walk's, at the world's scale",
          "[sim][generator][property]") {
  const kpo::random_rope_config c;
  for (std::uint64_t seed = 1; seed <= 4; ++seed) {
    CAPTURE(seed);
    const std::vector<Eigen::Vector3d> p = kpo::random_rope(c, seed);
    std::vector<Eigen::Vector2d> xy;
    for (const auto& q : p) {
      CHECK(q.z() == Approx(c.radius + c.drop_height));
      xy.push_back(q.head<2>());
    }
    kpo::rope_generator_config g;
    g.rope_radius = c.radius;
    g.strand_clearance = c.clearance / (2 * c.radius);
    g.min_bend_radius = c.min_bend_radius / (2 * c.radius);
    const Eigen::Vector2d inset = Eigen::Vector2d::Constant(c.radius);
    check_free_rope(xy, g, c.area_min + inset, c.area_max - inset, c.length);
    CHECK((xy[1] - xy[0]).norm() <= c.spacing * (1 + 1e-9));
    CHECK(kpo::random_rope(c, seed) == p);
    CHECK_FALSE(kpo::random_rope(c, seed + 10) == p);
  }
  kpo::random_rope_config bad = c;
  bad.min_bend_radius = 0.005;
  CHECK_THROWS_WITH(kpo::random_rope(bad, 1), Contains("random_rope_config.min_bend_radius"));
  bad = c;
  bad.clearance = c.radius;
  CHECK_THROWS_WITH(kpo::random_rope(bad, 1), Contains("random_rope_config.clearance"));
}
