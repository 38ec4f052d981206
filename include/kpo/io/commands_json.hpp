/// @file
/// JSON forms of robot-level parameters and robot commands (docs/manipulation.md, `kpo
/// commands` in docs/cli.md), both directions (link `kpo::json`):
///
/// ```
/// P = {"x": 0.61, "y": -0.02, "z": 0.004, "theta": 1.57}            (table frame, m, rad)
/// {"parameters": {"grasp": P, "cross": P, "destination": P, "via": [P, ...]},
///  "commands": [{"arm": "main", "cmd": "grasp_rope", "x": …, "y": …, "z": …, "theta": …},
///               {"arm": "main", "cmd": "lift_rope", "dz": 0.1},
///               {"arm": "main", "cmd": "move_rope", "x": …, "y": …, "z": …, "theta": …},
///               {"arm": "main", "cmd": "release_rope"}, ...]}
/// ```
#pragma once

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "kpo/core/error.hpp"
#include "kpo/io/json.hpp"
#include "kpo/manipulation/commands.hpp"
#include "kpo/manipulation/parameters.hpp"

namespace kpo {

/// `{"x": …, "y": …, "z": …, "theta": …}`.
template <class = void>
[[nodiscard]] inline nlohmann::ordered_json rope_point_to_json(const rope_point& p) {
  nlohmann::ordered_json j;
  j["x"] = p.position.x();
  j["y"] = p.position.y();
  j["z"] = p.position.z();
  j["theta"] = p.theta;
  return j;
}

/// Parses `rope_point_to_json`'s form; `where` names the object in messages.
/// @throws invalid_command naming the field.
template <class = void>
[[nodiscard]] inline rope_point rope_point_from_json(const nlohmann::json& j, const std::string& where) {
  using detail::json_field;
  using detail::json_number;
  rope_point p;
  p.position.x() = json_number<invalid_command>(json_field<invalid_command>(j, where, "x"), where + " field \"x\"");
  p.position.y() = json_number<invalid_command>(json_field<invalid_command>(j, where, "y"), where + " field \"y\"");
  p.position.z() = json_number<invalid_command>(json_field<invalid_command>(j, where, "z"), where + " field \"z\"");
  p.theta = json_number<invalid_command>(json_field<invalid_command>(j, where, "theta"), where + " field \"theta\"");
  return p;
}

/// One command: `{"arm": "main"|"helper", "cmd": …}` with P's fields for grasp and move, `"dz"`
/// for lift.
template <class = void>
[[nodiscard]] inline nlohmann::ordered_json command_to_json(const robot_command& c) {
  nlohmann::ordered_json j;
  j["arm"] = to_string(arm_of(c));
  j["cmd"] = command_name(c);
  const auto point = [&](const rope_point& p) {
    j["x"] = p.position.x();
    j["y"] = p.position.y();
    j["z"] = p.position.z();
    j["theta"] = p.theta;
  };
  if (const auto* g = std::get_if<grasp_rope>(&c)) point(g->at);
  if (const auto* m = std::get_if<move_rope>(&c)) point(m->to);
  if (const auto* l = std::get_if<lift_rope>(&c)) j["dz"] = l->dz;
  return j;
}

/// Parses one command; `where` names it in messages ("commands[3]").
/// @throws invalid_command naming the field, an unknown arm or command name, or a malformed
///   value (`validate_command`).
template <class = void>
[[nodiscard]] inline robot_command command_from_json(const nlohmann::json& j, const std::string& where,
                                                     std::size_t index = 0) {
  using detail::json_field;
  const nlohmann::json& a = json_field<invalid_command>(j, where, "arm");
  const nlohmann::json& n = json_field<invalid_command>(j, where, "cmd");
  if (!a.is_string()) detail::raise<invalid_command>(where + " field \"arm\": expected a string, got " + a.dump());
  if (!n.is_string()) detail::raise<invalid_command>(where + " field \"cmd\": expected a string, got " + n.dump());
  arm_id arm = arm_id::main;
  try {
    arm = arm_from_string(a.get<std::string>());
  } catch (const invalid_command& e) {
    detail::raise<invalid_command>(where + " field \"arm\": " + e.what());
  }
  const std::string name = n.get<std::string>();
  robot_command c;
  if (name == "grasp_rope")
    c = grasp_rope{arm, rope_point_from_json(j, where)};
  else if (name == "move_rope")
    c = move_rope{arm, rope_point_from_json(j, where)};
  else if (name == "lift_rope")
    c = lift_rope{arm, detail::json_number<invalid_command>(json_field<invalid_command>(j, where, "dz"),
                                                            where + " field \"dz\"")};
  else if (name == "release_rope")
    c = release_rope{arm};
  else
    detail::raise<invalid_command>(where + " field \"cmd\": unknown command \"" + name +
                                   "\" (grasp_rope, lift_rope, move_rope, release_rope)");
  validate_command(c, index);
  return c;
}

/// A command list as a JSON array.
template <class = void>
[[nodiscard]] inline nlohmann::ordered_json commands_to_json(const std::vector<robot_command>& cs) {
  nlohmann::ordered_json a = nlohmann::ordered_json::array();
  for (const robot_command& c : cs) a.push_back(command_to_json(c));
  return a;
}

/// Parses a JSON array of commands. @throws invalid_command naming the element and field.
template <class = void>
[[nodiscard]] inline std::vector<robot_command> commands_from_json(const nlohmann::json& j,
                                                                   const std::string& where = "commands") {
  if (!j.is_array()) detail::raise<invalid_command>(where + ": expected an array, got " + std::string(j.type_name()));
  std::vector<robot_command> out;
  for (std::size_t i = 0; i < j.size(); ++i)
    out.push_back(command_from_json(j[i], where + "[" + std::to_string(i) + "]", i));
  return out;
}

/// `{"grasp": P, "cross": P, "destination": P, "via": [P, …]}`.
template <class = void>
[[nodiscard]] inline nlohmann::ordered_json parameters_to_json(const robot_parameters& r) {
  nlohmann::ordered_json j;
  j["grasp"] = rope_point_to_json(r.grasp);
  j["cross"] = rope_point_to_json(r.cross);
  j["destination"] = rope_point_to_json(r.destination);
  j["via"] = nlohmann::ordered_json::array();
  for (const rope_point& v : r.via) j["via"].push_back(rope_point_to_json(v));
  return j;
}

/// The points of `parameters_to_json`'s form (the path is rebuilt from G, C and their θ with
/// the default handle; the rest of `robot_parameters` is not part of the form).
/// @throws invalid_command naming the field.
template <class = void>
[[nodiscard]] inline robot_parameters parameters_from_json(const nlohmann::json& j,
                                                           const std::string& where = "parameters") {
  using detail::json_field;
  robot_parameters r;
  r.grasp = rope_point_from_json(json_field<invalid_command>(j, where, "grasp"), where + ".grasp");
  r.cross = rope_point_from_json(json_field<invalid_command>(j, where, "cross"), where + ".cross");
  r.destination = rope_point_from_json(json_field<invalid_command>(j, where, "destination"),
                                       where + ".destination");
  const nlohmann::json& v = json_field<invalid_command>(j, where, "via");
  if (!v.is_array()) detail::raise<invalid_command>(where + ".via: expected an array");
  for (std::size_t i = 0; i < v.size(); ++i)
    r.via.push_back(rope_point_from_json(v[i], where + ".via[" + std::to_string(i) + "]"));
  r.destination_distance = (r.destination.position - r.cross.position).head<2>().norm();
  r.path = thesis_bezier(r.grasp.position.head<2>(), r.grasp.theta, r.cross.position.head<2>(),
                         r.cross.theta);
  return r;
}

}  // namespace kpo
