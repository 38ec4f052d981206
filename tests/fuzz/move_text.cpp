// Fuzzes the move text reader (`parse_identified_move`, `parse_move`: `kpo apply`, plan files)
// and applying the move to a few states.
#include <string>
#include <string_view>

#include "fuzz_support.hpp"
#include "kpo/topology.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  const auto im = kpo::fuzz::accepted([&] { return kpo::parse_identified_move(text); });
  if (!im) return 0;
  KPO_FUZZ_CHECK(kpo::parse_move(kpo::to_string(im->m)) == im->m, "move text round trip");
  static const kpo::pdata states[] = {
      kpo::pdata{},
      kpo::pdata::parse("1 2 3 4 5 6\n4 5 6 1 2 3\n3 1 2 4 2 1\n"),
      kpo::pdata::parse("1 2 3 4\n3 4 1 2\n4 3 3 4\n"),
  };
  for (const kpo::pdata& p : states) {
    const auto q = kpo::fuzz::accepted([&] { return kpo::apply(p, im->m); });
    if (!q) continue;
    const int d = q->size() - p.size();
    KPO_FUZZ_CHECK(d == 0 || d == 2 || d == -2 || d == 4 || d == -4,
                   "a move changes at most two crossings");
  }
  return 0;
}
