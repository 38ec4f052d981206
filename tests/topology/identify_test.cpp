// Movement primitive identification (the contract in docs/topology.md#identification-contract):
// hand-worked examples, the degenerate rope of identical curls, and property tests of the fast
// identification against the thesis' try-every-candidate oracle.
#include "kpo/topology/identify.hpp"

#include <catch2/catch.hpp>
#include <unordered_map>

#include "random_moves.hpp"

using kpo::identified_move;
using kpo::identify;
using kpo::identify_reference;
using kpo::level;
using kpo::parse_move;
using kpo::pdata;

namespace {

const pdata fig33 = pdata::parse("1 2 3 4 5 6\n4 5 6 1 2 3\n3 1 2 4 2 1\n");

std::vector<std::string> texts(const std::vector<identified_move>& ms) {
  std::vector<std::string> out;
  for (const auto& m : ms) out.push_back(kpo::to_string(m));
  return out;
}

using strings = std::vector<std::string>;

// Both engines, checked against each other on every call.
std::vector<identified_move> both(const pdata& b, const pdata& a, kpo::identify_options o = {}) {
  const auto fast = identify(b, a, o);
  const auto ref = identify_reference(b, a, o);
  CHECK(fast == ref);
  return fast;
}

// Flips the sign (or the levels) of the crossing at passage x: still a valid P-data.
pdata mutate(const pdata& p, int x, bool sign) {
  std::vector<int> sigma = p.sigma_row();
  std::vector<int> attr(p.attr_row().begin(), p.attr_row().end());
  for (const int c : {x, p.sigma(x)}) {
    const level v = p.vertical(c);
    const int s = p.sign(c);
    attr[static_cast<std::size_t>(c - 1)] =
        sign ? kpo::attr_code(v, -s) : kpo::attr_code(kpo::opposite(v), s);
  }
  return pdata::from_columns(sigma, attr);
}

}  // namespace

TEST_CASE("identify: the demo step on Fig. 3.3", "[topology][identify][example]") {
  const pdata after = kpo::apply(fig33, parse_move("Ce s=2 terminal=over sign=+"));
  CHECK(texts(both(fig33, after)) == strings{"Ce s=2 terminal=over sign=+"});
  CHECK(texts(both(after, fig33)) == strings{"inverse Ce s=2 terminal=over sign=+"});
}

TEST_CASE("identify: equal states give no move", "[topology][identify][example]") {
  CHECK(both(fig33, fig33).empty());
  CHECK(both(pdata{}, pdata{}).empty());
  CHECK(both(fig33, fig33, {.either_end = true}).empty());
}

TEST_CASE("identify: one example of each kind", "[topology][identify][example]") {
  // an interior curl: only R1 explains it
  CHECK(texts(both(fig33, kpo::apply(fig33, parse_move("R1 s=3 first=upper sign=+")))) ==
        strings{"R1 s=3 first=upper sign=+"});
  // a curl on a terminal segment is also a Cross move of that terminal
  // (docs/topology.md#corrections, item 5)
  CHECK(texts(both(fig33, kpo::apply(fig33, parse_move("R1 s=1 first=upper sign=+")))) ==
        strings{"R1 s=1 first=upper sign=+", "Cs s=1 terminal=over sign=+"});
  CHECK(texts(both(fig33, kpo::apply(fig33, parse_move("R1 s=7 first=lower sign=-")))) ==
        strings{"R1 s=7 first=lower sign=-", "Ce s=7 terminal=over sign=-"});
  CHECK(
      texts(both(fig33,
                 kpo::apply(fig33, parse_move("R2 s=2 u=5 top=u pairing=antiparallel sign=-")))) ==
      strings{"R2 s=2 u=5 top=u pairing=antiparallel sign=-"});
  CHECK(texts(both(fig33,
                   kpo::apply(fig33, parse_move("R2 s=2 u=5 top=s pairing=parallel sign=+")))) ==
        strings{"R2 s=2 u=5 top=s pairing=parallel sign=+"});
  CHECK(texts(both(pdata{},
                   kpo::apply(pdata{}, parse_move("R2 s=1 u=1 top=s pairing=parallel sign=+")))) ==
        strings{"R2 s=1 u=1 top=s pairing=parallel sign=+"});
  CHECK(texts(both(fig33, kpo::apply(fig33, parse_move("R3 i=2 j=6 k=4")))) ==
        strings{"R3 i=2 j=6 k=4"});
  CHECK(texts(both(fig33, kpo::apply(fig33, parse_move("Cs s=3 terminal=under sign=-")))) ==
        strings{"Cs s=3 terminal=under sign=-"});
}

TEST_CASE("identify: transitions no single primitive explains", "[topology][identify][example]") {
  const pdata two = kpo::apply(kpo::apply(fig33, parse_move("R1 s=3 first=upper sign=+")),
                               parse_move("Ce s=2 terminal=over sign=+"));
  CHECK(both(fig33, two).empty());                     // two moves at once
  CHECK(both(fig33, mutate(fig33, 1, true)).empty());  // a sign changed: no move does that
  CHECK(both(pdata{}, fig33).empty());                 // six crossings at once
}

TEST_CASE("identify: a rope of identical curls has one answer per curl",
          "[topology][identify][example]") {
  for (const int k : {0, 1, 5, 40}) {
    CAPTURE(k);
    const pdata before = kpo::test::curl_rope(k);
    const pdata after = kpo::test::curl_rope(k + 1);
    const auto got = both(before, after);
    strings want;
    for (int s = 1; s <= 2 * k + 1; s += 2)
      want.push_back("R1 s=" + std::to_string(s) + " first=upper sign=+");
    want.push_back("Cs s=1 terminal=over sign=+");
    want.push_back("Ce s=" + std::to_string(2 * k + 1) + " terminal=under sign=+");
    CHECK(texts(got) == want);
    const auto back = both(after, before);
    REQUIRE(back.size() == got.size());
    for (std::size_t t = 0; t < got.size(); ++t) CHECK(back[t] == identified_move{got[t].m, true});
  }
}

TEST_CASE("identify: either end", "[topology][identify][example]") {
  const kpo::move m = parse_move("Ce s=2 terminal=over sign=+");
  const pdata after = kpo::apply(fig33, m).reversed();
  CHECK(both(fig33, after).empty());
  CHECK(texts(both(fig33, after, {.either_end = true})) ==
        strings{"reversed Ce s=2 terminal=over sign=+"});
  CHECK(texts(both(after, fig33, {.either_end = true})) ==
        strings{"reversed inverse Cs s=6 terminal=over sign=+"});
  // a state equal to its own reversal: matches are direct, never reported twice
  const pdata curls = kpo::test::curl_rope(3, level::upper, -1);
  const pdata more = kpo::test::curl_rope(4, level::upper, -1);
  CHECK(both(curls, more, {.either_end = true}) == both(curls, more));
}

TEST_CASE("identified moves print and parse", "[topology][identify][example]") {
  for (const char* text : {"R1 s=3 first=upper sign=+", "inverse R3 i=2 j=6 k=4",
                           "reversed Cs s=1 terminal=over sign=-",
                           "reversed inverse R2 s=1 u=2 top=u pairing=parallel sign=+"})
    CHECK(kpo::to_string(kpo::parse_identified_move(text)) == text);
}

TEST_CASE("identify: every random move is found, and only valid answers",
          "[topology][identify][property]") {
  kpo::test::rng g(12345);
  int r3_count = 0;
  for (int trial = 0; trial < 600; ++trial) {
    const pdata before = kpo::test::random_state(g, kpo::test::uniform(g, 0, 30));
    const kpo::move m = kpo::test::random_move(before, g);
    r3_count += std::holds_alternative<kpo::r3_move>(m) ? 1 : 0;
    const pdata after = kpo::apply(before, m);
    CAPTURE(before, kpo::to_string(m));
    const auto got = both(before, after);
    CHECK(std::find(got.begin(), got.end(), identified_move{m}) != got.end());
    for (const auto& x : got) {
      CHECK_FALSE(x.inverse);
      CHECK_FALSE(x.reversed);
      CHECK(kpo::apply(before, x.m) == after);
    }
    // removing crossings: the same moves, as inverses (R3 is its own inverse)
    const bool r3 = std::holds_alternative<kpo::r3_move>(m);
    const auto back = both(after, before);
    REQUIRE(back.size() == got.size());
    for (std::size_t t = 0; t < got.size(); ++t) {
      CHECK(back[t].inverse == !r3);
      CHECK(kpo::apply(r3 ? after : before, back[t].m) == (r3 ? before : after));
    }
    // traced from the other end
    const pdata rev = after.reversed();
    const auto either = both(before, rev, {.either_end = true});
    const bool palindrome = rev == after;
    CHECK(std::find(either.begin(), either.end(), identified_move{m, false, !palindrome}) !=
          either.end());
  }
  CHECK(r3_count > 20);  // the planted triangles make R3 common enough to test
}

TEST_CASE("identify: fast equals reference on near misses and unrelated states",
          "[topology][identify][property]") {
  kpo::test::rng g(777);
  for (int trial = 0; trial < 600; ++trial) {
    const pdata before = kpo::test::random_state(g, kpo::test::uniform(g, 0, 25));
    const pdata after = kpo::apply(before, kpo::test::random_move(before, g));
    CAPTURE(before, after);
    if (!after.empty()) {
      const int x = kpo::test::uniform(g, 1, after.size());
      const pdata near = mutate(after, x, kpo::test::uniform(g, 0, 1) == 1);
      for (const auto& y : both(before, near, {.either_end = true})) {
        const pdata target = y.reversed ? near.reversed() : near;
        CHECK(kpo::apply(y.inverse ? target : before, y.m) == (y.inverse ? before : target));
      }
    }
    // a second move on top, or an unrelated state of a nearby size
    const pdata twice = kpo::apply(after, kpo::test::random_move(after, g));
    (void)both(before, twice, {.either_end = true});
    const pdata other = kpo::test::random_state(g, kpo::test::uniform(g, 0, 25));
    (void)both(before, other, {.either_end = true});
  }
}

TEST_CASE("identify: degenerate repetitive states, fast equals reference",
          "[topology][identify][property]") {
  // blocks whose repetition makes many insertion points give equal states
  const std::vector<pdata> blocks{
      kpo::apply(pdata{}, parse_move("R1 s=1 first=upper sign=+")),
      kpo::apply(pdata{}, parse_move("R1 s=1 first=lower sign=-")),
      kpo::apply(pdata{}, parse_move("R2 s=1 u=1 top=s pairing=antiparallel sign=+")),
      kpo::apply(pdata{}, parse_move("R2 s=1 u=1 top=u pairing=parallel sign=-")),
      kpo::test::repeat_block(kpo::apply(pdata{}, parse_move("R1 s=1 first=upper sign=+")), 2),
  };
  kpo::test::rng g(99);
  for (std::size_t b = 0; b < blocks.size(); ++b) {
    const pdata& block = blocks[b];
    for (int k = 0; k <= 6; ++k) {
      const pdata before = kpo::test::repeat_block(block, k);
      CAPTURE(before);
      // every forward move from `before` whose result is also a repetition is found by both
      for (int t = 0; t < 40; ++t) {
        const kpo::move m = kpo::test::random_move(before, g);
        const pdata after = kpo::apply(before, m);
        const auto got = both(before, after);
        CHECK(std::find(got.begin(), got.end(), identified_move{m}) != got.end());
      }
      const auto grow = both(before, kpo::test::repeat_block(block, k + 1));
      // one more copy of a one-move block: that move at each of the k+1 copy boundaries
      if (b < 4) CHECK(static_cast<int>(grow.size()) >= k + 1);
    }
  }
}

TEST_CASE("identify: exhaustive over every move of small states",
          "[topology][identify][property]") {
  kpo::test::rng g(2025);
  for (int trial = 0; trial < 40; ++trial) {
    const pdata before = kpo::test::random_state(g, kpo::test::uniform(g, 0, 6));
    CAPTURE(before);
    const int n1 = before.size() + 1;
    std::vector<kpo::move> all;
    for (int s = 1; s <= n1; ++s)
      for (const level v : {level::upper, level::lower})
        for (const int sign : {1, -1}) {
          all.push_back(kpo::r1_move{s, v, sign});
          all.push_back(kpo::cs_move{s, v, sign});
          all.push_back(kpo::ce_move{s, v, sign});
          for (int u = s; u <= n1 && v == level::upper; ++u)
            for (const auto top : {kpo::r2_top::s, kpo::r2_top::u})
              for (const auto pr : {kpo::r2_pairing::parallel, kpo::r2_pairing::antiparallel})
                all.push_back(kpo::r2_move{s, u, top, pr, sign});
        }
    for (const auto& r3 : kpo::r3_moves(before)) all.push_back(r3);
    // group the moves by result: identify must return exactly each group
    std::unordered_map<pdata, std::vector<identified_move>> groups;
    for (const auto& m : all) groups[kpo::apply(before, m)].push_back({m});
    for (auto& [after, want] : groups) {
      std::sort(want.begin(), want.end(), kpo::canonical_less);
      CHECK(both(before, after) == want);
    }
  }
}

TEST_CASE("identify: exhaustive over all pairs of small states", "[topology][identify][property]") {
  // every pair (before, after) with n(after) <= 6, and with n(after) = 8 for R2: each fast
  // answer must be valid; fast == reference wherever either answers, and on a sample elsewhere
  std::vector<std::vector<pdata>> states;
  for (int n = 0; n <= 8; n += 2) states.push_back(kpo::test::all_states(n));
  REQUIRE(states[3].size() == 960);  // 5·3·1 matchings · 4^3
  long pairs = 0, answered = 0;
  for (int na = 0; na <= 8; na += 2)
    for (const int d : {0, 2, 4}) {
      const int nb = na - d;
      if (nb < 0 || (na == 8 && d != 4)) continue;
      for (const pdata& a : states[static_cast<std::size_t>(na / 2)])
        for (const pdata& b : states[static_cast<std::size_t>(nb / 2)]) {
          const auto fast = identify(b, a);
          ++pairs;
          answered += fast.empty() ? 0 : 1;
          for (const auto& x : fast)
            if (kpo::apply(b, x.m) != a)
              FAIL("invalid answer " << kpo::to_string(x) << "\n" << b << a);
          if ((!fast.empty() || pairs % 97 == 0) && fast != identify_reference(b, a))
            FAIL("fast != reference\n" << b << a);
        }
    }
  CHECK(pairs == 2264325);  // 1+16+4+2304+192+48+921600+46080+3840+1290240
  CHECK(answered > 5000);
}

TEST_CASE("the thesis' C_s without its condition would match a non-crossing",
          "[topology][identify][example]") {
  // A: σ = 4 3 2 1 (an outer crossing 1-4 around a curl 2-3). Removing columns 1 and 3 — the
  // thesis' C_s(P|2) as written — leaves a valid one-crossing state although σ(1) = 4 ≠ 3, so
  // the columns are no crossing and no Cross move explains the step: the reference must check
  // the move's condition, not only compare the transition function's result.
  const pdata a = pdata::from_columns(std::vector<int>{4, 3, 2, 1}, std::vector<int>{3, 3, 4, 4});
  const pdata b = pdata::from_columns(std::vector<int>{2, 1}, std::vector<int>{3, 4});
  std::vector<int> sigma;
  std::vector<std::uint8_t> attr;
  const std::array cols{1, 3};
  kpo::detail::delete_columns_into(a, cols, sigma, attr);
  CHECK(sigma == b.sigma_row());
  CHECK(attr == b.attr_row());
  CHECK_FALSE(kpo::transition_cs(a, 2).has_value());
  // what does explain it: the curl, or either terminal crossing the whole rope
  CHECK(texts(both(b, a)) == strings{"R1 s=2 first=upper sign=+", "Cs s=3 terminal=over sign=+",
                                     "Ce s=1 terminal=under sign=+"});
}
