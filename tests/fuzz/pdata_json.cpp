// Fuzzes the P-data JSON reader (`pdata_from_json`, behind `read_pdata_json` and plan states).
#include "fuzz_support.hpp"
#include "json_common.hpp"
#include "kpo/io/json.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const auto j = kpo::fuzz::parse_json(data, size);
  if (!j) return 0;
  const auto p = kpo::fuzz::accepted([&] { return kpo::pdata_from_json(*j); });
  if (!p) return 0;
  KPO_FUZZ_CHECK(kpo::pdata_from_json(nlohmann::json(*p)) == *p, "P-data JSON round trip");
  KPO_FUZZ_CHECK(kpo::pdata::parse(p->to_string()) == *p, "P-data text round trip");
  return 0;
}
