// Stage 1 (docs/vision.md): background subtraction, the table model, mask cleanup and the rope
// width.
#include "kpo/vision/background.hpp"

#include <catch2/catch.hpp>
#include <random>

#include "kpo/vision/hilditch.hpp"
#include "kpo/vision/rope_width.hpp"
#include "test_support.hpp"

using kpo::frame;
using kpo::image_u8;

namespace {

// A synthetic frame: a noisy table of colour `table`, the rope region of `rope` drawn in
// `colour` with height `height` (units), optional per-channel noise and missing depth.
frame make_frame(const image_u8& rope, std::array<int, 3> table, std::array<int, 3> colour,
                 int height, double colour_noise, double height_noise, double hole_p,
                 std::mt19937& rng) {
  frame f = frame::blank(rope.width(), rope.height());
  std::normal_distribution<double> cn(0.0, colour_noise), hn(0.0, height_noise);
  std::bernoulli_distribution hole(hole_p);
  for (int y = 0; y < rope.height(); ++y)
    for (int x = 0; x < rope.width(); ++x) {
      const bool on = rope(x, y) != 0;
      for (int c = 0; c < 3; ++c) {
        const double v =
            (on ? colour : table)[static_cast<std::size_t>(c)] + (colour_noise > 0 ? cn(rng) : 0.0);
        f.rgb(x, y, c) = static_cast<std::uint8_t>(std::clamp(v, 0.0, 255.0) + 0.5);
      }
      double hv = (on ? height : 0) + (height_noise > 0 ? hn(rng) : 0.0);
      if (hole(rng)) hv = 0;
      f.height(x, y) = static_cast<std::uint16_t>(std::clamp(hv, 0.0, 65535.0) + 0.5);
    }
  return f;
}

image_u8 rope_shape(int w, int h, double r) {
  image_u8 m(w, h);
  kpo::test::draw_thick_line(m, 10, 10, w - 12.0, h - 15.0, r);
  kpo::test::draw_thick_line(m, w - 12.0, h - 15.0, 15, h - 8.0, r);
  return m;
}

int differing(const image_u8& a, const image_u8& b) {
  int n = 0;
  for (int y = 0; y < a.height(); ++y)
    for (int x = 0; x < a.width(); ++x) n += (a(x, y) != 0) != (b(x, y) != 0) ? 1 : 0;
  return n;
}

}  // namespace

TEST_CASE("background frame: exact on a clean frame, close on a noisy one",
          "[vision][background][example]") {
  std::mt19937 rng(3);
  const image_u8 rope = rope_shape(120, 90, 5);
  const frame bg = make_frame(image_u8(120, 90), {170, 160, 140}, {0, 0, 0}, 0, 0, 0, 0, rng);
  const frame f = make_frame(rope, {170, 160, 140}, {200, 40, 40}, 100, 0, 0, 0, rng);
  CHECK(kpo::subtract_background(f.view(), bg.view()) == rope);

  const frame nbg = make_frame(image_u8(120, 90), {170, 160, 140}, {0, 0, 0}, 0, 6, 10, 0.0, rng);
  const frame nf = make_frame(rope, {170, 160, 140}, {200, 40, 40}, 100, 6, 10, 0.05, rng);
  image_u8 m = kpo::subtract_background(nf.view(), nbg.view());
  const auto report = kpo::clean_mask(m.view(), 11.0);
  REQUIRE(report.blobs.size() == 1);
  CHECK(differing(m, rope) < 20);
}

TEST_CASE("table model: the dominant colour is the table, and height alone finds a camouflaged rope",
          "[vision][background][example]") {
  std::mt19937 rng(4);
  const image_u8 rope = rope_shape(120, 90, 4);
  const frame f = make_frame(rope, {90, 120, 60}, {240, 230, 220}, 80, 5, 8, 0.05, rng);
  image_u8 m = kpo::segment_by_table_model(f.view());
  kpo::clean_mask(m.view(), 9.0);
  CHECK(differing(m, rope) < 20);
  // Same colour as the table: only the height says where the rope is.
  const frame g = make_frame(rope, {90, 120, 60}, {90, 120, 60}, 80, 3, 8, 0.0, rng);
  image_u8 mg = kpo::segment_by_table_model(g.view());
  kpo::clean_mask(mg.view(), 9.0);
  CHECK(differing(mg, rope) < 40);
  // Height switched off: the camouflaged rope disappears, and nothing else appears.
  kpo::background_options no_height;
  no_height.use_height = false;
  image_u8 mn = kpo::segment_by_table_model(g.view(), no_height);
  const auto r = kpo::clean_mask(mn.view(), 9.0);
  CHECK(r.blobs.empty());
}

TEST_CASE("an empty table gives an empty mask", "[vision][background][example]") {
  std::mt19937 rng(5);
  const image_u8 none(100, 80);
  const frame bg = make_frame(none, {150, 150, 150}, {0, 0, 0}, 0, 5, 10, 0.02, rng);
  const frame f = make_frame(none, {150, 150, 150}, {0, 0, 0}, 0, 5, 10, 0.02, rng);
  image_u8 m = kpo::subtract_background(f.view(), bg.view());
  CHECK(kpo::clean_mask(m.view(), 8.0).blobs.empty());
  image_u8 m2 = kpo::segment_by_table_model(f.view());
  CHECK(kpo::clean_mask(m2.view(), 8.0).blobs.empty());
}

TEST_CASE("clean_mask fills pinholes, keeps faces, drops specks", "[vision][background][example]") {
  image_u8 m(80, 60);
  kpo::test::draw_disc(m, 30, 30, 20);
  kpo::test::draw_disc(m, 30, 30, 8, 0);  // a face: area ~200 > 0.3·w²
  m(45, 30) = 0;                          // pinholes
  m(30, 14) = 0;
  m(31, 14) = 0;
  m(70, 10) = 255;  // specks
  m(71, 10) = 255;
  kpo::test::draw_disc(m, 70, 50, 2);
  const auto r = kpo::clean_mask(m.view(), 10.0);
  CHECK(r.filled_holes == 2);
  CHECK(r.removed_blobs == 2);
  REQUIRE(r.blobs.size() == 1);
  CHECK(m(45, 30) == 255);
  CHECK(m(30, 14) == 255);
  CHECK(m(30, 30) == 0);
  CHECK(m(70, 10) == 0);
  CHECK(m(70, 50) == 0);
  CHECK(r.blobs[0].area > 1000);
  // Two big blobs are both reported, largest first.
  image_u8 two(80, 60);
  kpo::test::draw_thick_line(two, 5, 10, 70, 10, 4);
  kpo::test::draw_thick_line(two, 5, 40, 40, 40, 4);
  const auto r2 = kpo::clean_mask(two.view(), 9.0);
  REQUIRE(r2.blobs.size() == 2);
  CHECK(r2.blobs[0].area > r2.blobs[1].area);
  CHECK(r2.blobs[1].y >= 35);
}

TEST_CASE("rope width from the mask and along the skeleton", "[vision][background][property]") {
  for (const double r : {3.0, 4.5, 6.0, 8.0, 10.0}) {
    for (const double angle : {0.0, 0.4, 0.785398, 1.2}) {
      image_u8 m(200, 200);
      kpo::test::draw_thick_line(m, 100 - 80 * std::cos(angle), 100 - 80 * std::sin(angle),
                                 100 + 80 * std::cos(angle), 100 + 80 * std::sin(angle), r);
      kpo::distance_map dm;
      kpo::compute_distance_map(m, dm);
      const double expected = 2 * r + 1;  // pixels across a disc-swept band of radius r
      CAPTURE(r, angle);
      CHECK(kpo::estimate_rope_width(dm) == Approx(expected).epsilon(0.15));
      CHECK(kpo::measure_rope_width(dm, kpo::hilditch_thin(m)) == Approx(expected).epsilon(0.15));
    }
  }
  image_u8 empty(10, 10);
  kpo::distance_map dm;
  kpo::compute_distance_map(empty, dm);
  CHECK(kpo::estimate_rope_width(dm) == 0.0);
}

TEST_CASE("stage 1 rejects malformed input", "[vision][background][error]") {
  const frame a = frame::blank(10, 10);
  const frame b = frame::blank(11, 10);
  CHECK_THROWS_AS(kpo::subtract_background(a.view(), b.view()), kpo::invalid_image);
  image_u8 rgb(4, 4, 3);
  CHECK_THROWS_AS(kpo::clean_mask(rgb.view(), 5.0), kpo::invalid_image);
  image_u8 m(4, 4);
  CHECK_THROWS_AS(kpo::clean_mask(m.view(), 0.0), kpo::invalid_image);
}

TEST_CASE("height noise on a large table does not become rope (regression)",
          "[vision][background][regression]") {
  // A short rope (under 1 % of the frame) on a table whose heights carry σ = 10 units of
  // noise clamped at 0: Otsu alone puts the threshold inside the noise.
  std::mt19937 rng(28);
  image_u8 rope(320, 240);
  kpo::test::draw_thick_line(rope, 100, 100, 160, 110, 4);
  const frame f = make_frame(rope, {120, 130, 140}, {205, 70, 45}, 80, 2, 10, 0.0, rng);
  kpo::background_thresholds used;
  image_u8 m = kpo::segment_by_table_model(f.view(), {}, &used);
  CHECK(used.height_noise == Approx(10).epsilon(0.3));
  CHECK(used.height > 40);
  const auto r = kpo::clean_mask(m.view(), 9.0);
  CHECK(r.blobs.size() == 1);
  CHECK(r.removed_blobs == 0);
  CHECK(differing(m, rope) < 10);
}
