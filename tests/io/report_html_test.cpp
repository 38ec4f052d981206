// The closed-loop report page (kpo/io/report_html.hpp) from a run record filled in by hand:
// self-contained (every image a data URI that decodes back to the frame), one figure per frame,
// both arms' plots, text escaped; rendered by headless Chromium when it is installed.
#include "kpo/io/report_html.hpp"

#include <catch2/catch.hpp>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "../geometry/kdata_fixtures.hpp"
#include "kpo/geometry/kdata_to_pdata.hpp"

namespace {

int count(const std::string& s, const std::string& what) {
  int n = 0;
  for (std::size_t p = s.find(what); p != std::string::npos; p = s.find(what, p + 1)) ++n;
  return n;
}

std::vector<std::uint8_t> unbase64(const std::string& s) {
  const std::string tab = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::vector<std::uint8_t> out;
  std::uint32_t v = 0;
  int bits = 0;
  for (const char c : s) {
    if (c == '=') break;
    const std::size_t k = tab.find(c);
    REQUIRE(k != std::string::npos);
    v = (v << 6) | static_cast<std::uint32_t>(k);
    bits += 6;
    if (bits >= 8) {
      bits -= 8;
      out.push_back(static_cast<std::uint8_t>((v >> bits) & 0xff));
    }
  }
  return out;
}

kpo::joint_trajectory ramp(int samples, double t_end, double phase) {
  kpo::joint_trajectory t;
  for (int k = 0; k < samples; ++k) {
    const double u = static_cast<double>(k) / (samples - 1);
    t.time.push_back(u * t_end);
    Eigen::VectorXd q(7);
    for (int j = 0; j < 7; ++j) q(j) = std::sin(phase + j + 3 * u);
    t.q.push_back(q);
  }
  return t;
}

// A run of two frames and one step, as an executor would record it, with a curl's K-data.
kpo::run_record hand_record() {
  kpo::run_record r;
  r.cam = kpo::camera(0.01, Eigen::Vector2d(-0.5, 2.0), 0.001);  // the curl spans 0..3 m
  for (std::size_t i = 0; i < 2; ++i) {
    kpo::observed_frame f;
    f.index = i;
    f.time = 1.5 * static_cast<double>(i);
    f.rgb = kpo::image_u8(301, 251, 3);
    for (int y = 0; y < 251; ++y)
      for (int x = 0; x < 301; ++x)
        for (int c = 0; c < 3; ++c) f.rgb(x, y, c) = static_cast<std::uint8_t>((x + 2 * y + 50 * c) % 256);
    f.k = kpo_test::curl(i == 0);
    f.p = kpo::kdata_to_pdata(f.k);
    r.frames.push_back(f);
  }
  kpo::executed_step s;
  s.plan_step = 1;
  s.move = "Ce s=1 terminal=over sign=+";
  s.policy = "thesis grasp, free yaw";
  s.frame_before = 0;
  s.frame_after = 1;
  s.commands = {"grasp_rope main (0.5, 0.1, 0.004, 0)", "release_rope main"};
  for (int k = 0; k <= 20; ++k) s.path.emplace_back(0.5 + 0.05 * k, 1.0 + 0.02 * k, 0.1);
  s.trajectories[0] = ramp(40, 6.0, 0.0);
  s.expected = r.frames[1].p;
  s.observed = r.frames[1].p;
  s.status = kpo::step_outcome::matched;
  s.matched = true;
  r.steps.push_back(s);
  r.decisions.push_back({1, "observed <b>&</b> differs: searching"});
  r.outcome.success = true;
  r.outcome.final_p = r.frames[1].p;
  r.outcome.final_knot = "0_1";
  r.outcome.target_knot = "0_1";
  r.outcome.message = "plan completed";
  return r;
}

}  // namespace

TEST_CASE("report page: self-contained, every frame with its P-data, path and plots", "[io][report]") {
  const kpo::run_record r = hand_record();
  kpo::report_options o;
  o.frame_step = 2;
  const std::string page = kpo::report_html(r, o);
  CHECK(page.rfind("<!DOCTYPE html>", 0) == 0);
  CHECK(page.find("</html>") != std::string::npos);
  // Nothing outside the page: no script, no linked file, the only URL the SVG namespace.
  CHECK(page.find("<script") == std::string::npos);
  CHECK(page.find("src=") == std::string::npos);
  CHECK(count(page, "http") == count(page, "http://www.w3.org/2000/svg"));
  CHECK(count(page, "<figure") == 2);
  // Each frame's image decodes back to the frame, every second pixel.
  const std::string key = "data:image/png;base64,";
  std::size_t at = page.find(key);
  int images = 0;
  while (at != std::string::npos) {
    const std::size_t end = page.find('"', at);
    const kpo::image_u8 img = kpo::decode_png_u8(unbase64(page.substr(at + key.size(), end - at - key.size())));
    CHECK(img.width() == 151);
    CHECK(img.height() == 126);
    CHECK(img(10, 20, 1) == r.frames[0].rgb(20, 40, 1));
    ++images;
    at = page.find(key, end);
  }
  CHECK(images == 2);
  // The P-data of both frames, the step's path and its two plots (the helper did not move).
  CHECK(page.find(r.frames[0].p.to_string()) != std::string::npos);
  CHECK(page.find("stroke-dasharray") != std::string::npos);
  CHECK(count(page, "main arm, joints") == 1);
  CHECK(page.find("helper: no motion") != std::string::npos);
  // Text is escaped.
  CHECK(page.find("observed &lt;b&gt;&amp;&lt;/b&gt; differs") != std::string::npos);
  CHECK(page.find("<b>&</b>") == std::string::npos);
  CHECK(page.find(">tied<") != std::string::npos);
}

TEST_CASE("report page: a run without images or camera still draws", "[io][report]") {
  kpo::run_record r = hand_record();
  r.cam.reset();
  for (auto& f : r.frames) f.rgb = {};
  r.frames[1].vision_error = "no rope in the frame";
  r.outcome = {};
  r.outcome.attempted = false;
  const std::string page = kpo::report_html(r);
  CHECK(page.find("data:image") == std::string::npos);
  CHECK(page.find("vision failed: no rope in the frame") != std::string::npos);
  CHECK(page.find("not attempted") != std::string::npos);
}

TEST_CASE("report page: headless Chromium loads it without errors", "[io][report]") {
  const char* chromium = "/usr/bin/chromium";
  if (!std::filesystem::exists(chromium)) {
    WARN("skipped: " << chromium << " is not installed");
    return;
  }
  namespace fs = std::filesystem;
  const fs::path dir = fs::temp_directory_path() / ("kpo_report_" + std::to_string(std::rand()));
  fs::create_directories(dir / "profile");
  const fs::path page = dir / "report.html", dom = dir / "dom.html", log = dir / "log.txt";
  kpo::write_report_html(page.string(), hand_record());
  const std::string cmd = std::string(chromium) +
                          " --headless --no-sandbox --disable-gpu --disable-background-networking"
                          " --disable-component-update --disable-sync --no-first-run"
                          " --user-data-dir=" + (dir / "profile").string() +
                          " --dump-dom file://" + page.string() + " >" + dom.string() + " 2>" +
                          log.string();
  const int rc = std::system(cmd.c_str());
  std::ifstream in(dom);
  std::stringstream ss;
  ss << in.rdbuf();
  std::ifstream lg(log);
  std::stringstream ls;
  ls << lg.rdbuf();
  INFO(ls.str());
  CHECK(rc == 0);
  // The parsed document has every section and figure, and the console reported no error.
  CHECK(ss.str().find("id=\"decisions\"") != std::string::npos);
  CHECK(count(ss.str(), "<figure") == 2);
  CHECK(ls.str().find("ERROR:CONSOLE") == std::string::npos);
  fs::remove_all(dir);
}
