/// @file
/// JSON form of a knot-tying plan (docs/cli.md `kpo plan`), both directions, so that a plan made
/// once from a demonstration can be executed later (link `kpo::json`).
///
/// ```
/// {"states": [{"sigma": [...], "attr": [...]}, ...],
///  "steps":  [{"moves": ["Ce s=1 terminal=over sign=+", ...],
///              "cross": {"terminal": "end", "segment": 1, "position": 0.5,
///                        "direction": "over", "argument": -90.0, "length": 0.2}}, ...],
///  "knot":   {"name": "3_1", "mirror": false, "jones": {"1": 1, "3": 1, "4": -1},
///             "alexander": {"-1": 1, "0": -1, "1": 1}, "determinant": 3},
///  "frames": [0, 3, 5, 8],
///  "kdata":  [{"points": [...], "segments": [...]}, ...]}
/// ```
/// `cross` is null for steps that are not Cross moves, `knot` null when the last state is not
/// realisable, `name`/`mirror` null when the invariants do not determine them. `frames` and
/// `kdata` (one per state) are optional on reading: a plan written by hand may list the
/// P-data only. Polynomials are objects from exponent (a string) to coefficient, as in
/// `kpo invariants`.
#pragma once

#include <cstdint>
#include <fstream>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "kpo/core/error.hpp"
#include "kpo/geometry/kdata_to_pdata.hpp"
#include "kpo/io/json.hpp"
#include "kpo/planning/plan.hpp"

namespace kpo {

/// The largest |exponent| of a polynomial in a plan's `knot` (docs/limits.md): a knot of 100
/// crossings has Jones exponents within ±100 and Alexander within ±50.
inline constexpr int plan_max_exponent = 10000;

namespace detail {

// nlohmann::json (sorted keys) → ordered_json (insertion order), recursively.
template <class = void>
inline nlohmann::ordered_json to_ordered(const nlohmann::json& j) {
  if (j.is_object()) {
    nlohmann::ordered_json o = nlohmann::ordered_json::object();
    for (const auto& [k, v] : j.items()) o[k] = to_ordered(v);
    return o;
  }
  if (j.is_array()) {
    nlohmann::ordered_json a = nlohmann::ordered_json::array();
    for (const auto& v : j) a.push_back(to_ordered(v));
    return a;
  }
  if (j.is_number_unsigned()) return j.get<std::uint64_t>();
  if (j.is_number_integer()) return j.get<std::int64_t>();
  if (j.is_number_float()) return j.get<double>();
  if (j.is_boolean()) return j.get<bool>();
  if (j.is_string()) return j.get<std::string>();
  return nullptr;
}

// A P-data in the field order (docs/cli.md#json-pdata): {"sigma": [...], "attr": [...]}.
template <class = void>
inline nlohmann::ordered_json pdata_to_ordered(const pdata& p) {
  nlohmann::ordered_json j;
  j["sigma"] = p.sigma_row();
  j["attr"] = nlohmann::ordered_json::array();
  for (std::uint8_t a : p.attr_row()) j["attr"].push_back(static_cast<int>(a));
  return j;
}

template <class = void>
inline nlohmann::ordered_json poly_to_json(const laurent& p) {
  nlohmann::ordered_json j = nlohmann::ordered_json::object();
  for (const auto& [e, c] : p.terms()) j[std::to_string(e)] = c;
  return j;
}

template <class = void>
inline laurent poly_from_json(const nlohmann::json& j, const std::string& what) {
  if (!j.is_object())
    raise<invalid_input>(what + ": expected an object from exponent to coefficient");
  std::vector<std::pair<int, laurent::coefficient>> terms;
  for (const auto& [k, v] : j.items()) {
    std::size_t used = 0;
    int e = 0;
    try {
      e = std::stoi(k, &used);
    } catch (const std::exception&) {
      used = 0;
    }
    // Canonical decimal only ("07" and "+7" would be a second key for t^7).
    if (used != k.size() || k.empty() || std::to_string(e) != k)
      raise<invalid_input>(what + ": exponent \"" + printable(k) + "\" is not an integer");
    // Polynomials are stored densely: a bounded exponent keeps {"-2000000000": 1,
    // "2000000000": 1} from asking for 4·10^9 coefficients (docs/limits.md).
    if (e < -plan_max_exponent || e > plan_max_exponent)
      raise<invalid_input>(what + ": exponent " + k + " is beyond the limit of ±" +
                           std::to_string(plan_max_exponent) + " (docs/limits.md)");
    if (!v.is_number_integer() ||
        (v.is_number_unsigned() && v.template get<std::uint64_t>() > 9223372036854775807u))
      raise<invalid_input>(what + "[\"" + k + "\"]: expected an integer (64-bit)");
    terms.emplace_back(e, v.template get<laurent::coefficient>());
  }
  return laurent::from_terms(terms);
}

template <class = void>
inline const nlohmann::json& plan_field(const nlohmann::json& j, const std::string& where,
                                        const char* key) {
  return json_field<invalid_input>(j, where, key);
}

// A knot summary as written ({"name", "mirror", "jones", "alexander", "determinant"}); name and
// mirror may be null or absent.
template <class = void>
inline knot_summary knot_from_json(const nlohmann::json& kj, const std::string& w) {
  knot_summary k;
  k.jones = poly_from_json(plan_field(kj, w, "jones"), w + " jones");
  k.alexander = poly_from_json(plan_field(kj, w, "alexander"), w + " alexander");
  const auto& d = plan_field(kj, w, "determinant");
  if (!d.is_number_integer() || d.get<std::int64_t>() < 0)
    raise<invalid_input>(w + " determinant: expected a non-negative integer");
  k.determinant = d.get<std::int64_t>();
  if (const auto it = kj.find("name"); it != kj.end() && !it->is_null()) {
    if (!it->is_string()) raise<invalid_input>(w + " name: expected a string or null");
    k.name = it->get<std::string>();
  }
  if (const auto it = kj.find("mirror"); it != kj.end() && !it->is_null()) {
    if (!it->is_boolean()) raise<invalid_input>(w + " mirror: expected true, false or null");
    k.mirror = it->get<bool>();
  }
  return k;
}

}  // namespace detail

/// The JSON form of a Cross move's object-level parameters.
template <class = void>
[[nodiscard]] inline nlohmann::ordered_json cross_to_json(const cross_parameters& c) {
  nlohmann::ordered_json j;
  j["terminal"] = to_string(c.terminal);
  j["segment"] = c.segment;
  j["position"] = c.position;
  j["direction"] = over_under(c.direction);
  j["argument"] = c.argument;
  j["length"] = c.length;
  return j;
}

/// Parses the JSON form of `cross_to_json`; `where` names the object in messages.
/// @throws invalid_input naming the field.
template <class = void>
[[nodiscard]] inline cross_parameters cross_from_json(const nlohmann::json& j,
                                                      const std::string& where = "cross") {
  using detail::plan_field;
  cross_parameters c;
  const auto& t = plan_field(j, where, "terminal");
  if (t == "start")
    c.terminal = rope_terminal::start;
  else if (t == "end")
    c.terminal = rope_terminal::end;
  else
    detail::raise<invalid_input>(
        where + " field \"terminal\": expected \"start\" or \"end\", got " + detail::json_quote(t));
  c.segment = detail::json_int<invalid_input>(plan_field(j, where, "segment"),
                                              where + " field \"segment\"");
  c.position = detail::json_number<invalid_input>(plan_field(j, where, "position"),
                                                  where + " field \"position\"");
  const auto& d = plan_field(j, where, "direction");
  if (d == "over")
    c.direction = level::upper;
  else if (d == "under")
    c.direction = level::lower;
  else
    detail::raise<invalid_input>(
        where + " field \"direction\": expected \"over\" or \"under\", got " +
        detail::json_quote(d));
  c.argument = detail::json_number<invalid_input>(plan_field(j, where, "argument"),
                                                  where + " field \"argument\"");
  c.length = detail::json_number<invalid_input>(plan_field(j, where, "length"),
                                                where + " field \"length\"");
  return c;
}

/// The JSON form of a knot summary (null fields for what is unknown).
template <class = void>
[[nodiscard]] inline nlohmann::ordered_json knot_to_json(const knot_summary& k) {
  nlohmann::ordered_json j;
  j["name"] = k.name ? nlohmann::ordered_json(*k.name) : nlohmann::ordered_json(nullptr);
  j["mirror"] = k.mirror ? nlohmann::ordered_json(*k.mirror) : nlohmann::ordered_json(nullptr);
  j["jones"] = detail::poly_to_json(k.jones);
  j["alexander"] = detail::poly_to_json(k.alexander);
  j["determinant"] = k.determinant;
  return j;
}

/// The JSON form of a plan (see the file comment). `with_kdata`: also write each state's
/// K-data (needed to execute the plan; large).
template <class = void>
[[nodiscard]] inline nlohmann::ordered_json plan_to_json(const plan& p, bool with_kdata = true) {
  nlohmann::ordered_json j;
  j["states"] = nlohmann::ordered_json::array();
  for (const plan_state& s : p.states) j["states"].push_back(detail::pdata_to_ordered(s.p));
  j["steps"] = nlohmann::ordered_json::array();
  for (const plan_step& st : p.steps) {
    nlohmann::ordered_json sj;
    sj["moves"] = nlohmann::ordered_json::array();
    for (const identified_move& x : st.moves) sj["moves"].push_back(to_string(x));
    sj["cross"] = st.cross ? cross_to_json(*st.cross) : nlohmann::ordered_json(nullptr);
    j["steps"].push_back(std::move(sj));
  }
  j["knot"] = p.knot ? knot_to_json(*p.knot) : nlohmann::ordered_json(nullptr);
  j["frames"] = nlohmann::ordered_json::array();
  for (const plan_state& s : p.states) j["frames"].push_back(s.frame);
  if (with_kdata) {
    j["kdata"] = nlohmann::ordered_json::array();
    for (const plan_state& s : p.states)
      j["kdata"].push_back(detail::to_ordered(nlohmann::json(s.k)));
  }
  return j;
}

/// The most states a plan read from JSON may have (docs/limits.md); a step may list at most
/// `plan_max_moves_per_step` moves.
inline constexpr std::size_t plan_max_states = 100000;
inline constexpr std::size_t plan_max_moves_per_step = 1000;

/// What `plan_from_json` does beyond reading and `validate_plan`.
struct plan_read_options {
  /// Compute the last state's over-closure knot (`over_closure_knot`): check a given `knot`
  /// against it (every field) and fill it in when absent. Off by default — reading computes
  /// nothing it was not asked for, and the invariants of a large state are costly (and
  /// limited, see `invariants_max_crossings`).
  bool verify_knot = false;
};

/// Parses the JSON form of a plan and checks it (`validate_plan`): every move explains its
/// step and each K-data's P-data is its state's. The `knot` is taken as written (absent or
/// null: none); `options.verify_knot` recomputes it.
/// @throws invalid_input (or `invalid_pdata`, `invalid_move`) naming the field, step or state,
/// or a size beyond `plan_max_states` / `plan_max_moves_per_step`.
template <class = void>
[[nodiscard]] inline plan plan_from_json(const nlohmann::json& j, plan_read_options options = {}) {
  using detail::plan_field;
  const std::string w = "plan JSON";
  const auto& states = plan_field(j, w, "states");
  const auto& steps = plan_field(j, w, "steps");
  if (!states.is_array()) detail::raise<invalid_input>(w + ": field \"states\" is not an array");
  if (!steps.is_array()) detail::raise<invalid_input>(w + ": field \"steps\" is not an array");
  if (states.size() > plan_max_states || steps.size() > plan_max_states)
    detail::raise<invalid_input>(w + ": " + std::to_string(states.size()) + " states and " +
                                 std::to_string(steps.size()) + " steps, more than the limit of " +
                                 std::to_string(plan_max_states) + " (docs/limits.md)");
  plan p;
  for (std::size_t i = 0; i < states.size(); ++i) {
    plan_state s;
    try {
      s.p = pdata_from_json(states[i]);
    } catch (const invalid_pdata& e) {
      detail::raise<invalid_pdata>(w + " states[" + std::to_string(i) + "]: " + e.what());
    }
    s.frame = static_cast<int>(i);
    p.states.push_back(std::move(s));
  }
  for (std::size_t i = 0; i < steps.size(); ++i) {
    const std::string sw = w + " steps[" + std::to_string(i) + "]";
    const auto& moves = plan_field(steps[i], sw, "moves");
    if (!moves.is_array()) detail::raise<invalid_input>(sw + ": field \"moves\" is not an array");
    if (moves.size() > plan_max_moves_per_step)
      detail::raise<invalid_input>(sw + ": " + std::to_string(moves.size()) +
                                   " moves, more than the limit of " +
                                   std::to_string(plan_max_moves_per_step) + " (docs/limits.md)");
    plan_step st;
    for (std::size_t m = 0; m < moves.size(); ++m) {
      if (!moves[m].is_string())
        detail::raise<invalid_input>(sw + " moves[" + std::to_string(m) + "]: expected a string");
      try {
        st.moves.push_back(parse_identified_move(moves[m].template get<std::string>()));
      } catch (const invalid_move& e) {
        detail::raise<invalid_move>(sw + " moves[" + std::to_string(m) + "]: " + e.what());
      }
    }
    if (steps[i].contains("cross") && !steps[i]["cross"].is_null())
      st.cross = cross_from_json(steps[i]["cross"], sw + " cross");
    p.steps.push_back(std::move(st));
  }
  if (j.contains("frames")) {
    const auto& f = j["frames"];
    if (!f.is_array() || f.size() != p.states.size())
      detail::raise<invalid_input>(w + ": \"frames\" must be an array with one index per state");
    for (std::size_t i = 0; i < f.size(); ++i)
      p.states[i].frame =
          detail::json_int<invalid_input>(f[i], w + " frames[" + std::to_string(i) + "]");
  }
  if (j.contains("kdata")) {
    const auto& ks = j["kdata"];
    if (!ks.is_array() || ks.size() != p.states.size())
      detail::raise<invalid_input>(w + ": \"kdata\" must be an array with one K-data per state");
    for (std::size_t i = 0; i < ks.size(); ++i) {
      const std::string kw = w + " kdata[" + std::to_string(i) + "]";
      try {
        p.states[i].k = kdata_from_json(ks[i]);
      } catch (const invalid_input& e) {
        detail::raise<invalid_input>(kw + ": " + e.what());
      }
      if (kdata_to_pdata(p.states[i].k) != p.states[i].p)
        detail::raise<invalid_input>(kw + ": its P-data is not that of states[" +
                                     std::to_string(i) + "]");
    }
  }
  validate_plan(p);
  if (j.contains("knot") && !j["knot"].is_null())
    p.knot = detail::knot_from_json(j["knot"], w + " knot");
  if (options.verify_knot && !p.states.empty()) {
    const std::optional<knot_summary> actual = over_closure_knot(p.states.back().p);
    if (p.knot && !actual)
      detail::raise<invalid_input>(w + ": a knot is given but the last state is not realisable");
    if (p.knot && actual && p.knot->jones != actual->jones)
      detail::raise<invalid_input>(w +
                                   ": the knot's Jones polynomial is not that of the last "
                                   "state's over-closure (" +
                                   actual->jones.to_string() + ")");
    if (p.knot && actual && *p.knot != *actual)
      detail::raise<invalid_input>(w +
                                   ": the knot (Alexander polynomial, determinant, name or "
                                   "mirror) is not that of the last state's over-closure");
    p.knot = actual;
  }
  return p;
}

/// Writes `plan_to_json(p, with_kdata)` to a file (indented by 2).
/// @throws invalid_input if the file cannot be written.
template <class = void>
inline void write_plan(const std::string& path, const plan& p, bool with_kdata = true) {
  std::ofstream f(path);
  if (!f) detail::raise<invalid_input>("cannot write '" + path + "'");
  f << plan_to_json(p, with_kdata).dump(2) << '\n';
  if (!f) detail::raise<invalid_input>("cannot write '" + path + "'");
}

/// Reads a plan file written by `write_plan` (or by `kpo plan --json`); see `plan_from_json`.
/// @throws invalid_input naming the file and what is wrong.
template <class = void>
[[nodiscard]] inline plan read_plan(const std::string& path, plan_read_options options = {}) {
  const nlohmann::json j = read_json_file(path);
  return detail::with_file(path, [&] { return plan_from_json(j, options); });
}

}  // namespace kpo
