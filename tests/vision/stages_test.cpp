// The named phases of stage 8 (reorder.hpp) on their own, stage 10 in its header, and the
// pipeline's stage visitor (pipeline.hpp): hooks in order, a failing stage stops them, and
// stages_collector keeps what extract_kdata_stages returns.
#include <algorithm>
#include <array>
#include <catch2/catch.hpp>
#include <cmath>
#include <numbers>
#include <random>
#include <string>
#include <vector>

#include "kpo/vision/pipeline.hpp"
#include "kpo/vision/to_kdata.hpp"
#include "test_support.hpp"

namespace {

using Eigen::Vector2d;

Vector2d at_angle(double a) { return {std::cos(a), std::sin(a)}; }

// A stroke from `a` to `b` in 1-px steps.
std::vector<Vector2d> stroke(const Vector2d& a, const Vector2d& b) {
  std::vector<Vector2d> out;
  const int n = static_cast<int>(std::ceil((b - a).norm()));
  for (int i = 0; i <= n; ++i) out.push_back(a + (b - a) * (static_cast<double>(i) / n));
  return out;
}

// Records the order of the hooks called.
struct order_visitor : kpo::pipeline_visitor {
  std::vector<std::string> calls;
  double rope_width = 0;
  std::size_t crossings = 0;
  void on_thresholds(const kpo::background_thresholds&) { calls.emplace_back("thresholds"); }
  void on_mask(const kpo::image_u8&) { calls.emplace_back("mask"); }
  void on_cleanup(const kpo::image_u8&, const kpo::mask_report&, double) {
    calls.emplace_back("cleanup");
  }
  void on_skeleton(const kpo::image_u8&, double w) {
    calls.emplace_back("skeleton");
    rope_width = w;
  }
  void on_points(const kpo::skeleton_graph&) { calls.emplace_back("points"); }
  void on_segments(const kpo::skeleton_graph&) { calls.emplace_back("segments"); }
  void on_spurs_removed(const kpo::skeleton_graph&) { calls.emplace_back("spurs"); }
  void on_single(const kpo::skeleton_graph&) { calls.emplace_back("single"); }
  void on_merged(const kpo::skeleton_graph&) { calls.emplace_back("merged"); }
  void on_rope(const kpo::traced_rope& r) {
    calls.emplace_back("rope");
    crossings = r.crossings.size();
  }
  void on_heights(const std::vector<kpo::crossing_heights>&) { calls.emplace_back("heights"); }
  void on_upper(const std::vector<bool>&) { calls.emplace_back("upper"); }
  void on_kdata(const kpo::kdata&) { calls.emplace_back("kdata"); }
};

// Only one hook: the others keep the base's do-nothing default.
struct width_visitor : kpo::pipeline_visitor {
  double rope_width = 0;
  void on_skeleton(const kpo::image_u8&, double w) { rope_width = w; }
};

// One loop (one crossing), drawn differently from the other tests' loops.
std::vector<Vector2d> one_loop() {
  return kpo::test::smooth_path(
      {{30, 150}, {120, 140}, {190, 90}, {150, 40}, {100, 80}, {160, 150}, {270, 160}});
}

}  // namespace

TEST_CASE("pair_branches pairs the most nearly opposite branches, in any port order",
          "[vision][reorder][property]") {
  std::mt19937 rng(88);
  std::uniform_real_distribution<double> angle(0, 2 * std::numbers::pi);
  // Crossing angles 40°..140°, each branch bent up to ±8.6° off straight: the pairing is
  // unambiguous (the pipeline's shallow crossings are reorder_test's business).
  std::uniform_real_distribution<double> cross(40 * std::numbers::pi / 180,
                                               140 * std::numbers::pi / 180);
  std::uniform_real_distribution<double> bend(-0.15, 0.15);
  for (int k = 0; k < 500; ++k) {
    const double a = angle(rng), b = a + cross(rng);
    // branches 0/1 strand A, 2/3 strand B; then a random port order
    std::array<Vector2d, 4> dir = {at_angle(a + bend(rng)),
                                   at_angle(a + std::numbers::pi + bend(rng)),
                                   at_angle(b + bend(rng)),
                                   at_angle(b + std::numbers::pi + bend(rng))};
    std::array<int, 4> strand = {0, 0, 1, 1}, perm = {0, 1, 2, 3};
    std::shuffle(perm.begin(), perm.end(), rng);
    std::array<Vector2d, 4> ported;
    std::array<int, 4> ported_strand{};
    for (std::size_t i = 0; i < 4; ++i) {
      ported[i] = dir[static_cast<std::size_t>(perm[i])];
      ported_strand[i] = strand[static_cast<std::size_t>(perm[i])];
    }
    const std::array<int, 4> p = kpo::detail::pair_branches(ported);
    for (std::size_t i = 0; i < 4; ++i) {
      CHECK(p[static_cast<std::size_t>(p[i])] == static_cast<int>(i));  // an involution
      CHECK(p[i] != static_cast<int>(i));
      CHECK(ported_strand[static_cast<std::size_t>(p[i])] == ported_strand[i]);
    }
  }
}

TEST_CASE("strand_centre: where two strands' lines meet, else the junction",
          "[vision][reorder][example]") {
  // An X of two straight strands through (50, 40) at ±30° to the x axis, skeleton junction
  // displaced to (52, 41) as thinning leaves it.
  const Vector2d x0(50, 40), c(52, 41);
  const double a = std::numbers::pi / 6;
  std::array<std::vector<Vector2d>, 4> px;
  kpo::detail::crossing_pairing cp;
  const std::array<double, 4> dirs = {a, a + std::numbers::pi, -a, std::numbers::pi - a};
  for (std::size_t b = 0; b < 4; ++b) {
    px[b] = stroke(x0 + 1.0 * at_angle(dirs[b]), x0 + 30.0 * at_angle(dirs[b]));
    cp.dir[b] = kpo::detail::branch_direction(px[b], c, 0.75 * 8, 2.0 * 8);
  }
  cp.partner = kpo::detail::pair_branches(cp.dir);
  CHECK(cp.partner == std::array<int, 4>{1, 0, 3, 2});
  const auto [centre, sin_angle] = kpo::detail::strand_centre(px, cp, c, {}, 8.0, {});
  CHECK(sin_angle == Approx(std::sin(2 * a)).epsilon(0.05));
  CHECK((centre - x0).norm() < 0.5);
  // A merged point whose mean lies two rope widths along a strand (the junctions of a hole in
  // the mask beside the crossing were merged with the crossing's): the lines' intersection is
  // taken when it lies on the point's own pixels, and not when it lies on none of them.
  const Vector2d far_mean = x0 + 16.0 * at_angle(dirs[0]);
  const std::vector<kpo::pixel_pos> merged = {{50, 40}, {51, 40}, {62, 47}, {64, 48}};
  const auto [on_point, s1] = kpo::detail::strand_centre(px, cp, far_mean, merged, 8.0, {});
  CHECK((on_point - x0).norm() < 0.5);
  const std::vector<kpo::pixel_pos> elsewhere = {{62, 47}, {64, 48}, {70, 52}};
  const auto [off_point, s2] = kpo::detail::strand_centre(px, cp, far_mean, elsewhere, 8.0, {});
  CHECK(off_point == far_mean);
  CHECK(s1 == s2);
  // Shallower than |sin| 0.2: the junction's own centre.
  std::array<std::vector<Vector2d>, 4> flat;
  const double f = 0.05;
  const std::array<double, 4> fdirs = {f, f + std::numbers::pi, -f, std::numbers::pi - f};
  for (std::size_t b = 0; b < 4; ++b) {
    flat[b] = stroke(x0 + 1.0 * at_angle(fdirs[b]), x0 + 30.0 * at_angle(fdirs[b]));
    cp.dir[b] = kpo::detail::branch_direction(flat[b], c, 6, 16);
  }
  cp.partner = kpo::detail::pair_branches(cp.dir);
  const auto [fc, fs] = kpo::detail::strand_centre(flat, cp, c, {}, 8.0, {});
  CHECK(fs < 0.2);
  CHECK(fc == c);
}

TEST_CASE("chord tangents, chain points and smoothing", "[vision][reorder][property]") {
  // A circle of radius 40 sampled every 1 px: chord tangents are the circle's tangents.
  std::vector<Vector2d> circle;
  for (int i = 0; i < 200; ++i) circle.push_back(40.0 * at_angle(i / 40.0));
  const auto t = kpo::detail::chord_tangents(circle, 4);
  REQUIRE(t.size() == circle.size());
  for (std::size_t i = 4; i + 4 < circle.size(); ++i) {
    CHECK(t[i].norm() == Approx(1.0));
    CHECK(std::abs(t[i].dot(circle[i].normalized())) < 1e-9);          // perpendicular to radius
    CHECK(t[i].dot(at_angle(static_cast<double>(i) / 40.0 + 1.6)) > 0);  // counter-clockwise
  }
  CHECK(kpo::detail::chord_tangent({Vector2d(3, 3), Vector2d(3, 3)}, 0, 2) == Vector2d(1, 0));
  CHECK(kpo::detail::tangent_half_window(1.0, {}) == 2);
  CHECK(kpo::detail::tangent_half_window(12.0, {}) == 6);

  // Chain points: a jump of more than 1.5 px is filled at 1 px spacing.
  std::vector<Vector2d> chain = {Vector2d(0, 0)};
  kpo::detail::append_chain_point(chain, Vector2d(1.4, 0));
  CHECK(chain.size() == 2);
  kpo::detail::append_chain_point(chain, Vector2d(6.4, 0));
  REQUIRE(chain.size() == 7);
  for (std::size_t i = 2; i < chain.size(); ++i)
    CHECK((chain[i] - chain[i - 1]).norm() == Approx(1.0));

  // Smoothing keeps the fixed points, leaves a straight run alone, and shortens a staircase.
  std::vector<Vector2d> stair;
  for (int i = 0; i < 60; ++i) stair.emplace_back(i, (i / 2) % 2);
  const std::vector<std::size_t> fixed = {0, 20, 59};
  std::vector<Vector2d> smooth = stair;
  kpo::detail::smooth_chain(smooth, fixed, 3);
  for (const std::size_t i : fixed) CHECK(smooth[i] == stair[i]);
  auto length = [](const std::vector<Vector2d>& p) {
    double s = 0;
    for (std::size_t i = 1; i < p.size(); ++i) s += (p[i] - p[i - 1]).norm();
    return s;
  };
  CHECK(length(smooth) < length(stair));
  std::vector<Vector2d> line = stroke(Vector2d(0, 0), Vector2d(40, 30));
  const std::vector<Vector2d> before = line;
  kpo::detail::smooth_chain(line, {0, line.size() - 1}, 3);
  for (std::size_t i = 0; i < line.size(); ++i) CHECK((line[i] - before[i]).norm() < 1e-9);
  kpo::detail::smooth_chain(line, {}, 0);  // k < 1: nothing
  CHECK(line.size() == before.size());
}

TEST_CASE("start_and_end: the end nearest the given pixel starts", "[vision][reorder][example]") {
  kpo::skeleton_graph g;
  g.points.resize(3);
  g.points[0].centre = Vector2d(10, 10);
  g.points[1].centre = Vector2d(50, 50);
  g.points[2].centre = Vector2d(90, 10);
  CHECK(kpo::detail::start_and_end(g, {0, 2}, Vector2d(0, 0)) == std::array<int, 2>{0, 2});
  CHECK(kpo::detail::start_and_end(g, {0, 2}, Vector2d(100, 0)) == std::array<int, 2>{2, 0});
  CHECK(kpo::detail::start_and_end(g, {0, 2}, Vector2d(50, 0)) == std::array<int, 2>{0, 2});
}

TEST_CASE("the pipeline visitor sees every stage in order and stages_collector keeps them",
          "[vision][pipeline][example]") {
  const auto toy = kpo::test::draw_toy_rope(one_loop(), 5.0, 300, 200, {true});
  const auto f = kpo::test::toy_frame(toy);
  const kpo::camera cam(0.001, Vector2d(-0.1, 0.2), 0.0001);
  kpo::pipeline_workspace ws;
  order_visitor v;
  const kpo::kdata k = kpo::extract_kdata(f.view(), cam, {}, ws, v);
  CHECK(v.calls == std::vector<std::string>{"thresholds", "mask", "cleanup", "skeleton", "points",
                                            "segments", "spurs", "single", "merged", "rope",
                                            "heights", "upper", "kdata"});
  CHECK(v.crossings == 1);
  // The visitor changes nothing: the same K-data as without one, and as the collector's.
  CHECK(k == kpo::extract_kdata(f.view(), cam));
  kpo::pipeline_stages st;
  kpo::stages_collector keep(st);
  CHECK(kpo::extract_kdata(f.view(), cam, {}, ws, keep) == k);
  CHECK(st.result == k);
  const kpo::pipeline_stages again = kpo::extract_kdata_stages(f.view(), cam);
  CHECK(st.rope == again.rope);
  CHECK(st.merged == again.merged);
  CHECK(st.heights == again.heights);
  CHECK(st.rope_width == v.rope_width);
  CHECK(st.upper.size() == 2);
  CHECK(kpo::to_kdata(st.rope, st.upper, cam) == k);
  width_visitor w;
  (void)kpo::extract_kdata(f.view(), cam, {}, ws, w);
  CHECK(w.rope_width == v.rope_width);
  // A given mask: stage 1 chooses no thresholds.
  kpo::pipeline_options opt;
  opt.mask = toy.mask.view();
  order_visitor m;
  (void)kpo::extract_kdata(f.view(), cam, opt, ws, m);
  CHECK(m.calls.front() == "mask");
}

TEST_CASE("a failing stage stops the visitor's hooks after the stages before it",
          "[vision][pipeline][error]") {
  // A closed ring: stages 1-7 run, stage 8 throws.
  kpo::image_u8 ring(120, 120);
  for (int i = 0; i < 400; ++i) {
    const Vector2d p = Vector2d(60, 60) + 35.0 * at_angle(i * 2 * std::numbers::pi / 400);
    kpo::test::draw_disc(ring, p.x(), p.y(), 5);
  }
  order_visitor v;
  kpo::pipeline_workspace ws;
  kpo::frame f;
  f.rgb = kpo::image_u8(120, 120, 3);
  f.height = kpo::image_u16(120, 120);
  kpo::pipeline_options opt;
  opt.mask = ring.view();
  CHECK_THROWS_WITH(kpo::extract_kdata(f.view(), kpo::camera(), opt, ws, v),
                    Catch::Contains("no ends"));
  CHECK(v.calls.back() == "merged");
  // No height data: stage 9 throws, after its heights hook.
  const auto toy = kpo::test::draw_toy_rope(one_loop(), 5.0, 300, 200, {true});
  kpo::frame flat = kpo::test::toy_frame(toy);
  flat.height = kpo::image_u16(300, 200);
  kpo::pipeline_options with_mask;
  with_mask.mask = toy.mask.view();
  order_visitor h;
  CHECK_THROWS_WITH(kpo::extract_kdata(flat.view(), kpo::camera(), with_mask, ws, h),
                    Catch::Contains("no height data"));
  CHECK(h.calls.back() == "heights");
}
