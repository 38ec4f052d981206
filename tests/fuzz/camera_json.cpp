// Fuzzes the camera file reader (`camera_from_json`, behind `read_camera`: `kpo kdata/plan
// --camera`). An accepted camera must round-trip and map pixels to finite table points.
#include "fuzz_support.hpp"
#include "json_common.hpp"
#include "kpo/io/json.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const auto j = kpo::fuzz::parse_json(data, size);
  if (!j) return 0;
  const auto c = kpo::fuzz::accepted([&] { return kpo::camera_from_json(*j); });
  if (!c) return 0;
  KPO_FUZZ_CHECK(kpo::camera_from_json(nlohmann::json::parse(nlohmann::json(*c).dump())) == *c,
                 "camera JSON round trip");
  KPO_FUZZ_CHECK(c->meters_per_pixel() >= kpo::camera_min_meters_per_pixel &&
                     c->meters_per_pixel() <= kpo::camera_max_meters_per_pixel,
                 "meters_per_pixel in its range");
  if (!c->homography()) {
    const Eigen::Vector2d t = c->to_table(Eigen::Vector2d(640.0, 480.0));
    KPO_FUZZ_CHECK(t.allFinite(), "finite table point");
    KPO_FUZZ_CHECK(c->to_pixel(t).allFinite(), "finite pixel");
  }
  return 0;
}
