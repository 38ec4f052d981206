// JSON forms of the camera file, P-data and K-data: round trips and errors naming the field.
#if __has_include(<nlohmann/json.hpp>)  // optional dependency: the test is empty without it
#include "kpo/io/json.hpp"

#include <catch2/catch.hpp>
#include <fstream>

#include "../geometry/kdata_fixtures.hpp"
#include "io_fixtures.hpp"
#include "kpo/geometry/centreline.hpp"

using Catch::Matchers::Contains;
using nlohmann::json;

TEST_CASE("camera files round-trip (the camera model)", "[io][json][example]") {
  const json j = json::parse(R"({"meters_per_pixel": 0.0015, "origin": [-0.4, 0.3],
                                 "height_scale": 0.0001, "comment": "ignored"})");
  const kpo::camera cam = j.get<kpo::camera>();
  CHECK(cam.meters_per_pixel() == 0.0015);
  CHECK(cam.origin() == Eigen::Vector2d(-0.4, 0.3));
  CHECK(cam.height_scale() == 0.0001);
  CHECK_FALSE(cam.homography());
  CHECK(json(cam).get<kpo::camera>() == cam);
  CHECK_FALSE(json(cam).contains("homography"));
  Eigen::Matrix3d h;
  h << 0.001, 0.0001, -0.2, -0.00005, -0.0011, 0.3, 0.00002, 0.00001, 1.0;
  const kpo::camera hc(0.001, Eigen::Vector2d(-0.2, 0.3), 0.0001, h);
  const json hj = hc;
  CHECK(hj["homography"].size() == 3);
  CHECK(hj.get<kpo::camera>() == hc);
  // homography only: the nominal scale and origin come from it
  const json only = {{"height_scale", 0.0002}, {"homography", hj["homography"]}};
  const kpo::camera oc = kpo::camera_from_json(only);
  CHECK(oc.origin().isApprox(Eigen::Vector2d(-0.2, 0.3)));
  CHECK(oc.height_scale() == 0.0002);
  const kpo_test::temp_dir dir;
  kpo::write_camera(dir.file("cam.json"), hc);
  CHECK(kpo::read_camera(dir.file("cam.json")) == hc);
}

TEST_CASE("bad camera files name the field", "[io][json][error]") {
  const auto bad = [](const char* text, const std::string& what) {
    CAPTURE(text);
    CHECK_THROWS_AS(kpo::camera_from_json(json::parse(text)), kpo::invalid_image);
    CHECK_THROWS_WITH(kpo::camera_from_json(json::parse(text)), Contains(what));
  };
  bad(R"({"origin": [0, 0], "height_scale": 0.001})", "\"meters_per_pixel\" is missing");
  bad(R"({"meters_per_pixel": 0.001, "height_scale": 0.001})", "\"origin\" is missing");
  bad(R"({"meters_per_pixel": 0.001, "origin": [0, 0]})", "\"height_scale\" is missing");
  bad(R"({"meters_per_pixel": "1", "origin": [0, 0], "height_scale": 0.001})",
      "\"meters_per_pixel\": expected a number, got string");
  bad(R"({"meters_per_pixel": 0.001, "origin": [0], "height_scale": 0.001})", "\"origin\"");
  bad(R"({"meters_per_pixel": 0.001, "origin": [0, "a"], "height_scale": 0.001})", "\"origin\"[1]");
  bad(R"({"meters_per_pixel": -0.001, "origin": [0, 0], "height_scale": 0.001})",
      "meters_per_pixel must be a positive");
  bad(R"({"meters_per_pixel": 0.001, "origin": [0, 0], "height_scale": 0.001,
          "homography": [[1, 0, 0], [0, 1, 0]]})",
      "\"homography\"");
  bad(R"({"meters_per_pixel": 0.001, "origin": [0, 0], "height_scale": 0.001,
          "homography": [[1, 2, 3], [2, 4, 6], [0, 0, 1]]})",
      "singular");
  bad("[1, 2]", "expected a JSON object");
  const kpo_test::temp_dir dir;
  { std::ofstream(dir.file("broken.json")) << R"({"meters_per_pixel": 0.001,)"; }
  CHECK_THROWS_WITH(kpo::read_camera(dir.file("broken.json")),
                    Contains("broken.json") && Contains("malformed JSON"));
  { std::ofstream(dir.file("nos.json")) << R"({"origin": [0, 0], "height_scale": 1})"; }
  CHECK_THROWS_AS(kpo::read_camera(dir.file("nos.json")), kpo::invalid_image);
  CHECK_THROWS_WITH(kpo::read_camera(dir.file("nos.json")),
                    Contains("nos.json") && Contains("meters_per_pixel"));
  CHECK_THROWS_WITH(kpo::read_camera(dir.file("absent.json")), Contains("cannot open"));
}

TEST_CASE("P-data JSON round-trips (the P-data JSON form)", "[io][json][example]") {
  const kpo::pdata p = kpo::pdata::parse("1 2 3 4 5 6\n4 5 6 1 2 3\n3 1 2 4 2 1\n");
  const json j = p;
  CHECK(j.dump() == R"({"attr":[3,1,2,4,2,1],"sigma":[4,5,6,1,2,3]})");
  CHECK(j.get<kpo::pdata>() == p);
  CHECK(json(kpo::pdata{}).get<kpo::pdata>() == kpo::pdata{});
  CHECK(json(kpo::pdata{}).dump() == R"({"attr":[],"sigma":[]})");
}

TEST_CASE("bad P-data JSON names the field or column", "[io][json][error]") {
  const auto bad = [](const char* text, const std::string& what) {
    CAPTURE(text);
    CHECK_THROWS_AS(kpo::pdata_from_json(json::parse(text)), kpo::invalid_pdata);
    CHECK_THROWS_WITH(kpo::pdata_from_json(json::parse(text)), Contains(what));
  };
  bad(R"({"sigma": [2, 1]})", "\"attr\" is missing");
  bad(R"({"sigma": 3, "attr": [1]})", "\"sigma\" is not an array");
  bad(R"({"sigma": [2, 1.5], "attr": [1, 2]})", "\"sigma\"[1] (column 2): expected an integer");
  bad(R"({"sigma": [2, 1], "attr": [1, 1]})", "both upper");
  bad(R"({"sigma": [2, 1], "attr": [1]})", "columns");
}

TEST_CASE("K-data JSON round-trips exactly", "[io][json][example]") {
  for (const kpo::kdata& k : {kpo_test::curl(true), kpo_test::curl(false), kpo_test::arc(7)}) {
    const json j = k;
    CHECK(j["points"].size() == k.points.size());
    CHECK(j["points"][0]["kind"] == "start");
    CHECK(j.get<kpo::kdata>() == k);
    CHECK(json::parse(j.dump()).get<kpo::kdata>() == k);  // through text, bit for bit
  }
  const json j = kpo_test::curl(true);
  CHECK(j["points"][1]["kind"] == "upper");
  CHECK(j["points"][1]["partner"] == 2);
  CHECK(j["segments"][1]["chain"][2] == json::array({3.0, 1.0}));
  // a trefoil with irrational coordinates survives text exactly
  std::vector<Eigen::Vector3d> p;
  for (int i = 0; i <= 300; ++i) {
    const double t = 0.2 + 5.9 * i / 300;
    p.emplace_back(std::sin(t) + 2 * std::sin(2 * t), std::cos(t) - 2 * std::cos(2 * t),
                   -std::sin(3 * t));
  }
  const kpo::kdata tre = kpo::kdata_from_centreline(p);
  const kpo_test::temp_dir dir;
  kpo::write_json_file(dir.file("k.json"), tre, -1);
  CHECK(kpo::read_kdata(dir.file("k.json")) == tre);
  // partner may be omitted for terminals
  json t = kpo_test::arc(3);
  t["points"][0].erase("partner");
  CHECK(t.get<kpo::kdata>() == kpo_test::arc(3));
}

TEST_CASE("bad K-data JSON names the field, point or segment", "[io][json][error]") {
  const json good = kpo_test::curl(true);
  const auto bad = [](const json& j, const std::string& what) {
    CAPTURE(j.dump());
    CHECK_THROWS_AS(kpo::kdata_from_json(j), kpo::invalid_input);
    CHECK_THROWS_WITH(kpo::kdata_from_json(j), Contains(what));
  };
  bad(json::object(), "field \"points\" is missing");
  {
    json j = good;
    j.erase("segments");
    bad(j, "field \"segments\" is missing");
  }
  {
    json j = good;
    j["points"][2]["kind"] = "middle";
    bad(j, "points[2] field \"kind\": expected");
  }
  {
    json j = good;
    j["points"][1].erase("table");
    bad(j, "points[1]: field \"table\" is missing");
  }
  {
    json j = good;
    j["points"][1].erase("partner");
    bad(j, "points[1]: field \"partner\" is missing");
  }
  {
    json j = good;
    j["points"][1]["pixel"] = {1, 2, 3};
    bad(j, "points[1] field \"pixel\"");
  }
  {
    json j = good;
    j["segments"][1]["chain"][2] = "x";
    bad(j, "segments[1] (segment 2) field \"chain\"[2]");
  }
  {
    json j = good;
    j["points"][1]["partner"] = 1;  // structurally fine, semantically not
    bad(j, "K-data point 1: partner 1");
  }
  const kpo_test::temp_dir dir;
  json j = good;
  j["points"][2]["partner"] = 2;
  kpo::write_json_file(dir.file("bad.json"), j);
  CHECK_THROWS_WITH(kpo::read_kdata(dir.file("bad.json")),
                    Contains("bad.json") && Contains("point"));
}
#endif
