// Fuzzes the K-data reader (`kdata_from_json`, behind `read_kdata` and plan files). Accepted
// K-data must round-trip exactly and yield a P-data.
#include "fuzz_support.hpp"
#include "json_common.hpp"
#include "kpo/geometry.hpp"
#include "kpo/io/json.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const auto j = kpo::fuzz::parse_json(data, size);
  if (!j) return 0;
  const auto k = kpo::fuzz::accepted([&] { return kpo::kdata_from_json(*j); });
  if (!k) return 0;
  KPO_FUZZ_CHECK(kpo::kdata_from_json(nlohmann::json::parse(nlohmann::json(*k).dump())) == *k,
                 "K-data JSON round trip");
  kpo::fuzz::expect_kpo_errors([&] { (void)kpo::kdata_to_pdata(*k); });
  return 0;
}
