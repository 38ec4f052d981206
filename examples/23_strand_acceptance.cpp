// The vision pipeline's acceptance count on the second generator (docs/vision.md, "The second
// generator"; kpo/testing/strand_images.hpp): N frames of B-spline ropes with designed shallow
// and curved crossings (10–90° between the strands, loops down to 3 rope widths across, bent
// motifs), a width varying by ±10 % along the rope, shading under a tilted light, σ = 1.5 mm
// height noise and 2 % missing depth; every 10th frame also has two strands lying in contact.
// Each goes frame → K-data → P-data and is compared with the ground truth of the drawn
// centreline; for the exact ones, every passage's arc length from the start tip and the
// direction chain's tangent there are compared with the truth's. Prints the counts by crossing
// angle, the position and direction errors, and every failure.
//
//   example_23_strand_acceptance [N] [--png DIR]   (default N = 16, 6 under ASan; docs/vision.md
//                                                  records N = 600)
//
// Exits 0 when no frame is misread (a wrong P-data; a frame may be rejected by name) and nothing
// crashed; the exact rate is reported (docs/vision.md says how far it is from issue 14's 99 %).
#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <iomanip>
#include <iostream>
#include <sstream>
#include <kpo/io/png.hpp>
#include <kpo/kpo.hpp>
#include <kpo/testing/strand_images.hpp>
#include <kpo/vision/pipeline.hpp>
#include <string>
#include <vector>

namespace {

double quantile(std::vector<double> v, double q) {
  if (v.empty()) return 0;
  std::sort(v.begin(), v.end());
  return v[static_cast<std::size_t>(q * static_cast<double>(v.size() - 1))];
}

// Arc length from the start tip to each passage (1..n) of a K-data.
std::vector<double> passage_arcs(const kpo::kdata& k) {
  std::vector<double> out;
  double s = 0;
  for (std::size_t g = 0; g + 1 < k.segments.size(); ++g) {
    const auto& c = k.segments[g].chain;
    for (std::size_t i = 1; i < c.size(); ++i) s += (c[i] - c[i - 1]).norm();
    out.push_back(s);
  }
  return out;
}

}  // namespace

int main(int argc, char** argv) {
#if defined(__SANITIZE_ADDRESS__)
  int n = 6;  // the sanitizer build runs every example as a test, 10x slower
#else
  int n = 16;
#endif
  std::string png_dir;
  for (int a = 1; a < argc; ++a) {
    const std::string arg = argv[a];
    if (arg == "--png" && a + 1 < argc)
      png_dir = argv[++a];
    else
      n = std::atoi(argv[a]);
  }
  kpo::pipeline_workspace ws;
  // Angle bins of the crossings (degrees): frames are binned by their shallowest crossing.
  const std::vector<double> bins{10, 15, 20, 30, 45, 90.01};
  std::vector<int> bin_frames(bins.size() - 1, 0), bin_exact(bins.size() - 1, 0);
  int exact = 0, wrong = 0, rejected = 0, crashed = 0, not_generated = 0;
  int touch_frames = 0, touch_exact = 0, touch_rejected = 0, touch_wrong = 0;
  std::vector<double> dir_err, dir_err_curved, pos_err_w;
  double worst_dir = 0;
  std::string worst_dir_what;
  for (int i = 0; i < n; ++i) {
    kpo::testing::strand_image_config cfg;
    cfg.rope_width = 6 + (i * 7919) % 7;
    cfg.loops = 1 + i % 2;
    cfg.touch = i % 10 == 9;
    // Every other frame draws its designed crossings from the shallow end.
    if (i % 2 == 0) cfg.max_angle = 30;
    const kpo::camera cam = kpo::testing::strand_image_camera(cfg);
    const auto g = kpo::testing::try_strand_image(cfg, 5000 + static_cast<unsigned>(i), cam);
    if (!g) {
      ++not_generated;
      continue;
    }
    if (!png_dir.empty())
      kpo::write_png(png_dir + "/strand_" + std::to_string(i) + ".png", g->image.rgb.view());
    double shallowest = 90;
    for (double a : g->crossing_angle) shallowest = std::min(shallowest, a);
    std::size_t bin = 0;
    while (bin + 2 < bins.size() && shallowest >= bins[bin + 1]) ++bin;
    const bool touch = g->touching;
    if (touch)
      ++touch_frames;
    else
      ++bin_frames[bin];
    std::ostringstream what;
    what << "frame " << i << " (" << g->crossing_angle.size() << " crossings, shallowest "
         << std::fixed << std::setprecision(1) << shallowest << " deg, " << cfg.rope_width
         << " px" << (touch ? ", strands in contact" : "") << ")";
    kpo::pipeline_options opt;
    opt.start = g->truth_kdata.points.front().table;
    try {
      const kpo::kdata k = kpo::extract_kdata(g->image.view(), cam, opt, ws);
      const kpo::pdata p = kpo::kdata_to_pdata(k);
      if (p != g->truth_pdata) {
        ++wrong;
        if (touch) ++touch_wrong;
        std::cout << what.str() << ": WRONG P-data\n" << p << "truth:\n" << g->truth_pdata;
        continue;
      }
      ++exact;
      if (touch)
        ++touch_exact;
      else
        ++bin_exact[bin];
      const auto arcs = passage_arcs(k);
      const double w_m = g->rope_width * cam.meters_per_pixel();
      for (std::size_t q = 0; q < g->passages.size(); ++q) {
        const auto& t = g->passages[q];
        pos_err_w.push_back(std::abs(arcs[q] - t.arc) / w_m);
        const Eigen::Vector2d d = k.segments[q].direction.back();
        const double e =
            std::acos(std::clamp(d.dot(t.tangent), -1.0, 1.0)) * 180 / 3.14159265358979;
        dir_err.push_back(e);
        // "Curved": the rope's bending radius there is under 10 rope widths.
        if (t.curvature * 10 * w_m > 1) dir_err_curved.push_back(e);
        if (e > worst_dir) {
          worst_dir = e;
          worst_dir_what = what.str() + ", passage " + std::to_string(q + 1);
        }
      }
    } catch (const kpo::invalid_input& e) {
      ++rejected;
      if (touch) ++touch_rejected;
      std::cout << what.str() << ": rejected: " << e.what() << "\n";
    } catch (const std::exception& e) {
      ++crashed;
      std::cout << what.str() << ": CRASH: " << e.what() << "\n";
    }
  }
  const int tried = exact + wrong + rejected + crashed;
  const int plain = tried - touch_frames;
  const int plain_exact = exact - touch_exact;
  std::cout << std::setprecision(2) << std::fixed;
  std::cout << "frames " << tried << " (" << not_generated << " not generated): exact " << exact
            << ", wrong " << wrong << ", rejected " << rejected << ", crashed " << crashed << "\n"
            << "without contact: " << plain_exact << "/" << plain << " exact ("
            << (plain ? 100.0 * plain_exact / plain : 0) << " %)\nby shallowest crossing:";
  for (std::size_t b = 0; b + 1 < bins.size(); ++b)
    std::cout << " [" << bins[b] << "," << std::min(90.0, bins[b + 1]) << "): " << bin_exact[b]
              << "/" << bin_frames[b];
  std::cout << "\nstrands in contact: " << touch_frames << " frames, " << touch_exact << " exact, "
            << touch_rejected << " rejected, " << touch_wrong << " wrong\n"
            << "direction at passages (deg): median " << quantile(dir_err, 0.5) << ", 95 % "
            << quantile(dir_err, 0.95) << ", max " << worst_dir << " (" << worst_dir_what
            << "); on curved strands (radius < 10 w, " << dir_err_curved.size()
            << " passages): 95 % " << quantile(dir_err_curved, 0.95) << "\n"
            << "passage arc length (rope widths): median " << quantile(pos_err_w, 0.5) << ", 95 % "
            << quantile(pos_err_w, 0.95) << ", max " << quantile(pos_err_w, 1.0) << "\n";
  const bool ok = crashed == 0 && wrong == 0 && tried > 0;
  return ok ? 0 : 1;
}
