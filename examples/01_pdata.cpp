// 01_pdata: the topological state of a rope (P-data, docs/topology.md#p-data) and the five movement
// primitives (docs/topology.md#moves). Parses the thesis' Fig. 3.3, reads it back through the
// accessors, applies one primitive of each kind and undoes them with the thesis' transition
// functions.
#include <iostream>

#include "kpo/topology.hpp"

int main() {
  // The thesis' Fig. 3.3: ids 1..n, then σ (the other passage of the same crossing), then the
  // cross attribute (1 upper/−, 2 lower/−, 3 upper/+, 4 lower/+).
  const kpo::pdata fig = kpo::pdata::parse(
      "# Fig. 3.3\n"
      "1 2 3 4 5 6\n"
      "4 5 6 1 2 3\n"
      "3 1 2 4 2 1\n");
  std::cout << "Fig. 3.3 has " << fig.crossings() << " crossings, " << fig.segments()
            << " segments, writhe " << fig.writhe() << '\n';
  for (int p = 1; p <= fig.size(); ++p)
    std::cout << "  passage " << p << ": meets " << fig.sigma(p) << ", "
              << (fig.is_upper(p) ? "upper" : "lower") << ", sign " << (fig.sign(p) > 0 ? '+' : '-')
              << '\n';

  // Traced from the other end: same crossings, numbered backwards, same signs.
  std::cout << "reversed:\n" << fig.reversed();

  // Bad input is rejected with a message naming the column.
  try {
    (void)kpo::pdata::parse("1 2 3 4\n2 3 4 1\n3 4 3 4\n");
  } catch (const kpo::invalid_pdata& e) {
    std::cout << "rejected: " << e.what() << '\n';
  }

  // One movement primitive of each kind, in the text form (docs/topology.md#move-text-forms). Call
  // apply qualified: `move` is a std::variant, so an unqualified apply(p, m) would also find
  // std::apply.
  for (const char* text :
       {"R1 s=3 first=upper sign=+", "R2 s=2 u=5 top=u pairing=antiparallel sign=-",
        "R3 i=2 j=6 k=4", "Cs s=3 terminal=under sign=-", "Ce s=2 terminal=over sign=+"}) {
    const kpo::move m = kpo::parse_move(text);
    const kpo::pdata after = kpo::apply(fig, m);
    std::cout << "\n" << kpo::to_string(m) << ":\n" << after;
    // ...and back with the matching transition function (one column deletion each)
    std::optional<kpo::pdata> back;
    if (const auto* r1 = std::get_if<kpo::r1_move>(&m)) back = kpo::transition_r1(after, r1->s);
    if (const auto* r2 = std::get_if<kpo::r2_move>(&m))
      back = kpo::transition_r2(after, r2->s, r2->u);
    if (std::holds_alternative<kpo::r3_move>(m)) back = kpo::apply(after, m);  // its own inverse
    if (const auto* cs = std::get_if<kpo::cs_move>(&m)) back = kpo::transition_cs(after, cs->s);
    if (const auto* ce = std::get_if<kpo::ce_move>(&m)) back = kpo::transition_ce(after, ce->s);
    if (!back || *back != fig) {
      std::cerr << "the inverse did not give Fig. 3.3 back\n";
      return 1;
    }
  }

  // The R3 triangle of Fig. 3.3 (type F, legal by the sign rule of docs/topology.md#r3).
  for (const kpo::r3_move& m : kpo::r3_moves(fig))
    std::cout << "\nR3 candidate " << kpo::to_string(m) << ": type "
              << static_cast<char>(*kpo::r3_type_of(fig, m)) << '\n';

  // A move that does not fit is an invalid_move with the reason.
  try {
    (void)kpo::apply(fig, kpo::parse_move("R3 i=2 j=4 k=6"));
  } catch (const kpo::invalid_move& e) {
    std::cout << "rejected: " << e.what() << '\n';
  }
  return 0;
}
