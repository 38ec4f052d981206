// Optional: the real photographs' ground-truth masks of the shared data folder's real-rope/ (mBEST
// data set, Choi et al., RA-L 2023, GPL-3.0; read in place, not redistributed). The crossing
// count of every single-rope mask must equal the count in that folder's README (made by eye);
// the two-rope masks must be rejected. No height data: stages 1 (cleanup) to 8 only.
#include <catch2/catch.hpp>
#include <filesystem>
#include <string>
#include <utility>
#include <vector>

#include "data_paths.hpp"
#include "kpo/io/png.hpp"
#include "kpo/vision/pipeline.hpp"

TEST_CASE("real rope masks: crossing counts as the data set's README says",
          "[vision][pipeline][real]") {
  const std::filesystem::path dir = std::filesystem::path(kpo_test::shared_data_dir()) / "real-rope/mbest";
  if (!std::filesystem::exists(dir / "S1_img0_mask.png")) {
    WARN("skipped: " << dir.string() << " is absent");
    return;
  }
  // README of real-rope/: single rope, crossings by eye (ends in the image or at its border).
  const std::vector<std::pair<std::string, int>> single = {
      {"S1_img0", 1},  {"S1_img1", 3},  {"S1_img2", 2},  {"S1_img4", 3},
      {"S1_img7", 2},  {"S1_img10", 2}, {"S1_img12", 2}, {"S1_img13", 2},
      {"S1_img14", 2}, {"S1_img16", 3}, {"S1_img18", 3}, {"S1_img19", 2},
      {"S1_img20", 2}, {"S1_img21", 2}, {"S1_img23", 2}, {"S1_img25", 3}};
  for (const auto& [name, crossings] : single) {
    CAPTURE(name);
    const kpo::image_u8 m =
        kpo::read_png_u8((dir / (name + "_mask.png")).string(), kpo::png_channels::gray);
    const kpo::pipeline_stages st = kpo::trace_mask(m);
    CHECK(static_cast<int>(st.rope.crossings.size()) == crossings);
    CHECK(st.rope_width == Approx(13).margin(4));  // README: ≈ 10–15 px, median ≈ 13
  }
  // Two ropes that cross each other: one blob with four ends.
  for (const char* name : {"S2_img0", "S2_img5"}) {
    CAPTURE(name);
    const kpo::image_u8 m = kpo::read_png_u8((dir / (std::string(name) + "_mask.png")).string(),
                                             kpo::png_channels::gray);
    CHECK_THROWS_WITH(kpo::trace_mask(m), Catch::Contains("more than two rope ends (4)") &&
                                              Catch::Contains("at pixels ("));
  }
}
