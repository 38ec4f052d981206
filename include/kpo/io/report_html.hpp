/// @file
/// The report of one closed-loop run as a single self-contained HTML page (docs/closed-loop.md):
/// the outcome, every observed frame (PNG data URI) with its K-data drawn over it and its
/// P-data, each step's tool path over the frame it was planned on, both arms' joint
/// trajectories as plots, the steps' results and every decision. No external file, script or
/// style sheet: the page opens offline in any browser. Needs libpng (`kpo::png`).
#pragma once

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <fstream>
#include <limits>
#include <span>
#include <string>
#include <vector>

#include "kpo/core/error.hpp"
#include "kpo/execution/run_record.hpp"
#include "kpo/io/png.hpp"

namespace kpo {

/// Options of `report_html`.
struct report_options {
  std::string title = "kpo closed-loop run";
  /// Every `frame_step`-th pixel of a frame goes into the page (1 = full resolution); the
  /// drawings over it keep full precision.
  int frame_step = 2;
  /// Width [CSS px] of a drawn frame and of a joint plot.
  int frame_width = 420;
  int plot_width = 420, plot_height = 180;
};

namespace detail::report {

inline std::string esc(const std::string& s) {
  std::string o;
  o.reserve(s.size());
  for (const char c : s) {
    switch (c) {
      case '&': o += "&amp;"; break;
      case '<': o += "&lt;"; break;
      case '>': o += "&gt;"; break;
      case '"': o += "&quot;"; break;
      case '\'': o += "&#39;"; break;
      default: o += c;
    }
  }
  return o;
}

inline std::string num(double v, int decimals = 2) {
  if (!std::isfinite(v)) return "0";
  if (std::abs(v) < 0.5 * std::pow(10.0, -decimals)) v = 0.0;
  char buf[48];
  std::snprintf(buf, sizeof buf, "%.*f", decimals, v);
  return buf;
}

inline std::string base64(std::span<const std::uint8_t> b) {
  static constexpr char tab[] =
      "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string o;
  o.reserve((b.size() + 2) / 3 * 4);
  std::size_t i = 0;
  for (; i + 2 < b.size(); i += 3) {
    const std::uint32_t v = (std::uint32_t{b[i]} << 16) | (std::uint32_t{b[i + 1]} << 8) | b[i + 2];
    o += tab[(v >> 18) & 63], o += tab[(v >> 12) & 63], o += tab[(v >> 6) & 63], o += tab[v & 63];
  }
  if (i + 1 == b.size()) {
    const std::uint32_t v = std::uint32_t{b[i]} << 16;
    o += tab[(v >> 18) & 63], o += tab[(v >> 12) & 63], o += "==";
  } else if (i + 2 == b.size()) {
    const std::uint32_t v = (std::uint32_t{b[i]} << 16) | (std::uint32_t{b[i + 1]} << 8);
    o += tab[(v >> 18) & 63], o += tab[(v >> 12) & 63], o += tab[(v >> 6) & 63], o += '=';
  }
  return o;
}

// Every `step`-th pixel of `img` (at least 1 × 1).
inline image_u8 subsample(const image_u8& img, int step) {
  const int w = std::max(1, (img.width() + step - 1) / step);
  const int h = std::max(1, (img.height() + step - 1) / step);
  image_u8 o(w, h, img.channels());
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x)
      for (int c = 0; c < img.channels(); ++c)
        o(x, y, c) = img(std::min(x * step, img.width() - 1), std::min(y * step, img.height() - 1), c);
  return o;
}

inline std::string pdata_html(const pdata& p) {
  if (p.empty()) return "<pre class=\"p\">(no crossing)</pre>";
  return "<pre class=\"p\">" + esc(p.to_string()) + "</pre>";
}

// The frame as an SVG in pixel coordinates: the image, the K-data chain (lower strands broken
// open at their crossings is left to kdata_svg; here a line with the crossings marked: filled
// = upper passage), and the tool paths of the steps planned on it.
inline std::string frame_svg(const run_record& r, const observed_frame& f,
                             const report_options& o) {
  if (f.rgb.empty() && f.k.points.empty()) return "<p class=\"warn\">no image kept</p>";
  double w = f.rgb.width(), h = f.rgb.height();
  if (f.rgb.empty()) {  // no image: a box around the K-data
    for (const kpoint& p : f.k.points) w = std::max(w, p.pixel.x() + 20), h = std::max(h, p.pixel.y() + 20);
  }
  const int step = std::max(1, o.frame_step);
  std::string s = "<svg xmlns=\"http://www.w3.org/2000/svg\" viewBox=\"0 0 " + num(w, 0) + " " +
                  num(h, 0) + "\" width=\"" + std::to_string(o.frame_width) + "\" height=\"" +
                  num(o.frame_width * h / std::max(1.0, w), 0) + "\">";
  if (!f.rgb.empty()) {
    const image_u8 img = step > 1 ? subsample(f.rgb, step) : f.rgb;
    s += "<image x=\"0\" y=\"0\" width=\"" + num(w, 0) + "\" height=\"" + num(h, 0) +
         "\" preserveAspectRatio=\"none\" href=\"data:image/png;base64," +
         base64(encode_png(img.view())) + "\"/>";
  } else {
    s += "<rect width=\"100%\" height=\"100%\" fill=\"#eee\"/>";
  }
  const double lw = std::max(2.0, w / 250);
  // K-data: the segments' chains mapped to pixels through the camera when known (the chains
  // are table positions); else the points' pixels joined.
  if (!f.k.points.empty()) {
    std::string pts;
    if (r.cam) {
      for (const ksegment& g : f.k.segments)
        for (const Eigen::Vector2d& t : g.chain) {
          const Eigen::Vector2d px = r.cam->to_pixel(t);
          pts += num(px.x(), 1) + "," + num(px.y(), 1) + " ";
        }
    } else {
      for (const kpoint& p : f.k.points) pts += num(p.pixel.x(), 1) + "," + num(p.pixel.y(), 1) + " ";
    }
    s += "<polyline points=\"" + pts + "\" fill=\"none\" stroke=\"#1f77b4\" stroke-opacity=\"0.7\" stroke-width=\"" +
         num(lw) + "\"/>";
    for (std::size_t i = 0; i < f.k.points.size(); ++i) {
      const kpoint& p = f.k.points[i];
      const bool upper = p.kind == point_kind::upper;
      const bool tip = i == 0 || i + 1 == f.k.points.size();
      s += "<circle cx=\"" + num(p.pixel.x(), 1) + "\" cy=\"" + num(p.pixel.y(), 1) + "\" r=\"" +
           num(2.2 * lw) + "\" fill=\"" + (tip ? "#2ca02c" : upper ? "#d62728" : "white") +
           "\" stroke=\"#d62728\" stroke-width=\"" + num(lw / 2) + "\"/>";
      s += "<text x=\"" + num(p.pixel.x() + 3 * lw, 1) + "\" y=\"" + num(p.pixel.y() - 3 * lw, 1) +
           "\" font-size=\"" + num(7 * lw) + "\" fill=\"#000\">" + std::to_string(i) + "</text>";
    }
  }
  // The tool paths of the steps planned on this frame.
  if (r.cam) {
    static constexpr const char* colours[] = {"#ff7f0e", "#9467bd", "#8c564b", "#e377c2", "#17becf"};
    int c = 0;
    for (const executed_step& st : r.steps) {
      if (st.frame_before != f.index || st.path.empty()) continue;
      std::string pts;
      for (const Eigen::Vector3d& t : st.path) {
        const Eigen::Vector2d px = r.cam->to_pixel(t.head<2>());
        pts += num(px.x(), 1) + "," + num(px.y(), 1) + " ";
      }
      s += "<polyline points=\"" + pts + "\" fill=\"none\" stroke=\"" + colours[c % 5] +
           "\" stroke-width=\"" + num(lw) + "\" stroke-dasharray=\"" + num(3 * lw) + "," +
           num(1.5 * lw) + "\"><title>" + esc(st.move) + "</title></polyline>";
      ++c;
    }
  }
  return s + "</svg>";
}

// One arm's joint trajectory: the seven (or however many) joints against time.
inline std::string trajectory_svg(const joint_trajectory& t, const std::string& arm,
                                  const report_options& o) {
  if (t.q.empty() || t.time.size() != t.q.size())
    return "<p class=\"muted\">" + esc(arm) + ": no motion</p>";
  const double W = o.plot_width, H = o.plot_height, l = 40, rt = 60, tp = 16, bt = 24;
  double qmin = std::numeric_limits<double>::infinity(), qmax = -qmin;
  for (const Eigen::VectorXd& q : t.q)
    for (Eigen::Index j = 0; j < q.size(); ++j)
      if (std::isfinite(q(j))) qmin = std::min(qmin, q(j)), qmax = std::max(qmax, q(j));
  if (!(qmax > qmin)) qmin -= 1, qmax += 1;
  const double t0 = t.time.front(), t1 = std::max(t.time.back(), t0 + 1e-9);
  const auto X = [&](double v) { return l + (W - l - rt) * (v - t0) / (t1 - t0); };
  const auto Y = [&](double v) { return tp + (H - tp - bt) * (qmax - v) / (qmax - qmin); };
  std::string s = "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" + num(W, 0) + "\" height=\"" +
                  num(H, 0) + "\" viewBox=\"0 0 " + num(W, 0) + " " + num(H, 0) +
                  "\" font-size=\"10\"><rect x=\"" + num(l) + "\" y=\"" + num(tp) + "\" width=\"" +
                  num(W - l - rt) + "\" height=\"" + num(H - tp - bt) +
                  "\" fill=\"#fafafa\" stroke=\"#999\"/>";
  s += "<text x=\"" + num(l) + "\" y=\"11\">" + esc(arm) + " arm, joints [rad] against time [s]</text>";
  for (int k = 0; k <= 4; ++k) {
    const double v = qmin + (qmax - qmin) * k / 4, tt = t0 + (t1 - t0) * k / 4;
    s += "<text x=\"2\" y=\"" + num(Y(v) + 3) + "\">" + num(v) + "</text>";
    s += "<text x=\"" + num(X(tt) - 8) + "\" y=\"" + num(H - 8) + "\">" + num(tt, 1) + "</text>";
  }
  static constexpr const char* colours[] = {"#1f77b4", "#ff7f0e", "#2ca02c", "#d62728",
                                            "#9467bd", "#8c564b", "#e377c2", "#7f7f7f"};
  const Eigen::Index joints = t.q.front().size();
  for (Eigen::Index j = 0; j < joints; ++j) {
    std::string pts;
    for (std::size_t k = 0; k < t.q.size(); ++k)
      if (t.q[k].size() > j && std::isfinite(t.q[k](j)))
        pts += num(X(t.time[k]), 1) + "," + num(Y(t.q[k](j)), 1) + " ";
    const char* col = colours[static_cast<std::size_t>(j) % 8];
    s += "<polyline points=\"" + pts + "\" fill=\"none\" stroke=\"" + col + "\" stroke-width=\"1.5\"/>";
    s += "<text x=\"" + num(W - rt + 6) + "\" y=\"" + num(tp + 12.0 * static_cast<double>(j) + 8) +
         "\" fill=\"" + col + "\">q" + std::to_string(j + 1) + "</text>";
  }
  return s + "</svg>";
}

}  // namespace detail::report

/// The report of run `r` as one self-contained HTML page (docs/closed-loop.md#report).
/// @throws invalid_image if a kept frame cannot be encoded as PNG.
[[nodiscard]] inline std::string report_html(const run_record& r, const report_options& o = {}) {
  using namespace detail::report;
  const run_outcome& out = r.outcome;
  std::string s =
      "<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\"><title>" + esc(o.title) +
      "</title><style>body{font-family:sans-serif;margin:1.5em;max-width:1400px}"
      "figure{display:inline-block;vertical-align:top;margin:0 1em 1em 0}"
      "pre.p{font-size:11px;background:#f4f4f4;padding:4px;margin:2px 0;overflow-x:auto;max-width:420px}"
      "table{border-collapse:collapse;font-size:12px}td,th{border:1px solid #ccc;padding:3px 6px;"
      "vertical-align:top;text-align:left}.ok{color:#1a7f1a;font-weight:bold}"
      ".bad{color:#b00;font-weight:bold}.muted{color:#777}.warn{color:#b60}"
      "</style></head><body>\n<h1>" + esc(o.title) + "</h1>\n";
  s += "<section id=\"outcome\"><h2>Outcome</h2><p class=\"" + std::string(out.success ? "ok" : "bad") +
       "\">" + (out.success ? "tied" : (out.attempted ? "not tied" : "not attempted")) + "</p><p>";
  s += "demonstrated knot: <b>" + esc(out.target_knot.empty() ? "?" : out.target_knot) +
       "</b>; final knot (over-closure of the last observed frame): <b>" +
       esc(out.final_knot.empty() ? "unknown" : out.final_knot) + "</b><br>" + esc(out.message) +
       "<br>" + std::to_string(r.frames.size()) + " frames, " + std::to_string(r.steps.size()) +
       " executed steps, " + std::to_string(r.decisions.size()) + " decisions</p>";
  s += "final P-data:" + pdata_html(out.final_p) + "</section>\n";

  s += "<section id=\"frames\"><h2>Observed frames</h2><p class=\"muted\">Blue: the K-data read "
       "from the frame; red dots: upper passages, white: lower, green: the terminals; dashed: the "
       "tool path of each step planned on the frame.</p>\n";
  for (const observed_frame& f : r.frames) {
    s += "<figure id=\"frame" + std::to_string(f.index) + "\">" + frame_svg(r, f, o) +
         "<figcaption>frame " + std::to_string(f.index);
    if (std::isfinite(f.time)) s += ", t = " + num(f.time) + " s";
    s += "<br>";
    if (!f.vision_error.empty())
      s += "<span class=\"bad\">vision failed: " + esc(f.vision_error) + "</span>";
    else
      s += "P-data (" + std::to_string(f.p.crossings()) + " crossings):" + pdata_html(f.p);
    s += "</figcaption></figure>\n";
  }
  s += "</section>\n<section id=\"steps\"><h2>Steps</h2>\n";
  for (std::size_t i = 0; i < r.steps.size(); ++i) {
    const executed_step& st = r.steps[i];
    s += "<div class=\"step\" id=\"step" + std::to_string(i + 1) + "\"><h3>" + std::to_string(i + 1) +
         ". plan step " + std::to_string(st.plan_step) +
         (st.replanned ? " (replanned move)" : "") +
         (st.attempt > 0 ? ", retry " + std::to_string(st.attempt) : "") + ": " + esc(st.move) +
         " <span class=\"" + (st.matched ? "ok" : "bad") + "\">" + esc(to_string(st.status)) +
         "</span></h3>";
    s += "<table><tr><th>policy</th><td>" + esc(st.policy) + "</td></tr><tr><th>frames</th><td>" +
         std::to_string(st.frame_before) + " → " + std::to_string(st.frame_after) +
         "</td></tr><tr><th>commands</th><td>";
    for (const std::string& c : st.commands) s += esc(c) + "<br>";
    s += "</td></tr><tr><th>expected</th><td>" + pdata_html(st.expected) +
         "</td></tr><tr><th>observed</th><td>" +
         (st.observed ? pdata_html(*st.observed) : std::string("<span class=\"muted\">nothing</span>")) +
         "</td></tr>";
    if (!st.failure.empty()) s += "<tr><th>failure</th><td class=\"bad\">" + esc(st.failure) + "</td></tr>";
    s += "</table>" + trajectory_svg(st.trajectories[0], "main", o) +
         trajectory_svg(st.trajectories[1], "helper", o) + "</div>\n";
  }
  s += "</section>\n<section id=\"decisions\"><h2>Decisions</h2>";
  if (r.decisions.empty()) s += "<p class=\"muted\">none: the plan was followed</p>";
  s += "<ol>";
  for (const run_decision& d : r.decisions)
    s += "<li>step " + std::to_string(d.plan_step) + ": " + esc(d.text) + "</li>";
  s += "</ol></section>\n</body></html>\n";
  return s;
}

/// Writes `report_html(r, o)` to `path`.
/// @throws invalid_input naming the file if it cannot be written.
inline void write_report_html(const std::string& path, const run_record& r,
                              const report_options& o = {}) {
  const std::string page = report_html(r, o);
  std::ofstream f(path, std::ios::binary);
  if (!f || !(f << page) || !f.flush())
    detail::raise<invalid_input>("write_report_html: cannot write '" + path + "'");
}

}  // namespace kpo
