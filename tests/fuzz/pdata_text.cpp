// Fuzzes the P-data text reader (`pdata::parse`, the input of `kpo apply/identify/invariants`)
// and what the CLI does with a state: realisability, closures, the invariants (curls removed
// first), the reversed reading.
#include <stdexcept>
#include <string_view>

#include "fuzz_support.hpp"
#include "kpo/topology.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  const auto p = kpo::fuzz::accepted([&] { return kpo::pdata::parse(text); });
  if (!p) return 0;
  KPO_FUZZ_CHECK(kpo::pdata::parse(p->to_string()) == *p, "text round trip");
  KPO_FUZZ_CHECK(p->reversed().reversed() == *p, "reversal is an involution");
  const bool realisable = kpo::is_realisable(*p);
  KPO_FUZZ_CHECK(realisable == kpo::is_realisable(p->reversed()), "reversal keeps realisability");
  // The invariants: anything up to the documented limit is computed, or refused by the limit
  // (invalid_input); a virtual diagram too wide for the bracket programme is its documented
  // std::length_error.
  std::optional<kpo::rope_invariants> inv;
  try {
    inv = kpo::fuzz::accepted([&] { return kpo::invariants_of(*p); });
  } catch (const std::length_error&) {
    return 0;
  }
  if (!inv) return 0;
  KPO_FUZZ_CHECK(inv->crossings == p->crossings(), "crossing count");
  KPO_FUZZ_CHECK(inv->realisable == realisable, "realisability");
  if (realisable) {
    KPO_FUZZ_CHECK(inv->over && inv->under, "closures of a realisable rope");
    KPO_FUZZ_CHECK(inv->over->alexander.value_at(1) == 1, "Alexander polynomial at 1");
    KPO_FUZZ_CHECK(inv->over->jones.value_at(1) == 1, "Jones polynomial at 1");
  }
  return 0;
}
