// Stages 8 and 9 (docs/vision.md): tracing through crossings, start terminal, over/under from
// heights; and the whole pipeline on hand-made rope pictures, including its errors.
#include <catch2/catch.hpp>
#include <random>

#include "kpo/vision/pipeline.hpp"
#include "test_support.hpp"

using kpo::image_u8;
using kpo::point_kind;

namespace {

std::vector<Eigen::Vector2d> loop_path() {
  return kpo::test::smooth_path({{20, 100},
                                 {80, 100},
                                 {140, 100},
                                 {170, 70},
                                 {140, 40},
                                 {110, 70},
                                 {140, 110},
                                 {200, 140},
                                 {280, 140}});
}

// K-data passages as (crossing id by first appearance, upper?).
std::vector<std::pair<int, bool>> passages(const kpo::kdata& k) {
  std::vector<std::pair<int, bool>> out;
  std::vector<int> id(k.points.size(), -1);
  int next = 0;
  for (std::size_t p = 1; p + 1 < k.points.size(); ++p) {
    const auto partner = static_cast<std::size_t>(k.points[p].partner);
    if (id[p] < 0) id[p] = id[partner] = next++;
    out.emplace_back(id[p], k.points[p].kind == point_kind::upper);
  }
  return out;
}

// Renumbers the toy's crossing ids by first appearance, to compare with `passages`.
std::vector<std::pair<int, bool>> canonical(std::vector<std::pair<int, bool>> v) {
  std::vector<int> id(v.size(), -1);
  int next = 0;
  for (auto& [c, u] : v) {
    if (id[static_cast<std::size_t>(c)] < 0) id[static_cast<std::size_t>(c)] = next++;
    c = id[static_cast<std::size_t>(c)];
  }
  return v;
}

void check_kdata_shape(const kpo::kdata& k) {
  const std::size_t n = k.points.size() - 2;
  REQUIRE(k.segments.size() == n + 1);
  CHECK(k.points.front().kind == point_kind::start);
  CHECK(k.points.back().kind == point_kind::end);
  for (std::size_t s = 0; s <= n; ++s) {
    const auto& seg = k.segments[s];
    REQUIRE(seg.chain.size() >= 2);
    REQUIRE(seg.chain.size() == seg.direction.size());
    CHECK((seg.chain.front() - k.points[s].table).norm() < 1e-12);
    CHECK((seg.chain.back() - k.points[s + 1].table).norm() < 1e-12);
    for (const auto& d : seg.direction) CHECK(d.norm() == Approx(1.0));
  }
  for (std::size_t p = 1; p <= n; ++p) {
    const auto q = static_cast<std::size_t>(k.points[p].partner);
    REQUIRE(q >= 1);
    REQUIRE(q <= n);
    CHECK(q != p);
    CHECK(static_cast<std::size_t>(k.points[q].partner) == p);
    CHECK(k.points[q].kind != k.points[p].kind);
    CHECK((k.points[q].table - k.points[p].table).norm() < 1e-12);
  }
}

}  // namespace

TEST_CASE("stage 8: tracing through an X (a loop) and choosing the start terminal",
          "[vision][reorder][example]") {
  for (const double r : {3.0, 5.0, 9.0}) {
    CAPTURE(r);
    const auto toy = kpo::test::draw_toy_rope(loop_path(), r, 300, 200);
    REQUIRE(toy.crossings.size() == 1);
    const auto st = kpo::trace_mask(toy.mask);
    const auto& rope = st.rope;
    REQUIRE(rope.crossings.size() == 1);
    REQUIRE(rope.point_index.size() == 4);
    CHECK(rope.crossing_of == std::vector<int>{0, 0});
    CHECK(rope.crossings[0].passages == std::array<int, 2>{1, 2});
    CHECK((rope.crossings[0].centre - toy.crossings[0].at).norm() < r);
    // Starts at the left end (nearest pixel (0, 0)), near the true tip; ends at the right one.
    CHECK((rope.polyline.front() - Eigen::Vector2d(20 - r, 100)).norm() < 0.5 * r + 1.5);
    CHECK((rope.polyline.back() - Eigen::Vector2d(280 + r, 140)).norm() < 0.5 * r + 1.5);
    // The two passages cross: the strand directions are far from parallel.
    const Eigen::Vector2d t1 = rope.tangent[rope.point_index[1]];
    const Eigen::Vector2d t2 = rope.tangent[rope.point_index[2]];
    CHECK(std::abs(t1.x() * t2.y() - t1.y() * t2.x()) > 0.5);
    // The polyline is continuous: chain points at most 1.5 px apart.
    for (std::size_t i = 1; i < rope.polyline.size(); ++i)
      CHECK((rope.polyline[i] - rope.polyline[i - 1]).norm() <= 1.5);
    // Start from the other end when asked to.
    const auto rev = kpo::trace_mask(toy.mask, {}, Eigen::Vector2d(290, 150));
    CHECK((rev.rope.polyline.front() - Eigen::Vector2d(280 + r, 140)).norm() < 0.5 * r + 1.5);
  }
}

// A straight strand crossed at 40° by one that bends at 1.5 rope widths (the generator's
// shallowest crossing and tightest bend) right through the crossing: the Y-junctions of the X
// lie far apart (a bridge of more than 2 widths).
std::vector<Eigen::Vector2d> bent_crossing_path(double r) {
  const double R = 1.5 * (2 * r + 1);
  const Eigen::Vector2d x(200, 200), t(0.766, 0.643), u(-t.y(), t.x());
  const Eigen::Vector2d c = x + R * u;
  const double ax = std::atan2(-u.y(), -u.x());
  std::vector<Eigen::Vector2d> p;
  for (double px = 20; px <= 380; px += 0.5) p.emplace_back(px, 200);
  const auto lead =
      kpo::test::smooth_path({{380, 200},
                              {420, 150},
                              {380, 60},
                              {250, 40},
                              {c.x() + R * std::cos(ax - 1.3), c.y() + R * std::sin(ax - 1.3)}});
  p.insert(p.end(), lead.begin() + 1, lead.end());
  for (double a = ax - 1.3; a <= ax + 1.3; a += 0.5 / R)
    p.push_back(c + R * Eigen::Vector2d(std::cos(a), std::sin(a)));
  const Eigen::Vector2d e = c + R * Eigen::Vector2d(std::cos(ax + 1.3), std::sin(ax + 1.3));
  const Eigen::Vector2d d(-std::sin(ax + 1.3), std::cos(ax + 1.3));
  for (double s = 0.5; s < 80; s += 0.5) p.push_back(e + s * d);
  return p;
}

TEST_CASE("stage 7-8: a shallow crossing on a tight bend is one crossing (regression)",
          "[vision][reorder][regression]") {
  for (const double r : {3.0, 4.0, 7.0}) {
    CAPTURE(r);
    const auto path = bent_crossing_path(r);
    const auto toy = kpo::test::draw_toy_rope(path, r, 460, 400, {true});
    REQUIRE(toy.crossings.size() == 1);
    const auto st = kpo::trace_mask(toy.mask, {}, path.front());
    CHECK(st.rope.crossings.size() == 1);
  }
}

TEST_CASE("stage 8: an open trefoil has three crossings, traced in the right order",
          "[vision][reorder][example]") {
  for (const double r : {3.0, 4.5, 7.0}) {
    CAPTURE(r);
    const auto toy = kpo::test::draw_toy_rope(kpo::test::trefoil_path(55, {200, 200}), r, 400, 400,
                                              {true, false, true});
    REQUIRE(toy.crossings.size() == 3);
    const auto f = kpo::test::toy_frame(toy);
    // Start at the toy's first end: the trace must then meet the crossings in the toy's order.
    kpo::pipeline_options opt;
    opt.start = kpo::camera().to_table(kpo::test::trefoil_path(55, {200, 200}).front());
    const kpo::kdata k = kpo::extract_kdata(f.view(), kpo::camera(), opt);
    check_kdata_shape(k);
    CHECK(passages(k) == canonical(kpo::test::toy_passages(toy)));
    // From the other end: the reversed order.
    opt.start = kpo::camera().to_table(kpo::test::trefoil_path(55, {200, 200}).back());
    auto rev = kpo::test::toy_passages(toy);
    std::reverse(rev.begin(), rev.end());
    CHECK(passages(kpo::extract_kdata(f.view(), kpo::camera(), opt)) == canonical(rev));
  }
}

TEST_CASE("stage 9: over/under from heights, robust to noise and holes",
          "[vision][vertical][property]") {
  std::mt19937 rng(11);
  for (const bool first_upper : {false, true}) {
    for (const double r : {3.0, 6.0}) {
      auto toy = kpo::test::draw_toy_rope(loop_path(), r, 300, 200, {first_upper});
      // σ = 1 mm at 0.1 mm per unit (1 px = 1 mm here), 30 % missing depth.
      std::normal_distribution<double> noise(0, 10);
      std::bernoulli_distribution hole(0.3);
      for (int y = 0; y < 200; ++y)
        for (int x = 0; x < 300; ++x) {
          double v = toy.height(x, y);
          if (v > 0) v += noise(rng);
          if (hole(rng)) v = 0;
          toy.height(x, y) = static_cast<std::uint16_t>(std::clamp(v, 0.0, 65535.0));
        }
      const auto st = kpo::trace_mask(toy.mask);
      std::vector<kpo::crossing_heights> hs;
      const auto upper = kpo::vertical_positions(st.rope, toy.height, st.rope_width, {}, &hs);
      CAPTURE(first_upper, r, hs[0].median[0], hs[0].median[1]);
      REQUIRE(upper.size() == 2);
      CHECK(upper[0] == first_upper);
      CHECK(upper[1] == !first_upper);
      CHECK(hs[0].samples[0] > 10);
    }
  }
  // No height data at all around the crossing: a clear error naming it.
  const auto toy = kpo::test::draw_toy_rope(loop_path(), 4, 300, 200);
  const auto st = kpo::trace_mask(toy.mask);
  const kpo::image_u16 none(300, 200);
  CHECK_THROWS_WITH(kpo::vertical_positions(st.rope, none, st.rope_width),
                    Catch::Contains("no height data") && Catch::Contains("crossing at pixel"));
}

TEST_CASE("pipeline: hand-made frames with 1 and 3 crossings give the drawn K-data",
          "[vision][pipeline][example]") {
  std::mt19937 rng(5);
  for (const double r : {3.0, 5.0, 9.5}) {
    CAPTURE(r);
    const auto toy = kpo::test::draw_toy_rope(loop_path(), r, 300, 200, {true});
    const auto f = kpo::test::toy_frame(toy, &rng, 4.0);
    const kpo::camera cam(0.001, Eigen::Vector2d(-0.1, 0.2), 0.0001);
    const auto st = kpo::extract_kdata_stages(f.view(), cam);
    const kpo::kdata& k = st.result;
    check_kdata_shape(k);
    REQUIRE(k.points.size() == 4);
    CHECK(k.points[1].kind == point_kind::upper);
    CHECK(k.points[2].kind == point_kind::lower);
    CHECK(st.rope_width == Approx(2 * r + 1).epsilon(0.25));
    // Table positions through the camera: x = -0.1 + 0.001 u, y = 0.2 - 0.001 v.
    CHECK(k.points[1].table.x() == Approx(-0.1 + 0.001 * k.points[1].pixel.x()));
    CHECK(k.points[1].table.y() == Approx(0.2 - 0.001 * k.points[1].pixel.y()));
    // Same K-data with a reused workspace and with the stages kept.
    kpo::pipeline_workspace ws;
    CHECK(kpo::extract_kdata(f.view(), cam, {}, ws) == k);
    CHECK(kpo::extract_kdata(f.view(), cam, {}, ws) == k);
  }
}

TEST_CASE("pipeline: a background frame or a given mask work as well",
          "[vision][pipeline][example]") {
  const auto toy = kpo::test::draw_toy_rope(loop_path(), 5, 300, 200, {false});
  const auto f = kpo::test::toy_frame(toy);
  const auto bg =
      kpo::test::toy_frame(kpo::test::draw_toy_rope({{-50, -50}, {-40, -50}}, 1, 300, 200));
  kpo::pipeline_options with_bg;
  with_bg.background = bg.view();
  const auto k1 = kpo::extract_kdata(f.view(), kpo::camera(), with_bg);
  kpo::pipeline_options with_mask;
  with_mask.mask = toy.mask.view();
  const auto k2 = kpo::extract_kdata(f.view(), kpo::camera(), with_mask);
  const auto k3 = kpo::extract_kdata(f.view(), kpo::camera());
  CHECK(k1 == k3);
  CHECK(k2 == k3);
  CHECK(k3.points[1].kind == point_kind::lower);
}

TEST_CASE("pipeline errors name the problem and the pixel", "[vision][pipeline][error]") {
  const kpo::camera cam;
  auto frame_of = [](const image_u8& mask) {
    kpo::test::toy_rope t;
    t.mask = mask;
    t.height = kpo::image_u16(mask.width(), mask.height(), 1, 50);
    return kpo::test::toy_frame(t);
  };
  // No rope.
  CHECK_THROWS_WITH(kpo::extract_kdata(frame_of(image_u8(100, 80)).view(), cam),
                    Catch::Contains("no rope"));
  // Two ropes.
  image_u8 two(200, 120);
  kpo::test::draw_thick_line(two, 10, 20, 190, 20, 4);
  kpo::test::draw_thick_line(two, 10, 90, 190, 90, 4);
  CHECK_THROWS_WITH(kpo::extract_kdata(frame_of(two).view(), cam),
                    Catch::Contains("more than one rope") && Catch::Contains("(10, 86)"));
  // Two ropes crossing: four ends.
  image_u8 x(200, 200);
  kpo::test::draw_thick_line(x, 20, 20, 180, 180, 4);
  kpo::test::draw_thick_line(x, 180, 20, 20, 180, 4);
  CHECK_THROWS_WITH(kpo::trace_mask(x), Catch::Contains("more than two rope ends (4)"));
  // A branch (T junction).
  image_u8 t(200, 120);
  kpo::test::draw_thick_line(t, 10, 30, 190, 30, 4);
  kpo::test::draw_thick_line(t, 100, 30, 100, 110, 4);
  CHECK_THROWS_WITH(kpo::trace_mask(t),
                    Catch::Contains("is not a crossing") && Catch::Contains("3 branches"));
  // Three strands through one point.
  image_u8 star(200, 200);
  for (const double a : {0.0, 1.0472, 2.0944})
    kpo::test::draw_thick_line(star, 100 - 90 * std::cos(a), 100 - 90 * std::sin(a),
                               100 + 90 * std::cos(a), 100 + 90 * std::sin(a), 4);
  CHECK_THROWS_WITH(kpo::trace_mask(star),
                    Catch::Contains("three strands") || Catch::Contains("more than two rope ends"));
  // One rope passing three times through one point (strands 60° apart, joined by loops
  // outside): thinning makes it two 4-way points a pixel apart.
  {
    const Eigen::Vector2d c(130, 130);
    auto at = [&](double deg, double r) {
      return Eigen::Vector2d(c + r * Eigen::Vector2d(std::cos(deg * 3.14159265358979 / 180),
                                                     std::sin(deg * 3.14159265358979 / 180)));
    };
    std::vector<Eigen::Vector2d> p;
    auto seg = [&](const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
      const int n = static_cast<int>((b - a).norm() * 2);
      for (int i = 0; i < n; ++i) p.push_back(a + (b - a) * (static_cast<double>(i) / n));
    };
    auto arc = [&](double r, double d0, double d1) {
      const int n = static_cast<int>(std::abs(d1 - d0) * 3.14159265358979 / 180 * r * 2);
      for (int i = 0; i < n; ++i) p.push_back(at(d0 + (d1 - d0) * i / n, r));
    };
    seg(at(180, 110), at(180, 60));
    seg(at(180, 60), at(0, 60));
    seg(at(0, 60), at(0, 85));
    arc(85, 0, -120);
    seg(at(240, 85), at(240, 60));
    seg(at(240, 60), at(60, 60));
    seg(at(60, 60), at(60, 85));
    arc(85, 60, 120);
    seg(at(120, 85), at(120, 60));
    seg(at(120, 60), at(300, 60));
    seg(at(300, 60), at(300, 115));
    p.push_back(at(300, 115));
    const auto toy = kpo::test::draw_toy_rope(p, 4, 260, 260);
    CHECK_THROWS_WITH(kpo::trace_mask(toy.mask), Catch::Contains("a crossing of three strands") &&
                                                     Catch::Contains("(130, 131)"));
  }
  // The same three passes moved apart into a triangle: each strand `h` px off the centre. At
  // h = 20 the triangle's hole is a few pixels wide and its three crossings are joined pairwise
  // by segments shorter than 2.5 rope widths: rejected, the order of the passes is not in the
  // picture. At h = 26 the hole is open: three ordinary crossings (an R3 triangle), and the
  // tail crossing the first loop.
  for (const double h : {20.0, 26.0}) {
    CAPTURE(h);
    const Eigen::Vector2d c(130, 130);
    const double pi = 3.14159265358979;
    auto at = [&](double deg, double r) {
      return Eigen::Vector2d(c + r * Eigen::Vector2d(std::cos(deg * pi / 180), std::sin(deg * pi / 180)));
    };
    auto off = [&](double deg) {  // the strand at `deg` shifted 5 px to its left
      return Eigen::Vector2d(h * Eigen::Vector2d(-std::sin(deg * pi / 180), std::cos(deg * pi / 180)));
    };
    std::vector<Eigen::Vector2d> p;
    auto seg = [&](const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
      const int n = static_cast<int>((b - a).norm() * 2);
      for (int i = 0; i < n; ++i) p.push_back(a + (b - a) * (static_cast<double>(i) / n));
    };
    auto arc = [&](double r, double d0, double d1) {
      const int n = static_cast<int>(std::abs(d1 - d0) * pi / 180 * r * 2);
      for (int i = 0; i < n; ++i) p.push_back(at(d0 + (d1 - d0) * i / n, r));
    };
    seg(at(180, 110) + off(0), at(180, 60) + off(0));
    seg(at(180, 60) + off(0), at(0, 60) + off(0));
    seg(at(0, 60) + off(0), at(0, 85));
    arc(85, 0, -120);
    seg(at(240, 85), at(240, 60) + off(60));
    seg(at(240, 60) + off(60), at(60, 60) + off(60));
    seg(at(60, 60) + off(60), at(60, 85));
    arc(85, 60, 120);
    seg(at(120, 85), at(120, 60) + off(300));
    seg(at(120, 60) + off(300), at(300, 60) + off(300));
    seg(at(300, 60) + off(300), at(300, 115) + off(300));
    p.push_back(at(300, 115) + off(300));
    const auto toy = kpo::test::draw_toy_rope(p, 4, 260, 260);
    if (h < 25)
      CHECK_THROWS_WITH(kpo::trace_mask(toy.mask),
                        Catch::Contains("a crossing of three strands") &&
                            Catch::Contains("three crossings closer than the rope allows"));
    else
      CHECK(kpo::trace_mask(toy.mask).rope.crossings.size() == 4);  // and the tail over a loop
  }
  // A closed ring: no ends.
  image_u8 ring(120, 120);
  kpo::test::draw_disc(ring, 60, 60, 40);
  kpo::test::draw_disc(ring, 60, 60, 32, 0);
  CHECK_THROWS_WITH(kpo::trace_mask(ring), Catch::Contains("no ends"));
  // Mask of the wrong size.
  kpo::pipeline_options opt;
  const image_u8 small(10, 10);
  opt.mask = small.view();
  CHECK_THROWS_AS(kpo::extract_kdata(frame_of(two).view(), cam, opt), kpo::invalid_image);
}
