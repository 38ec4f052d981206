/// @file
/// Exact Laurent polynomials with integer coefficients (the values of the knot invariants).
#pragma once

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <functional>
#include <optional>
#include <ostream>
#include <stdexcept>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "kpo/core/error.hpp"

namespace kpo {

namespace detail {
/// Checked int64 arithmetic: a Laurent coefficient that leaves the int64 range is an
/// `std::overflow_error`, never undefined behaviour.
template <class = void>
[[nodiscard]] inline std::int64_t checked_add(std::int64_t a, std::int64_t b) {
  std::int64_t r = 0;
  if (__builtin_add_overflow(a, b, &r))
    raise<std::overflow_error>("laurent: coefficient overflows int64");
  return r;
}
template <class = void>
[[nodiscard]] inline std::int64_t checked_mul(std::int64_t a, std::int64_t b) {
  std::int64_t r = 0;
  if (__builtin_mul_overflow(a, b, &r))
    raise<std::overflow_error>("laurent: coefficient overflows int64");
  return r;
}
}  // namespace detail

/// A Laurent polynomial Σ c_e x^e with `std::int64_t` coefficients and `int` exponents, the
/// value type of the Kauffman bracket (in A), the Jones polynomial (in t) and the Alexander
/// polynomial (in t) (docs/invariants.md).
///
/// Stored densely from the lowest to the highest nonzero term, always trimmed, so `==` is
/// equality of polynomials. A regular value type. Arithmetic is exact: a coefficient that
/// leaves the int64 range throws `std::overflow_error`.
class laurent {
 public:
  /// Coefficient type.
  using coefficient = std::int64_t;

  /// The zero polynomial.
  laurent() = default;

  /// The constant polynomial `c`.
  [[nodiscard]] static laurent constant(coefficient c) { return monomial(c, 0); }

  /// The monomial `c·x^e`.
  [[nodiscard]] static laurent monomial(coefficient c, int e) {
    laurent p;
    if (c != 0) {
      p.low_ = e;
      p.coef_.push_back(c);
    }
    return p;
  }

  /// The polynomial Σ_i `coefficients[i]`·x^(low+i). Zeros at either end are trimmed.
  [[nodiscard]] static laurent from_coefficients(int low, std::vector<coefficient> coefficients) {
    laurent p;
    p.low_ = low;
    p.coef_ = std::move(coefficients);
    p.trim();
    return p;
  }

  /// The polynomial Σ c·x^e over (e, c) pairs; repeated exponents are added.
  /// @throws std::overflow_error if a sum leaves the int64 range.
  [[nodiscard]] static laurent from_terms(const std::vector<std::pair<int, coefficient>>& terms) {
    laurent p;
    for (const auto& [e, c] : terms) p += monomial(c, e);
    return p;
  }

  /// Parses a polynomial in the variable `var` (default `t`): a sum of terms `c`, `c*t`,
  /// `c*t^e`, `t^e`, `t^(e)` with optional signs; blanks are ignored. Reads KnotInfo's text
  /// (`t^(-2)-t^(-1)+ 1-t+ t^2`, `2-3*t+2*t^2`) and the output of `to_string`. "0" and the
  /// empty string are the zero polynomial.
  /// @throws invalid_input naming the character where parsing failed.
  [[nodiscard]] static laurent parse(std::string_view text, std::string_view var = "t") {
    std::string s;
    for (char ch : text)
      if (ch != ' ' && ch != '\t' && ch != '\r' && ch != '\n') s += ch;
    laurent p;
    std::size_t i = 0;
    const auto fail = [&](const std::string& why) {
      detail::raise<invalid_input>("polynomial '" + std::string(text) + "': " + why +
                                   " at character " + std::to_string(i + 1) + " (blanks removed)");
    };
    const auto read_int = [&](std::int64_t& out) {
      const std::size_t start = i;
      std::int64_t v = 0;
      while (i < s.size() && s[i] >= '0' && s[i] <= '9') {
        v = detail::checked_add(detail::checked_mul(v, 10), s[i] - '0');
        ++i;
      }
      if (i == start) return false;
      out = v;
      return true;
    };
    if (s.empty() || s == "0") return p;
    while (i < s.size()) {
      coefficient sign = 1;
      if (s[i] == '+' || s[i] == '-') {
        sign = s[i] == '-' ? -1 : 1;
        ++i;
      } else if (i != 0) {
        fail("expected '+' or '-'");
      }
      std::int64_t c = 1;
      const bool has_number = read_int(c);
      int e = 0;
      if (i < s.size() && s[i] == '*') {
        if (!has_number) fail("'*' without a coefficient");
        ++i;
        if (s.compare(i, var.size(), var) != 0) fail("expected '" + std::string(var) + "'");
      }
      if (!var.empty() && s.compare(i, var.size(), var) == 0) {
        i += var.size();
        e = 1;
        if (i < s.size() && s[i] == '^') {
          ++i;
          const bool paren = i < s.size() && s[i] == '(';
          if (paren) ++i;
          coefficient esign = 1;
          if (i < s.size() && (s[i] == '-' || s[i] == '+')) {
            esign = s[i] == '-' ? -1 : 1;
            ++i;
          }
          std::int64_t ev = 0;
          if (!read_int(ev) || ev > 1'000'000'000) fail("expected an exponent");
          e = static_cast<int>(esign * ev);
          if (paren) {
            if (i >= s.size() || s[i] != ')') fail("expected ')'");
            ++i;
          }
        }
      } else if (!has_number) {
        fail("expected a number or '" + std::string(var) + "'");
      }
      p += monomial(sign * c, e);
    }
    return p;
  }

  /// True for the zero polynomial.
  [[nodiscard]] bool is_zero() const noexcept { return coef_.empty(); }
  /// Lowest exponent with a nonzero coefficient. Precondition: not zero.
  [[nodiscard]] int low_exponent() const noexcept { return low_; }
  /// Highest exponent with a nonzero coefficient. Precondition: not zero.
  [[nodiscard]] int high_exponent() const noexcept {
    return low_ + static_cast<int>(coef_.size()) - 1;
  }
  /// Coefficient of x^e (0 outside the stored range).
  [[nodiscard]] coefficient operator[](int e) const noexcept {
    if (coef_.empty() || e < low_ || e > high_exponent()) return 0;
    return coef_[static_cast<std::size_t>(e - low_)];
  }
  /// The nonzero terms (exponent, coefficient), exponents increasing.
  [[nodiscard]] std::vector<std::pair<int, coefficient>> terms() const {
    std::vector<std::pair<int, coefficient>> out;
    for (std::size_t i = 0; i < coef_.size(); ++i)
      if (coef_[i] != 0) out.emplace_back(low_ + static_cast<int>(i), coef_[i]);
    return out;
  }
  /// The dense coefficients from `low_exponent()` to `high_exponent()`.
  [[nodiscard]] const std::vector<coefficient>& coefficients() const noexcept { return coef_; }

  /// −p.
  [[nodiscard]] laurent operator-() const {
    laurent r = *this;
    for (auto& c : r.coef_) c = detail::checked_mul(c, -1);
    return r;
  }
  /// p + q. @throws std::overflow_error on coefficient overflow. Complexity O(size).
  laurent& operator+=(const laurent& q) { return add(q, 1); }
  /// p − q. @throws std::overflow_error on coefficient overflow. Complexity O(size).
  laurent& operator-=(const laurent& q) { return add(q, -1); }
  /// p·q. @throws std::overflow_error on coefficient overflow. Complexity O(size(p)·size(q)).
  laurent& operator*=(const laurent& q) { return *this = *this * q; }

  friend laurent operator+(laurent p, const laurent& q) { return p += q; }
  friend laurent operator-(laurent p, const laurent& q) { return p -= q; }
  friend laurent operator*(const laurent& p, const laurent& q) {
    if (p.is_zero() || q.is_zero()) return {};
    std::vector<coefficient> c(p.coef_.size() + q.coef_.size() - 1, 0);
    for (std::size_t i = 0; i < p.coef_.size(); ++i) {
      if (p.coef_[i] == 0) continue;
      for (std::size_t j = 0; j < q.coef_.size(); ++j)
        c[i + j] = detail::checked_add(c[i + j], detail::checked_mul(p.coef_[i], q.coef_[j]));
    }
    return from_coefficients(p.low_ + q.low_, std::move(c));
  }
  friend bool operator==(const laurent&, const laurent&) = default;

  /// p^k for k ≥ 0 (p^0 = 1). @throws std::overflow_error on coefficient overflow.
  [[nodiscard]] laurent pow(unsigned k) const {
    laurent result = constant(1), base = *this;
    while (k) {
      if (k & 1u) result *= base;
      k >>= 1u;
      if (k) base *= base;
    }
    return result;
  }

  /// x^k·p (shifts every exponent by k).
  [[nodiscard]] laurent shifted(int k) const {
    laurent r = *this;
    if (!r.is_zero()) r.low_ += k;
    return r;
  }

  /// p(x^k) for k ≠ 0; k = −1 is the mirror substitution x → 1/x.
  /// @throws invalid_input if k = 0.
  [[nodiscard]] laurent substitute_power(int k) const {
    if (k == 0) detail::raise<invalid_input>("laurent::substitute_power: k must be nonzero");
    std::vector<std::pair<int, coefficient>> t;
    for (const auto& [e, c] : terms()) t.emplace_back(e * k, c);
    return from_terms(t);
  }

  /// p(x^(1/k)): divides every exponent by k ≠ 0 when all are multiples of k (k < 0 also
  /// inverts the variable); nullopt otherwise. Used for V(t) = f(A = t^(−1/4)) (k = −4).
  [[nodiscard]] std::optional<laurent> divide_exponents(int k) const {
    if (k == 0) return std::nullopt;
    std::vector<std::pair<int, coefficient>> t;
    for (const auto& [e, c] : terms()) {
      if (e % k != 0) return std::nullopt;
      t.emplace_back(e / k, c);
    }
    return from_terms(t);
  }

  /// True if p(x) = p(1/x).
  [[nodiscard]] bool is_symmetric() const { return substitute_power(-1) == *this; }

  /// Exact value at the integer t. Negative exponents need t = ±1.
  /// @throws invalid_input if the polynomial has negative exponents and |t| ≠ 1;
  /// std::overflow_error if the value leaves the int64 range.
  [[nodiscard]] std::int64_t value_at(std::int64_t t) const {
    if (is_zero()) return 0;
    if (low_ < 0 && t != 1 && t != -1)
      detail::raise<invalid_input>("laurent::value_at: negative exponents need t = 1 or t = -1");
    std::int64_t v = 0;
    for (std::size_t i = coef_.size(); i-- > 0;)  // Horner on x^low·Σ c_i x^i
      v = detail::checked_add(detail::checked_mul(v, t), coef_[i]);
    const bool odd_low = (low_ % 2) != 0;
    if (low_ != 0 && t == -1 && odd_low) v = detail::checked_mul(v, -1);
    if (low_ > 0 && t != 1 && t != -1)
      for (int i = 0; i < low_; ++i) v = detail::checked_mul(v, t);
    return v;
  }

  /// Floating-point value at t (t ≠ 0 when there are negative exponents).
  [[nodiscard]] double evaluate(double t) const {
    double v = 0;
    for (std::size_t i = coef_.size(); i-- > 0;) v = v * t + static_cast<double>(coef_[i]);
    return is_zero() ? 0.0 : v * std::pow(t, low_);
  }

  /// Human-readable form, exponents increasing: `t + t^3 - t^4`, `-t^-2 + 3`, `0`.
  [[nodiscard]] std::string to_string(std::string_view var = "t") const {
    if (is_zero()) return "0";
    std::string out;
    bool first = true;
    for (const auto& [e, c] : terms()) {
      if (!first)
        out += c < 0 ? " - " : " + ";
      else if (c < 0)
        out += '-';
      first = false;
      append_term(out, c < 0 ? -c : c, e, var, false);
    }
    return out;
  }

  /// KnotInfo's text form: exponents increasing, `*` before powers, negative powers as
  /// `t^(-2)`, and `plus` (KnotInfo writes `"+ "` in its Jones column and `"+"` in its
  /// Alexander column) before every positive term but the first, e.g. `t^(-2)-t^(-1)+ 1-t+ t^2`.
  [[nodiscard]] std::string to_knotinfo(std::string_view plus = "+ ",
                                        std::string_view var = "t") const {
    if (is_zero()) return "0";
    std::string out;
    bool first = true;
    for (const auto& [e, c] : terms()) {
      if (c < 0)
        out += '-';
      else if (!first)
        out += plus;
      first = false;
      append_term(out, c < 0 ? -c : c, e, var, true);
    }
    return out;
  }

 private:
  static void append_term(std::string& out, coefficient abs_c, int e, std::string_view var,
                          bool knotinfo) {
    if (e == 0) {
      out += std::to_string(abs_c);
      return;
    }
    if (abs_c != 1) out += std::to_string(abs_c) + "*";
    out += var;
    if (e == 1) return;
    out += '^';
    if (knotinfo && e < 0)
      out += "(" + std::to_string(e) + ")";
    else
      out += std::to_string(e);
  }

  laurent& add(const laurent& q, coefficient sign) {
    if (q.is_zero()) return *this;
    if (is_zero()) {
      *this = q;
      if (sign < 0) *this = -*this;
      return *this;
    }
    const int lo = std::min(low_, q.low_);
    const int hi = std::max(high_exponent(), q.high_exponent());
    std::vector<coefficient> c(static_cast<std::size_t>(hi - lo + 1), 0);
    for (std::size_t i = 0; i < coef_.size(); ++i)
      c[static_cast<std::size_t>(low_ - lo) + i] = coef_[i];
    for (std::size_t i = 0; i < q.coef_.size(); ++i) {
      auto& dst = c[static_cast<std::size_t>(q.low_ - lo) + i];
      dst = detail::checked_add(dst, detail::checked_mul(sign, q.coef_[i]));
    }
    low_ = lo;
    coef_ = std::move(c);
    trim();
    return *this;
  }

  void trim() {
    std::size_t b = 0;
    while (b < coef_.size() && coef_[b] == 0) ++b;
    if (b == coef_.size()) {
      coef_.clear();
      low_ = 0;
      return;
    }
    std::size_t e = coef_.size();
    while (coef_[e - 1] == 0) --e;
    coef_.erase(coef_.begin() + static_cast<std::ptrdiff_t>(e), coef_.end());
    coef_.erase(coef_.begin(), coef_.begin() + static_cast<std::ptrdiff_t>(b));
    low_ += static_cast<int>(b);
  }

  int low_ = 0;                    // exponent of coef_[0]; 0 for the zero polynomial
  std::vector<coefficient> coef_;  // trimmed: first and last nonzero
};

/// Writes `p.to_string()`.
template <class = void>
inline std::ostream& operator<<(std::ostream& os, const laurent& p) { return os << p.to_string(); }

}  // namespace kpo

/// Hash of a Laurent polynomial, for unordered containers.
template <>
struct std::hash<kpo::laurent> {
  std::size_t operator()(const kpo::laurent& p) const noexcept {
    constexpr std::uint64_t basis = 1469598103934665603u;  // FNV-1a
    std::uint64_t h = basis ^ static_cast<std::uint32_t>(p.low_exponent());
    for (auto c : p.coefficients()) {
      h ^= static_cast<std::uint64_t>(c);
      h *= 1099511628211ull;
    }
    return static_cast<std::size_t>(h);
  }
};
