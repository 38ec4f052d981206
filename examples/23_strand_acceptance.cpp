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
//   example_23_strand_acceptance [N] [--first F] [--png DIR]
//       (frames F .. F+N-1, default F = 0 and N = 16, 6 under ASan; docs/vision.md records
//       N = 400; with KPO_WHY set in the environment, a misread frame's stage-9 heights are
//       printed)
//
// Also measured on the exact frames: the planning layer's direction fits at the passages
// (docs/planning.md#measuring-parameters) and stage 9's smallest height difference per frame.
//
// Exits 0 when no frame is misread (a wrong P-data; a frame may be rejected by name) and nothing
// crashed; the exact rate is reported (docs/vision.md says how far it is from issue 14's 99 %).
#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <iomanip>
#include <iostream>
#include <kpo/io/png.hpp>
#include <kpo/kpo.hpp>
#include <kpo/planning/detail/rope_curve.hpp>
#include <kpo/planning/object_parameters.hpp>
#include <kpo/testing/strand_images.hpp>
#include <kpo/vision/pipeline.hpp>
#include <sstream>
#include <string>
#include <vector>

namespace {

// Stage 9's heights and the rope width, kept for the lift statistics.
struct lift_keeper : kpo::pipeline_visitor {
  std::vector<kpo::crossing_heights> heights;
  double width = 0;
  void on_skeleton(const kpo::image_u8&, double w) { width = w; }
  void on_heights(const std::vector<kpo::crossing_heights>& h) { heights = h; }
  // The smallest difference of the two strands' median heights over the crossings, in rope
  // widths.
  double min_lift(const kpo::camera& cam) const {
    double m = 1e9;
    for (const auto& h : heights)
      m = std::min(m, std::abs(h.median[0] - h.median[1]) * cam.height_scale() /
                          (width * cam.meters_per_pixel()));
    return m;
  }
};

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
  int first = 0;
  for (int a = 1; a < argc; ++a) {
    const std::string arg = argv[a];
    if (arg == "--png" && a + 1 < argc)
      png_dir = argv[++a];
    else if (arg == "--first" && a + 1 < argc)
      first = std::atoi(argv[++a]);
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
  std::vector<double> lifts;  // per exact frame: the smallest height difference at a crossing (w)
  // The planning layer's direction fits (kpo/planning/detail/rope_curve.hpp) at the passages of
  // the exact frames' K-data: the fixed window and the curvature-following one.
  std::vector<double> fit_fixed, fit_adaptive, fit_fixed_curved, fit_adaptive_curved;
  const kpo::object_parameter_options po;
  double worst_dir = 0;
  std::string worst_dir_what;
  for (int i = first; i < first + n; ++i) {
    const kpo::testing::strand_image_config cfg = kpo::testing::strand_acceptance_config(i);
    const kpo::camera cam = kpo::testing::strand_image_camera(cfg);
    const auto g = kpo::testing::try_strand_image(cfg, kpo::testing::strand_acceptance_seed(i), cam);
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
      lift_keeper lk;
      const kpo::kdata k = kpo::extract_kdata(g->image.view(), cam, opt, ws, lk);
      const kpo::pdata p = kpo::kdata_to_pdata(k);
      if (p != g->truth_pdata) {
        ++wrong;
        if (touch) ++touch_wrong;
        std::cout << what.str() << ": WRONG P-data (smallest lift " << lk.min_lift(cam) << " w)\n"
                  << p << "truth:\n"
                  << g->truth_pdata;
        if (std::getenv("KPO_WHY")) {
          const auto st = kpo::extract_kdata_stages(g->image.view(), cam, opt);
          std::cout << "  width " << st.rope_width << "\n";
          for (std::size_t c = 0; c < st.rope.crossings.size(); ++c) {
            const auto& x = st.rope.crossings[c];
            std::cout << "  crossing " << c << " at (" << x.centre.x() << ", " << x.centre.y()
                      << ") sin " << x.sin_angle << " passages " << x.passages[0] << ","
                      << x.passages[1] << " heights " << st.heights[c].median[0] << " ("
                      << st.heights[c].samples[0] << ") " << st.heights[c].median[1] << " ("
                      << st.heights[c].samples[1] << ")\n";
          }
          for (const auto& t : g->passages)
            std::cout << "  truth passage crossing " << t.crossing << (t.upper ? " over" : " under")
                      << " at pixel " << cam.to_pixel(t.at).transpose() << "\n";
        }
        continue;
      }
      ++exact;
      if (!lk.heights.empty()) lifts.push_back(lk.min_lift(cam));
      if (touch)
        ++touch_exact;
      else
        ++bin_exact[bin];
      const auto arcs = passage_arcs(k);
      const kpo::detail::rope_curve rc(k);
      const double len = rc.length();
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
        const double a = rc.point_arc(static_cast<int>(q) + 1);
        const auto angle = [&](const Eigen::Vector2d& v) {
          return std::acos(std::clamp(v.dot(t.tangent), -1.0, 1.0)) * 180 / 3.14159265358979;
        };
        const double ef =
            angle(rc.fitted_direction(a, po.direction_window * len, po.direction_core * len));
        const double ea =
            angle(rc.adaptive_direction(a, po.direction_window * len, po.direction_min_window * len,
                                        po.direction_core * len, po.direction_max_turn));
        fit_fixed.push_back(ef);
        fit_adaptive.push_back(ea);
        if (t.curvature * 10 * w_m > 1) {
          fit_fixed_curved.push_back(ef);
          fit_adaptive_curved.push_back(ea);
        }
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
            << "planning fits at passages (deg), fixed window: median " << quantile(fit_fixed, 0.5)
            << ", 95 % " << quantile(fit_fixed, 0.95) << ", max " << quantile(fit_fixed, 1.0)
            << ", curved 95 % " << quantile(fit_fixed_curved, 0.95) << " max "
            << quantile(fit_fixed_curved, 1.0) << "; curvature-following: median "
            << quantile(fit_adaptive, 0.5) << ", 95 % " << quantile(fit_adaptive, 0.95) << ", max "
            << quantile(fit_adaptive, 1.0) << ", curved 95 % "
            << quantile(fit_adaptive_curved, 0.95) << " max " << quantile(fit_adaptive_curved, 1.0)
            << "\n"
            << "smallest lift per exact frame (rope widths): min " << quantile(lifts, 0.0)
            << ", 1 % " << quantile(lifts, 0.01) << ", median " << quantile(lifts, 0.5)
            << "; under 0.1 w: "
            << std::count_if(lifts.begin(), lifts.end(), [](double l) { return l < 0.1; })
            << ", 0.15 w: "
            << std::count_if(lifts.begin(), lifts.end(), [](double l) { return l < 0.15; })
            << ", 0.2 w: "
            << std::count_if(lifts.begin(), lifts.end(), [](double l) { return l < 0.2; }) << "\n"
            << "passage arc length (rope widths): median " << quantile(pos_err_w, 0.5) << ", 95 % "
            << quantile(pos_err_w, 0.95) << ", max " << quantile(pos_err_w, 1.0) << "\n";
  const bool ok = crashed == 0 && wrong == 0 && tried > 0;
  return ok ? 0 : 1;
}
