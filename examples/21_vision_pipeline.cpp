// The vision pipeline (docs/vision.md) on a rendered frame: a random rope with three crossings is
// rendered with 1 mm height noise and missing depth, turned into K-data and P-data, compared
// with the ground truth, and every stage is written as a picture into the current directory
// (vision_mask.png, vision_skeleton.png, vision_graph.png, vision_trace.png, vision_kdata.svg;
// docs/vision.md shows them).
//
// `example_21_vision_pipeline --test-data DIR` also writes the small frames the CLI tests of
// `kpo kdata` use (tests/data/kdata/ was made this way).
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <kpo/io.hpp>
#include <kpo/io/svg.hpp>
#include <kpo/kpo.hpp>
#include <kpo/sim/rope_generator.hpp>
#include <kpo/sim/rope_renderer.hpp>
#include <kpo/vision/debug_pictures.hpp>
#include <kpo/vision/pipeline.hpp>

namespace {

// Frames for tests/data/kdata: one rope (with its background, exact mask and truth from both
// ends) and two separate ropes.
void write_test_data(const std::string& dir) {
  namespace fs = std::filesystem;
  fs::create_directories(dir);
  const auto at = [&](const char* name) { return (fs::path(dir) / name).string(); };
  const kpo::camera cam(0.001, Eigen::Vector2d(-0.12, 0.09), 0.0001);
  const int w = 240, h = 180;
  kpo::render_config look;
  look.width = w;
  look.height = h;
  look.height_noise = 0.001;
  look.holes = 4;
  look.rgb_noise = 1.0;
  const kpo::rope_renderer renderer(cam, look);
  kpo::rope_generator_config cfg;
  cfg.crossings = 2;
  cfg.rope_radius = 0.004;
  const kpo::generated_rope g = kpo::generate_rope(cam, w, h, cfg, 21);
  const kpo::rendered_frame f = renderer.render(g.centreline, 1);
  kpo::write_frame(f.image.view(), at("rope_rgb.png"), at("rope_height.png"));
  const kpo::frame bg = renderer.render_background(2);
  kpo::write_frame(bg.view(), at("table_rgb.png"), at("table_height.png"));
  kpo::write_png(at("rope_mask.png"), f.rope_mask);
  kpo::write_camera(at("camera.json"), cam);
  std::ofstream(at("rope.pdata")) << "# ground truth of rope_*.png, traced from the start\n"
                                  << g.truth_pdata;
  std::ofstream(at("rope_reversed.pdata")) << "# traced from the other end\n"
                                           << g.truth_pdata.reversed();
  const Eigen::Vector2d s = g.truth_kdata.points.front().table;
  const Eigen::Vector2d e = g.truth_kdata.points.back().table;
  std::ofstream(at("rope_ends.txt")) << s.x() << "," << s.y() << "\n"
                                     << e.x() << "," << e.y() << "\n";
  // Two ropes side by side: each generated in its own half of the frame.
  kpo::rope_generator_config two;
  two.crossings = 0;
  two.rope_radius = 0.004;
  // The right half of the frame seen as its own camera: pixel u of it is pixel u + w/2.
  const kpo::camera right(0.001, Eigen::Vector2d(-0.12 + 0.001 * (w / 2), 0.09), 0.0001);
  const auto a = kpo::generate_rope(cam, w / 2, h, two, 5);
  const auto b = kpo::generate_rope(right, w / 2, h, two, 6);
  kpo::rendered_frame fa = renderer.render(a.centreline, 3);
  const kpo::rendered_frame fb2 = renderer.render(b.centreline, 4);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x)
      if (fb2.rope_mask(x, y) != 0) {
        for (int c = 0; c < 3; ++c) fa.image.rgb(x, y, c) = fb2.image.rgb(x, y, c);
        fa.image.height(x, y) = fb2.image.height(x, y);
      }
  kpo::write_frame(fa.image.view(), at("two_ropes_rgb.png"), at("two_ropes_height.png"));
  std::cout << "test data written to " << dir << "\n";
}

}  // namespace

int main(int argc, char** argv) {
  if (argc == 3 && std::strcmp(argv[1], "--test-data") == 0) {
    write_test_data(argv[2]);
    return 0;
  }
  const kpo::camera cam(0.001, Eigen::Vector2d(-0.32, 0.24), 0.0001);
  const int width = 640, height = 480;
  kpo::rope_generator_config rope;
  rope.crossings = 3;
  rope.rope_radius = 0.006;  // 12 px wide
  const kpo::generated_rope g = kpo::generate_rope(cam, width, height, rope, /*seed=*/7);
  kpo::render_config look;
  look.width = width;
  look.height = height;
  look.height_noise = 0.001;  // σ = 1 mm
  look.holes = 12;            // missing depth
  const kpo::rope_renderer renderer(cam, look);
  const kpo::rendered_frame f = renderer.render(g.centreline, /*noise_seed=*/3);

  // The start terminal: the rope end nearest the truth's start (docs/vision.md).
  kpo::pipeline_options opt;
  opt.start = g.truth_kdata.points.front().table;
  const kpo::pipeline_stages st = kpo::extract_kdata_stages(f.image.view(), cam, opt);
  const kpo::pdata p = kpo::kdata_to_pdata(st.result);

  kpo::write_png("vision_frame.png", f.image.rgb);
  kpo::write_png("vision_mask.png", kpo::picture_mask(f.image.rgb, st.mask));
  kpo::write_png("vision_skeleton.png", kpo::picture_points(st.mask, st.skeleton, st.points));
  kpo::write_png("vision_graph.png", kpo::picture_graph(st.mask, st.merged));
  kpo::write_png("vision_trace.png", kpo::picture_trace(st.mask, st.rope, st.upper));
  kpo::kdata_svg_options svg;
  svg.background_href = "vision_frame.png";
  kpo::write_kdata_svg("vision_kdata.svg", st.result, cam, width, height, svg);

  std::cout << "rope width " << st.rope_width << " px (true " << 2 * rope.rope_radius / 0.001
            << "), " << st.points.points.size() << " skeleton points, "
            << st.segments.segments.size() << " traced segments (each twice), "
            << st.merged.points.size() << " points after merging\n";
  for (std::size_t c = 0; c < st.heights.size(); ++c)
    std::cout << "crossing at pixel (" << st.rope.crossings[c].centre.transpose()
              << "): strand heights " << st.heights[c].median[0] << " and "
              << st.heights[c].median[1] << " (0.1 mm)\n";
  std::cout << "P-data from the frame:\n" << p << "ground truth:\n" << g.truth_pdata;
  return p == g.truth_pdata ? 0 : 1;
}
