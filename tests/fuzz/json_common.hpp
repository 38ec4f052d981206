// The JSON harnesses' first step: the bytes as a JSON document (malformed JSON is nlohmann's
// parse_error, which `read_json_file` turns into an invalid_input; nothing to test here).
#pragma once

#include <nlohmann/json.hpp>
#include <optional>

namespace kpo::fuzz {

inline std::optional<nlohmann::json> parse_json(const std::uint8_t* data, std::size_t size) {
  nlohmann::json j = nlohmann::json::parse(data, data + size, nullptr, false);
  if (j.is_discarded()) return std::nullopt;
  return j;
}

}  // namespace kpo::fuzz
