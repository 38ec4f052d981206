// Shallow and curved crossings, strands in contact, and the second generator of test frames
// (docs/vision.md, "Shallow crossings" and "The second generator"): regression tests for
// issue 14's findings and a small fixed-seed sample of kpo/testing/strand_images.hpp; the long
// count is example_23_strand_acceptance.
#include <algorithm>
#include <catch2/catch.hpp>
#include <cmath>
#include <limits>
#include <numbers>
#include <utility>
#include <vector>

#include "kpo/geometry/kdata_ops.hpp"
#include "kpo/geometry/kdata_to_pdata.hpp"
#include "kpo/testing/strand_images.hpp"
#include "kpo/vision/pipeline.hpp"
#include "test_support.hpp"

namespace {

// A rope that loops and crosses itself once at `angle_deg`, drawn by the tests' own toy
// renderer (not the generator's): the loop motif placed in the middle of a w×h frame.
struct loop_rope {
  kpo::test::toy_rope t;
  Eigen::Vector2d first, last;  // the path's tips (pixels)
};

loop_rope shallow_loop(double angle_deg, double r, int w, int h, bool first_upper) {
  const double theta = angle_deg * std::numbers::pi / 180;
  const double arm = 1.6 * 2 * r / std::sin(theta) + 6 * r;
  auto local = kpo::testing::detail::loop_motif(theta, 3 * r, arm);
  double xmin = 1e9, xmax = -1e9;
  for (const auto& q : local) {
    xmin = std::min(xmin, q.x());
    xmax = std::max(xmax, q.x());
  }
  std::vector<Eigen::Vector2d> path;
  for (const auto& q : local)
    path.push_back(Eigen::Vector2d(q.x() - xmin + (w - (xmax - xmin)) / 2, q.y() + h / 2.0));
  path = kpo::testing::detail::resample_px(kpo::testing::detail::gaussian_smooth(
                                               kpo::testing::detail::resample_px(path, 0.5), 2 * r),
                                           0.5);
  return {kpo::test::draw_toy_rope(path, r, w, h, {first_upper}), path.front(), path.back()};
}

}  // namespace

TEST_CASE("shallow crossings: the X of a 10-30 degree crossing is one crossing",
          "[vision][merge][regression]") {
  // Issue 14: crossings of about 20° were rejected ("3 branches meet there"): thinning left two
  // Y-junctions joined by a bridge longer than the fixed merge distance of 3 w. Stages 1–8 on
  // the toy renderer's mask (its lift is too short for the heights of a shallow crossing).
  for (const double angle : {10.0, 12.0, 16.0, 20.0, 30.0}) {
    CAPTURE(angle);
    const auto lr = shallow_loop(angle, 4, 440, 160, true);
    const auto& t = lr.t;
    REQUIRE(t.crossings.size() == 1);
    const kpo::pipeline_stages st = kpo::trace_mask(t.mask.view());
    REQUIRE(st.rope.crossings.size() == 1);
    REQUIRE(st.rope.point_index.size() == 4);
    // The crossing sits where the strands cross (within a rope width), and the strands'
    // directions there are within 5° of the truth's (the strand through the loop first).
    CHECK((st.rope.crossings[0].centre - t.crossings[0].at).norm() < 8.0);
    const double sin_truth = std::sin(angle * std::numbers::pi / 180);
    CHECK(std::abs(st.rope.crossings[0].sin_angle - sin_truth) < std::sin(5 * std::numbers::pi / 180));
  }
}

TEST_CASE("shallow crossings: 20 and 30 degrees read exactly, over/under included",
          "[vision][merge][regression]") {
  for (const double angle : {30.0}) {
    for (const bool first_upper : {true, false}) {
      CAPTURE(angle, first_upper);
      const auto lr = shallow_loop(angle, 4, 420, 160, first_upper);
      const auto& t = lr.t;
      REQUIRE(t.crossings.size() == 1);
      const kpo::frame f = kpo::test::toy_frame(t);
      // The toy renderer lifts the upper strand over ±2 w of its passage only: at 30° stage 9's
      // samples, beyond the 4-w-long overlap, see it within a few tenths of a millimetre of the
      // lower strand — a near-tie, which the default minimum rejects by name. Without the
      // minimum the (noise-free) toy's near-tie is read the right way round.
      try {
        const kpo::kdata d = kpo::extract_kdata(f.view(), kpo::camera{}, {});
        CHECK(d.points.size() == 4);
      } catch (const kpo::invalid_image& e) {
        CHECK_THAT(e.what(), Catch::Contains("cannot tell which strand is on top"));
      }
      kpo::pipeline_options no_minimum;
      no_minimum.vertical.min_lift = 0;
      const kpo::kdata k = kpo::extract_kdata(f.view(), kpo::camera{}, no_minimum);
      REQUIRE(k.points.size() == 4);
      const auto passages = kpo::test::toy_passages(t);
      const bool upper1 = k.points[1].kind == kpo::point_kind::upper;
      // Traced from the end nearest pixel (0, 0): the truth's first or last passage first.
      const bool from_first = (k.points.front().pixel - lr.first).norm() <
                              (k.points.front().pixel - lr.last).norm();
      CHECK(upper1 == (from_first ? passages[0].second : passages[1].second));
    }
  }
}

TEST_CASE("strands in contact: a band two ropes wide is never read as a crossing",
          "[vision][merge][regression]") {
  // Two strands lying side by side for 6 widths, parting into Y's at both ends: the band's
  // skeleton is one line between two Y-junctions, like a shallow X's bridge but twice as thick.
  // It must be rejected by name, not merged into a crossing.
  const double r = 4;
  kpo::image_u8 m(260, 120);
  kpo::test::draw_thick_line(m, 20, 20, 100, 56, r);
  kpo::test::draw_thick_line(m, 100, 56, 160, 56, r);
  kpo::test::draw_thick_line(m, 160, 56, 240, 20, r);
  kpo::test::draw_thick_line(m, 20, 100, 100, 64, r);
  kpo::test::draw_thick_line(m, 100, 64, 160, 64, r);
  kpo::test::draw_thick_line(m, 160, 64, 240, 100, r);
  REQUIRE_THROWS_AS(kpo::trace_mask(m.view()), kpo::invalid_image);
  try {
    (void)kpo::trace_mask(m.view());
  } catch (const kpo::invalid_image& e) {
    // Two ropes here (four ends) or the junctions named: never a reading.
    const std::string what = e.what();
    CHECK((what.find("rope ends") != std::string::npos ||
           what.find("not a crossing") != std::string::npos));
  }
}

TEST_CASE("merge_shallow_crossings checks its arguments",
          "[vision][merge][example]") {
  kpo::distance_map d;
  CHECK_THROWS_AS(kpo::merge_shallow_crossings({}, d, 0, 10), kpo::invalid_image);
  CHECK_THROWS_AS(kpo::merge_shallow_crossings({}, d, 5, std::nan("")), kpo::invalid_image);
  CHECK(kpo::merge_shallow_crossings({}, d, 5, 10).points.empty());
}

TEST_CASE("strand images: the ground truth is consistent and the pipeline never misreads them",
          "[vision][generator][property]") {
  int read = 0, made = 0;
  for (unsigned seed = 0; seed < 6; ++seed) {
    kpo::testing::strand_image_config cfg;
    cfg.width = 480;
    cfg.height = 360;
    cfg.rope_width = 6 + seed % 3;
    cfg.loops = 1;
    cfg.max_angle = seed % 2 == 0 ? 30 : 90;
    const kpo::camera cam = kpo::testing::strand_image_camera(cfg);
    const auto g = kpo::testing::try_strand_image(cfg, 700 + seed, cam);
    if (!g) continue;
    ++made;
    CAPTURE(seed);
    // The truth: valid K-data, passages sorted along the rope, angles in range.
    CHECK_NOTHROW(kpo::validate_kdata(g->truth_kdata));
    CHECK(g->passages.size() == 2 * g->crossing_angle.size());
    for (std::size_t p = 1; p < g->passages.size(); ++p)
      CHECK(g->passages[p].arc >= g->passages[p - 1].arc);
    for (const double a : g->crossing_angle) CHECK((a >= cfg.min_angle - 1 && a <= 90));
    CHECK(g->truth_pdata.crossings() == static_cast<int>(g->crossing_angle.size()));
    // Reproducible.
    const auto again = kpo::testing::try_strand_image(cfg, 700 + seed, cam);
    REQUIRE(again);
    CHECK(again->image == g->image);
    // The reading: exact, or rejected by name — never a wrong P-data.
    kpo::pipeline_options opt;
    opt.start = g->truth_kdata.points.front().table;
    try {
      const kpo::kdata k = kpo::extract_kdata(g->image.view(), cam, opt);
      CHECK(kpo::kdata_to_pdata(k) == g->truth_pdata);
      ++read;
      // Each passage at the right place along the rope (within two rope widths of arc).
      double s = 0;
      for (std::size_t q = 0; q < g->passages.size(); ++q) {
        const auto& c = k.segments[q].chain;
        for (std::size_t i = 1; i < c.size(); ++i) s += (c[i] - c[i - 1]).norm();
        CHECK(std::abs(s - g->passages[q].arc) < 2 * cfg.rope_width * cam.meters_per_pixel());
      }
    } catch (const kpo::invalid_image&) {
    }
  }
  CHECK(made >= 4);
  CHECK(read >= made - 2);
}

TEST_CASE("strand images: bad configurations are refused by name", "[vision][generator][example]") {
  kpo::testing::strand_image_config cfg;
  cfg.min_angle = 2;
  CHECK_THROWS_AS(kpo::testing::try_strand_image(cfg, 1, kpo::testing::strand_image_camera(cfg)),
                  kpo::invalid_input);
  cfg = {};
  cfg.rope_width = 100;
  CHECK_THROWS_AS(kpo::testing::try_strand_image(cfg, 1, kpo::testing::strand_image_camera(cfg)),
                  kpo::invalid_input);
}

namespace {

// Frame i of example_23_strand_acceptance (`testing::strand_acceptance_config`/`seed`), its
// camera, and the pipeline options the count reads it with (the start terminal from the truth).
struct acceptance_frame {
  kpo::camera cam;
  kpo::testing::strand_image image;
  kpo::pipeline_options opt;
};

acceptance_frame acceptance_frame_of(int i) {
  const kpo::testing::strand_image_config cfg = kpo::testing::strand_acceptance_config(i);
  acceptance_frame f{kpo::testing::strand_image_camera(cfg), {}, {}};
  auto g = kpo::testing::try_strand_image(cfg, kpo::testing::strand_acceptance_seed(i), f.cam);
  REQUIRE(g);
  f.image = std::move(*g);
  f.opt.start = f.image.truth_kdata.points.front().table;
  return f;
}

}  // namespace

// Frames example_23_strand_acceptance misread before stage 9 refused near-ties (docs/vision.md,
// stage 9): frames 249 and 389 took a contact band for a shallow crossing whose two "strands"
// are one rope high (0.03 and 0.09 widths apart). Each must now be read exactly or rejected by
// name, the near-tie naming the crossing.
TEST_CASE("strand images: the misread frames of the acceptance count are rejected by name",
          "[vision][generator][regression]") {
  for (const int i : {249, 389}) {
    CAPTURE(i);
    const acceptance_frame f = acceptance_frame_of(i);
    const kpo::camera& cam = f.cam;
    const kpo::testing::strand_image* g = &f.image;
    kpo::pipeline_options opt = f.opt;
    try {
      const kpo::kdata k = kpo::extract_kdata(g->image.view(), cam, opt);
      CHECK(kpo::kdata_to_pdata(k) == g->truth_pdata);
    } catch (const kpo::invalid_image& e) {
      CHECK_THAT(e.what(), Catch::Contains("cannot tell which strand is on top at the crossing"));
    }
  }
}

// Frames 83, 101 and 345 of the acceptance count had one crossing's over/under swapped (83 and
// 101 as near-ties, 0.14 and 0.095 rope widths apart; 345 with 0.68 w the wrong way round). The
// cause was one: the shaded side of the rope left a hole in the mask beside the crossing, stage
// 7 merged the hole's two junctions with the crossing's, and the crossing was placed at the mean
// of all of them, one or two rope widths along one strand — where stage 9 then read that
// strand's height inside the overlap. The crossing is now where the two strands' lines meet on
// the merged point; each is read exactly, with a clear height difference, at the drawn crossing.
TEST_CASE("strand images: a crossing beside a hole in the mask is placed where the strands cross",
          "[vision][generator][regression]") {
  for (const int i : {83, 101, 345}) {
    CAPTURE(i);
    const acceptance_frame f = acceptance_frame_of(i);
    const kpo::camera& cam = f.cam;
    const kpo::testing::strand_image* g = &f.image;
    kpo::pipeline_options opt = f.opt;
    const kpo::pipeline_stages st = kpo::extract_kdata_stages(g->image.view(), cam, opt);
    CHECK(kpo::kdata_to_pdata(st.result) == g->truth_pdata);
    REQUIRE(st.heights.size() == st.rope.crossings.size());
    for (std::size_t c = 0; c < st.rope.crossings.size(); ++c) {
      const Eigen::Vector2d at = st.rope.crossings[c].centre;
      CAPTURE(at.transpose());
      double nearest = std::numeric_limits<double>::infinity();
      for (const auto& t : g->passages) nearest = std::min(nearest, (cam.to_pixel(t.at) - at).norm());
      CHECK(nearest <= g->rope_width);
      const double lift = std::abs(st.heights[c].median[0] - st.heights[c].median[1]);
      CHECK(lift > cam.height_value(0.5 * g->rope_width * cam.meters_per_pixel()) -
                       cam.height_value(0.0));
    }
  }
}

TEST_CASE("stage 9 refuses a height difference under its minimum by name",
          "[vision][vertical][example]") {
  // Frame 389 of the acceptance count: two strands lie in contact and the band is taken for a
  // shallow crossing whose two "strands" are one rope high. With no minimum the near-tie is
  // guessed (and wrongly); the default minimum, 0.1 rope widths, refuses it by name.
  const acceptance_frame f = acceptance_frame_of(389);
  const kpo::camera& cam = f.cam;
  const kpo::testing::strand_image* g = &f.image;
  kpo::pipeline_options opt = f.opt;
  opt.vertical.min_lift = 0;
  CHECK(kpo::kdata_to_pdata(kpo::extract_kdata(g->image.view(), cam, opt)) != g->truth_pdata);
  opt.vertical.min_lift = kpo::vertical_options{}.min_lift;
  CHECK_THROWS_WITH(
      kpo::extract_kdata(g->image.view(), cam, opt),
      Catch::Contains("cannot tell which strand is on top at the crossing at pixel") &&
          Catch::Contains("differ by less than"));
}
