// Fuzzes the plan reader (`plan_from_json`, behind `read_plan`): reading validates but computes
// no invariants, so it must stay quick on any input; an accepted plan must round-trip.
#include "kpo/io/plan_json.hpp"

#include "fuzz_support.hpp"
#include "json_common.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const auto j = kpo::fuzz::parse_json(data, size);
  if (!j) return 0;
  const auto p = kpo::fuzz::accepted([&] { return kpo::plan_from_json(*j); });
  if (!p) return 0;
  // K-data is written back only if it was read (all states have it, or none).
  const bool with_kdata = !p->states.empty() && !p->states.front().k.points.empty();
  const kpo::plan q =
      kpo::plan_from_json(nlohmann::json::parse(kpo::plan_to_json(*p, with_kdata).dump()));
  KPO_FUZZ_CHECK(q.steps == p->steps && q.knot == p->knot && q.states.size() == p->states.size(),
                 "plan JSON round trip");
  return 0;
}
