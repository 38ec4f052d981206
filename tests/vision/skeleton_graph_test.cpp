// Stages 3–7 (docs/vision.md): point extraction, segment generation, spur removal, double-count
// removal and point merging, on hand-drawn skeletons and thinned hand-drawn masks.
#include <catch2/catch.hpp>

#include "kpo/vision/double_counts.hpp"
#include "kpo/vision/hilditch.hpp"
#include "kpo/vision/merge.hpp"
#include "kpo/vision/points.hpp"
#include "kpo/vision/segments.hpp"
#include "kpo/vision/spurs.hpp"
#include "test_support.hpp"

using kpo::image_u8;
using kpo::skeleton_graph;
using kpo::skeleton_point_kind;
using kpo::test::mask_from_text;

namespace {

int count_kind(const skeleton_graph& g, skeleton_point_kind k) {
  int n = 0;
  for (const auto& p : g.points) n += p.kind == k ? 1 : 0;
  return n;
}

skeleton_graph stages_3_to_7(const image_u8& mask, double w) {
  const image_u8 s = kpo::hilditch_thin(mask);
  skeleton_graph g = kpo::generate_segments(s, kpo::extract_points(s));
  g = kpo::remove_double_counts(kpo::remove_spurs(std::move(g), 1.5 * w));
  return kpo::merge_points(std::move(g), 2.5 * w);
}

}  // namespace

TEST_CASE("stage 3: ends and junctions by counting branches", "[vision][points][example]") {
  // A line, a Y, and a diagonal staircase whose pixels have 3 neighbours but 2 branches.
  const image_u8 line = mask_from_text({".......", ".#####.", "......."});
  auto g = kpo::extract_points(line);
  REQUIRE(g.points.size() == 2);
  CHECK(count_kind(g, skeleton_point_kind::end) == 2);
  CHECK(g.points[0].pixel == kpo::pixel_pos{1, 1});
  CHECK(g.points[1].pixel == kpo::pixel_pos{5, 1});

  const image_u8 y = mask_from_text({"#...#", ".#.#.", "..#..", "..#..", "..#.."});
  g = kpo::extract_points(y);
  CHECK(count_kind(g, skeleton_point_kind::end) == 3);
  REQUIRE(count_kind(g, skeleton_point_kind::junction) == 1);
  for (const auto& p : g.points)
    if (p.kind == skeleton_point_kind::junction) {
      CHECK(p.pixel == kpo::pixel_pos{2, 2});
      CHECK(p.branches == 3);
    }

  const image_u8 stair = mask_from_text({"##....", ".##...", "..##..", "...##.", "....##"});
  g = kpo::extract_points(stair);
  CHECK(count_kind(g, skeleton_point_kind::junction) == 0);
  CHECK(count_kind(g, skeleton_point_kind::end) == 2);
  CHECK(kpo::skeleton_branches(stair, 1, 1) == 2);  // three neighbours, two branches

  const image_u8 plus = mask_from_text({"..#..", "..#..", "#####", "..#..", "..#.."});
  g = kpo::extract_points(plus);
  CHECK(count_kind(g, skeleton_point_kind::end) == 4);
  CHECK(kpo::skeleton_branches(plus, 2, 2) == 4);

  const image_u8 dot = mask_from_text({"...", ".#.", "..."});
  g = kpo::extract_points(dot);
  REQUIRE(g.points.size() == 1);
  CHECK(g.points[0].branches == 0);
  CHECK_THROWS_AS(kpo::extract_points(image_u8(3, 3, 3)), kpo::invalid_image);
}

TEST_CASE("stage 4: each segment is found twice, with its pixels and length",
          "[vision][segments][example]") {
  const image_u8 y = mask_from_text({"#...#", ".#.#.", "..#..", "..#..", "..#.."});
  const auto g = kpo::generate_segments(y, kpo::extract_points(y));
  REQUIRE(g.segments.size() == 6);  // 3 branches, each from both ends
  int straight = 0;
  for (const auto& s : g.segments) {
    CHECK(s.path.size() == 1);
    const bool vertical = s.from_pixel.x == s.to_pixel.x;
    straight += vertical ? 1 : 0;
    CHECK(s.length == Approx(vertical ? 2.0 : 2 * std::sqrt(2.0)));
  }
  CHECK(straight == 2);
  CHECK(kpo::remove_double_counts(g).segments.size() == 3);

  // A ring with no point at all is reported as a loop; a ring with a tail gives a segment
  // from the junction back to itself (twice: once per direction).
  image_u8 ring(30, 30);
  kpo::test::draw_disc(ring, 15, 15, 10);
  kpo::test::draw_disc(ring, 15, 15, 6, 0);
  const image_u8 rs = kpo::hilditch_thin(ring);
  const auto rg = kpo::generate_segments(rs, kpo::extract_points(rs));
  CHECK(rg.segments.empty());
  CHECK(rg.loops.size() == 1);

  image_u8 tail = ring;
  kpo::test::draw_thick_line(tail, 25, 15, 29, 15, 1.5);
  const image_u8 ts = kpo::hilditch_thin(tail);
  auto tg = kpo::remove_double_counts(kpo::generate_segments(ts, kpo::extract_points(ts)));
  int loops = 0;
  for (const auto& s : tg.segments) loops += s.from == s.to ? 1 : 0;
  CHECK(loops == 1);
  CHECK(tg.loops.empty());
}

TEST_CASE("stage 5: spurs go, real branches and a rope without crossings stay",
          "[vision][spurs][example]") {
  // A long horizontal stroke with a short bump-spur and a long branch.
  const image_u8 t = mask_from_text({
      "..............................",
      "...............#..............",
      "...............#..............",
      ".##########################...",
      "........#.....................",
      "........#.....................",
      "........#.....................",
      "........#.....................",
      "........#.....................",
      "........#.....................",
  });
  auto g = kpo::generate_segments(t, kpo::extract_points(t));
  CHECK(g.segments.size() == 10);
  g = kpo::remove_spurs(std::move(g), 4.0);  // the 2-pixel spur at x = 15 goes
  CHECK(g.segments.size() == 8);
  CHECK(count_kind(g, skeleton_point_kind::end) == 3);
  g = kpo::merge_points(kpo::remove_double_counts(std::move(g)), 1.0);
  // The junction at x = 15 lost a branch and is dissolved: one junction (x = 8) remains.
  CHECK(count_kind(g, skeleton_point_kind::junction) == 1);
  CHECK(g.segments.size() == 3);

  const image_u8 line = mask_from_text({".......", ".#####.", "......."});
  auto lg = kpo::remove_spurs(kpo::generate_segments(line, kpo::extract_points(line)), 100.0);
  CHECK(lg.segments.size() == 2);  // end to end: not a spur
  CHECK_THROWS_AS(kpo::remove_spurs(lg, -1.0), kpo::invalid_image);
}

TEST_CASE("stage 7: the two Y-junctions of a thinned X merge into one 4-way crossing",
          "[vision][merge][property]") {
  for (const double r : {3.0, 5.0, 8.0}) {
    for (const double deg : {90.0, 70.0, 50.0, 35.0}) {
      CAPTURE(r, deg);
      const double a = deg * 3.14159265358979 / 180.0 / 2;
      image_u8 m(200, 200);
      const double L = 80;
      kpo::test::draw_thick_line(m, 100 - L * std::cos(a), 100 - L * std::sin(a),
                                 100 + L * std::cos(a), 100 + L * std::sin(a), r);
      kpo::test::draw_thick_line(m, 100 - L * std::cos(a), 100 + L * std::sin(a),
                                 100 + L * std::cos(a), 100 - L * std::sin(a), r);
      const auto g = stages_3_to_7(m, 2 * r + 1);
      CHECK(count_kind(g, skeleton_point_kind::end) == 4);
      REQUIRE(count_kind(g, skeleton_point_kind::junction) == 1);
      const auto deg4 = g.degrees();
      for (std::size_t i = 0; i < g.points.size(); ++i)
        if (g.points[i].kind == skeleton_point_kind::junction) {
          CHECK(deg4[i] == 4);
          CHECK((g.points[i].centre - Eigen::Vector2d(100, 100)).norm() < r + 1);
        }
      CHECK(g.segments.size() == 4);
    }
  }
}

TEST_CASE("stage 7: two crossings a few widths apart stay two crossings",
          "[vision][merge][example]") {
  // A horizontal strand crossed by two vertical ones 4 widths apart.
  const double r = 4;
  image_u8 m(200, 120);
  kpo::test::draw_thick_line(m, 10, 60, 190, 60, r);
  kpo::test::draw_thick_line(m, 82, 10, 82, 110, r);
  kpo::test::draw_thick_line(m, 118, 10, 118, 110, r);
  const auto g = stages_3_to_7(m, 2 * r + 1);
  CHECK(count_kind(g, skeleton_point_kind::junction) == 2);
  for (const int d : g.degrees()) CHECK((d == 1 || d == 4));
  CHECK_THROWS_AS(kpo::merge_points(g, -1), kpo::invalid_image);
}

TEST_CASE("stage 3: a 2x2 block where four diagonal branches meet is a junction (regression)",
          "[vision][points][regression]") {
  // Hilditch leaves this block at a perfectly diagonal X; each block pixel has 2 branches.
  const image_u8 x = mask_from_text({
      "#........#",
      ".#......#.",
      "..#....#..",
      "...#..#...",
      "....##....",
      "....##....",
      "...#..#...",
      "..#....#..",
      ".#......#.",
      "#........#",
  });
  CHECK(kpo::hilditch_thin(x) == x);  // irreducible
  auto g = kpo::extract_points(x);
  CHECK(count_kind(g, skeleton_point_kind::junction) == 4);
  CHECK(count_kind(g, skeleton_point_kind::end) == 4);
  g = kpo::merge_points(kpo::remove_double_counts(kpo::generate_segments(x, std::move(g))), 3.0);
  REQUIRE(count_kind(g, skeleton_point_kind::junction) == 1);
  for (std::size_t i = 0; i < g.points.size(); ++i)
    if (g.points[i].kind == skeleton_point_kind::junction) {
      CHECK(g.degrees()[i] == 4);
      CHECK((g.points[i].centre - Eigen::Vector2d(4.5, 4.5)).norm() < 1e-9);
    }
}
