// Limits on what input can ask for, and the findings of the first fuzzing run (docs/limits.md):
// PNG headers that claim huge images, directories given as files, out-of-range cameras, raw
// bytes in messages, and plan files that must not make reading compute invariants.
#if __has_include(<png.h>) && __has_include(<nlohmann/json.hpp>)
#include <catch2/catch.hpp>
#include <cstdint>
#include <fstream>
#include <string>
#include <vector>

#include "io_fixtures.hpp"
#include "kpo/io/json.hpp"
#include "kpo/io/plan_json.hpp"
#include "kpo/io/png.hpp"
#include "kpo/testing/generators.hpp"

using Catch::Matchers::Contains;
using json = nlohmann::json;

namespace {

// A PNG of the given header and one IDAT chunk holding `idat` (no CRC check is needed to
// reach the size checks: they come right after the header).
std::uint32_t crc32(const std::vector<std::uint8_t>& d, std::size_t from) {
  std::uint32_t c = 0xffffffffu;
  for (std::size_t i = from; i < d.size(); ++i) {
    c ^= d[i];
    for (int k = 0; k < 8; ++k) c = (c >> 1) ^ (0xedb88320u & (0u - (c & 1u)));
  }
  return ~c;
}
void put32(std::vector<std::uint8_t>& d, std::uint32_t v) {
  for (int s = 24; s >= 0; s -= 8) d.push_back(static_cast<std::uint8_t>(v >> s));
}
void chunk(std::vector<std::uint8_t>& out, const char* type,
           const std::vector<std::uint8_t>& body) {
  put32(out, static_cast<std::uint32_t>(body.size()));
  const std::size_t start = out.size();
  out.insert(out.end(), type, type + 4);
  out.insert(out.end(), body.begin(), body.end());
  put32(out, crc32(out, start));
}
std::vector<std::uint8_t> png_claiming(std::uint32_t w, std::uint32_t h, std::uint8_t color) {
  std::vector<std::uint8_t> out = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n'};
  std::vector<std::uint8_t> ihdr;
  put32(ihdr, w);
  put32(ihdr, h);
  ihdr.insert(ihdr.end(), {8, color, 0, 0, 0});
  chunk(out, "IHDR", ihdr);
  chunk(out, "IDAT", {0x78, 0x9c, 0x63, 0x60, 0x00, 0x00, 0x00, 0x02, 0x00, 0x01});  // "\0\0"
  chunk(out, "IEND", {});
  return out;
}

}  // namespace

TEST_CASE("A PNG header claiming a huge image is a named error, not an allocation",
          "[io][png][limits][error]") {
  // Like the fuzzer's 69-byte file: 1000000 x 1000000 pixels passed the old per-side cap and asked
  // image<unsigned char> for a terabyte (std::bad_alloc).
  const std::vector<std::uint8_t> bomb = png_claiming(1000000, 1000000, 0);
  CHECK(bomb.size() < 70);
  CHECK_THROWS_AS(kpo::decode_png_u8(bomb, kpo::png_channels::keep, "bomb.png"),
                  kpo::invalid_image);
  CHECK_THROWS_WITH(kpo::decode_png_u8(bomb, kpo::png_channels::keep, "bomb.png"),
                    Contains("'bomb.png'") && Contains("1000000x1000000") &&
                        Contains("limit of 67108864 pixels"));
  // 20000 x 20000 used to zero-fill about 1 GB before libpng said "Not enough image data".
  CHECK_THROWS_WITH(kpo::decode_png_u16(png_claiming(20000, 20000, 2)),
                    Contains("20000x20000") && Contains("limit"));
  // Within the pixel limit, but the file is far too small to hold the samples it claims.
  CHECK_THROWS_WITH(
      kpo::decode_png_u8(png_claiming(8000, 8000, 2), kpo::png_channels::keep, "x"),
      Contains("8000x8000") && Contains("192000000 bytes of samples") && Contains("cannot hold"));
  // Through a file: the message names it.
  const kpo_test::temp_dir dir;
  const std::string path = dir.file("bomb.png");
  {
    std::ofstream f(path, std::ios::binary);
    f.write(reinterpret_cast<const char*>(bomb.data()), static_cast<std::streamsize>(bomb.size()));
  }
  CHECK_THROWS_WITH(kpo::read_png_u8(path), Contains(path) && Contains("1000000x1000000"));
  // A genuine one-pixel image with the same structure still decodes.
  const kpo::image_u8 one = kpo::decode_png_u8(png_claiming(1, 1, 0));
  CHECK(one.width() == 1);
  CHECK(one(0, 0) == 0);
}

TEST_CASE("An owning image refuses shapes beyond the pixel limit", "[io][image][limits][error]") {
  CHECK_THROWS_WITH(kpo::image_u8(20000, 20000, 3), Contains("limit of"));
  CHECK_THROWS_AS(kpo::image_u16(1 << 21, 1), kpo::invalid_image);
  CHECK_NOTHROW(kpo::image_u8(8192, 1, 1));
  CHECK(kpo::max_image_pixels == 67108864);
}

TEST_CASE("Readers given a directory name it in a kpo error", "[io][json][error]") {
  const kpo_test::temp_dir dir;
  const std::string d = dir.path.string();
  // These let std::ios_base::failure ("basic_filebuf::underflow error") escape.
  CHECK_THROWS_AS(kpo::read_camera(d), kpo::invalid_input);
  CHECK_THROWS_WITH(kpo::read_camera(d), Contains(d) && Contains("read error"));
  CHECK_THROWS_WITH(kpo::read_kdata(d), Contains(d));
  CHECK_THROWS_WITH(kpo::read_pdata_json(d), Contains(d));
  CHECK_THROWS_WITH(kpo::read_plan(d), Contains(d));
  CHECK_THROWS_WITH(kpo::read_json_file(d), Contains(d));
  CHECK_THROWS_AS(kpo::read_png_u8(d), kpo::invalid_image);
  CHECK_THROWS_WITH(kpo::read_camera(dir.file("absent.json")),
                    Contains("absent.json") && Contains("cannot open"));
}

TEST_CASE("A camera outside the physical range is a named error", "[io][json][limits][error]") {
  const Eigen::Vector2d o(0, 0);
  CHECK_THROWS_WITH(kpo::camera(5e-324, o, 0.0001),
                    Contains("meters_per_pixel") && Contains("physical range"));
  CHECK_THROWS_WITH(kpo::camera(1e308, o, 0.0001), Contains("physical range"));
  CHECK_THROWS_WITH(kpo::camera(0.001, o, 1e300), Contains("height_scale"));
  CHECK_THROWS_WITH(kpo::camera(0.001, Eigen::Vector2d(1e300, 0), 0.0001), Contains("origin"));
  CHECK_NOTHROW(kpo::camera(1e-6, o, 1e-9));
  CHECK_NOTHROW(kpo::camera(1.0, o, 1.0));
  json j = {{"meters_per_pixel", 5e-324}, {"origin", {0, 0}}, {"height_scale", 0.0001}};
  CHECK_THROWS_AS(kpo::camera_from_json(j), kpo::invalid_image);
  // A homography whose scale at pixel (0, 0) is absurd is refused the same way.
  json h = {{"height_scale", 0.0001}, {"homography", {{1e-300, 0, 0}, {0, 1e-300, 0}, {0, 0, 1}}}};
  CHECK_THROWS_AS(kpo::camera_from_json(h), kpo::invalid_image);
}

TEST_CASE("Error messages escape raw bytes of the input", "[io][json][error]") {
  const std::string nasty = std::string("\x01\x1b[2J\xff", 6) + std::string(1, '\0') + "z";
  const auto clean = [](const std::string& msg) {
    for (const char c : msg)
      if (static_cast<unsigned char>(c) < 0x20 || static_cast<unsigned char>(c) >= 0x7f)
        return false;
    return true;
  };
  json k = {{"points", json::array({{{"kind", nasty}, {"table", {0, 0}}, {"pixel", {0, 0}}}})},
            {"segments", json::array()}};
  try {
    (void)kpo::kdata_from_json(k);
    FAIL("accepted");
  } catch (const kpo::invalid_input& e) {
    CHECK(clean(e.what()));
    CHECK_THAT(e.what(), Contains("\\x01") && Contains("\\x1b"));
  }
  json c = {{"terminal", nasty}};
  try {
    (void)kpo::cross_from_json(c);
    FAIL("accepted");
  } catch (const kpo::invalid_input& e) {
    CHECK(clean(e.what()));
  }
  const kpo_test::temp_dir dir;
  {
    std::ofstream f(dir.file("bin.json"), std::ios::binary);
    f << "{\"a\": " << nasty << "}";
  }
  try {
    (void)kpo::read_json_file(dir.file("bin.json"));
    FAIL("accepted");
  } catch (const kpo::invalid_input& e) {
    CHECK(clean(e.what()));
  }
}

TEST_CASE("Reading a plan computes no invariants unless asked", "[io][plan][limits]") {
  // The last state is a random 150-crossing rope: its over-closure keeps more crossings than
  // the invariants' limit, so any knot computation while reading would throw.
  const kpo::pdata big = kpo::testing::random_realisable_state(150, 5);
  json j = {{"states", json::array({json(big)})}, {"steps", json::array()}};
  const kpo::plan p = kpo::plan_from_json(j);
  CHECK(p.states.size() == 1);
  CHECK_FALSE(p.knot.has_value());
  CHECK_THROWS_WITH(kpo::plan_from_json(j, {.verify_knot = true}), Contains("limit"));
  // A given knot is taken as written, and checked on request.
  const kpo::pdata overhand = kpo::pdata::parse("1 2 3 4\n3 4 1 2\n4 3 3 4\n");
  json o = {{"states", json::array({json(overhand)})},
            {"steps", json::array()},
            {"knot",
             {{"name", "3_1"},
              {"mirror", false},
              {"jones", {{"1", 1}, {"3", 1}, {"4", -1}}},
              {"alexander", {{"-1", 1}, {"0", -1}, {"1", 1}}},
              {"determinant", 3}}}};
  const kpo::plan q = kpo::plan_from_json(o);
  REQUIRE(q.knot);
  CHECK(q.knot->name == "3_1");
  CHECK(q.knot->determinant == 3);
  CHECK(kpo::plan_from_json(o, {.verify_knot = true}).knot == q.knot);
  o["knot"]["determinant"] = 5;
  CHECK_NOTHROW(kpo::plan_from_json(o));
  CHECK_THROWS_WITH(kpo::plan_from_json(o, {.verify_knot = true}), Contains("determinant"));
  // Without a knot, verify_knot fills it in.
  o.erase("knot");
  const kpo::plan r = kpo::plan_from_json(o, {.verify_knot = true});
  REQUIRE(r.knot);
  CHECK(r.knot->name == "3_1");
}

TEST_CASE("Plan and K-data sizes are checked against their limits", "[io][plan][limits][error]") {
  json steps = json::array();
  json moves = json::array();
  for (std::size_t i = 0; i <= kpo::plan_max_moves_per_step; ++i) moves.push_back("R3 i=1 j=2 k=3");
  steps.push_back({{"moves", moves}, {"cross", nullptr}});
  json j = {{"states", json::array({json(kpo::pdata{}), json(kpo::pdata{})})}, {"steps", steps}};
  CHECK_THROWS_WITH(kpo::plan_from_json(j), Contains("1001 moves") && Contains("limit"));
  // A knot polynomial is stored densely: a huge exponent span is refused, not allocated.
  const kpo::pdata overhand = kpo::pdata::parse("1 2 3 4\n3 4 1 2\n4 3 3 4\n");
  json k = {{"states", json::array({json(overhand)})},
            {"steps", json::array()},
            {"knot",
             {{"jones", {{"-2000000000", 1}, {"2000000000", 1}}},
              {"alexander", {{"0", 1}}},
              {"determinant", 1}}}};
  CHECK_THROWS_WITH(kpo::plan_from_json(k), Contains("beyond the limit"));
  k["knot"]["jones"] = {{"07", 1}};
  CHECK_THROWS_WITH(kpo::plan_from_json(k), Contains("not an integer"));
}
#endif
