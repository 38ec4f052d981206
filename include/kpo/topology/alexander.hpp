/// @file
/// The Alexander polynomial (Conway-normalised) and the determinant of a classical knot
/// diagram, exactly, from the Wirtinger presentation's Alexander matrix
/// (docs/invariants.md#alexander).
#pragma once

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <limits>
#include <optional>
#include <stdexcept>
#include <utility>
#include <vector>

#include "kpo/core/assert.hpp"
#include "kpo/core/error.hpp"
#include "kpo/topology/closed_diagram.hpp"
#include "kpo/topology/laurent.hpp"

namespace kpo {

namespace detail {

/// Deterministic Miller–Rabin for 32-bit n (bases 2, 3, 5, 7 suffice below 3.2·10⁹).
template <class = void>
[[nodiscard]] inline bool is_prime_u32(std::uint32_t n) {
  if (n < 2) return false;
  for (std::uint32_t q : {2u, 3u, 5u, 7u})
    if (n % q == 0) return n == q;
  std::uint32_t d = n - 1;
  int r = 0;
  while (d % 2 == 0) {
    d /= 2;
    ++r;
  }
  for (std::uint64_t a : {2u, 3u, 5u, 7u}) {
    std::uint64_t x = 1, b = a, e = d;
    while (e) {
      if (e & 1) x = x * b % n;
      b = b * b % n;
      e >>= 1;
    }
    if (x == 1 || x == n - 1) continue;
    bool composite = true;
    for (int i = 1; i < r && composite; ++i) {
      x = x * x % n;
      if (x == n - 1) composite = false;
    }
    if (composite) return false;
  }
  return true;
}

/// The k-th largest prime below 2^31 (k = 0, 1, …), cached.
template <class = void>
[[nodiscard]] inline std::uint32_t modular_prime(std::size_t k) {
  static thread_local std::vector<std::uint32_t> primes;
  std::uint32_t x = primes.empty() ? 0x7FFFFFFFu : primes.back() - 2;
  while (primes.size() <= k) {
    while (!is_prime_u32(x)) x -= 2;
    primes.push_back(x);
    x -= 2;
  }
  return primes[k];
}

template <class = void>
[[nodiscard]] inline std::uint32_t pow_mod(std::uint64_t b, std::uint64_t e, std::uint32_t p) {
  std::uint64_t x = 1;
  b %= p;
  while (e) {
    if (e & 1) x = x * b % p;
    b = b * b % p;
    e >>= 1;
  }
  return static_cast<std::uint32_t>(x);
}

/// One entry a + b·t of the Alexander matrix.
struct alexander_entry {
  int column;
  int a;
  int b;
};

/// Determinant mod p of the matrix rows evaluated at t, by Gaussian elimination. O(k³).
template <class = void>
[[nodiscard]] inline std::uint32_t det_mod(const std::vector<std::vector<alexander_entry>>& rows,
                                           std::uint32_t t, std::uint32_t p,
                                           std::vector<std::uint32_t>& work) {
  const std::size_t k = rows.size();
  if (k == 0) return 1;
  work.assign(k * k, 0);
  for (std::size_t r = 0; r < k; ++r)
    for (const auto& e : rows[r]) {
      const auto sp = static_cast<std::int64_t>(p);
      const std::int64_t v =
          (static_cast<std::int64_t>(e.a) + static_cast<std::int64_t>(e.b) * t) % sp + sp;
      auto& w = work[r * k + static_cast<std::size_t>(e.column)];
      w = static_cast<std::uint32_t>((w + static_cast<std::uint64_t>(v)) % p);
    }
  std::uint64_t det = 1;
  for (std::size_t c = 0; c < k; ++c) {
    std::size_t piv = c;
    while (piv < k && work[piv * k + c] == 0) ++piv;
    if (piv == k) return 0;
    if (piv != c) {
      for (std::size_t j = c; j < k; ++j) std::swap(work[piv * k + j], work[c * k + j]);
      det = (p - det) % p;
    }
    const std::uint64_t pv = work[c * k + c];
    det = det * pv % p;
    const std::uint64_t inv = pow_mod(pv, p - 2, p);
    for (std::size_t r = c + 1; r < k; ++r) {
      const std::uint64_t f = work[r * k + c] * inv % p;
      if (f == 0) continue;
      const std::uint64_t nf = p - f;
      for (std::size_t j = c; j < k; ++j)
        work[r * k + j] = static_cast<std::uint32_t>((work[r * k + j] + nf * work[c * k + j]) % p);
    }
  }
  return static_cast<std::uint32_t>(det);
}

/// Coefficients (degree 0..D) mod p of the polynomial with values v[i] at x = i, by Newton's
/// divided differences. O(D²).
template <class = void>
[[nodiscard]] inline std::vector<std::uint32_t> interpolate_mod(std::vector<std::uint32_t> v,
                                                                std::uint32_t p) {
  const std::size_t n = v.size();
  // Divided differences with nodes 0..n-1: v[i] ← (v[i] − v[i−1]) / (i − (i−j)).
  for (std::size_t j = 1; j < n; ++j)
    for (std::size_t i = n - 1; i >= j; --i) {
      const std::uint64_t diff = (v[i] + static_cast<std::uint64_t>(p) - v[i - 1]) % p;
      v[i] = static_cast<std::uint32_t>(diff * pow_mod(j, p - 2, p) % p);
      if (i == j) break;
    }
  // Newton form Σ v[j] Π_{i<j} (x − i) to monomials (Horner from the top).
  std::vector<std::uint64_t> c(n, 0);
  for (std::size_t j = n; j-- > 0;) {
    // c ← c·(x − j) + v[j]
    for (std::size_t i = n - 1; i > 0; --i) c[i] = (c[i - 1] + (p - (j % p)) * c[i]) % p;
    c[0] = ((p - (j % p)) * c[0] + v[j]) % p;
  }
  std::vector<std::uint32_t> out(n);
  for (std::size_t i = 0; i < n; ++i) out[i] = static_cast<std::uint32_t>(c[i]);
  return out;
}

/// Little-endian base-2^32 natural number, just enough for Chinese remaindering.
struct small_bigint {
  std::vector<std::uint32_t> limb;
  void mul_add(std::uint32_t m, std::uint32_t a) {
    std::uint64_t carry = a;
    for (auto& l : limb) {
      const std::uint64_t v = static_cast<std::uint64_t>(l) * m + carry;
      l = static_cast<std::uint32_t>(v);
      carry = v >> 32;
    }
    if (carry) limb.push_back(static_cast<std::uint32_t>(carry));
  }
  [[nodiscard]] int compare(const small_bigint& o) const {
    std::size_t n = std::max(limb.size(), o.limb.size());
    while (n-- > 0) {
      const std::uint32_t x = n < limb.size() ? limb[n] : 0, y = n < o.limb.size() ? o.limb[n] : 0;
      if (x != y) return x < y ? -1 : 1;
    }
    return 0;
  }
  /// this − o for this ≥ o.
  [[nodiscard]] small_bigint minus(const small_bigint& o) const {
    small_bigint r = *this;
    std::int64_t borrow = 0;
    for (std::size_t i = 0; i < r.limb.size(); ++i) {
      std::int64_t v = static_cast<std::int64_t>(r.limb[i]) - borrow -
                       (i < o.limb.size() ? static_cast<std::int64_t>(o.limb[i]) : 0);
      borrow = v < 0 ? 1 : 0;
      if (v < 0) v += std::int64_t{1} << 32;
      r.limb[i] = static_cast<std::uint32_t>(v);
    }
    return r;
  }
  /// The value if it is below 2^63.
  [[nodiscard]] std::optional<std::int64_t> to_int64() const {
    std::size_t n = limb.size();
    while (n > 0 && limb[n - 1] == 0) --n;
    if (n > 2 || (n == 2 && limb[1] >= 0x80000000u)) return std::nullopt;
    std::uint64_t v = 0;
    for (std::size_t i = n; i-- > 0;) v = (v << 32) | limb[i];
    return static_cast<std::int64_t>(v);
  }
};

/// The symmetric representative in (−P/2, P/2) of the residues r[i] mod primes[i] (Garner).
/// @throws std::overflow_error if it does not fit int64.
template <class = void>
[[nodiscard]] inline std::int64_t chinese_remainder(const std::vector<std::uint32_t>& r,
                                                    const std::vector<std::uint32_t>& primes) {
  const std::size_t k = r.size();
  std::vector<std::uint32_t> v(k);  // mixed-radix digits
  for (std::size_t i = 0; i < k; ++i) {
    const std::uint32_t p = primes[i];
    // x_i = (r_i − (v_0 + v_1 p_0 + … )) / (p_0 … p_{i−1}) mod p_i
    std::uint64_t acc = 0, prod = 1;
    for (std::size_t j = 0; j < i; ++j) {
      acc = (acc + v[j] * prod) % p;
      prod = prod * (primes[j] % p) % p;
    }
    const std::uint64_t diff = (r[i] + static_cast<std::uint64_t>(p) - acc) % p;
    v[i] = static_cast<std::uint32_t>(diff * pow_mod(prod, p - 2, p) % p);
  }
  small_bigint x, modulus;
  x.limb = {0};
  modulus.limb = {1};
  for (std::size_t i = k; i-- > 0;) x.mul_add(primes[i], v[i]);
  for (std::size_t i = 0; i < k; ++i) modulus.mul_add(primes[i], 0);
  small_bigint twice = x;
  twice.mul_add(2, 0);
  if (twice.compare(modulus) < 0) {
    if (auto val = x.to_int64()) return *val;
  } else {
    if (auto val = modulus.minus(x).to_int64()) return -*val;
  }
  raise<std::overflow_error>("alexander: a coefficient does not fit int64");
}

/// The Alexander matrix of a classical diagram with M ≥ 2 crossings, last row and column
/// deleted: Wirtinger arcs (maximal over-arcs) 0..M−1, the arc after the n-th under passage
/// being arc n mod M; at a crossing with over arc k, incoming under arc i and outgoing j the
/// Fox derivative row is (1−t)·x_k + t·x_i − x_j for sign + and (1−t)·x_k − x_i + t·x_j for
/// sign − (the two conjugation directions; swapping them gives the mirror, same Δ).
template <class = void>
[[nodiscard]] inline std::vector<std::vector<alexander_entry>> alexander_matrix(
    const closed_diagram& d) {
  const int n = d.size(), m = d.crossings();
  std::vector<int> arc_after(static_cast<std::size_t>(n + 1), 0);  // Wirtinger arc of arc p
  int count = 0;
  for (int p = 1; p <= n; ++p) {
    arc_after[static_cast<std::size_t>(p)] = count % m;  // rope arc p (entering passage p)
    if (!d.is_upper(p)) ++count;
  }
  const auto arc_of = [&](int p) { return arc_after[static_cast<std::size_t>(p)]; };
  std::vector<std::vector<alexander_entry>> rows;
  for (int l = 1; l <= n; ++l) {
    if (d.is_upper(l)) continue;
    const int u = d.sigma(l);
    const int k = arc_of(u), i = arc_of(l), j = arc_of(l == n ? 1 : l + 1);
    std::vector<alexander_entry> row;
    const auto add = [&](int col, int a, int b) {
      if (col == m - 1) return;  // deleted column
      for (auto& e : row)
        if (e.column == col) {
          e.a += a;
          e.b += b;
          return;
        }
      row.push_back({col, a, b});
    };
    add(k, 1, -1);
    if (d.sign(l) > 0) {
      add(i, 0, 1);
      add(j, -1, 0);
    } else {
      add(i, -1, 0);
      add(j, 0, 1);
    }
    std::erase_if(row, [](const alexander_entry& e) { return e.a == 0 && e.b == 0; });
    rows.push_back(std::move(row));
  }
  rows.pop_back();  // one Wirtinger relation is redundant
  return rows;
}

}  // namespace detail

/// The Alexander polynomial Δ(t) of a classical knot diagram, Conway-normalised: Δ(t) =
/// Δ(1/t) and Δ(1) = 1 (docs/invariants.md#alexander); the circle and every unknot diagram give 1.
/// Computed exactly as the determinant of the Alexander matrix (Wirtinger presentation, Fox
/// calculus), evaluated at M points modulo enough 31-bit primes to beat the Hadamard bound,
/// interpolated and Chinese-remaindered. Complexity O(M⁴ · primes) with primes ≈ 2M/31 + 1.
/// @throws invalid_input if the diagram is virtual; std::overflow_error if a coefficient does
/// not fit int64.
template <class = void>
[[nodiscard]] inline laurent alexander(const closed_diagram& d) {
  if (!d.is_classical())
    detail::raise<invalid_input>("alexander: the diagram is virtual (not planar)");
  if (d.crossings() <= 1) return laurent::constant(1);
  const auto rows = detail::alexander_matrix(d);
  const std::size_t k = rows.size();
  double log2_bound = 1;  // Hadamard-type bound: Π_rows Σ |a| + |b|, plus sign bit
  for (const auto& row : rows) {
    int norm = 0;
    for (const auto& e : row) norm += std::abs(e.a) + std::abs(e.b);
    log2_bound += std::log2(std::max(norm, 1));
  }
  std::vector<std::uint32_t> primes;
  double log2_modulus = 0;
  while (log2_modulus < log2_bound + 2) {
    primes.push_back(detail::modular_prime(primes.size()));
    log2_modulus += std::log2(static_cast<double>(primes.back()));
  }
  // coefficients[i][prime]: the det's coefficient of t^i (degree ≤ k) modulo each prime.
  std::vector<std::vector<std::uint32_t>> residues(k + 1);
  std::vector<std::uint32_t> work;
  for (std::uint32_t p : primes) {
    std::vector<std::uint32_t> values(k + 1);
    for (std::size_t x = 0; x <= k; ++x)
      values[x] = detail::det_mod(rows, static_cast<std::uint32_t>(x), p, work);
    const auto c = detail::interpolate_mod(std::move(values), p);
    for (std::size_t i = 0; i <= k; ++i) residues[i].push_back(c[i]);
  }
  std::vector<laurent::coefficient> coef(k + 1);
  for (std::size_t i = 0; i <= k; ++i) coef[i] = detail::chinese_remainder(residues[i], primes);
  laurent det = laurent::from_coefficients(0, std::move(coef));
  KPO_ASSERT(!det.is_zero(), "a knot's Alexander polynomial is nonzero");
  const int span = det.high_exponent() - det.low_exponent();
  KPO_ASSERT(span % 2 == 0, "a knot's Alexander polynomial has even span");
  det = det.shifted(-(det.low_exponent() + span / 2));
  if (det.value_at(1) < 0) det = -det;
  KPO_ASSERT(det.value_at(1) == 1 && det.is_symmetric(), "Conway normalisation");
  return det;
}

/// The Alexander polynomial of a knot given by some representative ±t^k·Δ(t) (KnotInfo's
/// text, for instance), Conway-normalised: symmetric with value 1 at t = 1.
/// @throws invalid_input if no unit multiple is symmetric with Δ(1) = 1.
template <class = void>
[[nodiscard]] inline laurent conway_normalised(const laurent& p) {
  if (p.is_zero()) detail::raise<invalid_input>("Alexander polynomial: zero");
  const int span = p.high_exponent() - p.low_exponent();
  if (span % 2 != 0) detail::raise<invalid_input>("Alexander polynomial: odd span");
  laurent q = p.shifted(-(p.low_exponent() + span / 2));
  if (q.value_at(1) < 0) q = -q;
  if (q.value_at(1) != 1 || !q.is_symmetric())
    detail::raise<invalid_input>("Alexander polynomial " + p.to_string() +
                                 ": no unit multiple is symmetric with value 1 at t = 1");
  return q;
}

/// The determinant |Δ(−1)| of a classical knot diagram (= |V(−1)|).
/// @throws as `alexander`.
template <class = void>
[[nodiscard]] inline std::int64_t knot_determinant(const closed_diagram& d) {
  const std::int64_t v = alexander(d).value_at(-1);
  return v < 0 ? -v : v;
}

}  // namespace kpo
