// Shared helpers of kpo's libFuzzer harnesses (docs/limits.md, "Fuzzing"). A harness calls one
// input-facing entry point; bad input must come back as a kpo::invalid_input (caught here).
// Anything else — a foreign exception, a crash, a sanitizer report, a broken property
// (KPO_FUZZ_CHECK) — is a finding.
#pragma once

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <optional>
#include <span>
#include <string>

#include "kpo/core/error.hpp"

namespace kpo::fuzz {

/// Aborts with a message (libFuzzer then saves the input) if a property fails.
#define KPO_FUZZ_CHECK(cond, what)                                                              \
  do {                                                                                          \
    if (!(cond)) {                                                                              \
      std::fprintf(stderr, "kpo fuzz property failed: %s (%s:%d)\n", what, __FILE__, __LINE__); \
      std::abort();                                                                             \
    }                                                                                           \
  } while (0)

/// Reads fixed-size values from the front of the input; zeros once it runs out.
class byte_reader {
 public:
  byte_reader(const std::uint8_t* data, std::size_t size) : data_(data), size_(size) {}
  [[nodiscard]] std::uint8_t byte() { return pos_ < size_ ? data_[pos_++] : 0; }
  [[nodiscard]] double raw_double() {
    unsigned char b[sizeof(double)] = {};
    for (auto& x : b) x = byte();
    double d = 0;
    std::memcpy(&d, b, sizeof d);
    return d;
  }
  /// A value in [lo, hi] from two bytes.
  [[nodiscard]] double in_range(double lo, double hi) {
    const unsigned v = static_cast<unsigned>(byte()) << 8 | byte();
    return lo + (hi - lo) * static_cast<double>(v) / 65535.0;
  }
  [[nodiscard]] std::size_t left() const { return size_ - pos_; }
  [[nodiscard]] const std::uint8_t* rest() const { return data_ + pos_; }

 private:
  const std::uint8_t* data_;
  std::size_t size_;
  std::size_t pos_ = 0;
};

/// `f()`, or nothing if it refuses the input with kpo's documented input error. What the
/// caller then does with an accepted value must not throw at all.
template <class F>
auto accepted(F&& f) -> std::optional<decltype(f())> {
  try {
    return f();
  } catch (const kpo::invalid_input&) {
    return std::nullopt;
  }
}

/// Runs `f`, accepting kpo's documented input errors.
template <class F>
void expect_kpo_errors(F&& f) {
  try {
    f();
  } catch (const kpo::invalid_input&) {
  }
}

}  // namespace kpo::fuzz
