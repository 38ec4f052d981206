// `kpo invariants FILE [--json]` (docs/cli.md): crossings, writhe, realisability, the virtual
// closure's normalised bracket and, for realisable input, the over and under closures' Jones
// and Alexander polynomials, determinants and knot names.
#include <string>
#include <vector>

#include "kpo/topology/invariants.hpp"
#include "tool.hpp"

namespace {

using ordered_json = nlohmann::ordered_json;

ordered_json poly_json(const kpo::laurent& p) {
  ordered_json j = ordered_json::object();
  for (const auto& [e, c] : p.terms()) j[std::to_string(e)] = c;
  return j;
}

ordered_json match_json(const kpo::knot_match& m) {
  ordered_json j;
  j["name"] = std::string(m.name);
  if (m.mirror)
    j["mirror"] = *m.mirror;
  else
    j["mirror"] = nullptr;
  return j;
}

ordered_json closure_json(const kpo::knot_invariants& k) {
  ordered_json j;
  j["jones"] = poly_json(k.jones);
  j["alexander"] = poly_json(k.alexander);
  j["determinant"] = k.determinant;
  if (const auto m = k.knot())
    j["knot"] = match_json(*m);
  else
    j["knot"] = nullptr;
  if (k.candidates.size() > 1) {  // the table cannot tell these apart: report them all
    ordered_json c = ordered_json::array();
    for (const auto& m : k.candidates) c.push_back(match_json(m));
    j["candidates"] = c;
  }
  return j;
}

std::string match_text(const kpo::knot_match& m) {
  std::string s(m.name);
  if (!m.mirror)
    s += " (chirality not determined by V)";
  else if (*m.mirror)
    s += " (mirror image)";
  return s;
}

void closure_text(std::ostream& out, const char* what, const kpo::knot_invariants& k) {
  out << what << " closure (" << k.crossings << " crossings)\n";
  out << "  jones: " << k.jones.to_string("t") << '\n';
  out << "  alexander: " << k.alexander.to_string("t") << '\n';
  out << "  determinant: " << k.determinant << '\n';
  out << "  knot: ";
  if (k.candidates.empty()) {
    out << "unknown (not a prime knot of at most 10 crossings)\n";
  } else if (k.candidates.size() == 1) {
    out << match_text(k.candidates.front()) << '\n';
  } else {
    out << "ambiguous:";
    for (std::size_t i = 0; i < k.candidates.size(); ++i)
      out << (i ? ", " : " ") << match_text(k.candidates[i]);
    out << '\n';
  }
}

int run(kpo::tool::context& ctx) {
  const bool json = kpo::tool::take_flag(ctx.args, "--json");
  kpo::tool::reject_unknown_options(ctx.args);
  if (ctx.args.size() != 1)
    throw kpo::tool::usage_error("invariants: expected one P-data FILE (or -), got " +
                                 std::to_string(ctx.args.size()) + " arguments");
  const kpo::pdata p = kpo::pdata::parse(kpo::tool::read_input(ctx.args[0], ctx.in));
  const kpo::rope_invariants inv = kpo::invariants_of(p);
  if (json) {
    ordered_json j;
    j["crossings"] = inv.crossings;
    j["writhe"] = inv.writhe;
    j["realisable"] = inv.realisable;
    j["bracket_virtual"] = poly_json(inv.bracket_virtual);
    if (inv.over) j["over"] = closure_json(*inv.over);
    if (inv.under) j["under"] = closure_json(*inv.under);
    ctx.out << j.dump() << '\n';
    return kpo::tool::success;
  }
  ctx.out << "crossings: " << inv.crossings << '\n';
  ctx.out << "writhe: " << inv.writhe << '\n';
  ctx.out << "realisable: " << (inv.realisable ? "yes" : "no (a virtual diagram)") << '\n';
  ctx.out << "bracket (virtual closure): " << inv.bracket_virtual.to_string("A") << '\n';
  if (inv.over) closure_text(ctx.out, "over", *inv.over);
  if (inv.under) closure_text(ctx.out, "under", *inv.under);
  return kpo::tool::success;
}

const kpo::tool::registrar reg{"invariants",
                               "FILE [--json]  crossings, writhe, realisability, bracket, and the "
                               "over/under closures' Jones, Alexander, determinant and knot name",
                               &run};

}  // namespace
