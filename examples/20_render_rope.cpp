// A random rope with four crossings, rendered as a camera would see it, and its exact ground
// truth: writes rope_rgb.png (colour), rope_height.png (16-bit heights, 0.1 mm per unit),
// rope_height_view.png (the heights stretched to 8 bits for viewing), rope_camera.json,
// rope_kdata.json and rope_kdata.svg (the K-data numbered as in the thesis' Fig. 4.1, the lower
// strand broken at each crossing) into the current directory, and prints the P-data.
//
// The files feed the vision pipeline directly:
//   kpo kdata --rgb rope_rgb.png --height rope_height.png --camera rope_camera.json
#include <algorithm>
#include <iostream>
#include <kpo/io.hpp>
#include <kpo/kpo.hpp>
#include <kpo/sim.hpp>

int main() {
  // A top-down camera over a 64 cm × 48 cm table area: 1 mm per pixel, 0.1 mm height units.
  const kpo::camera cam(0.001, Eigen::Vector2d(-0.32, 0.24), 0.0001);
  const int width = 640, height = 480;

  kpo::rope_generator_config rope;
  rope.crossings = 4;
  rope.rope_radius = 0.005;  // a 10 mm rope: 10 px wide
  const kpo::generated_rope g = kpo::generate_rope(cam, width, height, rope, /*seed=*/2005);

  kpo::render_config look;
  look.width = width;
  look.height = height;
  look.height_noise = 0.001;  // 1 mm, like a stereo camera
  look.holes = 12;            // missing depth
  const kpo::rope_renderer renderer(cam, look);
  const kpo::rendered_frame f = renderer.render(g.centreline, /*noise_seed=*/1);

  kpo::write_png("rope_rgb.png", f.image.rgb);
  kpo::write_png("rope_height.png", f.image.height);
  kpo::image_u8 view(width, height, 1);
  const double top = 4 * rope.rope_radius / cam.height_scale();  // an upper strand's top
  for (int y = 0; y < height; ++y)
    for (int x = 0; x < width; ++x)
      view(x, y) = static_cast<std::uint8_t>(std::min(255.0, 255.0 * f.image.height(x, y) / top));
  kpo::write_png("rope_height_view.png", view);
  kpo::write_camera("rope_camera.json", cam);
  kpo::write_json_file("rope_kdata.json", g.truth_kdata);
  kpo::kdata_svg_options svg;
  svg.background_href = "rope_rgb.png";
  kpo::write_kdata_svg("rope_kdata.svg", g.truth_kdata, cam, width, height, svg);

  std::cout << "rope of " << kpo::rope_length(g.truth_kdata) << " m with "
            << g.truth_pdata.crossings() << " crossings, writhe " << g.truth_pdata.writhe()
            << "\nground-truth P-data (ids, sigma, attr):\n"
            << g.truth_pdata;
  for (const kpo::rope_crossing& x : g.crossings)
    std::cout << "crossing at (" << x.point.x() << ", " << x.point.y() << ") m, "
              << x.angle * 180 / 3.14159265358979 << " deg, "
              << (x.first_upper ? "first pass over" : "first pass under") << ", sign "
              << (x.sign > 0 ? '+' : '-') << "\n";
  // The ground truth is consistent by construction; check it like a user would.
  return kpo::kdata_to_pdata(g.truth_kdata) == g.truth_pdata && g.truth_pdata.crossings() == 4 ? 0
                                                                                               : 1;
}
