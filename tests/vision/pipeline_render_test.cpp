// The whole pipeline (docs/vision.md) on frames from the renderer (kpo/sim) with exact ground
// truth: 0–8 crossings, rope widths 6–20 px, σ = 1 mm height noise, missing-depth holes. The full
// acceptance count (≥ 500 frames) is example 22 (docs/vision.md records it).
#include <catch2/catch.hpp>
#include <string>

#include "kpo/geometry/kdata_ops.hpp"
#include "kpo/geometry/kdata_to_pdata.hpp"
#include "kpo/sim/rope_generator.hpp"
#include "kpo/sim/rope_renderer.hpp"
#include "kpo/vision/pipeline.hpp"

namespace {

#if defined(__SANITIZE_ADDRESS__)
constexpr int frames_per_count = 1;  // the sanitizer build is ~10x slower
#else
constexpr int frames_per_count = 3;
#endif

const kpo::camera& cam() {
  static const kpo::camera c(0.001, Eigen::Vector2d(-0.32, 0.24), 0.0001);
  return c;
}

kpo::render_config look(double height_noise, int holes) {
  kpo::render_config r;
  r.height_noise = height_noise;
  r.holes = holes;
  return r;
}

}  // namespace

TEST_CASE("rendered ropes: P-data equals the ground truth (0-8 crossings, 6-20 px)",
          "[vision][pipeline][render]") {
  const kpo::rope_renderer renderer(cam(), look(0.001, 12));
  kpo::pipeline_workspace ws;
  int frames = 0;
  for (int m = 0; m <= 8; ++m)
    for (int rep = 0; rep < frames_per_count; ++rep) {
      const int i = m * frames_per_count + rep;
      const double width_px = 6 + (i * 7) % 15;  // 6..20
      kpo::rope_generator_config cfg;
      cfg.crossings = m;
      cfg.rope_radius = width_px / 2 * cam().meters_per_pixel();
      const auto g = kpo::try_generate_rope(cam(), 640, 480, cfg, 500 + static_cast<unsigned>(i));
      if (!g) continue;  // too many crossings for so thick a rope in this image
      const kpo::rendered_frame f = renderer.render(g->centreline, 900 + static_cast<unsigned>(i));
      kpo::pipeline_options opt;
      opt.start = g->truth_kdata.points.front().table;
      CAPTURE(m, width_px, i);
      const kpo::kdata k = kpo::extract_kdata(f.image.view(), cam(), opt, ws);
      CHECK(kpo::kdata_to_pdata(k) == g->truth_pdata);
      // Crossings where the truth has them (within a rope width), terminals near the tips.
      const auto& truth = g->truth_kdata;
      REQUIRE(k.points.size() == truth.points.size());
      for (std::size_t p = 0; p < k.points.size(); ++p)
        CHECK((k.points[p].table - truth.points[p].table).norm() < 2 * cfg.rope_radius);
      CHECK(kpo::rope_length(k) == Approx(kpo::rope_length(truth)).epsilon(0.04));
      ++frames;
    }
  CHECK(frames >= 9 * frames_per_count - 3);
}

TEST_CASE("rendered ropes: background frame, no height noise, heavy texture",
          "[vision][pipeline][render]") {
  kpo::render_config textured = look(0.0, 0);
  textured.table_texture = 0.3;
  textured.rgb_noise = 4.0;
  const kpo::rope_renderer renderer(cam(), textured);
  const kpo::frame table = renderer.render_background(5);
  for (const int m : {0, 3, 6}) {
    kpo::rope_generator_config cfg;
    cfg.crossings = m;
    cfg.rope_radius = 0.005;
    const auto g = kpo::generate_rope(cam(), 640, 480, cfg, 70 + static_cast<unsigned>(m));
    const kpo::rendered_frame f = renderer.render(g.centreline, 11);
    kpo::pipeline_options opt;
    opt.start = g.truth_kdata.points.front().table;
    opt.background = table.view();
    CAPTURE(m);
    CHECK(kpo::kdata_to_pdata(kpo::extract_kdata(f.image.view(), cam(), opt)) == g.truth_pdata);
    // The exact mask gives the same answer.
    kpo::pipeline_options with_mask;
    with_mask.start = opt.start;
    with_mask.mask = f.rope_mask.view();
    CHECK(kpo::kdata_to_pdata(kpo::extract_kdata(f.image.view(), cam(), with_mask)) ==
          g.truth_pdata);
  }
}

TEST_CASE("rendered ropes: the start terminal is the end nearest the given point",
          "[vision][pipeline][render]") {
  const kpo::rope_renderer renderer(cam(), look(0.001, 6));
  kpo::rope_generator_config cfg;
  cfg.crossings = 4;
  cfg.rope_radius = 0.005;
  const auto g = kpo::generate_rope(cam(), 640, 480, cfg, 44);
  const kpo::rendered_frame f = renderer.render(g.centreline, 1);
  kpo::pipeline_options opt;
  opt.start = g.truth_kdata.points.back().table;  // the truth's end: traced backwards
  CHECK(kpo::kdata_to_pdata(kpo::extract_kdata(f.image.view(), cam(), opt)) ==
        g.truth_pdata.reversed());
}
