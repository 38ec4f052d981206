// The camera model (docs/vision-data.md#camera-file): orthographic mapping, homography, height
// units.
#include "kpo/vision/camera.hpp"

#include <Eigen/Geometry>
#include <catch2/catch.hpp>
#include <cmath>
#include <limits>
#include <random>

using Catch::Matchers::Contains;

TEST_CASE("orthographic mapping follows the camera model", "[vision][camera][example]") {
  const kpo::camera cam(0.002, Eigen::Vector2d(-0.3, 0.5), 0.0001);
  // x = origin_x + s·u, y = origin_y − s·v
  const Eigen::Vector2d t = cam.to_table(Eigen::Vector2d(100, 50));
  CHECK(t.x() == Approx(-0.3 + 0.2));
  CHECK(t.y() == Approx(0.5 - 0.1));
  const Eigen::Vector2d p = cam.to_pixel(t);
  CHECK(p.x() == Approx(100));
  CHECK(p.y() == Approx(50));
  CHECK(cam.scale_at(Eigen::Vector2d(3, 4)) == 0.002);
  CHECK(cam.height_of(120) == Approx(0.012));
  CHECK(cam.height_value(0.012) == 120);
  CHECK(cam.height_value(0.01204) == 120);
  CHECK(cam.height_value(0.01206) == 121);
  CHECK(cam.height_value(-1.0) == 0);
  CHECK(cam.height_value(std::numeric_limits<double>::quiet_NaN()) == 0);
  CHECK(cam.height_value(100.0) == 65535);
  CHECK(kpo::camera{} == kpo::camera{});
  CHECK(kpo::camera{} != cam);
}

TEST_CASE("a homography equal to the orthographic map gives the same mapping",
          "[vision][camera][property]") {
  const double s = 0.0015;
  const Eigen::Vector2d o(0.1, 0.4);
  const kpo::camera ortho(s, o, 0.0002);
  Eigen::Matrix3d h;
  h << s, 0, o.x(), 0, -s, o.y(), 0, 0, 1;
  const kpo::camera homo = kpo::camera::from_homography(h, 0.0002);
  CHECK(homo.meters_per_pixel() == Approx(s));
  CHECK(homo.origin().isApprox(o));
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-50, 700);
  for (int i = 0; i < 100; ++i) {
    const Eigen::Vector2d px(u(rng), u(rng));
    CAPTURE(px.transpose());
    CHECK((ortho.to_table(px) - homo.to_table(px)).norm() < 1e-12);
    CHECK((homo.to_pixel(homo.to_table(px)) - px).norm() < 1e-9);
    CHECK(homo.scale_at(px) == Approx(s));
  }
}

TEST_CASE("a projective homography round-trips and has a local scale",
          "[vision][camera][property]") {
  Eigen::Matrix3d h;
  h << 0.001, 0.0001, -0.2, -0.00005, -0.0011, 0.3, 0.00002, 0.00001, 1.0;
  const kpo::camera cam(0.001, Eigen::Vector2d(-0.2, 0.3), 0.0001, h);
  REQUIRE(cam.homography().has_value());
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> u(0, 640);
  for (int i = 0; i < 100; ++i) {
    const Eigen::Vector2d px(u(rng), u(rng) * 0.75);
    CAPTURE(px.transpose());
    const Eigen::Vector2d t = cam.to_table(px);
    const Eigen::Vector3d q = h * px.homogeneous();
    CHECK((t - q.hnormalized()).norm() < 1e-12);
    CHECK((cam.to_pixel(t) - px).norm() < 1e-8);
    // the local scale is the square root of the area ratio of a small pixel square
    const double e = 1e-3;
    const Eigen::Vector2d a = cam.to_table(px + Eigen::Vector2d(e, 0)) - t;
    const Eigen::Vector2d b = cam.to_table(px + Eigen::Vector2d(0, e)) - t;
    const double area = std::abs(a.x() * b.y() - a.y() * b.x()) / (e * e);
    CHECK(cam.scale_at(px) == Approx(std::sqrt(area)).epsilon(1e-5));
  }
  kpo::camera c2 = cam;
  c2.clear_homography();
  CHECK_FALSE(c2.homography().has_value());
  CHECK(c2.to_table(Eigen::Vector2d(10, 10)).isApprox(Eigen::Vector2d(-0.19, 0.29)));
}

TEST_CASE("bad camera parameters are rejected with the field's name", "[vision][camera][error]") {
  const Eigen::Vector2d o(0, 0);
  CHECK_THROWS_WITH(kpo::camera(0.0, o, 0.001), Contains("meters_per_pixel"));
  CHECK_THROWS_WITH(kpo::camera(-1.0, o, 0.001), Contains("meters_per_pixel"));
  CHECK_THROWS_WITH(kpo::camera(std::nan(""), o, 0.001), Contains("meters_per_pixel"));
  CHECK_THROWS_WITH(kpo::camera(0.001, o, 0.0), Contains("height_scale"));
  CHECK_THROWS_WITH(kpo::camera(0.001, Eigen::Vector2d(std::nan(""), 0), 0.001),
                    Contains("origin"));
  CHECK_THROWS_AS(
      kpo::camera(0.001, Eigen::Vector2d(0, 0), std::numeric_limits<double>::infinity()),
      kpo::invalid_image);
  Eigen::Matrix3d singular;
  singular << 1, 2, 3, 2, 4, 6, 0, 0, 1;
  CHECK_THROWS_WITH(kpo::camera::from_homography(singular, 0.001), Contains("singular"));
  Eigen::Matrix3d nan = Eigen::Matrix3d::Identity();
  nan(0, 1) = std::nan("");
  CHECK_THROWS_WITH(kpo::camera::from_homography(nan, 0.001), Contains("non-finite"));
  Eigen::Matrix3d h = Eigen::Matrix3d::Identity();
  h(2, 0) = 1.0;  // the pixel column u = -1 maps to infinity
  const kpo::camera cam = kpo::camera::from_homography(h, 0.001);
  CHECK_THROWS_WITH(cam.to_table(Eigen::Vector2d(-1, 5)), Contains("infinity"));
}
