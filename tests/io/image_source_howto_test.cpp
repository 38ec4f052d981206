// The how-to of docs/concepts/image-source.md, compiled and run: an ImageSource over a recorded
// demonstration on disk (frame_0_rgb.png, frame_0_height.png, frame_1_…), the kind of source a
// user writes for frames saved by their own camera.
#include <catch2/catch.hpp>
#include <cstdint>
#include <filesystem>
#include <optional>
#include <random>
#include <string>
#include <utility>
#include <vector>

#include "kpo/io/png.hpp"
#include "kpo/vision/concepts.hpp"

namespace {

// --- the model (docs/concepts/image-source.md#writing-your-own) ----------------------------
class png_directory_source {
 public:
  using frame_type = kpo::frame;  // owning: the source hands the frame over

  explicit png_directory_source(std::filesystem::path dir, std::string stem = "frame")
      : dir_(std::move(dir)), stem_(std::move(stem)) {}

  // The next frame, or nullopt when frame_<i>_rgb.png does not exist. A frame whose height
  // image is missing or does not match throws kpo::invalid_image naming the file.
  std::optional<kpo::frame> next() {
    const auto name = [&](const char* kind) {
      return (dir_ / (stem_ + "_" + std::to_string(index_) + "_" + kind + ".png")).string();
    };
    if (!std::filesystem::exists(name("rgb"))) return std::nullopt;
    kpo::frame f = kpo::read_frame(name("rgb"), name("height"));
    ++index_;
    return f;
  }

 private:
  std::filesystem::path dir_;
  std::string stem_;
  int index_ = 0;
};
static_assert(kpo::ImageSource<png_directory_source>);

// --- a generic consumer, as the library's own would be ----------------------------------------
template <kpo::ImageSource S>
std::vector<typename S::frame_type> drain(S& source) {
  std::vector<typename S::frame_type> out;
  while (auto f = source.next()) out.push_back(std::move(*f));
  return out;
}

kpo::frame test_frame(int w, int h, int seed) {
  kpo::frame f{kpo::image_u8(w, h, 3), kpo::image_u16(w, h)};
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      for (int c = 0; c < 3; ++c)
        f.rgb(x, y, c) = static_cast<std::uint8_t>((seed * 31 + x * 7 + y * 13 + c * 50) % 256);
      f.height(x, y) = static_cast<std::uint16_t>(seed * 1000 + x * 11 + y * 101);
    }
  return f;
}

struct temp_dir {
  std::filesystem::path path;
  explicit temp_dir(const std::string& name)
      : path(std::filesystem::temp_directory_path() /
             (name + "_" + std::to_string(std::random_device{}()))) {
    std::filesystem::remove_all(path);
    std::filesystem::create_directories(path);
  }
  ~temp_dir() { std::filesystem::remove_all(path); }
  temp_dir(const temp_dir&) = delete;
  temp_dir& operator=(const temp_dir&) = delete;
};

}  // namespace

TEST_CASE("image source how-to: a directory of PNG frames replays exactly",
          "[io][concepts][example]") {
  temp_dir dir("kpo_image_source_howto");
  std::vector<kpo::frame> written;
  for (int i = 0; i < 3; ++i) {
    written.push_back(test_frame(9 + i, 5, i));
    const std::string base = (dir.path / ("frame_" + std::to_string(i))).string();
    kpo::write_frame(written.back().view(), base + "_rgb.png", base + "_height.png");
  }
  png_directory_source src(dir.path);
  const std::vector<kpo::frame> read = drain(src);
  REQUIRE(read.size() == written.size());
  for (std::size_t i = 0; i < read.size(); ++i) {
    CAPTURE(i);
    CHECK(read[i].rgb == written[i].rgb);
    CHECK(read[i].height == written[i].height);
  }
  CHECK_FALSE(src.next().has_value());  // exhausted stays exhausted
}

TEST_CASE("image source how-to: a missing height image is an error naming the file",
          "[io][concepts][example]") {
  temp_dir dir("kpo_image_source_howto_missing");
  const kpo::frame f = test_frame(6, 4, 1);
  kpo::write_png((dir.path / "frame_0_rgb.png").string(), f.rgb);
  png_directory_source src(dir.path);
  CHECK_THROWS_AS(src.next(), kpo::invalid_image);
  CHECK_THROWS_WITH(src.next(), Catch::Contains("frame_0_height.png"));
}
