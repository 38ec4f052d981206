// 10_invariants: which knot has the robot tied? (docs/invariants.md.) Ties an overhand knot the way
// a hand does — the end terminal crosses over the rope's start, then dives under the loop — and
// after every step prints the planar map's faces, the legal moves, the over/under closures and
// their invariants with the knot's name from the KnotInfo-derived table. Ends with the trefoil
// and figure-eight knots read from the table itself, and the fast Jones polynomial of a random
// 30-crossing rope.
#include <chrono>
#include <iostream>
#include <string>

#include "kpo/testing/generators.hpp"
#include "kpo/topology.hpp"

namespace {

std::string name_of(const kpo::knot_invariants& k) {
  if (k.candidates.empty()) return "not in the table";
  std::string s;
  for (const auto& c : k.candidates) {
    if (!s.empty()) s += " or ";
    s += std::string(c.name);
    if (!c.mirror)
      s += " (either chirality)";
    else if (*c.mirror)
      s += " (mirror)";
  }
  return s;
}

void report(const kpo::pdata& p) {
  const kpo::planar_map map(p);
  const kpo::rope_invariants inv = kpo::invariants_of(p);
  std::cout << (p.empty() ? std::string("(no crossings)\n") : p.to_string()) << "  "
            << inv.crossings << " crossings, writhe " << inv.writhe << ", " << map.faces()
            << " faces, " << (inv.realisable ? "realisable" : "virtual")
            << ", start and end terminal "
            << (map.start_face() == map.end_face() ? "share" : "do not share")
            << " a face\n  virtual closure: f(A) = " << inv.bracket_virtual.to_string("A") << '\n';
  if (!inv.realisable) return;
  const std::pair<const char*, const kpo::knot_invariants*> closures[] = {{"over ", &*inv.over},
                                                                          {"under", &*inv.under}};
  for (const auto& [what, k] : closures)
    std::cout << "  " << what << " closure: " << k->crossings << " crossings, V(t) = " << k->jones
              << ", Δ(t) = " << k->alexander << ", det " << k->determinant << " -> " << name_of(*k)
              << '\n';
  std::cout << "  " << kpo::legal_moves(p).size() << " legal moves from here\n\n";
}

}  // namespace

int main() {
  // 1. Tie an overhand knot with two Cross moves of the end terminal.
  kpo::pdata rope;
  report(rope);
  const kpo::move steps[] = {kpo::ce_move{1, kpo::level::upper, +1},   // over the start: a loop
                             kpo::ce_move{2, kpo::level::lower, +1}};  // under, into the loop
  for (const kpo::move& m : steps) {
    if (!kpo::is_legal(rope, m)) {
      std::cerr << kpo::to_string(m) << " is not legal\n";
      return 1;
    }
    std::cout << "== " << kpo::to_string(m) << '\n';
    rope = kpo::apply(rope, m);
    report(rope);
  }
  const auto over = kpo::invariants_of(rope).over;
  if (!over || over->knot() != kpo::knot_match{"3_1", false}) return 1;  // the trefoil

  // 2. Knots from the table: KnotInfo's PD codes, cut open into ropes.
  for (const char* name : {"3_1", "4_1", "8_16"}) {
    const auto entry = kpo::find_knot(name);
    const kpo::pdata cut = entry->diagram().cut_open(1);
    std::cout << "== KnotInfo " << name << ", PD " << entry->pd_code() << '\n';
    report(cut);
  }

  // 3. The production Jones polynomial on a random 30-crossing rope.
  const kpo::pdata big = kpo::testing::random_realisable_state(30, 2024);
  const kpo::closed_diagram closed = kpo::over_closure(big);
  const auto t0 = std::chrono::steady_clock::now();
  const kpo::laurent v = kpo::jones(closed);
  const auto t1 = std::chrono::steady_clock::now();
  std::cout << "random 30-crossing rope: over closure has " << closed.crossings()
            << " crossings, width " << kpo::bracket_width(closed) << ", V(t) has "
            << v.terms().size() << " terms, computed in "
            << std::chrono::duration<double, std::milli>(t1 - t0).count() << " ms\n";
  return 0;
}
