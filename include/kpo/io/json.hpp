/// @file
/// JSON forms (nlohmann::json, link `kpo::json`) of the camera file
/// (docs/vision-data.md#camera-file), P-data (docs/cli.md#json-formats) and K-data, both
/// directions, plus file helpers.
///
/// Not included by `kpo/kpo.hpp`: it needs nlohmann_json. The `to_json`/`from_json` overloads
/// are nlohmann's ADL hooks, so `nlohmann::json j = cam;` and `j.get<kpo::kdata>()` work. They
/// are templates on the JSON type (constrained to `nlohmann::json`), and every other function
/// here a template on a defaulted parameter, so that a unit pays for the JSON code it calls
/// only (docs/compile-cost.md).
#pragma once

#include <cerrno>
#include <cmath>
#include <concepts>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "kpo/core/error.hpp"
#include "kpo/geometry/kdata.hpp"
#include "kpo/geometry/kdata_ops.hpp"
#include "kpo/topology/detail/printable.hpp"
#include "kpo/topology/pdata.hpp"
#include "kpo/vision/camera.hpp"

namespace kpo {

/// Limits of the JSON readers (docs/limits.md), checked before anything is built from the
/// input: a JSON file of at most 64 MiB; a K-data of at most `pdata_max_columns` + 2 points
/// and a segment's chain (and direction list) of at most 2^22 points.
inline constexpr std::uint64_t json_max_file_bytes = std::uint64_t{1} << 26;
inline constexpr std::size_t kdata_max_chain_points = std::size_t{1} << 22;

namespace detail {

// A JSON value quoted for an error message, every byte outside printable ASCII escaped
// (docs/limits.md): a string's own bytes in quotes, anything else as nlohmann writes it (with
// invalid UTF-8 replaced, so that dumping cannot throw).
template <class = void>
inline std::string json_quote(const nlohmann::json& v) {
  if (v.is_string()) return "\"" + printable(v.get_ref<const std::string&>()) + "\"";
  return printable(v.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace));
}

// Field access with kpo errors: E is the error type, `where` the path of the object ("camera",
// "K-data points[3]") so that every message names the offending field.
template <class E>
const nlohmann::json& json_field(const nlohmann::json& j, const std::string& where,
                                 const char* key) {
  if (!j.is_object()) raise<E>(where + ": expected a JSON object, got " + j.type_name());
  const auto it = j.find(key);
  if (it == j.end()) raise<E>(where + ": field \"" + key + "\" is missing");
  return *it;
}

template <class E>
double json_number(const nlohmann::json& v, const std::string& what) {
  if (!v.is_number()) raise<E>(what + ": expected a number, got " + v.type_name());
  const double d = v.get<double>();
  if (!std::isfinite(d)) raise<E>(what + ": expected a finite number");
  return d;
}

template <class E>
int json_int(const nlohmann::json& v, const std::string& what) {
  if (!v.is_number_integer()) raise<E>(what + ": expected an integer, got " + v.type_name());
  const auto i = v.get<std::int64_t>();
  if (i < -2147483647 || i > 2147483647) raise<E>(what + ": integer out of range");
  return static_cast<int>(i);
}

template <class E>
Eigen::Vector2d json_vec2(const nlohmann::json& v, const std::string& what) {
  if (!v.is_array() || v.size() != 2) raise<E>(what + ": expected an array of two numbers [x, y]");
  return {json_number<E>(v[0], what + "[0]"), json_number<E>(v[1], what + "[1]")};
}

template <class = void>
inline nlohmann::json vec2_json(const Eigen::Vector2d& v) {
  return nlohmann::json::array({v.x(), v.y()});
}

inline const char* kind_name(point_kind k) noexcept {
  switch (k) {
    case point_kind::start:
      return "start";
    case point_kind::end:
      return "end";
    case point_kind::upper:
      return "upper";
    case point_kind::lower:
      return "lower";
  }
  return "?";
}

// Re-throws a kpo error with the file name in front, keeping its dynamic type; a foreign
// exception from nlohmann (a value of an unexpected type deep inside) becomes an
// invalid_input naming the file.
template <class F>
auto with_file(const std::string& path, F&& f) -> decltype(f()) {
  const std::string name = "'" + printable(path, 4096) + "': ";
  try {
    return f();
  } catch (const invalid_pdata& e) {
    raise<invalid_pdata>(name + e.what());
  } catch (const invalid_move& e) {
    raise<invalid_move>(name + e.what());
  } catch (const invalid_image& e) {
    raise<invalid_image>(name + e.what());
  } catch (const invalid_input& e) {
    raise<invalid_input>(name + e.what());
  } catch (const nlohmann::json::exception& e) {
    raise<invalid_input>(name + printable(e.what(), 400));
  }
}

}  // namespace detail

// --- camera (docs/vision-data.md#camera-file) ----------------------------------------------------

/// The camera file form: `{"meters_per_pixel": s, "origin": [x, y], "height_scale": h}` plus
/// `"homography": [[h00, h01, h02], [h10, h11, h12], [h20, h21, h22]]` (pixel→table) when set.
template <class Json>
  requires std::same_as<Json, nlohmann::json>
void to_json(Json& j, const camera& c) {
  j = nlohmann::json{{"meters_per_pixel", c.meters_per_pixel()},
                     {"origin", detail::vec2_json(c.origin())},
                     {"height_scale", c.height_scale()}};
  if (const auto& h = c.homography()) {
    nlohmann::json rows = nlohmann::json::array();
    for (int r = 0; r < 3; ++r) rows.push_back({(*h)(r, 0), (*h)(r, 1), (*h)(r, 2)});
    j["homography"] = rows;
  }
}

/// Parses a camera file object. `height_scale` is required; `meters_per_pixel` and `origin`
/// are required unless a `homography` is given (then they default to its scale and image of
/// pixel (0, 0)). Unknown fields are ignored.
/// @throws invalid_image naming the missing or malformed field, or a bad value.
template <class = void>
inline camera camera_from_json(const nlohmann::json& j) {
  using detail::json_field;
  const std::string w = "camera";
  if (!j.is_object())
    detail::raise<invalid_image>(w + ": expected a JSON object, got " + std::string(j.type_name()));
  const double hs = detail::json_number<invalid_image>(
      json_field<invalid_image>(j, w, "height_scale"), w + " field \"height_scale\"");
  std::optional<Eigen::Matrix3d> h;
  if (const auto it = j.find("homography"); it != j.end()) {
    const std::string hw = w + " field \"homography\"";
    if (!it->is_array() || it->size() != 3)
      detail::raise<invalid_image>(hw + ": expected three rows of three numbers");
    Eigen::Matrix3d m;
    for (int r = 0; r < 3; ++r) {
      const auto& row = (*it)[static_cast<std::size_t>(r)];
      if (!row.is_array() || row.size() != 3)
        detail::raise<invalid_image>(hw + ": row " + std::to_string(r) +
                                     " is not an array of three numbers");
      for (int c = 0; c < 3; ++c)
        m(r, c) = detail::json_number<invalid_image>(
            row[static_cast<std::size_t>(c)],
            hw + "[" + std::to_string(r) + "][" + std::to_string(c) + "]");
    }
    h = m;
  }
  const bool has_s = j.contains("meters_per_pixel"), has_o = j.contains("origin");
  if (h && !has_s && !has_o) return camera::from_homography(*h, hs);
  const double s = detail::json_number<invalid_image>(
      json_field<invalid_image>(j, w, "meters_per_pixel"), w + " field \"meters_per_pixel\"");
  const Eigen::Vector2d o = detail::json_vec2<invalid_image>(
      json_field<invalid_image>(j, w, "origin"), w + " field \"origin\"");
  return h ? camera(s, o, hs, *h) : camera(s, o, hs);
}

/// nlohmann's hook for `j.get<camera>()`. @throws invalid_image as `camera_from_json`.
template <class Json>
  requires std::same_as<Json, nlohmann::json>
void from_json(const Json& j, camera& c) { c = camera_from_json(j); }

// --- P-data (docs/topology.md#p-data, docs/cli.md#json-pdata) ------------------------------------

/// The JSON form (docs/cli.md#json-pdata): `{"sigma": [σ(1), …, σ(n)], "attr": [attr(1), …,
/// attr(n)]}`.
template <class Json>
  requires std::same_as<Json, nlohmann::json>
void to_json(Json& j, const pdata& p) {
  j = nlohmann::json{{"sigma", p.sigma_row()}, {"attr", nlohmann::json::array()}};
  for (std::uint8_t a : p.attr_row()) j["attr"].push_back(static_cast<int>(a));
}

/// Parses `{"sigma": [...], "attr": [...]}` and validates it (docs/topology.md#p-data).
/// @throws invalid_pdata naming the missing/malformed field or the first offending column.
template <class = void>
inline pdata pdata_from_json(const nlohmann::json& j) {
  const std::string w = "P-data JSON";
  const auto row = [&](const char* key) {
    const auto& v = detail::json_field<invalid_pdata>(j, w, key);
    if (!v.is_array()) detail::raise<invalid_pdata>(w + ": field \"" + key + "\" is not an array");
    pdata::check_size(v.size());
    std::vector<int> out;
    out.reserve(v.size());
    for (std::size_t i = 0; i < v.size(); ++i)
      out.push_back(detail::json_int<invalid_pdata>(v[i], w + " field \"" + key + "\"[" +
                                                              std::to_string(i) + "] (column " +
                                                              std::to_string(i + 1) + ")"));
    return out;
  };
  const std::vector<int> sigma = row("sigma");
  const std::vector<int> attr = row("attr");
  return pdata::from_columns(sigma, attr);
}

/// nlohmann's hook for `j.get<pdata>()`. @throws invalid_pdata as `pdata_from_json`.
template <class Json>
  requires std::same_as<Json, nlohmann::json>
void from_json(const Json& j, pdata& p) { p = pdata_from_json(j); }

// --- K-data (docs/vision-data.md#k-data) ---------------------------------------------------------

/// The JSON form of K-data:
/// `{"points": [{"kind": "start"|"end"|"upper"|"lower", "table": [x, y], "pixel": [u, v],
///   "partner": i}, …], "segments": [{"chain": [[x, y], …], "direction": [[dx, dy], …]}, …]}`.
/// Points are 0..n+1 in rope order, segments 1..n+1 (`segments[s-1]`); `partner` is the index
/// of the other passage of the crossing (0 for the terminals). Table positions in metres.
template <class Json>
  requires std::same_as<Json, nlohmann::json>
void to_json(Json& j, const kdata& k) {
  nlohmann::json pts = nlohmann::json::array();
  for (const kpoint& p : k.points)
    pts.push_back({{"kind", detail::kind_name(p.kind)},
                   {"table", detail::vec2_json(p.table)},
                   {"pixel", detail::vec2_json(p.pixel)},
                   {"partner", p.partner}});
  nlohmann::json segs = nlohmann::json::array();
  for (const ksegment& s : k.segments) {
    nlohmann::json chain = nlohmann::json::array(), dir = nlohmann::json::array();
    for (const auto& c : s.chain) chain.push_back(detail::vec2_json(c));
    for (const auto& d : s.direction) dir.push_back(detail::vec2_json(d));
    segs.push_back({{"chain", std::move(chain)}, {"direction", std::move(dir)}});
  }
  j = nlohmann::json{{"points", std::move(pts)}, {"segments", std::move(segs)}};
}

/// Parses the JSON form of `to_json(json&, const kdata&)` and validates the result with
/// `validate_kdata`. `partner` may be omitted for the terminals.
/// @throws invalid_input naming the field (e.g. "K-data JSON points[2] field \"kind\": …") or,
/// from `validate_kdata`, the offending point or segment.
template <class = void>
inline kdata kdata_from_json(const nlohmann::json& j) {
  using E = invalid_input;
  const std::string w = "K-data JSON";
  const auto& pts = detail::json_field<E>(j, w, "points");
  const auto& segs = detail::json_field<E>(j, w, "segments");
  if (!pts.is_array()) detail::raise<E>(w + ": field \"points\" is not an array");
  if (!segs.is_array()) detail::raise<E>(w + ": field \"segments\" is not an array");
  const std::size_t max_points = static_cast<std::size_t>(pdata_max_columns) + 2;
  if (pts.size() > max_points || segs.size() > max_points)
    detail::raise<E>(w + ": " + std::to_string(pts.size()) + " points and " +
                     std::to_string(segs.size()) + " segments, more than the limit of " +
                     std::to_string(max_points) + " (docs/limits.md)");
  kdata k;
  k.points.reserve(pts.size());
  for (std::size_t i = 0; i < pts.size(); ++i) {
    const std::string pw = w + " points[" + std::to_string(i) + "]";
    kpoint p;
    const auto& kind = detail::json_field<E>(pts[i], pw, "kind");
    const std::string ks = kind.is_string() ? kind.get<std::string>() : std::string();
    if (ks == "start")
      p.kind = point_kind::start;
    else if (ks == "end")
      p.kind = point_kind::end;
    else if (ks == "upper")
      p.kind = point_kind::upper;
    else if (ks == "lower")
      p.kind = point_kind::lower;
    else
      detail::raise<E>(pw +
                       " field \"kind\": expected \"start\", \"end\", \"upper\" or "
                       "\"lower\", got " +
                       detail::json_quote(kind));
    p.table =
        detail::json_vec2<E>(detail::json_field<E>(pts[i], pw, "table"), pw + " field \"table\"");
    p.pixel =
        detail::json_vec2<E>(detail::json_field<E>(pts[i], pw, "pixel"), pw + " field \"pixel\"");
    const bool terminal = p.kind == point_kind::start || p.kind == point_kind::end;
    if (!terminal || pts[i].contains("partner"))
      p.partner = detail::json_int<E>(detail::json_field<E>(pts[i], pw, "partner"),
                                      pw + " field \"partner\"");
    k.points.push_back(p);
  }
  k.segments.reserve(segs.size());
  for (std::size_t i = 0; i < segs.size(); ++i) {
    const std::string sw =
        w + " segments[" + std::to_string(i) + "] (segment " + std::to_string(i + 1) + ")";
    ksegment s;
    const auto list = [&](const char* key, std::vector<Eigen::Vector2d>& out) {
      const auto& v = detail::json_field<E>(segs[i], sw, key);
      if (!v.is_array()) detail::raise<E>(sw + " field \"" + key + "\" is not an array");
      if (v.size() > kdata_max_chain_points)
        detail::raise<E>(sw + " field \"" + key + "\": " + std::to_string(v.size()) +
                         " points, more than the limit of " +
                         std::to_string(kdata_max_chain_points) + " (docs/limits.md)");
      out.reserve(v.size());
      for (std::size_t c = 0; c < v.size(); ++c)
        out.push_back(
            detail::json_vec2<E>(v[c], sw + " field \"" + key + "\"[" + std::to_string(c) + "]"));
    };
    list("chain", s.chain);
    list("direction", s.direction);
    k.segments.push_back(std::move(s));
  }
  validate_kdata(k);
  return k;
}

/// nlohmann's hook for `j.get<kdata>()`. @throws invalid_input as `kdata_from_json`.
template <class Json>
  requires std::same_as<Json, nlohmann::json>
void from_json(const Json& j, kdata& k) { k = kdata_from_json(j); }

// --- files --------------------------------------------------------------------------------------

namespace detail {
/// The bytes of a file, at most `max_bytes` of them. Never lets a stream exception out: a
/// directory, an unreadable or an over-long file is an invalid_input naming the file.
template <class = void>
inline std::string read_text_file(const std::string& path, std::uint64_t max_bytes) {
  const std::string name = "'" + printable(path, 4096) + "'";
  errno = 0;
  std::FILE* f = std::fopen(path.c_str(), "rb");
  if (!f) raise<invalid_input>(name + ": cannot open (" + std::strerror(errno) + ")");
  std::string bytes;
  char buf[65536];
  std::size_t n = 0;
  bool too_long = false;
  errno = 0;
  while ((n = std::fread(buf, 1, sizeof buf, f)) > 0) {
    if (bytes.size() + n > max_bytes) {
      too_long = true;
      break;
    }
    bytes.append(buf, n);
  }
  const int err = std::ferror(f) != 0 ? (errno != 0 ? errno : EIO) : 0;
  std::fclose(f);
  if (err != 0) raise<invalid_input>(name + ": read error (" + std::strerror(err) + ")");
  if (too_long)
    raise<invalid_input>(name + ": longer than the limit of " + std::to_string(max_bytes) +
                         " bytes (docs/limits.md)");
  return bytes;
}
}  // namespace detail

/// Parses a JSON file of at most `json_max_file_bytes`.
/// @throws invalid_input naming the file: cannot open or read (a directory, say), too long,
/// or the parser's message (with the byte position) for malformed JSON.
template <class = void>
[[nodiscard]] inline nlohmann::json read_json_file(const std::string& path) {
  const std::string bytes = detail::read_text_file(path, json_max_file_bytes);
  try {
    return nlohmann::json::parse(bytes);
  } catch (const nlohmann::json::exception& e) {
    detail::raise<invalid_input>("'" + detail::printable(path, 4096) +
                                 "': malformed JSON: " + detail::printable(e.what(), 400));
  }
}

/// Writes `j` to a file (pretty-printed with `indent` spaces; −1 for one line).
/// @throws invalid_input naming the file if it cannot be written.
template <class = void>
inline void write_json_file(const std::string& path, const nlohmann::json& j, int indent = 2) {
  std::ofstream f(path, std::ios::binary);
  if (!f) detail::raise<invalid_input>("'" + path + "': cannot create");
  f << j.dump(indent) << '\n';
  if (!f) detail::raise<invalid_input>("'" + path + "': write error");
}

/// Reads a camera file (docs/vision-data.md#camera-file).
/// @throws invalid_image naming the file and field; invalid_input if it is not JSON.
template <class = void>
[[nodiscard]] inline camera read_camera(const std::string& path) {
  const nlohmann::json j = read_json_file(path);
  return detail::with_file(path, [&] { return camera_from_json(j); });
}

/// Writes a camera file (docs/vision-data.md#camera-file). @throws invalid_input if it cannot be
/// written.
template <class = void>
inline void write_camera(const std::string& path, const camera& c) {
  write_json_file(path, nlohmann::json(c));
}

/// Reads a K-data JSON file. @throws invalid_input naming the file and the field.
template <class = void>
[[nodiscard]] inline kdata read_kdata(const std::string& path) {
  const nlohmann::json j = read_json_file(path);
  return detail::with_file(path, [&] { return kdata_from_json(j); });
}

/// Reads a P-data JSON file. @throws invalid_pdata naming the file and the column.
template <class = void>
[[nodiscard]] inline pdata read_pdata_json(const std::string& path) {
  const nlohmann::json j = read_json_file(path);
  return detail::with_file(path, [&] { return pdata_from_json(j); });
}

}  // namespace kpo
