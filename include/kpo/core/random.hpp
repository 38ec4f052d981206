/// @file
/// The library's one source of reproducible random numbers: a seed type, an engine whose
/// draws are mapped from its bits by our own arithmetic (never by the implementation-defined
/// standard distributions), and a fast stream for bulk noise. Used by the simulated ropes and
/// demonstrations (sim/), the test generators (testing/) and the restarts of numeric IK.
/// See docs/geometry.md ("Random numbers").
#pragma once

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <span>
#include <vector>

#include "kpo/core/assert.hpp"

namespace kpo {

// std::uniform_*_distribution, std::normal_distribution and std::discrete_distribution are
// implementation-defined: the same seed gives other numbers with another standard library.
// std::mt19937_64 and splitmix64 are fixed bit for bit, and every mapping below uses only
// their bits and integer or IEEE arithmetic, so a seed means the same draws everywhere.

/// The seed of every random draw in kpo.
using random_seed = std::uint64_t;

/// splitmix64: seeds and hashes (Steele, Lea, Flood 2014).
[[nodiscard]] constexpr std::uint64_t splitmix64(std::uint64_t x) noexcept {
  x += 0x9e3779b97f4a7c15ull;
  x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ull;
  x = (x ^ (x >> 27)) * 0x94d049bb133111ebull;
  return x ^ (x >> 31);
}

/// Uniform double in [0, 1) from the top 53 bits.
[[nodiscard]] constexpr double unit_double(std::uint64_t bits) noexcept {
  return static_cast<double>(bits >> 11) * 0x1.0p-53;
}

/// A standard-normal approximation from one 64-bit word: the Irwin–Hall sum of four 16-bit
/// uniforms, centred and scaled to variance 1 (support ±3.46σ). Integer arithmetic only.
[[nodiscard]] constexpr double irwin_hall_normal(std::uint64_t bits) noexcept {
  const std::uint64_t s =
      (bits & 0xffff) + ((bits >> 16) & 0xffff) + ((bits >> 32) & 0xffff) + (bits >> 48);
  // mean 4·65535/2, variance 4·(65536² − 1)/12
  constexpr double mean = 131070.0, inv_sd = 1.0 / 37837.23142;
  return (static_cast<double>(s) - mean) * inv_sd;
}

namespace detail {

// std::mt19937_64 written out (the standard fixes it bit for bit, [rand.predef]: its 10000th
// output from the default seed 5489 is 9981545732273789042), so that the library's engine does
// not pull in <random> and its distributions, some 0.4 s of every unit (docs/compile-cost.md).
class mt19937_64 {
 public:
  explicit constexpr mt19937_64(std::uint64_t seed) noexcept {
    x_[0] = seed;
    for (std::size_t i = 1; i < n; ++i)
      x_[i] = 6364136223846793005ull * (x_[i - 1] ^ (x_[i - 1] >> 62)) + i;
  }
  constexpr std::uint64_t operator()() noexcept {
    if (i_ == n) twist();
    std::uint64_t z = x_[i_++];
    z ^= (z >> 29) & 0x5555555555555555ull;
    z ^= (z << 17) & 0x71d67fffeda60000ull;
    z ^= (z << 37) & 0xfff7eee000000000ull;
    return z ^ (z >> 43);
  }

 private:
  static constexpr std::size_t n = 312, m = 156;
  static constexpr std::uint64_t upper = ~std::uint64_t{0} << 31, lower = ~upper;
  static constexpr std::uint64_t mix(std::uint64_t hi, std::uint64_t lo) noexcept {
    const std::uint64_t y = (hi & upper) | (lo & lower);
    return (y >> 1) ^ ((y & 1) ? 0xb5026f5aa96619e9ull : 0);
  }
  constexpr void twist() noexcept {
    std::size_t k = 0;
    for (; k < n - m; ++k) x_[k] = x_[k + m] ^ mix(x_[k], x_[k + 1]);
    for (; k < n - 1; ++k) x_[k] = x_[k + m - n] ^ mix(x_[k], x_[k + 1]);
    x_[n - 1] = x_[m - 1] ^ mix(x_[n - 1], x_[0]);
    i_ = 0;
  }
  std::uint64_t x_[n]{};
  std::size_t i_ = n;
};

}  // namespace detail

/// The library's random engine: std::mt19937_64 seeded with the seed itself, with portable
/// mappings of its bits. A standard UniformRandomBitGenerator (`operator()` gives the raw
/// 64 bits), so it also drives code that only needs bits.
class random_engine {
 public:
  using result_type = std::uint64_t;
  explicit random_engine(random_seed seed = 0) : e_(seed) {}
  [[nodiscard]] static constexpr result_type min() noexcept { return 0; }
  [[nodiscard]] static constexpr result_type max() noexcept {
    return std::numeric_limits<result_type>::max();
  }
  /// Raw 64 bits.
  result_type operator()() { return e_(); }
  /// Raw 64 bits (for seeding other streams).
  result_type bits() { return e_(); }
  /// Uniform in [0, 1) (`unit_double`).
  double uniform() { return unit_double(e_()); }
  /// Uniform in [a, b).
  double uniform(double a, double b) { return a + (b - a) * uniform(); }
  /// Uniform integer in [0, n) (n ≥ 1), by rejection: no modulo bias.
  std::size_t index(std::size_t n) {
    KPO_ASSERT(n >= 1, "random_engine::index of an empty range");
    const auto range = static_cast<std::uint64_t>(n);
    const std::uint64_t limit = max() - max() % range;
    std::uint64_t x = 0;
    do x = e_();
    while (x >= limit);
    return static_cast<std::size_t>(x % range);
  }
  /// Uniform integer in [a, b] (a ≤ b).
  int integer(int a, int b) {
    KPO_ASSERT(a <= b, "random_engine::integer of an empty range");
    const auto span = static_cast<std::size_t>(static_cast<std::int64_t>(b) - a + 1);
    return static_cast<int>(a + static_cast<std::int64_t>(index(span)));
  }
  /// True with probability p.
  bool chance(double p) { return uniform() < p; }
  /// Approximately standard normal (`irwin_hall_normal`).
  double normal() { return irwin_hall_normal(e_()); }
  /// An index i in [0, w.size()) with probability w[i] / Σw (weights ≥ 0, not all 0): the
  /// first i whose running sum exceeds a uniform draw in [0, Σw).
  std::size_t weighted_index(std::span<const double> w) {
    double total = 0;
    for (double x : w) total += x;
    KPO_ASSERT(!w.empty() && total > 0, "random_engine::weighted_index needs a positive weight");
    const double u = uniform() * total;
    double acc = 0;
    for (std::size_t i = 0; i < w.size(); ++i) {
      acc += w[i];
      if (u < acc && w[i] > 0) return i;
    }
    for (std::size_t i = w.size(); i-- > 0;)  // rounding: the last positive weight
      if (w[i] > 0) return i;
    return 0;
  }

 private:
  detail::mt19937_64 e_;
};

/// Φ⁻¹(p), the standard normal quantile, for 0 < p < 1: Acklam's rational approximation
/// (relative error < 1.2e-9), refined by one Halley step on erfc.
[[nodiscard]] inline double normal_quantile(double p) noexcept {
  static constexpr double a[] = {-3.969683028665376e+01, 2.209460984245205e+02,
                                 -2.759285104469687e+02, 1.383577518672690e+02,
                                 -3.066479806614716e+01, 2.506628277459239e+00};
  static constexpr double b[] = {-5.447609879822406e+01, 1.615858368580409e+02,
                                 -1.556989798598866e+02, 6.680131188771972e+01,
                                 -1.328068155288572e+01};
  static constexpr double c[] = {-7.784894002430293e-03, -3.223964580411365e-01,
                                 -2.400758277161838e+00, -2.549732539343734e+00,
                                 4.374664141464968e+00,  2.938163982698783e+00};
  static constexpr double d[] = {7.784695709041462e-03, 3.224671290700398e-01,
                                 2.445134137142996e+00, 3.754408661907416e+00};
  double x;
  if (p < 0.02425) {
    const double q = std::sqrt(-2 * std::log(p));
    x = (((((c[0] * q + c[1]) * q + c[2]) * q + c[3]) * q + c[4]) * q + c[5]) /
        ((((d[0] * q + d[1]) * q + d[2]) * q + d[3]) * q + 1);
  } else if (p > 1 - 0.02425) {
    const double q = std::sqrt(-2 * std::log(1 - p));
    x = -(((((c[0] * q + c[1]) * q + c[2]) * q + c[3]) * q + c[4]) * q + c[5]) /
        ((((d[0] * q + d[1]) * q + d[2]) * q + d[3]) * q + 1);
  } else {
    const double q = p - 0.5, r = q * q;
    x = (((((a[0] * r + a[1]) * r + a[2]) * r + a[3]) * r + a[4]) * r + a[5]) * q /
        (((((b[0] * r + b[1]) * r + b[2]) * r + b[3]) * r + b[4]) * r + 1);
  }
  const double e = 0.5 * std::erfc(-x / std::sqrt(2.0)) - p;
  const double u = e * std::sqrt(2 * 3.141592653589793) * std::exp(x * x / 2);
  return x - u / (1 + x * u / 2);
}

/// 4096 standard-normal quantiles at (i + ½)/4096 (16 KiB, stays in L1): a 12-bit index gives
/// a normal sample with support ±3.67σ, so one 64-bit word yields five.
[[nodiscard]] inline const float* normal_table() {
  static const std::vector<float> t = [] {
    std::vector<float> v(4096);
    for (std::size_t i = 0; i < v.size(); ++i)
      v[i] = static_cast<float>(normal_quantile((static_cast<double>(i) + 0.5) / 4096.0));
    return v;
  }();
  return t.data();
}

/// xoshiro256** (Blackman, Vigna 2018): a fast stream for per-pixel noise.
class fast_random_stream {
 public:
  explicit fast_random_stream(random_seed seed) noexcept {
    std::uint64_t x = seed;
    for (auto& w : s_) w = splitmix64(x++);
  }
  std::uint64_t next() noexcept {
    const std::uint64_t result = rotl(s_[1] * 5, 7) * 9;
    const std::uint64_t t = s_[1] << 17;
    s_[2] ^= s_[0];
    s_[3] ^= s_[1];
    s_[1] ^= s_[2];
    s_[0] ^= s_[3];
    s_[2] ^= t;
    s_[3] = rotl(s_[3], 45);
    return result;
  }
  double normal() noexcept { return irwin_hall_normal(next()); }
  double uniform() noexcept { return unit_double(next()); }
  /// Four standard-normal samples from one word, through `normal_table()`.
  void normal4(const float* table, float out[4]) noexcept {
    const std::uint64_t b = next();
    out[0] = table[b & 0xfff];
    out[1] = table[(b >> 12) & 0xfff];
    out[2] = table[(b >> 24) & 0xfff];
    out[3] = table[(b >> 36) & 0xfff];
  }

 private:
  static constexpr std::uint64_t rotl(std::uint64_t x, int k) noexcept {
    return (x << k) | (x >> (64 - k));
  }
  std::uint64_t s_[4];
};

}  // namespace kpo
