// `kpo apply FILE MOVE... [--json]` and `kpo identify BEFORE AFTER [--either-end] [--json]`
// (docs/cli.md): apply movement primitives to a P-data file, and name the primitive that explains a
// step between two P-data files. Files may be `-` for standard input.
#include <iostream>
#include <string>
#include <string_view>
#include <vector>

#include "kpo/topology/identify.hpp"
#include "kpo/topology/moves.hpp"
#include "kpo/topology/pdata.hpp"
#include "tool.hpp"

namespace {

using ordered_json = nlohmann::ordered_json;

// Reads and parses a P-data file; the error names the file (or stdin).
kpo::pdata read_pdata(const std::string& path, std::istream& in, const std::string& role) {
  const std::string text = kpo::tool::read_input(path, in);
  try {
    return kpo::pdata::parse(text);
  } catch (const kpo::invalid_pdata& e) {
    throw kpo::invalid_pdata(role + " '" + (path == "-" ? "<stdin>" : path) + "': " + e.what());
  }
}

// The moves of the command line: each argument may hold a whole move ("R1 s=3 first=upper
// sign=+") or a part of one; a new move starts at a token naming a kind.
std::vector<kpo::move> parse_moves(const std::vector<std::string>& args) {
  std::vector<std::string> groups;
  for (const std::string& arg : args) {
    std::string_view rest = arg;
    while (!rest.empty()) {
      const std::size_t b = rest.find_first_not_of(" \t\r\n");
      if (b == std::string_view::npos) break;
      rest.remove_prefix(b);
      const std::size_t e = std::min(rest.find_first_of(" \t\r\n"), rest.size());
      const std::string_view tok = rest.substr(0, e);
      rest.remove_prefix(e);
      const bool kind = tok == "R1" || tok == "R2" || tok == "R3" || tok == "Cs" || tok == "Ce";
      if (kind || groups.empty())
        groups.emplace_back(tok);
      else
        groups.back().append(" ").append(tok);
    }
  }
  std::vector<kpo::move> moves;
  for (const std::string& g : groups) moves.push_back(kpo::parse_move(g));
  return moves;
}

ordered_json pdata_json(const kpo::pdata& p) {
  ordered_json j;
  j["sigma"] = p.sigma_row();
  ordered_json attr = ordered_json::array();
  for (const std::uint8_t a : p.attr_row()) attr.push_back(static_cast<int>(a));
  j["attr"] = attr;
  return j;
}

int run_apply(kpo::tool::context& ctx) {
  const bool json = kpo::tool::take_flag(ctx.args, "--json");
  kpo::tool::reject_unknown_options(ctx.args);
  if (ctx.args.empty()) throw kpo::tool::usage_error("usage: kpo apply FILE MOVE... [--json]");
  kpo::pdata p = read_pdata(ctx.args[0], ctx.in, "FILE");
  const std::vector<std::string> rest(ctx.args.begin() + 1, ctx.args.end());
  const std::vector<kpo::move> moves = parse_moves(rest);
  for (std::size_t k = 0; k < moves.size(); ++k) {
    try {
      p = kpo::apply(p, moves[k]);
    } catch (const kpo::invalid_move& e) {
      throw kpo::invalid_move("move " + std::to_string(k + 1) + " of " +
                              std::to_string(moves.size()) + ": " + e.what());
    }
  }
  if (json)
    ctx.out << pdata_json(p).dump() << '\n';
  else
    ctx.out << p.to_string();
  return kpo::tool::success;
}

int run_identify(kpo::tool::context& ctx) {
  const bool json = kpo::tool::take_flag(ctx.args, "--json");
  const bool either_end = kpo::tool::take_flag(ctx.args, "--either-end");
  kpo::tool::reject_unknown_options(ctx.args);
  if (ctx.args.size() != 2)
    throw kpo::tool::usage_error("usage: kpo identify BEFORE AFTER [--either-end] [--json]");
  if (ctx.args[0] == "-" && ctx.args[1] == "-")
    throw kpo::tool::usage_error("only one of BEFORE and AFTER can be '-' (standard input)");
  const kpo::pdata before = read_pdata(ctx.args[0], ctx.in, "BEFORE");
  const kpo::pdata after = read_pdata(ctx.args[1], ctx.in, "AFTER");
  // One line per explanation: "identity" for equal states, otherwise the moves in canonical
  // order, and "reversed identity" when --either-end finds the same state traced backwards.
  std::vector<std::string> lines;
  if (before == after) {
    lines.emplace_back("identity");
  } else {
    for (const auto& m : kpo::identify(before, after, {.either_end = either_end}))
      lines.push_back(kpo::to_string(m));
    if (either_end && before == after.reversed()) lines.emplace_back("reversed identity");
  }
  if (json) {
    ordered_json j;
    j["moves"] = lines;
    ctx.out << j.dump() << '\n';
  } else {
    for (const auto& l : lines) ctx.out << l << '\n';
  }
  if (lines.empty()) {
    std::cerr << "kpo identify: no single movement primitive explains the transition\n";
    return kpo::tool::answer_no;
  }
  return kpo::tool::success;
}

const kpo::tool::registrar apply_reg{
    "apply",
    "FILE MOVE... [--json]  apply movement primitives (e.g. \"R1 s=3 first=upper sign=+\")",
    &run_apply};
const kpo::tool::registrar identify_reg{
    "identify", "BEFORE AFTER [--either-end] [--json]  name the primitive(s) explaining a step",
    &run_identify};

}  // namespace
