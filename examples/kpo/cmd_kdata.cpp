// `kpo kdata --rgb F --height F --camera F [--background F] [--mask F] [--start X,Y]
// [--debug DIR] [--json]` (docs/cli.md): one frame to K-data and P-data through the vision
// pipeline (docs/vision.md). With an RGB-D camera file ("model": "pinhole",
// docs/vision.md#rgbd), `--depth F` (16-bit PNG or float PFM) replaces `--height`: the frame
// goes through the RGB-D front end (table plane fit, resampling onto the table grid) first.
//
// Text output: the K-data as comment lines (`#`), then the P-data's three rows, so the output
// is itself a P-data file. JSON: {"kdata": {...}, "pdata": {"sigma": [...], "attr": [...]}}.
// --background F is an RGB PNG of the empty table, or RGB:HEIGHT to give its heights too.
// --start X,Y (metres): the start terminal is the rope end nearest that table point.
// --debug DIR writes the stages as pictures (also when a stage fails, up to that stage).
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <optional>
#include <sstream>
#include <string>
#include <variant>

#include "kpo/geometry/kdata_ops.hpp"
#include "kpo/geometry/kdata_to_pdata.hpp"
#include "kpo/io/json.hpp"
#include "kpo/io/png.hpp"
#include "kpo/io/rgbd_camera_json.hpp"
#include "kpo/io/svg.hpp"
#include "kpo/vision/debug_pictures.hpp"
#include "kpo/vision/pipeline.hpp"
#include "kpo/vision/rgbd_frame.hpp"
#include "tool.hpp"

namespace {

using kpo::tool::usage_error;

constexpr const char* usage_text =
    "usage: kpo kdata --rgb F (--height F | --depth F) --camera F [--background F[:HEIGHT]] "
    "[--mask F] [--start X,Y] [--debug DIR] [--json]";

std::string required(std::vector<std::string>& args, const std::string& name) {
  auto v = kpo::tool::take_option(args, name);
  if (!v) throw usage_error(std::string(name) + " is required; " + usage_text);
  return *v;
}

// The pictures of the stages reached, into `dir`.
nlohmann::ordered_json plane_json(const kpo::rgbd_result& r) {
  const auto& p = r.plane;
  return {{"normal", {p.normal.x(), p.normal.y(), p.normal.z()}},
          {"offset_m", p.offset},
          {"tilt_deg", p.tilt * 180 / 3.141592653589793},
          {"shift_m", p.shift},
          {"rms_residual_m", p.rms},
          {"noise_at_1m_m", p.noise_a},
          {"points", p.points},
          {"inliers", p.inliers}};
}

// The RGB-D front end's pictures: the colour frame, the plane's inliers (grey; other depth red,
// no depth black), the resampled top-down frame and its coverage.
void write_rgbd_debug(const std::string& dir, const kpo::image_u8& rgb, const kpo::rgbd_result& r) {
  namespace fs = std::filesystem;
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec) throw usage_error("--debug: cannot create directory '" + dir + "': " + ec.message());
  const auto path = [&](const char* name) { return (fs::path(dir) / name).string(); };
  kpo::write_png(path("rgbd_colour.png"), rgb.view());
  kpo::image_u8 in(r.inliers.width(), r.inliers.height(), 3);
  for (int y = 0; y < in.height(); ++y)
    for (int x = 0; x < in.width(); ++x) {
      const std::uint8_t v = r.inliers(x, y);
      in(x, y, 0) = v == 255 ? 200 : (v == 128 ? 230 : 0);
      in(x, y, 1) = v == 255 ? 200 : (v == 128 ? 40 : 0);
      in(x, y, 2) = v == 255 ? 200 : (v == 128 ? 40 : 0);
    }
  kpo::write_png(path("rgbd_inliers.png"), in.view());
  kpo::write_png(path("rgbd_top_down.png"), r.top_down.rgb.view());
  kpo::write_png(path("rgbd_top_down_height.png"), r.top_down.height.view());
  kpo::write_png(path("rgbd_coverage.png"), r.coverage.view());
  nlohmann::ordered_json j;
  j["plane"] = plane_json(r);
  j["fill_height_m"] = r.fill_height;
  j["grid"] = {r.top_down.rgb.width(), r.top_down.rgb.height()};
  std::ofstream out(path("rgbd.json"));
  out << j.dump(2) << '\n';
  if (!out) throw usage_error("--debug: cannot write '" + path("rgbd.json") + "'");
}

void write_debug(const std::string& dir, const kpo::frame& f, const kpo::camera& cam,
                 const kpo::pipeline_stages& st, const std::string& error) {
  namespace fs = std::filesystem;
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec) throw usage_error("--debug: cannot create directory '" + dir + "': " + ec.message());
  const auto path = [&](const char* name) { return (fs::path(dir) / name).string(); };
  kpo::write_png(path("frame.png"), f.rgb.view());
  if (!st.mask.empty()) kpo::write_png(path("mask.png"), kpo::picture_mask(f.rgb, st.mask));
  if (!st.skeleton.empty())
    kpo::write_png(path("skeleton.png"), kpo::picture_points(st.mask, st.skeleton, st.points));
  if (!st.merged.points.empty())
    kpo::write_png(path("graph.png"), kpo::picture_graph(st.mask, st.merged));
  if (!st.rope.polyline.empty())
    kpo::write_png(path("trace.png"), kpo::picture_trace(st.mask, st.rope, st.upper));
  if (!st.result.points.empty()) {
    kpo::kdata_svg_options svg;
    svg.background_href = "frame.png";
    kpo::write_kdata_svg(path("kdata.svg"), st.result, cam, f.rgb.width(), f.rgb.height(), svg);
  }
  nlohmann::ordered_json j;
  j["colour_threshold"] = st.thresholds.colour;
  j["height_threshold"] = st.thresholds.height;
  j["height_noise"] = st.thresholds.height_noise;
  j["width_estimate_px"] = st.width_estimate;
  j["rope_width_px"] = st.rope_width;
  j["filled_holes"] = st.cleanup.filled_holes;
  j["removed_blobs"] = st.cleanup.removed_blobs;
  j["blobs"] = st.cleanup.blobs.size();
  j["stage3_points"] = st.points.points.size();
  j["stage4_segments"] = st.segments.segments.size();
  j["stage5_segments"] = st.spurs_removed.segments.size();
  j["stage6_segments"] = st.single.segments.size();
  j["stage7_points"] = st.merged.points.size();
  j["stage7_segments"] = st.merged.segments.size();
  j["crossings"] = st.rope.crossings.size();
  nlohmann::ordered_json hs = nlohmann::ordered_json::array();
  for (std::size_t c = 0; c < st.heights.size(); ++c) {
    const auto& x = st.rope.crossings[c];
    hs.push_back({{"pixel", {x.centre.x(), x.centre.y()}},
                  {"passages", {x.passages[0], x.passages[1]}},
                  {"median_height", {st.heights[c].median[0], st.heights[c].median[1]}},
                  {"samples", {st.heights[c].samples[0], st.heights[c].samples[1]}}});
  }
  j["heights"] = hs;
  if (!error.empty()) j["error"] = error;
  std::ofstream out(path("stages.json"));
  out << j.dump(2) << '\n';
  if (!out) throw usage_error("--debug: cannot write '" + path("stages.json") + "'");
}

void print_text(std::ostream& os, const kpo::kdata& k, const kpo::pdata& p, double width_px) {
  const int n = kpo::passage_count(k);
  os << std::setprecision(6);
  os << "# K-data: " << n << " passages (" << n / 2 << " crossings), rope width " << width_px
     << " px, length " << kpo::rope_length(k) << " m\n";
  os << "# point kind x y (m) u v (px) partner\n";
  for (std::size_t i = 0; i < k.points.size(); ++i) {
    const auto& q = k.points[i];
    static const char* kinds[] = {"start", "end", "upper", "lower"};
    os << "# " << i << ' ' << kinds[static_cast<int>(q.kind)] << ' ' << q.table.x() << ' '
       << q.table.y() << ' ' << q.pixel.x() << ' ' << q.pixel.y() << ' ' << q.partner << '\n';
  }
  os << "# segment chain-points length (m)\n";
  for (std::size_t s = 0; s < k.segments.size(); ++s)
    os << "# " << s + 1 << ' ' << k.segments[s].chain.size() << ' '
       << kpo::segment_length(k.segments[s]) << '\n';
  os << "# P-data (ids, sigma, attr)\n" << p.to_string();
}

int run(kpo::tool::context& ctx) {
  auto& args = ctx.args;
  const bool json = kpo::tool::take_flag(args, "--json");
  const std::string rgb = required(args, "--rgb");
  const auto height = kpo::tool::take_option(args, "--height");
  const auto depth = kpo::tool::take_option(args, "--depth");
  const std::string camera_file = required(args, "--camera");
  const auto background = kpo::tool::take_option(args, "--background");
  const auto mask_file = kpo::tool::take_option(args, "--mask");
  const auto start = kpo::tool::take_option(args, "--start");
  const auto debug = kpo::tool::take_option(args, "--debug");
  kpo::tool::reject_unknown_options(args);
  if (!args.empty()) throw usage_error("unexpected argument '" + args[0] + "'; " + usage_text);
  if (height && depth) throw usage_error("give --height or --depth, not both; " + std::string(usage_text));

  const auto any_camera = kpo::read_any_camera(camera_file);
  kpo::camera cam;
  kpo::frame f;
  std::optional<kpo::rgbd_result> front;  // the RGB-D front end's result
  if (const auto* rc = std::get_if<kpo::rgbd_camera_file>(&any_camera)) {
    if (!depth)
      throw usage_error("--depth is required with an RGB-D camera file (\"model\": \"pinhole\"); " +
                        std::string(usage_text));
    if (background || mask_file)
      throw usage_error("--background and --mask work on top-down frames, not with --depth");
    const kpo::image_u8 colour = kpo::read_png_u8(rgb, kpo::png_channels::rgb);
    const kpo::depth_image d = kpo::read_depth(*depth, rc->camera);
    const kpo::table_grid grid = rc->grid_or_default();
    const kpo::rgbd_view view{colour.view(), d.u16.view(), d.f32.view()};
    try {
      front = kpo::rgbd_to_frame(view, rc->camera, grid);
    } catch (const kpo::invalid_image& e) {
      kpo::detail::raise<kpo::invalid_image>("'" + *depth + "': " + e.what());
    }
    if (debug) write_rgbd_debug(*debug, colour, *front);
    cam = grid.cam;
    f = front->top_down;
  } else {
    if (depth)
      throw usage_error("--depth needs an RGB-D camera file (\"model\": \"pinhole\"); '" +
                        camera_file + "' is a top-down camera: give --height");
    if (!height) throw usage_error("--height is required; " + std::string(usage_text));
    cam = std::get<kpo::camera>(any_camera);
    f = kpo::read_frame(rgb, *height);
  }
  kpo::pipeline_options opt;
  kpo::frame bg;
  if (background) {
    const std::size_t colon = background->find(':');
    if (colon != std::string::npos) {
      bg = kpo::read_frame(background->substr(0, colon), background->substr(colon + 1));
    } else {
      bg.rgb = kpo::read_png_u8(*background, kpo::png_channels::rgb);
      bg.height = kpo::image_u16(bg.rgb.width(), bg.rgb.height());
    }
    opt.background = bg.view();
  }
  kpo::image_u8 mask;
  if (mask_file) {
    mask = kpo::read_png_u8(*mask_file, kpo::png_channels::gray);
    opt.mask = mask.view();
  }
  if (start) opt.start = kpo::tool::parse_start_point(*start);

  // --debug keeps every stage (the ready-made stages_collector); otherwise the text output
  // needs only the rope width, which a one-hook visitor records.
  struct rope_width_visitor : kpo::pipeline_visitor {
    double rope_width = 0;
    void on_skeleton(const kpo::image_u8&, double w) { rope_width = w; }
  };
  kpo::pipeline_workspace ws;
  kpo::kdata k;
  double width_px = 0;
  if (debug) {
    kpo::pipeline_stages st;
    kpo::stages_collector keep(st);
    try {
      k = kpo::extract_kdata(f.view(), cam, opt, ws, keep);
    } catch (const kpo::invalid_input& e) {
      write_debug(*debug, f, cam, st, e.what());
      throw;
    }
    write_debug(*debug, f, cam, st, "");
    width_px = st.rope_width;
  } else {
    rope_width_visitor width;
    k = kpo::extract_kdata(f.view(), cam, opt, ws, width);
    width_px = width.rope_width;
  }
  const kpo::pdata p = kpo::kdata_to_pdata(k);
  if (json) {
    nlohmann::ordered_json j;
    j["kdata"] = nlohmann::json(k);
    j["pdata"] =
        nlohmann::ordered_json{{"sigma", p.sigma_row()}, {"attr", nlohmann::json(p)["attr"]}};
    if (front) {
      j["plane"] = plane_json(*front);
      nlohmann::ordered_json pts = nlohmann::ordered_json::array();
      for (const auto& q : kpo::kdata_points_3d(k, f.view(), cam, 0.25 * width_px * cam.meters_per_pixel()))
        pts.push_back(q ? nlohmann::ordered_json{q->x(), q->y(), q->z()} : nlohmann::ordered_json());
      j["points_3d"] = pts;
    }
    ctx.out << j.dump() << '\n';
  } else {
    if (front) {
      const auto& pl = front->plane;
      ctx.out << std::setprecision(6) << "# table plane: tilt " << pl.tilt * 180 / 3.141592653589793
              << " deg, shift " << pl.shift << " m, RMS residual " << pl.rms * 1000 << " mm, "
              << pl.inliers << " of " << pl.points << " depth points\n";
      ctx.out << "# 3-D points (fitted table frame, m): point x y z\n";
      const auto pts = kpo::kdata_points_3d(k, f.view(), cam, 0.25 * width_px * cam.meters_per_pixel());
      for (std::size_t i = 0; i < pts.size(); ++i) {
        ctx.out << "# " << i;
        if (pts[i])
          ctx.out << ' ' << pts[i]->x() << ' ' << pts[i]->y() << ' ' << pts[i]->z() << '\n';
        else
          ctx.out << " no-data\n";
      }
    }
    print_text(ctx.out, k, p, width_px);
  }
  return kpo::tool::success;
}

const kpo::tool::registrar reg{
    "kdata",
    "--rgb F (--height F | --depth F) --camera F [--background F] [--mask F] [--start X,Y] "
    "[--debug DIR] [--json]  one frame to K-data and P-data (see docs/vision.md)",
    &run};

}  // namespace
