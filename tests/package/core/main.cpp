// Consumer of the installed package: the README's snippet, built against find_package(kpo).
#include <kpo/kpo.hpp>

#include <iostream>

int main() {
  const kpo::pdata before = kpo::pdata::parse("1 2 3 4 5 6\n4 5 6 1 2 3\n3 1 2 4 2 1\n");
  const kpo::pdata after = kpo::apply(before, kpo::parse_move("Ce s=2 terminal=over sign=+"));
  const std::vector<kpo::identified_move> moves = kpo::identify(before, after);
  for (const kpo::identified_move& m : moves) std::cout << kpo::to_string(m) << '\n';
  const kpo::rope_invariants inv = kpo::invariants_of(after);
  if (inv.over && inv.over->knot()) std::cout << inv.over->knot()->name << '\n';
  return moves.size() == 1 && before.reversed().reversed() == before ? 0 : 1;
}
