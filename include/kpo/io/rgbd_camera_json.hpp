/// @file
/// The RGB-D camera file (docs/vision.md#rgbd-camera-file) in JSON, both directions, a reader
/// that takes either camera file (`read_any_camera`), and depth images: 16-bit PNG or a
/// 32-bit float PFM (link `kpo::json` and `kpo::png`).
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <nlohmann/json.hpp>
#include <optional>
#include <sstream>
#include <string>
#include <variant>
#include <vector>

#include "kpo/core/error.hpp"
#include "kpo/io/json.hpp"
#include "kpo/io/png.hpp"
#include "kpo/vision/pinhole_camera.hpp"
#include "kpo/vision/rgbd_frame.hpp"

namespace kpo {

/// What an RGB-D camera file holds: the camera and, optionally, the table grid to resample on
/// (without one, `default_table_grid`).
struct rgbd_camera_file {
  pinhole_camera camera;
  std::optional<table_grid> grid;
  /// The grid to use: the file's, or `default_table_grid(camera)`.
  [[nodiscard]] table_grid grid_or_default() const {
    return grid ? *grid : default_table_grid(camera);
  }
};

namespace detail {
inline nlohmann::json matrix_json(const Eigen::Matrix3d& m) {
  nlohmann::json rows = nlohmann::json::array();
  for (int r = 0; r < 3; ++r) rows.push_back({m(r, 0), m(r, 1), m(r, 2)});
  return rows;
}
}  // namespace detail

/// The file form (docs/vision.md#rgbd-camera-file):
/// `{"model": "pinhole", "width": W, "height": H, "fx", "fy", "cx", "cy",
///   "distortion": [k1, k2, p1, p2, k3], "depth": {"format": "uint16", "scale": 0.001} or
///   {"format": "float32"}, "pose": {"rotation": [[…], […], […]], "translation": [x, y, z]},
///   "table_grid": {"meters_per_pixel", "origin", "height_scale", "width", "height"}}`.
inline void to_json(nlohmann::json& j, const rgbd_camera_file& f) {
  const pinhole_camera& c = f.camera;
  const pinhole_intrinsics& k = c.intrinsics();
  j = nlohmann::json{{"model", "pinhole"},
                     {"width", k.width},
                     {"height", k.height},
                     {"fx", k.fx},
                     {"fy", k.fy},
                     {"cx", k.cx},
                     {"cy", k.cy},
                     {"distortion", {k.k1, k.k2, k.p1, k.p2, k.k3}}};
  if (c.format() == depth_format::uint16)
    j["depth"] = {{"format", "uint16"}, {"scale", c.depth_scale()}};
  else
    j["depth"] = {{"format", "float32"}};
  const Eigen::Vector3d t = c.pose().translation();
  j["pose"] = {{"rotation", detail::matrix_json(c.pose().linear())},
               {"translation", {t.x(), t.y(), t.z()}}};
  if (f.grid) {
    nlohmann::json g = f.grid->cam;
    g["width"] = f.grid->width;
    g["height"] = f.grid->height;
    j["table_grid"] = g;
  }
}

/// True if `j` is an RGB-D camera file (`"model": "pinhole"`), false for the orthographic form.
/// @throws invalid_image for a "model" other than "pinhole".
[[nodiscard]] inline bool is_rgbd_camera_json(const nlohmann::json& j) {
  if (!j.is_object()) return false;
  const auto it = j.find("model");
  if (it == j.end()) return false;
  if (it->is_string() && it->get_ref<const std::string&>() == "pinhole") return true;
  detail::raise<invalid_image>("camera: field \"model\": expected \"pinhole\" (an RGB-D camera) "
                               "or no model (the top-down camera), got " +
                               detail::json_quote(*it));
}

/// Parses an RGB-D camera file object. Required: "model", "width", "height", "fx", "fy", "cx",
/// "cy", "pose" (with "translation" and either "rotation", a 3×3 matrix, or "quaternion"
/// [x, y, z, w] as ROS writes it). Optional: "distortion" (0, 4 or 5 numbers, OpenCV order;
/// default none), "distortion_model" ("plumb_bob" or "radtan" if given), "depth" (default
/// uint16 with scale 0.001 = millimetres), "table_grid". Unknown fields are ignored.
/// @throws invalid_image naming the missing or malformed field, or a bad value.
[[nodiscard]] inline rgbd_camera_file rgbd_camera_from_json(const nlohmann::json& j) {
  using E = invalid_image;
  const std::string w = "RGB-D camera";
  if (!j.is_object()) detail::raise<E>(w + ": expected a JSON object, got " + j.type_name());
  (void)is_rgbd_camera_json(j);
  if (!j.contains("model")) detail::raise<E>(w + ": field \"model\" is missing");
  const auto field = [&](const nlohmann::json& o, const std::string& where, const char* key) -> const nlohmann::json& {
    return detail::json_field<E>(o, where, key);
  };
  const auto num = [&](const nlohmann::json& o, const std::string& where, const char* key) {
    return detail::json_number<E>(field(o, where, key), where + " field \"" + key + "\"");
  };
  pinhole_intrinsics k;
  k.width = detail::json_int<E>(field(j, w, "width"), w + " field \"width\"");
  k.height = detail::json_int<E>(field(j, w, "height"), w + " field \"height\"");
  k.fx = num(j, w, "fx");
  k.fy = num(j, w, "fy");
  k.cx = num(j, w, "cx");
  k.cy = num(j, w, "cy");
  if (const auto it = j.find("distortion_model"); it != j.end()) {
    const bool ok = it->is_string() && (it->get_ref<const std::string&>() == "plumb_bob" ||
                                        it->get_ref<const std::string&>() == "radtan");
    if (!ok)
      detail::raise<E>(w + " field \"distortion_model\": only \"plumb_bob\" (Brown–Conrady, "
                           "k1 k2 p1 p2 k3) is supported, got " +
                       detail::json_quote(*it));
  }
  if (const auto it = j.find("distortion"); it != j.end()) {
    const std::string dw = w + " field \"distortion\"";
    if (!it->is_array() || !(it->size() == 0 || it->size() == 4 || it->size() == 5))
      detail::raise<E>(dw + ": expected an array of 0, 4 or 5 numbers [k1, k2, p1, p2(, k3)]");
    double* dst[5] = {&k.k1, &k.k2, &k.p1, &k.p2, &k.k3};
    for (std::size_t i = 0; i < it->size(); ++i)
      *dst[i] = detail::json_number<E>((*it)[i], dw + "[" + std::to_string(i) + "]");
  }
  depth_format format = depth_format::uint16;
  double scale = 0.001;
  if (const auto it = j.find("depth"); it != j.end()) {
    const std::string dw = w + " field \"depth\"";
    const auto& fm = field(*it, dw, "format");
    const std::string fs = fm.is_string() ? fm.get<std::string>() : std::string();
    if (fs == "uint16") {
      format = depth_format::uint16;
      if (it->contains("scale")) scale = num(*it, dw, "scale");
    } else if (fs == "float32") {
      format = depth_format::float32;
    } else {
      detail::raise<E>(dw + " field \"format\": expected \"uint16\" or \"float32\", got " +
                       detail::json_quote(fm));
    }
  }
  const std::string pw = w + " field \"pose\"";
  const auto& pose_j = field(j, w, "pose");
  const auto& tj = field(pose_j, pw, "translation");
  if (!tj.is_array() || tj.size() != 3)
    detail::raise<E>(pw + " field \"translation\": expected an array of three numbers [x, y, z]");
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
  for (std::size_t i = 0; i < 3; ++i)
    pose.translation()(static_cast<Eigen::Index>(i)) =
        detail::json_number<E>(tj[i], pw + " field \"translation\"[" + std::to_string(i) + "]");
  const bool has_r = pose_j.is_object() && pose_j.contains("rotation");
  const bool has_q = pose_j.is_object() && pose_j.contains("quaternion");
  if (has_r == has_q)
    detail::raise<E>(pw + ": give exactly one of \"rotation\" (3x3) and \"quaternion\" [x, y, z, w]");
  if (has_r) {
    const auto& rj = pose_j["rotation"];
    const std::string rw = pw + " field \"rotation\"";
    if (!rj.is_array() || rj.size() != 3) detail::raise<E>(rw + ": expected three rows of three numbers");
    for (std::size_t r = 0; r < 3; ++r) {
      if (!rj[r].is_array() || rj[r].size() != 3)
        detail::raise<E>(rw + ": row " + std::to_string(r) + " is not an array of three numbers");
      for (std::size_t c = 0; c < 3; ++c)
        pose.linear()(static_cast<Eigen::Index>(r), static_cast<Eigen::Index>(c)) =
            detail::json_number<E>(rj[r][c], rw + "[" + std::to_string(r) + "][" + std::to_string(c) + "]");
    }
  } else {
    const auto& qj = pose_j["quaternion"];
    const std::string qw = pw + " field \"quaternion\"";
    if (!qj.is_array() || qj.size() != 4)
      detail::raise<E>(qw + ": expected an array of four numbers [x, y, z, w]");
    double q[4];
    for (std::size_t i = 0; i < 4; ++i)
      q[i] = detail::json_number<E>(qj[i], qw + "[" + std::to_string(i) + "]");
    Eigen::Quaterniond qq(q[3], q[0], q[1], q[2]);
    if (!(std::abs(qq.norm() - 1) < 1e-3))
      detail::raise<E>(qw + ": not a unit quaternion (norm " + pinhole_camera::number(qq.norm()) + ")");
    pose.linear() = qq.normalized().toRotationMatrix();
  }
  rgbd_camera_file out{pinhole_camera(k, pose, format, scale), std::nullopt};
  if (const auto it = j.find("table_grid"); it != j.end()) {
    const std::string gw = w + " field \"table_grid\"";
    table_grid g;
    try {
      g.cam = camera_from_json(*it);
    } catch (const invalid_image& e) {
      detail::raise<E>(gw + ": " + e.what());
    }
    g.width = detail::json_int<E>(field(*it, gw, "width"), gw + " field \"width\"");
    g.height = detail::json_int<E>(field(*it, gw, "height"), gw + " field \"height\"");
    validate(g);
    out.grid = g;
  }
  return out;
}

/// Reads an RGB-D camera file. @throws invalid_image naming the file and the field;
/// invalid_input if it is not JSON.
[[nodiscard]] inline rgbd_camera_file read_rgbd_camera(const std::string& path) {
  const nlohmann::json j = read_json_file(path);
  return detail::with_file(path, [&] { return rgbd_camera_from_json(j); });
}

/// Writes an RGB-D camera file. @throws invalid_input if it cannot be written.
inline void write_rgbd_camera(const std::string& path, const rgbd_camera_file& f) {
  nlohmann::json j;
  to_json(j, f);
  write_json_file(path, j);
}

/// Either camera file: the top-down `camera` (no "model") or an RGB-D camera
/// (`"model": "pinhole"`). @throws as `read_camera` and `read_rgbd_camera`.
[[nodiscard]] inline std::variant<camera, rgbd_camera_file> read_any_camera(const std::string& path) {
  const nlohmann::json j = read_json_file(path);
  return detail::with_file(path, [&]() -> std::variant<camera, rgbd_camera_file> {
    if (is_rgbd_camera_json(j)) return rgbd_camera_from_json(j);
    return camera_from_json(j);
  });
}

// --- depth images --------------------------------------------------------------------------------

/// A depth image as read from a file: 16-bit (`u16`) or float metres (`f32`); one is empty.
struct depth_image {
  image_u16 u16;
  image<float> f32;
};

/// Writes a float image (1 channel) as a PFM file (little-endian "Pf", bottom row first).
/// @throws invalid_image for an empty or multi-channel image, invalid_input if it cannot be
/// written.
inline void write_pfm(const std::string& path, image_view<const float> img) {
  if (img.empty() || img.channels() != 1)
    detail::raise<invalid_image>("PFM '" + path + "': need a non-empty 1-channel float image");
  std::ostringstream os;
  os << "Pf\n" << img.width() << ' ' << img.height() << "\n-1.0\n";
  std::string bytes = os.str();
  for (int y = img.height() - 1; y >= 0; --y)
    for (int x = 0; x < img.width(); ++x) {
      const float v = img(x, y);
      char b[4];
      std::memcpy(b, &v, 4);
      if (!detail::host_is_little_endian()) std::swap(b[0], b[3]), std::swap(b[1], b[2]);
      bytes.append(b, 4);
    }
  detail::write_file_bytes(path, std::vector<std::uint8_t>(bytes.begin(), bytes.end()));
}

/// Reads a 1-channel PFM file ("Pf", either byte order) into float samples.
/// @throws invalid_image naming the file: not a PFM, a colour PFM, a bad size, truncated.
[[nodiscard]] inline image<float> read_pfm(const std::string& path) {
  const std::vector<std::uint8_t> bytes = detail::read_file_bytes(path);
  const std::string name = "PFM '" + detail::printable(path, 4096) + "': ";
  std::size_t pos = 0;
  const auto token = [&]() {
    while (pos < bytes.size() && std::isspace(bytes[pos])) ++pos;
    std::string t;
    while (pos < bytes.size() && !std::isspace(bytes[pos]) && t.size() < 32)
      t.push_back(static_cast<char>(bytes[pos++]));
    return t;
  };
  const std::string magic = token();
  if (magic == "PF") detail::raise<invalid_image>(name + "a colour PFM; a depth image has one channel");
  if (magic != "Pf") detail::raise<invalid_image>(name + "not a PFM file (no \"Pf\" header)");
  const std::string ws = token(), hs = token(), ss = token();
  char* end = nullptr;
  const long w = std::strtol(ws.c_str(), &end, 10);
  const bool wok = !ws.empty() && *end == '\0';
  const long h = std::strtol(hs.c_str(), &end, 10);
  const bool hok = !hs.empty() && *end == '\0';
  const double sc = std::strtod(ss.c_str(), &end);
  const bool sok = !ss.empty() && *end == '\0' && std::isfinite(sc) && sc != 0;
  if (!wok || !hok || !sok || w < 1 || h < 1)
    detail::raise<invalid_image>(name + "malformed header (width, height, scale)");
  detail::check_image_shape(w, h, name + "image");
  ++pos;  // the single whitespace after the scale
  const std::size_t need = 4 * static_cast<std::size_t>(w) * static_cast<std::size_t>(h);
  if (bytes.size() < pos || bytes.size() - pos < need)
    detail::raise<invalid_image>(name + "truncated: " + std::to_string(w) + "x" +
                                 std::to_string(h) + " floats need " + std::to_string(need) +
                                 " bytes, the file has " +
                                 std::to_string(bytes.size() > pos ? bytes.size() - pos : 0));
  const bool little = sc < 0;
  image<float> out(static_cast<int>(w), static_cast<int>(h));
  for (long y = 0; y < h; ++y)
    for (long x = 0; x < w; ++x) {
      char b[4];
      std::memcpy(b, &bytes[pos + 4 * static_cast<std::size_t>((h - 1 - y) * w + x)], 4);
      if (little != detail::host_is_little_endian()) std::swap(b[0], b[3]), std::swap(b[1], b[2]);
      float v = 0;
      std::memcpy(&v, b, 4);
      out(static_cast<int>(x), static_cast<int>(y)) = v;
    }
  return out;
}

/// Reads the depth image of `cam`: a 16-bit grey PNG for uint16 cameras, a 1-channel PFM for
/// float32 cameras, and checks it against the camera.
/// @throws invalid_image naming the file: an 8-bit or colour PNG, a PNG for a float camera (or
/// the other way round), a size other than the camera's.
[[nodiscard]] inline depth_image read_depth(const std::string& path, const pinhole_camera& cam) {
  depth_image d;
  const std::string name = "depth image '" + detail::printable(path, 4096) + "': ";
  const std::vector<std::uint8_t> bytes = detail::read_file_bytes(path);
  const bool is_png = bytes.size() >= 8 && png_sig_cmp(bytes.data(), 0, 8) == 0;
  if (cam.format() == depth_format::uint16) {
    if (!is_png)
      detail::raise<invalid_image>(name + "the camera's depth format is uint16, which is read "
                                          "from a 16-bit grey PNG; this is not a PNG");
    detail::png_decoded p = detail::png_decode(bytes, path);
    if (p.u16.empty())
      detail::raise<invalid_image>(name + "has 8-bit samples; a uint16 depth image is a 16-bit PNG");
    if (p.u16.channels() != 1)
      detail::raise<invalid_image>(name + "is a colour PNG; a depth image has one channel");
    d.u16 = std::move(p.u16);
  } else {
    if (is_png)
      detail::raise<invalid_image>(name + "the camera's depth format is float32 (metres), read "
                                          "from a PFM file; this is a PNG");
    d.f32 = read_pfm(path);
  }
  const int w = d.u16.empty() ? d.f32.width() : d.u16.width();
  const int h = d.u16.empty() ? d.f32.height() : d.u16.height();
  if (w != cam.width() || h != cam.height())
    detail::raise<invalid_image>(name + std::to_string(w) + "x" + std::to_string(h) +
                                 " but the camera is " + std::to_string(cam.width()) + "x" +
                                 std::to_string(cam.height()));
  return d;
}

}  // namespace kpo
