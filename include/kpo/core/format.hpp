/// @file
/// The text of a number for messages and text forms, without `<sstream>` (which costs every
/// unit that includes it about 0.4 s to compile: docs/compile-cost.md).
#pragma once

#include <cstddef>
#include <cstdio>
#include <string>

namespace kpo::detail {

/// `v` as `std::ostream` prints it with `precision(precision)` — and `std::fixed` when `fixed`
/// — which the standard defines as printf's `%.<precision>g` (`%.<precision>f`).
template <class = void>
[[nodiscard]] std::string format_number(double v, int precision, bool fixed = false) {
  char buf[64];
  const int n = std::snprintf(buf, sizeof buf, fixed ? "%.*f" : "%.*g", precision, v);
  if (n < 0) return {};
  const auto len = static_cast<std::size_t>(n);
  if (len < sizeof buf) return std::string(buf, len);
  std::string s(len, '\0');  // a fixed-point 1e300 needs 300 digits
  std::snprintf(s.data(), len + 1, fixed ? "%.*f" : "%.*g", precision, v);
  return s;
}

}  // namespace kpo::detail
