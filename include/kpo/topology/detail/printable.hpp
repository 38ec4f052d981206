/// @file
/// Quoting pieces of untrusted input in error messages: control bytes, NUL and bytes outside
/// printable ASCII are written as `\xNN` (and `\` as `\\`), and long pieces are cut short, so
/// a message never copies raw binary to a terminal (docs/limits.md).
#pragma once

#include <cstddef>
#include <string>
#include <string_view>

namespace kpo::detail {

/// `text` with every byte outside 0x20..0x7E written as `\xNN` and `\` as `\\`; at most
/// `max_bytes` input bytes are shown, followed by "... (N bytes)" when the text is longer.
template <class = void>
[[nodiscard]] inline std::string printable(std::string_view text, std::size_t max_bytes = 80) {
  static constexpr char hex[] = "0123456789abcdef";
  std::string out;
  const std::size_t shown = text.size() < max_bytes ? text.size() : max_bytes;
  out.reserve(shown + 16);
  for (std::size_t i = 0; i < shown; ++i) {
    const auto c = static_cast<unsigned char>(text[i]);
    if (c == '\\') {
      out += "\\\\";
    } else if (c >= 0x20 && c < 0x7F) {
      out += static_cast<char>(c);
    } else {
      out += "\\x";
      out += hex[c >> 4];
      out += hex[c & 15];
    }
  }
  if (shown < text.size()) out += "... (" + std::to_string(text.size()) + " bytes)";
  return out;
}

}  // namespace kpo::detail
