// Fuzzes the vision pipeline (`extract_kdata`: `kpo kdata`, `kpo plan`) on small frames. The
// first byte picks how the rest is read: as raw RGB + height samples (noise, odd shapes), or as
// strokes of rope drawn on a table (so that skeletons, junctions and crossings are reached).
// An accepted frame must give valid K-data with a P-data.
#include <algorithm>
#include <cmath>
#include <cstdint>

#include "fuzz_support.hpp"
#include "kpo/geometry.hpp"
#include "kpo/vision.hpp"

namespace {

void draw_disc(kpo::image_u8& rgb, kpo::image_u16& height, double cx, double cy, double r,
               std::uint16_t h) {
  const int x0 = std::max(0, static_cast<int>(cx - r)),
            x1 = std::min(rgb.width() - 1, static_cast<int>(cx + r) + 1);
  const int y0 = std::max(0, static_cast<int>(cy - r)),
            y1 = std::min(rgb.height() - 1, static_cast<int>(cy + r) + 1);
  for (int y = y0; y <= y1; ++y)
    for (int x = x0; x <= x1; ++x)
      if ((x - cx) * (x - cx) + (y - cy) * (y - cy) <= r * r && height(x, y) <= h) {
        rgb(x, y, 0) = 200;
        rgb(x, y, 1) = 60;
        rgb(x, y, 2) = 40;
        height(x, y) = h;
      }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  kpo::fuzz::byte_reader in(data, size);
  const int mode = in.byte() % 2;
  const int w = 8 + in.byte() % 57, h = 8 + in.byte() % 57;  // 8..64 pixels a side
  kpo::image_u8 rgb(w, h, 3);
  kpo::image_u16 height(w, h, 1);
  if (mode == 0) {
    for (int y = 0; y < h; ++y)
      for (int x = 0; x < w; ++x) {
        for (int c = 0; c < 3; ++c) rgb(x, y, c) = in.byte();
        height(x, y) = static_cast<std::uint16_t>(in.byte() << 4);
      }
  } else {
    for (int y = 0; y < h; ++y)
      for (int x = 0; x < w; ++x) {
        rgb(x, y, 0) = 60;
        rgb(x, y, 1) = 110;
        rgb(x, y, 2) = 70;
      }
    // A polyline of up to 12 points, radius 1..4 px; later points lie higher (crossings).
    const double r = 1.0 + in.byte() % 4;
    const int points = 2 + in.byte() % 11;
    double px = in.byte() % w, py = in.byte() % h;
    for (int i = 1; i < points && in.left() >= 2; ++i) {
      const double qx = in.byte() % w, qy = in.byte() % h;
      const auto hv = static_cast<std::uint16_t>(100 + 20 * i);
      const int steps = 1 + static_cast<int>(std::hypot(qx - px, qy - py) * 2);
      for (int s = 0; s <= steps; ++s) {
        const double t = static_cast<double>(s) / steps;
        draw_disc(rgb, height, px + t * (qx - px), py + t * (qy - py), r, hv);
      }
      px = qx;
      py = qy;
    }
  }
  const kpo::frame_view frame{rgb.view(), height.view()};
  const kpo::camera cam(0.001, Eigen::Vector2d(0.0, 0.0), 0.0001);
  kpo::fuzz::expect_kpo_errors([&] {
    const kpo::kdata k = kpo::extract_kdata(frame, cam);
    kpo::validate_kdata(k);
    (void)kpo::kdata_to_pdata(k);
  });
  return 0;
}
