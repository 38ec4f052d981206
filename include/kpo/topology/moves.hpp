/// @file
/// The five movement primitives R1, R2, R3, Cs, Ce on P-data (docs/topology.md#moves, thesis
/// §3.2–3.3): value types, forward `apply`, the thesis' inverse transition functions, R3 types A–H
/// with the sign rule, and the text form `R1 s=3 first=upper sign=+`.
#pragma once

#include <array>
#include <compare>
#include <cstdint>
#include <initializer_list>
#include <optional>
#include <ostream>
#include <string>
#include <string_view>
#include <utility>
#include <variant>
#include <vector>

#include "kpo/core/error.hpp"
#include "kpo/topology/detail/columns.hpp"
#include "kpo/topology/detail/printable.hpp"
#include "kpo/topology/pdata.hpp"

namespace kpo {

/// R2: which of the two folded segments carries the upper passages of the two new crossings.
enum class r2_top : std::uint8_t { s, u };

/// R2: how the two new passages on segment s pair with the two on segment u
/// (docs/topology.md#moves). `parallel`: σ(s) = u+2, σ(s+1) = u+3; `antiparallel`: σ(s) = u+3,
/// σ(s+1) = u+2.
enum class r2_pairing : std::uint8_t { parallel, antiparallel };

/// Reidemeister move I on segment `s` (1 ≤ s ≤ n+1): a curl with new passages s, s+1; `first`
/// is the vertical position of passage s, `sign` (+1/−1) the curl crossing's sign.
/// Old passages p ≥ s become p+2. Text form `R1 s=S first=upper|lower sign=+|-`.
struct r1_move {
  int s = 1;
  level first = level::upper;
  int sign = 1;
  friend bool operator==(const r1_move&, const r1_move&) = default;
  friend auto operator<=>(const r1_move&, const r1_move&) = default;
};

/// Reidemeister move II between segments s ≤ u (both in 1..n+1; s = u folds one segment over
/// itself, docs/topology.md#corrections, item 3): new passages s, s+1 on segment s and u+2, u+3 on
/// segment u, paired as `pairing` says; `top` names the segment whose new passages are upper. The
/// crossing at passage s has `sign`, the other crossing the opposite sign. Old p: p < s stays, s ≤
/// p < u becomes p+2, p ≥ u becomes p+4.
/// Text form `R2 s=S u=U top=s|u pairing=parallel|antiparallel sign=+|-`.
struct r2_move {
  int s = 1;
  int u = 1;
  r2_top top = r2_top::s;
  r2_pairing pairing = r2_pairing::parallel;
  int sign = 1;
  friend bool operator==(const r2_move&, const r2_move&) = default;
  friend auto operator<=>(const r2_move&, const r2_move&) = default;
};

/// Reidemeister move III on segments i (top: bounded by two upper passages), j (middle: one
/// upper, one lower) and k (bottom: two lower), each in 2..n, whose six bounding passages form a
/// triangle. It reverses the order of the two passages on each strand (types A↔H, B↔G, C↔F,
/// D↔E); no passage is added or renumbered. Text form `R3 i=I j=J k=K`.
struct r3_move {
  int i = 2;
  int j = 4;
  int k = 6;
  friend bool operator==(const r3_move&, const r3_move&) = default;
  friend auto operator<=>(const r3_move&, const r3_move&) = default;
};

/// Cross move of the start terminal over (`terminal = upper`) or under (`lower`) segment s
/// (1 ≤ s ≤ n+1): new passage 1 (the terminal's) paired with new passage s+1; old p < s becomes
/// p+1, p ≥ s becomes p+2. `Cs s=1` gives the same state as `R1 s=1` (docs/topology.md#moves).
/// Text form `Cs s=S terminal=over|under sign=+|-`.
struct cs_move {
  int s = 1;
  level terminal = level::upper;
  int sign = 1;
  friend bool operator==(const cs_move&, const cs_move&) = default;
  friend auto operator<=>(const cs_move&, const cs_move&) = default;
};

/// Cross move of the end terminal over (`terminal = upper`) or under (`lower`) segment s
/// (1 ≤ s ≤ n+1): new passage n+2 (the terminal's) paired with new passage s; old p ≥ s
/// becomes p+1. `Ce s=n+1` gives the same state as `R1 s=n+1` (docs/topology.md#moves).
/// Text form `Ce s=S terminal=over|under sign=+|-`.
struct ce_move {
  int s = 1;
  level terminal = level::upper;
  int sign = 1;
  friend bool operator==(const ce_move&, const ce_move&) = default;
  friend auto operator<=>(const ce_move&, const ce_move&) = default;
};

/// Any movement primitive. Ordered by kind (R1 < R2 < R3 < Cs < Ce), then by the parameters in
/// declaration order — the canonical order of identification results.
using move = std::variant<r1_move, r2_move, r3_move, cs_move, ce_move>;

/// The thesis' eight R3 types (Fig. 3.8, docs/topology.md#r3), from (x_T, x_M, x_B): A=(1,1,1),
/// B=(1,1,0), C=(1,0,1), D=(1,0,0), E=(0,1,1), F=(0,1,0), G=(0,0,1), H=(0,0,0), where x_T = 1 iff
/// passage i−1 meets the middle strand, x_M = 1 iff j−1 meets the top strand, x_B = 1 iff k−1 meets
/// the top strand.
enum class r3_type : char { A = 'A', B, C, D, E, F, G, H };

namespace detail {

/// The six passages of an R3 triangle and what meets what (docs/topology.md#r3). `t_m` is the top
/// strand's passage at its crossing with the middle strand, `m_t` the middle strand's passage
/// there, etc.
struct r3_triangle {
  int t_m, t_b, m_t, m_b, b_t, b_m;
  bool x_t, x_m, x_b;
  int sign_tm, sign_tb, sign_mb;
  [[nodiscard]] r3_type type() const noexcept {
    const int idx = (x_t ? 0 : 4) + (x_m ? 0 : 2) + (x_b ? 0 : 1);
    return static_cast<r3_type>('A' + idx);
  }
  /// The R3 rule (docs/topology.md#r3): sign(TM)·sign(TB) = +1 ⇔ x_M = x_B, and sign(TB)·sign(MB) =
  /// +1 ⇔ x_T = x_M.
  [[nodiscard]] bool sign_rule_holds() const noexcept {
    return ((sign_tm * sign_tb > 0) == (x_m == x_b)) && ((sign_tb * sign_mb > 0) == (x_t == x_m));
  }
};

template <class = void>
inline std::string sign_text(int sign) { return sign > 0 ? "+" : "-"; }
template <class = void>
inline const char* level_text(level v) { return v == level::upper ? "upper" : "lower"; }
template <class = void>
inline const char* terminal_text(level v) { return v == level::upper ? "over" : "under"; }

/// Finds the R3 triangle on segments (i, j, k) of `p`, or explains in `why` (if non-null) why
/// there is none. Does not check the sign rule. Complexity: O(1).
template <class = void>
[[nodiscard]] inline std::optional<r3_triangle> find_r3_triangle(const pdata& p, const r3_move& m,
                                                                 std::string* why = nullptr) {
  const auto fail = [&](std::string msg) -> std::optional<r3_triangle> {
    if (why) *why = std::move(msg);
    return std::nullopt;
  };
  const int n = p.size();
  for (const auto& [name, seg] : {std::pair{"i", m.i}, std::pair{"j", m.j}, std::pair{"k", m.k}})
    if (seg < 2 || seg > n)
      return fail(std::string("segment ") + name + "=" + std::to_string(seg) +
                  " is out of range 2.." + std::to_string(n) +
                  " (R3 segments are bounded by two passages)");
  const auto apart = [](int a, int b) { return a - b >= 2 || b - a >= 2; };
  if (!apart(m.i, m.j) || !apart(m.i, m.k) || !apart(m.j, m.k))
    return fail("segments " + std::to_string(m.i) + ", " + std::to_string(m.j) + ", " +
                std::to_string(m.k) + " share a passage (the six passages must be distinct)");
  if (!p.is_upper(m.i - 1) || !p.is_upper(m.i))
    return fail("top segment i=" + std::to_string(m.i) + " is not bounded by two upper passages");
  if (p.is_upper(m.k - 1) || p.is_upper(m.k))
    return fail("bottom segment k=" + std::to_string(m.k) +
                " is not bounded by two lower passages");
  if (p.is_upper(m.j - 1) == p.is_upper(m.j))
    return fail("middle segment j=" + std::to_string(m.j) +
                " is not bounded by one upper and one lower passage");
  const auto on = [](int passage, int seg) { return passage == seg - 1 || passage == seg; };
  r3_triangle t{};
  const int a = p.sigma(m.i - 1);
  const int b = p.sigma(m.i);
  if (on(a, m.j) && on(b, m.k)) {
    t.x_t = true;
    t.t_m = m.i - 1;
    t.t_b = m.i;
  } else if (on(a, m.k) && on(b, m.j)) {
    t.x_t = false;
    t.t_m = m.i;
    t.t_b = m.i - 1;
  } else {
    return fail("the top strand's passages " + std::to_string(m.i - 1) + ", " +
                std::to_string(m.i) + " do not meet the middle and bottom segments once each");
  }
  t.m_t = p.sigma(t.t_m);
  t.b_t = p.sigma(t.t_b);
  t.m_b = t.m_t == m.j - 1 ? m.j : m.j - 1;
  t.b_m = t.b_t == m.k - 1 ? m.k : m.k - 1;
  if (p.sigma(t.m_b) != t.b_m)
    return fail("the middle strand's passage " + std::to_string(t.m_b) +
                " does not meet the bottom strand's passage " + std::to_string(t.b_m));
  t.x_m = t.m_t == m.j - 1;
  t.x_b = t.b_t == m.k - 1;
  t.sign_tm = p.sign(t.t_m);
  t.sign_tb = p.sign(t.t_b);
  t.sign_mb = p.sign(t.m_b);
  return t;
}

/// Why `m` cannot be applied to `p`, or nullopt if it can. Complexity: O(1).
template <class = void>
[[nodiscard]] inline std::optional<std::string> move_error(const pdata& p, const move& m);

}  // namespace detail

/// The text form (docs/topology.md#move-text-forms), e.g. `R1 s=3 first=upper sign=+`, `R3 i=2 j=4
/// k=6`. Round-trips with `parse_move`.
template <class = void>
[[nodiscard]] inline std::string to_string(const move& m) {
  using detail::sign_text;
  struct visitor {
    std::string operator()(const r1_move& x) const {
      return "R1 s=" + std::to_string(x.s) + " first=" + detail::level_text(x.first) +
             " sign=" + sign_text(x.sign);
    }
    std::string operator()(const r2_move& x) const {
      return "R2 s=" + std::to_string(x.s) + " u=" + std::to_string(x.u) +
             " top=" + (x.top == r2_top::s ? "s" : "u") +
             " pairing=" + (x.pairing == r2_pairing::parallel ? "parallel" : "antiparallel") +
             " sign=" + sign_text(x.sign);
    }
    std::string operator()(const r3_move& x) const {
      return "R3 i=" + std::to_string(x.i) + " j=" + std::to_string(x.j) +
             " k=" + std::to_string(x.k);
    }
    std::string operator()(const cs_move& x) const {
      return "Cs s=" + std::to_string(x.s) + " terminal=" + detail::terminal_text(x.terminal) +
             " sign=" + sign_text(x.sign);
    }
    std::string operator()(const ce_move& x) const {
      return "Ce s=" + std::to_string(x.s) + " terminal=" + detail::terminal_text(x.terminal) +
             " sign=" + sign_text(x.sign);
    }
  };
  return std::visit(visitor{}, m);
}

/// Writes the text form of a move.
template <class = void>
inline std::ostream& operator<<(std::ostream& os, const move& m) { return os << to_string(m); }

/// Parses the text form (docs/topology.md#move-text-forms): a kind (`R1`, `R2`, `R3`, `Cs`, `Ce`)
/// followed by every one of its `key=value` parameters exactly once, in any order, separated by
/// blanks. Values: integers for s, u, i, j, k; `upper|lower` (first), `over|under` (terminal),
/// `s|u` (top), `parallel|antiparallel` (pairing), `+|-|+1|-1` (sign). Only the syntax is checked
/// here; whether the move fits a state is checked by `apply`.
/// @throws invalid_move naming the offending token. Complexity: O(length).
template <class = void>
[[nodiscard]] inline move parse_move(std::string_view text) {
  const std::string whole = detail::printable(text);
  const auto bad = [&](const std::string& why) -> void {
    detail::raise<invalid_move>("move '" + whole + "': " + why);
  };
  std::vector<std::string_view> tokens;
  for (std::size_t pos = 0; pos < text.size();) {
    const std::size_t b = text.find_first_not_of(" \t\r\n", pos);
    if (b == std::string_view::npos) break;
    const std::size_t e = std::min(text.find_first_of(" \t\r\n", b), text.size());
    tokens.push_back(text.substr(b, e - b));
    pos = e;
  }
  if (tokens.empty()) bad("empty move (expected R1, R2, R3, Cs or Ce)");
  const std::string_view kind = tokens[0];
  std::vector<std::string_view> keys;
  if (kind == "R1")
    keys = {"s", "first", "sign"};
  else if (kind == "R2")
    keys = {"s", "u", "top", "pairing", "sign"};
  else if (kind == "R3")
    keys = {"i", "j", "k"};
  else if (kind == "Cs" || kind == "Ce")
    keys = {"s", "terminal", "sign"};
  else
    bad("unknown kind '" + detail::printable(kind) + "' (expected R1, R2, R3, Cs or Ce)");
  std::vector<std::string_view> values(keys.size());
  std::vector<bool> seen(keys.size(), false);
  for (std::size_t t = 1; t < tokens.size(); ++t) {
    const std::string_view tok = tokens[t];
    const std::size_t eq = tok.find('=');
    if (eq == std::string_view::npos || eq == 0 || eq + 1 == tok.size())
      bad("'" + detail::printable(tok) + "' is not of the form key=value");
    const std::string_view key = tok.substr(0, eq);
    const auto it = std::find(keys.begin(), keys.end(), key);
    if (it == keys.end())
      bad("unknown parameter '" + detail::printable(key) + "' for " + detail::printable(kind));
    const auto idx = static_cast<std::size_t>(it - keys.begin());
    if (seen[idx]) bad("parameter '" + detail::printable(key) + "' given twice");
    seen[idx] = true;
    values[idx] = tok.substr(eq + 1);
  }
  for (std::size_t idx = 0; idx < keys.size(); ++idx)
    if (!seen[idx]) bad("missing parameter '" + std::string(keys[idx]) + "'");
  const auto integer = [&](std::size_t idx) {
    int v = 0;
    const std::string_view s = values[idx];
    const auto [ptr, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
    if (ec != std::errc{} || ptr != s.data() + s.size())
      bad(std::string(keys[idx]) + "='" + detail::printable(s) + "' is not an integer");
    return v;
  };
  const auto choice = [&](std::size_t idx, std::string_view a, std::string_view b) {
    if (values[idx] == a) return false;
    if (values[idx] == b) return true;
    bad(std::string(keys[idx]) + " must be " + std::string(a) + " or " + std::string(b) +
        ", got '" + detail::printable(values[idx]) + "'");
    return false;
  };
  const auto sign = [&](std::size_t idx) {
    const std::string_view s = values[idx];
    if (s == "+" || s == "+1") return 1;
    if (s == "-" || s == "-1") return -1;
    bad("sign must be + or -, got '" + detail::printable(s) + "'");
    return 0;
  };
  const auto lvl = [](bool second) { return second ? level::lower : level::upper; };
  if (kind == "R1") return r1_move{integer(0), lvl(choice(1, "upper", "lower")), sign(2)};
  if (kind == "R2")
    return r2_move{
        integer(0), integer(1), choice(2, "s", "u") ? r2_top::u : r2_top::s,
        choice(3, "parallel", "antiparallel") ? r2_pairing::antiparallel : r2_pairing::parallel,
        sign(4)};
  if (kind == "R3") return r3_move{integer(0), integer(1), integer(2)};
  if (kind == "Cs") return cs_move{integer(0), lvl(choice(1, "over", "under")), sign(2)};
  return ce_move{integer(0), lvl(choice(1, "over", "under")), sign(2)};
}

/// The R3 type (A–H) of the triangle on segments (m.i, m.j, m.k) of `p`, or nullopt if those
/// segments do not bound a triangle with top i, middle j, bottom k (docs/topology.md#r3). The sign
/// rule is not checked here (see `r3_sign_rule_holds`). Complexity: O(1).
template <class = void>
[[nodiscard]] inline std::optional<r3_type> r3_type_of(const pdata& p, const r3_move& m) {
  const auto t = detail::find_r3_triangle(p, m);
  if (!t) return std::nullopt;
  return t->type();
}

/// True if (m.i, m.j, m.k) bound an R3 triangle in `p` whose crossing signs agree with its
/// type (docs/topology.md#r3): only then do the three strands bound a face, so that the move is
/// legal. Complexity: O(1).
template <class = void>
[[nodiscard]] inline bool r3_sign_rule_holds(const pdata& p, const r3_move& m) {
  const auto t = detail::find_r3_triangle(p, m);
  return t && t->sign_rule_holds();
}

/// The type R3 turns `t` into: the two passages on each strand swap (A↔H, B↔G, C↔F, D↔E).
[[nodiscard]] constexpr r3_type r3_flipped(r3_type t) noexcept {
  return static_cast<r3_type>('A' + ('H' - static_cast<char>(t)));
}

namespace detail {

template <class>
inline std::optional<std::string> move_error(const pdata& p, const move& m) {
  const int n = p.size();
  const std::string range = " is out of range 1.." + std::to_string(n + 1) + " (the state has " +
                            std::to_string(n) + " passages)";
  const auto sign_ok = [](int s) { return s == 1 || s == -1; };
  const auto level_ok = [](level v) { return v == level::upper || v == level::lower; };
  if (const auto* r1 = std::get_if<r1_move>(&m)) {
    if (r1->s < 1 || r1->s > n + 1) return "segment s=" + std::to_string(r1->s) + range;
    if (!level_ok(r1->first)) return std::string("first must be upper or lower");
    if (!sign_ok(r1->sign)) return "sign " + std::to_string(r1->sign) + " is not +1 or -1";
  } else if (const auto* r2 = std::get_if<r2_move>(&m)) {
    if (r2->s < 1 || r2->s > n + 1) return "segment s=" + std::to_string(r2->s) + range;
    if (r2->u < 1 || r2->u > n + 1) return "segment u=" + std::to_string(r2->u) + range;
    if (r2->s > r2->u)
      return "s=" + std::to_string(r2->s) + " must not exceed u=" + std::to_string(r2->u);
    if (r2->top != r2_top::s && r2->top != r2_top::u) return std::string("top must be s or u");
    if (r2->pairing != r2_pairing::parallel && r2->pairing != r2_pairing::antiparallel)
      return std::string("pairing must be parallel or antiparallel");
    if (!sign_ok(r2->sign)) return "sign " + std::to_string(r2->sign) + " is not +1 or -1";
  } else if (const auto* r3 = std::get_if<r3_move>(&m)) {
    std::string why;
    const auto t = find_r3_triangle(p, *r3, &why);
    if (!t) return "no R3 triangle there: " + why;
    if (!t->sign_rule_holds())
      return std::string("R3 sign rule broken (type ") + static_cast<char>(t->type()) +
             ", signs TM " + sign_text(t->sign_tm) + ", TB " + sign_text(t->sign_tb) + ", MB " +
             sign_text(t->sign_mb) + "): the three strands do not bound a face";
  } else {
    const int s =
        std::holds_alternative<cs_move>(m) ? std::get<cs_move>(m).s : std::get<ce_move>(m).s;
    const level term = std::holds_alternative<cs_move>(m) ? std::get<cs_move>(m).terminal
                                                          : std::get<ce_move>(m).terminal;
    const int sign =
        std::holds_alternative<cs_move>(m) ? std::get<cs_move>(m).sign : std::get<ce_move>(m).sign;
    if (s < 1 || s > n + 1) return "segment s=" + std::to_string(s) + range;
    if (!level_ok(term)) return std::string("terminal must be over or under");
    if (!sign_ok(sign)) return "sign " + std::to_string(sign) + " is not +1 or -1";
  }
  return std::nullopt;
}

/// apply for a move already known to be valid for `p`.
template <class = void>
[[nodiscard]] inline pdata apply_unchecked(const pdata& p, const move& m) {
  const int n = p.size();
  const auto code = [](level v, int sign) { return static_cast<std::uint8_t>(attr_code(v, sign)); };
  if (const auto* r1 = std::get_if<r1_move>(&m)) {
    const std::array cols{r1->s, r1->s + 1};
    const std::array sig{r1->s + 1, r1->s};
    const std::array at{code(r1->first, r1->sign), code(opposite(r1->first), r1->sign)};
    return insert_columns(p, cols, sig, at);
  }
  if (const auto* r2 = std::get_if<r2_move>(&m)) {
    const int s = r2->s;
    const int u = r2->u;
    const bool par = r2->pairing == r2_pairing::parallel;
    const level vs = r2->top == r2_top::s ? level::upper : level::lower;
    const level vu = opposite(vs);
    // crossing X1 at passage s has `sign`, crossing X2 at passage s+1 the opposite sign
    const int p_s = par ? u + 2 : u + 3;   // partner of s
    const int p_s1 = par ? u + 3 : u + 2;  // partner of s+1
    const std::array cols{s, s + 1, u + 2, u + 3};
    const std::array sig{p_s, p_s1, par ? s : s + 1, par ? s + 1 : s};
    const std::uint8_t a_s = code(vs, r2->sign);
    const std::uint8_t a_s1 = code(vs, -r2->sign);
    const std::uint8_t a_u2 = par ? code(vu, r2->sign) : code(vu, -r2->sign);
    const std::uint8_t a_u3 = par ? code(vu, -r2->sign) : code(vu, r2->sign);
    const std::array at{a_s, a_s1, a_u2, a_u3};
    return insert_columns(p, cols, sig, at);
  }
  if (const auto* r3 = std::get_if<r3_move>(&m)) {
    const auto t = find_r3_triangle(p, *r3);
    KPO_ASSERT(t.has_value(), "checked by move_error");
    std::vector<int> sigma = p.sigma_row();
    std::vector<std::uint8_t> attr = p.attr_row();
    // each strand's two passages swap roles; crossings keep their signs, strands their levels
    const int t_m = t->t_b, t_b = t->t_m, m_t = t->m_b, m_b = t->m_t, b_t = t->b_m, b_m = t->b_t;
    const auto set = [&](int x, int partner, level v, int sign) {
      sigma[static_cast<std::size_t>(x - 1)] = partner;
      attr[static_cast<std::size_t>(x - 1)] = code(v, sign);
    };
    set(t_m, m_t, level::upper, t->sign_tm);
    set(m_t, t_m, level::lower, t->sign_tm);
    set(t_b, b_t, level::upper, t->sign_tb);
    set(b_t, t_b, level::lower, t->sign_tb);
    set(m_b, b_m, level::upper, t->sign_mb);
    set(b_m, m_b, level::lower, t->sign_mb);
    return pdata::from_columns_unchecked(std::move(sigma), std::move(attr));
  }
  if (const auto* cs = std::get_if<cs_move>(&m)) {
    const std::array cols{1, cs->s + 1};
    const std::array sig{cs->s + 1, 1};
    const std::array at{code(cs->terminal, cs->sign), code(opposite(cs->terminal), cs->sign)};
    return insert_columns(p, cols, sig, at);
  }
  const auto& ce = std::get<ce_move>(m);
  const std::array cols{ce.s, n + 2};
  const std::array sig{n + 2, ce.s};
  const std::array at{code(opposite(ce.terminal), ce.sign), code(ce.terminal, ce.sign)};
  return insert_columns(p, cols, sig, at);
}

}  // namespace detail

/// True if `m` can be applied to `p` (segments in range, an R3 triangle obeying the sign rule
/// where R3 asks for one). Never throws. Complexity: O(1).
template <class = void>
[[nodiscard]] inline bool applicable(const pdata& p, const move& m) {
  return !detail::move_error(p, m).has_value();
}

/// Applies a movement primitive forwards, P_{t−1} → P_t, exactly as the table
/// (docs/topology.md#moves) says. Call it qualified, `kpo::apply(p, m)`: `move` is a
/// `std::variant`, so an unqualified `apply(p, m)` also finds `std::apply` by argument-dependent
/// lookup and fails to compile.
/// @throws invalid_move naming the move and what does not fit (segment out of range, no R3
/// triangle there, R3 sign rule broken, s > u, a sign other than ±1).
/// Complexity: O(n).
template <class = void>
[[nodiscard]] inline pdata apply(const pdata& before, const move& m) {
  if (auto why = detail::move_error(before, m))
    detail::raise<invalid_move>(to_string(m) + ": " + *why);
  return detail::apply_unchecked(before, m);
}

/// Every legal R3 move of `p` (triangle present and sign rule obeyed), in increasing (i, j, k).
/// Complexity: O(n).
template <class = void>
[[nodiscard]] inline std::vector<r3_move> r3_moves(const pdata& p) {
  std::vector<r3_move> out;
  const int n = p.size();
  const auto seg_of = [](int passage, bool upper_end) { return upper_end ? passage : passage + 1; };
  for (int i = 2; i <= n; ++i) {
    if (!p.is_upper(i - 1) || !p.is_upper(i)) continue;
    const int a = p.sigma(i - 1);
    const int b = p.sigma(i);
    // passage a bounds segment a (as its end) or segment a+1 (as its start); same for b
    for (int ea = 0; ea < 2; ++ea)
      for (int eb = 0; eb < 2; ++eb)
        for (int swap = 0; swap < 2; ++swap) {
          const int sa = seg_of(a, ea == 0);
          const int sb = seg_of(b, eb == 0);
          const r3_move m = swap ? r3_move{i, sb, sa} : r3_move{i, sa, sb};
          const auto t = detail::find_r3_triangle(p, m);
          if (t && t->sign_rule_holds()) out.push_back(m);
        }
  }
  std::sort(out.begin(), out.end());
  out.erase(std::unique(out.begin(), out.end()), out.end());
  return out;
}

// ---- the thesis' transition functions (inverse moves), all one column deletion -------------

namespace detail {
/// Throws invalid_move("<name>(P|<args>): <what>") unless `ok`; the message is built only then.
template <class = void>
inline void require_index(bool ok, const char* name, std::initializer_list<int> args,
                          const char* what, int bound) {
  if (ok) return;
  std::string msg = std::string(name) + "(P|";
  bool first = true;
  for (const int a : args) {
    if (!first) msg += ',';
    msg += std::to_string(a);
    first = false;
  }
  raise<invalid_move>(msg + "): " + what + std::to_string(bound));
}
}  // namespace detail

/// R_I(P|i) (thesis §3.3.2): undoes an R1 on segment i — removes columns i, i+1 of `after` and
/// renumbers the rest (ids and σ values) order-preservingly.
/// @returns nullopt if columns i, i+1 are not one crossing (σ(i) ≠ i+1).
/// @throws invalid_move if i is not in 1..n−1. Complexity: O(n).
template <class = void>
[[nodiscard]] inline std::optional<pdata> transition_r1(const pdata& after, int i) {
  detail::require_index(i >= 1 && i + 1 <= after.size(), "R_I", {i}, "index out of range 1..",
                        after.size() - 1);
  if (after.sigma(i) != i + 1) return std::nullopt;
  const std::array cols{i, i + 1};
  return detail::delete_columns(after, cols);
}

/// R_II(P|i,j) (thesis §3.3.3, docs/topology.md#corrections, items 3 and 4): undoes an R2 on
/// segments i ≤ j — removes columns i, i+1, j+2, j+3 and renumbers order-preservingly (ids i+2..j+1
/// drop by 2, later ones by 4, σ values alike).
/// @returns nullopt unless {σ(i), σ(i+1)} = {j+2, j+3} with passages i, i+1 at one vertical
/// position and of opposite signs (|attr(i) − attr(i+1)| = 2).
/// @throws invalid_move unless 1 ≤ i ≤ j and j+3 ≤ n. Complexity: O(n).
template <class = void>
[[nodiscard]] inline std::optional<pdata> transition_r2(const pdata& after, int i, int j) {
  detail::require_index(i >= 1 && i <= j && j + 3 <= after.size(), "R_II", {i, j},
                        "needs 1 <= i <= j <= n-3 = ", after.size() - 3);
  const int a = after.sigma(i);
  const int b = after.sigma(i + 1);
  if (!((a == j + 2 && b == j + 3) || (a == j + 3 && b == j + 2))) return std::nullopt;
  if (after.vertical(i) != after.vertical(i + 1) || after.sign(i) == after.sign(i + 1))
    return std::nullopt;
  const std::array cols{i, i + 1, j + 2, j + 3};
  return detail::delete_columns(after, cols);
}

/// R_III(P|i,j,k) (thesis §3.3.4, docs/topology.md#corrections, item 2): removes the six passages
/// i−1, i, j−1, j, k−1, k of the R3 triangle on segments i (top), j (middle), k (bottom). An R3
/// happened between P_{t−1} and P_t iff both have a triangle there, of flipped types with the same
/// crossing signs, the sign rule holds, and R_III(P_t|i,j,k) = R_III(P_{t−1}|i,j,k).
/// @returns nullopt if there is no triangle there (`r3_type_of` is nullopt).
/// @throws invalid_move unless i, j, k are in 2..n. Complexity: O(n).
template <class = void>
[[nodiscard]] inline std::optional<pdata> transition_r3(const pdata& p, int i, int j, int k) {
  const int n = p.size();
  detail::require_index(i >= 2 && i <= n && j >= 2 && j <= n && k >= 2 && k <= n, "R_III",
                        {i, j, k}, "segments must be in 2..", n);
  if (!detail::find_r3_triangle(p, r3_move{i, j, k})) return std::nullopt;
  std::array cols{i - 1, i, j - 1, j, k - 1, k};
  std::sort(cols.begin(), cols.end());
  return detail::delete_columns(p, cols);
}

/// C_s(P|i) (thesis §3.3.5, corrected as in docs/topology.md#corrections, item 1): undoes a Cross
/// move of the start terminal over/under segment i — removes columns 1 and i+1; ids 2..i drop by 1,
/// ids i+2..n by 2.
/// @returns nullopt unless σ(1) = i+1.
/// @throws invalid_move if i is not in 1..n−1. Complexity: O(n).
template <class = void>
[[nodiscard]] inline std::optional<pdata> transition_cs(const pdata& after, int i) {
  detail::require_index(i >= 1 && i + 1 <= after.size(), "C_s", {i}, "index out of range 1..",
                        after.size() - 1);
  if (after.sigma(1) != i + 1) return std::nullopt;
  const std::array cols{1, i + 1};
  return detail::delete_columns(after, cols);
}

/// C_e(P|i) (thesis §3.3.5): undoes a Cross move of the end terminal over/under segment i —
/// removes columns i and n; ids i+1..n−1 drop by 1.
/// @returns nullopt unless σ(n) = i.
/// @throws invalid_move if i is not in 1..n−1. Complexity: O(n).
template <class = void>
[[nodiscard]] inline std::optional<pdata> transition_ce(const pdata& after, int i) {
  const int n = after.size();
  detail::require_index(i >= 1 && i + 1 <= n, "C_e", {i}, "index out of range 1..", n - 1);
  if (after.sigma(n) != i) return std::nullopt;
  const std::array cols{i, n};
  return detail::delete_columns(after, cols);
}

}  // namespace kpo
