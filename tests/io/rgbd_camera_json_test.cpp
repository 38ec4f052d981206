// The RGB-D camera file and depth images (kpo/io/rgbd_camera_json.hpp, docs/vision.md#rgbd).
#include "kpo/io/rgbd_camera_json.hpp"

#include <catch2/catch.hpp>
#include <cmath>
#include <fstream>
#include <limits>
#include <numbers>
#include <string>

#include "io_fixtures.hpp"

using Catch::Matchers::Contains;

namespace {

kpo::rgbd_camera_file sample(kpo::depth_format f = kpo::depth_format::uint16) {
  kpo::pinhole_intrinsics k;
  k.width = 1280, k.height = 720, k.fx = 912.25, k.fy = 911.5, k.cx = 640.7, k.cy = 361.2;
  k.k1 = 0.11, k.k2 = -0.2, k.p1 = 0.0004, k.p2 = -0.0007, k.k3 = 0.08;
  const double t = 22 * std::numbers::pi / 180;
  const auto pose = kpo::pinhole_camera::look_at({0.3 * std::sin(t), 0.1, 0.7},
                                                 {0.02, -0.01, 0});
  kpo::rgbd_camera_file out{kpo::pinhole_camera(k, pose, f, 0.0001), std::nullopt};
  out.grid = kpo::table_grid{kpo::camera(0.0008, {-0.2, 0.15}, 0.0001), 500, 375};
  return out;
}

nlohmann::json sample_json() {
  nlohmann::json j;
  kpo::to_json(j, sample());
  return j;
}

}  // namespace

TEST_CASE("RGB-D camera file: written and read back exactly", "[io][rgbd][example]") {
  const kpo_test::temp_dir dir;
  for (const auto f : {kpo::depth_format::uint16, kpo::depth_format::float32}) {
    const kpo::rgbd_camera_file c = sample(f);
    kpo::write_rgbd_camera(dir.file("cam.json"), c);
    const kpo::rgbd_camera_file back = kpo::read_rgbd_camera(dir.file("cam.json"));
    CHECK(back.camera == c.camera);
    REQUIRE(back.grid.has_value());
    CHECK(*back.grid == *c.grid);
    const auto any = kpo::read_any_camera(dir.file("cam.json"));
    CHECK(std::holds_alternative<kpo::rgbd_camera_file>(any));
  }
  // The top-down camera file still reads as before.
  kpo::write_camera(dir.file("top.json"), kpo::camera(0.001, {-0.32, 0.24}, 0.0001));
  const auto top = kpo::read_any_camera(dir.file("top.json"));
  REQUIRE(std::holds_alternative<kpo::camera>(top));
  CHECK(std::get<kpo::camera>(top) == kpo::camera(0.001, {-0.32, 0.24}, 0.0001));
}

TEST_CASE("RGB-D camera file: ROS forms — quaternion pose, four distortion terms",
          "[io][rgbd][example]") {
  nlohmann::json j = sample_json();
  j["pose"].erase("rotation");
  // 180° about x: looking straight down, image y along table −y; ROS order [x, y, z, w].
  j["pose"]["quaternion"] = {1.0, 0.0, 0.0, 0.0};
  j["distortion"] = {0.1, -0.05, 0.001, 0.002};
  j["distortion_model"] = "plumb_bob";
  j.erase("depth");
  j.erase("table_grid");
  const kpo::rgbd_camera_file c = kpo::rgbd_camera_from_json(j);
  CHECK((c.camera.pose().linear() - kpo::pinhole_camera::looking_down(1).linear()).norm() < 1e-12);
  CHECK(c.camera.intrinsics().k3 == 0);
  CHECK(c.camera.intrinsics().p2 == 0.002);
  CHECK(c.camera.format() == kpo::depth_format::uint16);
  CHECK(c.camera.depth_scale() == 0.001);  // millimetres by default
  CHECK_FALSE(c.grid.has_value());
  const kpo::table_grid g = c.grid_or_default();
  CHECK(g.width > 100);
}

TEST_CASE("RGB-D camera file: malformed fields are named", "[io][rgbd][error]") {
  const auto fails = [](nlohmann::json j, const std::string& what) {
    CAPTURE(what);
    CHECK_THROWS_WITH(kpo::rgbd_camera_from_json(j), Contains(what));
    CHECK_THROWS_AS(kpo::rgbd_camera_from_json(j), kpo::invalid_image);
  };
  nlohmann::json j = sample_json();
  j.erase("fx");
  fails(j, "RGB-D camera: field \"fx\" is missing");
  j = sample_json();
  j["width"] = 12.5;
  fails(j, "field \"width\": expected an integer");
  j = sample_json();
  j["cy"] = "middle";
  fails(j, "field \"cy\": expected a number, got string");
  j = sample_json();
  j["model"] = "fisheye";
  fails(j, "field \"model\": expected \"pinhole\"");
  j = sample_json();
  j["distortion"] = {0.1, 0.2, 0.3};
  fails(j, "field \"distortion\": expected an array of 0, 4 or 5 numbers");
  j = sample_json();
  j["distortion_model"] = "equidistant";
  fails(j, "only \"plumb_bob\"");
  j = sample_json();
  j["depth"]["format"] = "int8";
  fails(j, "field \"format\": expected \"uint16\" or \"float32\", got \"int8\"");
  j = sample_json();
  j["depth"]["scale"] = -1;
  fails(j, "depth_scale -1 is not in");
  j = sample_json();
  j["pose"]["translation"] = {0, 0};
  fails(j, "field \"translation\": expected an array of three numbers");
  j = sample_json();
  j["pose"]["quaternion"] = {0, 0, 0, 1};
  fails(j, "give exactly one of \"rotation\" (3x3) and \"quaternion\"");
  j = sample_json();
  j["pose"].erase("rotation");
  j["pose"]["quaternion"] = {0, 0, 0, 2};
  fails(j, "not a unit quaternion");
  j = sample_json();
  j["pose"]["rotation"][1] = {0, 1};
  fails(j, "row 1 is not an array of three numbers");
  j = sample_json();
  j["pose"]["translation"][2] = -0.5;
  fails(j, "the camera is not above the table");
  j = sample_json();
  j["table_grid"]["width"] = 3;
  fails(j, "table grid: 3x375 cells is too small");
  j = sample_json();
  j["table_grid"].erase("height_scale");
  fails(j, "field \"table_grid\": camera: field \"height_scale\" is missing");
  CHECK_THROWS_WITH(kpo::rgbd_camera_from_json(nlohmann::json::array()),
                    Contains("expected a JSON object"));
  // With the file name in front.
  const kpo_test::temp_dir dir;
  j = sample_json();
  j.erase("pose");
  kpo::write_json_file(dir.file("bad.json"), j);
  CHECK_THROWS_WITH(kpo::read_any_camera(dir.file("bad.json")),
                    Contains("bad.json': RGB-D camera: field \"pose\" is missing"));
}

TEST_CASE("depth images: PFM round trip, wrong types and sizes are named", "[io][rgbd][error]") {
  const kpo_test::temp_dir dir;
  kpo::image<float> d(7, 5);
  for (int y = 0; y < 5; ++y)
    for (int x = 0; x < 7; ++x) d(x, y) = 0.5f + 0.01f * static_cast<float>(x + 7 * y);
  d(3, 2) = std::numeric_limits<float>::quiet_NaN();  // no data
  kpo::write_pfm(dir.file("d.pfm"), d.view());
  const kpo::image<float> back = kpo::read_pfm(dir.file("d.pfm"));
  REQUIRE(back.width() == 7);
  REQUIRE(back.height() == 5);
  for (int y = 0; y < 5; ++y)
    for (int x = 0; x < 7; ++x)
      if (x == 3 && y == 2)
        CHECK(std::isnan(back(x, y)));
      else
        CHECK(back(x, y) == d(x, y));
  std::ofstream(dir.file("short.pfm"), std::ios::binary) << "Pf\n7 5\n-1.0\n" << std::string(20, 'x');
  CHECK_THROWS_WITH(kpo::read_pfm(dir.file("short.pfm")), Contains("truncated"));
  std::ofstream(dir.file("colour.pfm"), std::ios::binary) << "PF\n1 1\n-1.0\n" << std::string(12, 'x');
  CHECK_THROWS_WITH(kpo::read_pfm(dir.file("colour.pfm")), Contains("a colour PFM"));
  std::ofstream(dir.file("text.pfm"), std::ios::binary) << "hello";
  CHECK_THROWS_WITH(kpo::read_pfm(dir.file("text.pfm")), Contains("not a PFM file"));
  std::ofstream(dir.file("hdr.pfm"), std::ios::binary) << "Pf\n7 x\n-1.0\n";
  CHECK_THROWS_WITH(kpo::read_pfm(dir.file("hdr.pfm")), Contains("malformed header"));

  kpo::pinhole_intrinsics k;
  k.width = 7, k.height = 5, k.cx = 3, k.cy = 2, k.fx = k.fy = 10;
  const Eigen::Isometry3d down = kpo::pinhole_camera::looking_down(1);
  const kpo::pinhole_camera c16(k, down), c32(k, down, kpo::depth_format::float32);
  CHECK(kpo::read_depth(dir.file("d.pfm"), c32).f32.width() == 7);
  CHECK_THROWS_WITH(kpo::read_depth(dir.file("d.pfm"), c16),
                    Contains("the camera's depth format is uint16"));
  kpo::write_png(dir.file("d16.png"), kpo::image_u16(7, 5, 1, 800).view());
  CHECK(kpo::read_depth(dir.file("d16.png"), c16).u16(2, 2) == 800);
  CHECK_THROWS_WITH(kpo::read_depth(dir.file("d16.png"), c32),
                    Contains("the camera's depth format is float32"));
  kpo::write_png(dir.file("d8.png"), kpo::image_u8(7, 5, 1, 80).view());
  CHECK_THROWS_WITH(kpo::read_depth(dir.file("d8.png"), c16), Contains("has 8-bit samples"));
  kpo::write_png(dir.file("d16c.png"), kpo::image_u16(7, 5, 3, 800).view());
  CHECK_THROWS_WITH(kpo::read_depth(dir.file("d16c.png"), c16), Contains("is a colour PNG"));
  kpo::write_png(dir.file("big.png"), kpo::image_u16(8, 5, 1, 800).view());
  CHECK_THROWS_WITH(kpo::read_depth(dir.file("big.png"), c16),
                    Contains("8x5 but the camera is 7x5"));
}
