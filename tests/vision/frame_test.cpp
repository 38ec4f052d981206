// Frames: validation of the RGB + height pair (docs/vision-data.md#frames, docs/vision.md).
#include "kpo/vision/frame.hpp"

#include <catch2/catch.hpp>
#include <cstdint>
#include <vector>

using Catch::Matchers::Contains;

TEST_CASE("a blank frame is valid and views its own images", "[vision][frame][example]") {
  kpo::frame f = kpo::frame::blank(64, 48);
  REQUIRE(f.rgb.channels() == 3);
  REQUIRE(f.height.channels() == 1);
  const kpo::frame_view v = f.view();
  CHECK_NOTHROW(kpo::validate_frame(v));
  CHECK(v.rgb.data() == f.rgb.data());
  CHECK(v.height.data() == f.height.data());
  f.rgb(3, 4, 1) = 7;
  f.height(3, 4) = 500;
  CHECK(v.rgb(3, 4, 1) == 7);
  CHECK(v.height(3, 4) == 500);
  CHECK(f == f);
  kpo::frame g = f;
  g.height(0, 0) = 1;
  CHECK(g != f);
}

TEST_CASE("a frame over user buffers with row padding", "[vision][frame][example]") {
  std::vector<std::uint8_t> rgb(10 * 32, 0);     // 8 px wide, 3 channels, stride 32
  std::vector<std::uint16_t> height(10 * 9, 0);  // 8 px wide, stride 9
  const kpo::frame_view v{kpo::view_u8(rgb.data(), 8, 10, 3, 32),
                          kpo::view_u16(height.data(), 8, 10, 1, 9)};
  CHECK_NOTHROW(kpo::validate_frame(v));
}

TEST_CASE("frame validation names the mismatch", "[vision][frame][error]") {
  const kpo::image_u8 rgb(8, 6, 3);
  const kpo::image_u8 grey(8, 6, 1);
  const kpo::image_u16 h(8, 6, 1);
  const kpo::image_u16 h_small(4, 6, 1);
  const kpo::image_u16 h3(8, 6, 3);
  CHECK_THROWS_WITH(kpo::validate_frame({rgb.view(), h_small.view()}),
                    Contains("8x6") && Contains("4x6"));
  CHECK_THROWS_WITH(kpo::validate_frame({grey.view(), h.view()}),
                    Contains("RGB image has 1 channel"));
  CHECK_THROWS_WITH(kpo::validate_frame({rgb.view(), h3.view()}),
                    Contains("height image has 3 channels"));
  CHECK_THROWS_AS(kpo::validate_frame({kpo::view_u8{}, h.view()}), kpo::invalid_image);
  CHECK_THROWS_AS(kpo::validate_frame({rgb.view(), kpo::view_u16{}}), kpo::invalid_image);
}
