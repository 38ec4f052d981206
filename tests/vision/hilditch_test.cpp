// Hilditch thinning (stage 2 of docs/vision.md): known patterns, topology preservation, and the
// fast border-list version against the plain reference on random masks.
#include "kpo/vision/hilditch.hpp"

#include <catch2/catch.hpp>
#include <random>

#include "test_support.hpp"

using kpo::image_u8;
using kpo::test::count_components;
using kpo::test::mask_from_text;
using kpo::test::mask_to_text;

namespace {

int neighbours(const image_u8& s, int x, int y) {
  int n = 0;
  for (int dy = -1; dy <= 1; ++dy)
    for (int dx = -1; dx <= 1; ++dx)
      if ((dx != 0 || dy != 0) && s.contains(x + dx, y + dy) && s(x + dx, y + dy) != 0) ++n;
  return n;
}

bool has_2x2_block(const image_u8& s) {
  for (int y = 0; y + 1 < s.height(); ++y)
    for (int x = 0; x + 1 < s.width(); ++x)
      if (s(x, y) && s(x + 1, y) && s(x, y + 1) && s(x + 1, y + 1)) return true;
  return false;
}

bool subset(const image_u8& a, const image_u8& b) {
  for (int y = 0; y < a.height(); ++y)
    for (int x = 0; x < a.width(); ++x)
      if (a(x, y) != 0 && b(x, y) == 0) return false;
  return true;
}

}  // namespace

TEST_CASE("Hilditch: the six conditions on single neighbourhoods", "[vision][hilditch][example]") {
  using kpo::detail::hilditch_deletable;
  using kpo::detail::hilditch_nc8;
  CHECK(hilditch_nc8(0x00) == 0);               // isolated
  CHECK(hilditch_nc8(0x01) == 1);               // one neighbour (E)
  CHECK(hilditch_nc8(0x11) == 2);               // E and W: a bridge
  CHECK(hilditch_nc8(0x05) == 1);               // E and N touch diagonally
  CHECK(hilditch_nc8(0x55) == 0);               // plus: x0 is interior (a hole if removed)
  CHECK(hilditch_nc8(0xAA) == 4);               // four diagonal neighbours
  CHECK_FALSE(hilditch_deletable(0x01, 0));     // end point (condition 3)
  CHECK_FALSE(hilditch_deletable(0x11, 0));     // bridge (condition 5)
  CHECK_FALSE(hilditch_deletable(0xFF, 0));     // interior (condition 2)
  CHECK(hilditch_deletable(0x07, 0));           // corner of a blob: E, NE, N
  CHECK_FALSE(hilditch_deletable(0x07, 0x07));  // all marked: isolated (condition 4)
}

TEST_CASE("Hilditch: a thick line thins to a 1-pixel line", "[vision][hilditch][example]") {
  image_u8 m(40, 9);
  for (int y = 2; y <= 6; ++y)
    for (int x = 3; x <= 36; ++x) m(x, y) = 255;
  const image_u8 s = kpo::hilditch_thin(m);
  INFO(mask_to_text(s));
  CHECK(s == kpo::hilditch_thin_reference(m));
  CHECK(count_components(s, true) == 1);
  CHECK_FALSE(has_2x2_block(s));
  CHECK(subset(s, m));
  // Away from the ends the skeleton is exactly one pixel per column, on the middle row.
  for (int x = 8; x <= 31; ++x) {
    int count = 0;
    for (int y = 0; y < 9; ++y) count += s(x, y) != 0 ? 1 : 0;
    CHECK(count == 1);
    CHECK(s(x, 4) != 0);
  }
}

TEST_CASE("Hilditch: a filled rectangle keeps one connected skeleton",
          "[vision][hilditch][example]") {
  image_u8 m(30, 20);
  for (int y = 3; y < 17; ++y)
    for (int x = 4; x < 26; ++x) m(x, y) = 255;
  const image_u8 s = kpo::hilditch_thin(m);
  INFO(mask_to_text(s));
  CHECK(s == kpo::hilditch_thin_reference(m));
  CHECK(count_components(s, true) == 1);
  CHECK(count_components(s, false) == 1);
  CHECK_FALSE(has_2x2_block(s));
  CHECK(subset(s, m));
  // Thinned, not eroded away: the skeleton is the middle line, shortened by about half the
  // short side at each end (Hilditch erodes the corners instead of keeping corner arms).
  int minx = 100, maxx = -1;
  for (int y = 0; y < 20; ++y)
    for (int x = 0; x < 30; ++x)
      if (s(x, y)) {
        minx = std::min(minx, x);
        maxx = std::max(maxx, x);
      }
  CHECK(maxx - minx >= 22 - 14 - 2);
}

TEST_CASE("Hilditch: a ring keeps its hole and becomes a closed curve",
          "[vision][hilditch][example]") {
  image_u8 m(41, 41);
  kpo::test::draw_disc(m, 20, 20, 16);
  kpo::test::draw_disc(m, 20, 20, 9, 0);
  const image_u8 s = kpo::hilditch_thin(m);
  INFO(mask_to_text(s));
  CHECK(s == kpo::hilditch_thin_reference(m));
  CHECK(count_components(s, true) == 1);
  CHECK(count_components(s, false) == 2);  // outside + the hole
  CHECK_FALSE(has_2x2_block(s));
  for (int y = 0; y < 41; ++y)
    for (int x = 0; x < 41; ++x)
      if (s(x, y)) CHECK(neighbours(s, x, y) >= 2);  // no end points on a closed curve
}

TEST_CASE("Hilditch: an X thins to four arms through one junction region",
          "[vision][hilditch][example]") {
  image_u8 m(50, 50);
  kpo::test::draw_thick_line(m, 5, 5, 44, 44, 3.5);
  kpo::test::draw_thick_line(m, 44, 5, 5, 44, 3.5);
  const image_u8 s = kpo::hilditch_thin(m);
  INFO(mask_to_text(s));
  CHECK(s == kpo::hilditch_thin_reference(m));
  CHECK(count_components(s, true) == 1);
  CHECK(count_components(s, false) == 1);
  // Far from the centre, each arm is a single 1-pixel curve: 4 crossings of a circle r=15.
  int runs = 0;
  bool prev = false;
  bool first = false;
  for (int a = 0; a <= 720; ++a) {
    const double t = a * 3.14159265358979 / 360.0;
    const int x = static_cast<int>(std::lround(24.5 + 15 * std::cos(t)));
    const int y = static_cast<int>(std::lround(24.5 + 15 * std::sin(t)));
    const bool on = s(x, y) != 0 || (s.contains(x + 1, y) && s(x + 1, y) != 0);
    if (a == 0) first = on;
    if (on && !prev) ++runs;
    prev = on;
  }
  if (first && prev) --runs;
  CHECK(runs == 4);
}

TEST_CASE("Hilditch: edge cases", "[vision][hilditch][example]") {
  CHECK(kpo::hilditch_thin(image_u8(0, 0)).empty());
  const image_u8 dot = mask_from_text({"...", ".#.", "..."});
  CHECK(kpo::hilditch_thin(dot) == dot);  // isolated pixels are kept
  const image_u8 full = mask_from_text({"###", "###", "###"});
  const image_u8 s = kpo::hilditch_thin(full);
  CHECK(count_components(s, true) == 1);  // touching the image border is fine
  const image_u8 two = mask_from_text({"........", ".######.", ".######.", "........"});
  const image_u8 s2 = kpo::hilditch_thin(two);
  INFO(mask_to_text(s2));
  CHECK(count_components(s2, true) == 1);  // condition 6: a 2-wide line is not erased
  CHECK_FALSE(has_2x2_block(s2));
}

TEST_CASE("Hilditch: wrong shapes are rejected", "[vision][hilditch][error]") {
  const image_u8 m(4, 4);
  image_u8 out(5, 4);
  kpo::hilditch_workspace ws;
  CHECK_THROWS_AS(kpo::hilditch_thin(m, out.view(), ws), kpo::invalid_image);
  const image_u8 rgb(4, 4, 3);
  CHECK_THROWS_AS(kpo::hilditch_thin(rgb), kpo::invalid_image);
  CHECK_THROWS_AS(kpo::hilditch_thin_reference(rgb), kpo::invalid_image);
}

TEST_CASE("Hilditch: fast == reference, topology kept, idempotent (random masks)",
          "[vision][hilditch][property]") {
  std::mt19937 rng(20240611);
  kpo::hilditch_workspace ws;
  for (int trial = 0; trial < 60; ++trial) {
    std::uniform_int_distribution<int> size(1, 70);
    const int w = size(rng);
    const int h = size(rng);
    const image_u8 m = kpo::test::random_mask(rng, w, h);
    CAPTURE(trial, w, h);
    image_u8 s(w, h);
    kpo::hilditch_thin(m, s.view(), ws);  // reused workspace across sizes
    INFO(mask_to_text(m));
    REQUIRE(s == kpo::hilditch_thin_reference(m));
    CHECK(subset(s, m));
    CHECK(count_components(s, true) == count_components(m, true));
    CHECK(count_components(s, false) == count_components(m, false));
    CHECK(kpo::hilditch_thin(s) == s);
    CHECK_FALSE(has_2x2_block(s));
  }
}

TEST_CASE("Hilditch: in-place thinning on a strided view", "[vision][hilditch][example]") {
  std::mt19937 rng(7);
  const image_u8 m = kpo::test::random_mask(rng, 33, 21);
  // Embed in a wider buffer (stride 40) and thin in place.
  std::vector<std::uint8_t> buf(40 * 21, 77);
  for (int y = 0; y < 21; ++y)
    for (int x = 0; x < 33; ++x) buf[static_cast<std::size_t>(y * 40 + x)] = m(x, y);
  kpo::image_view<std::uint8_t> v(buf.data(), 33, 21, 1, 40);
  kpo::hilditch_workspace ws;
  kpo::hilditch_thin(v, v, ws);
  const image_u8 expect = kpo::hilditch_thin_reference(m);
  for (int y = 0; y < 21; ++y) {
    for (int x = 0; x < 33; ++x) CHECK(v(x, y) == expect(x, y));
    for (int x = 33; x < 40; ++x) CHECK(buf[static_cast<std::size_t>(y * 40 + x)] == 77);
  }
}
