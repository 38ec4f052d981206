// Removing curls before the invariants (docs/invariants.md, "Simplification"), the invariants'
// size limit and the P-data size limit (docs/limits.md): ropes of 1000 curls, 10^6 columns.
#include "kpo/topology/simplify.hpp"

#include <catch2/catch.hpp>
#include <random>
#include <string>

#include "kpo/testing/generators.hpp"
#include "kpo/topology/closure.hpp"
#include "kpo/topology/invariants.hpp"
#include "kpo/topology/moves.hpp"

using Catch::Matchers::Contains;
using kpo::closed_diagram;
using kpo::pdata;

namespace {

// True if no two passages met one after the other (cyclically) belong to one crossing.
bool curl_free(const closed_diagram& d) {
  const int n = d.size();
  for (int p = 1; p <= n; ++p)
    if (d.sigma(p) == p % n + 1) return false;
  return true;
}

// `p` with `count` curls added by R1 moves on random segments, random levels and signs.
pdata with_curls(pdata p, int count, std::mt19937_64& rng) {
  for (int i = 0; i < count; ++i) {
    std::uniform_int_distribution<int> seg(1, p.segments());
    const auto bits = rng();
    p = kpo::apply(p, kpo::r1_move{seg(rng), (bits & 1) ? kpo::level::upper : kpo::level::lower,
                                   (bits & 2) ? 1 : -1});
  }
  return p;
}

// A rope of `n` curls in a row (each one a crossing of consecutive passages).
pdata curl_chain(int n) {
  std::vector<int> sigma, attr;
  for (int c = 0; c < n; ++c) {
    sigma.insert(sigma.end(), {2 * c + 2, 2 * c + 1});
    attr.insert(attr.end(),
                c % 2 ? std::initializer_list<int>{3, 4} : std::initializer_list<int>{2, 1});
  }
  return pdata::from_columns(sigma, attr);
}

}  // namespace

TEST_CASE("remove_curls: worked examples", "[topology][simplify][example]") {
  // One curl, nested curls, and a curl across the seam (passages N and 1) all vanish.
  CHECK(kpo::remove_curls(closed_diagram::from_columns(std::vector{2, 1}, std::vector{3, 4}))
            .empty());
  CHECK(kpo::remove_curls(closed_diagram::join_ends(pdata::parse("1 2 3 4\n4 3 2 1\n3 3 4 4\n")))
            .empty());
  CHECK(kpo::remove_curls(closed_diagram::join_ends(pdata::parse("1 2 3 4\n4 3 2 1\n1 2 1 2\n")))
            .empty());
  // The trefoil has no curl and is returned unchanged.
  const closed_diagram t = closed_diagram::parse_pd("[[1,5,2,4],[3,1,4,6],[5,3,6,2]]");
  CHECK(kpo::remove_curls(t) == t);
  // A curl inside the trefoil's first arc: passages 1, 2 form it; the rest is renumbered.
  const closed_diagram tc = closed_diagram::join_ends(
      pdata::parse("1 2 3 4 5 6 7 8\n2 1 6 7 8 3 4 5\n3 4 4 3 4 3 4 3\n"));
  CHECK(kpo::remove_curls(tc) == t);
}

TEST_CASE("remove_curls keeps every invariant and leaves no curl",
          "[topology][simplify][property]") {
  std::mt19937_64 rng(20261218);
  for (int trial = 0; trial < 60; ++trial) {
    const pdata base = kpo::testing::random_realisable_state(
        1 + trial % 9, 1000u + static_cast<std::uint64_t>(trial));
    const pdata curly = with_curls(base, 1 + trial % 7, rng);
    for (const closed_diagram& d :
         {kpo::over_closure(curly), kpo::under_closure(curly), kpo::virtual_closure(curly)}) {
      const closed_diagram s = kpo::remove_curls(d);
      CHECK(curl_free(s));
      CHECK(s.crossings() <= d.crossings());
      CHECK(kpo::remove_curls(s) == s);
      CHECK(s.is_classical() == d.is_classical());
      CHECK(kpo::normalised_bracket(s) == kpo::normalised_bracket(d));
      if (d.is_classical()) CHECK(kpo::alexander(s) == kpo::alexander(d));
    }
    // The rope's invariants are those of the rope without the added curls.
    const kpo::rope_invariants a = kpo::invariants_of(base), b = kpo::invariants_of(curly);
    CHECK(b.realisable == a.realisable);
    CHECK(b.bracket_virtual == a.bracket_virtual);
    REQUIRE(a.over);
    REQUIRE(b.over);
    CHECK(b.over->jones == a.over->jones);
    CHECK(b.over->alexander == a.over->alexander);
    CHECK(b.under->jones == a.under->jones);
    CHECK(b.crossings == curly.crossings());
  }
}

TEST_CASE("A rope of 1000 curls is the unknot, computed without a determinant of 1000",
          "[topology][simplify][limits]") {
  // Reading such ropes used to take over a minute (O(M^5) Alexander determinant of the
  // unsimplified diagram). Curls change neither polynomial.
  const kpo::rope_invariants inv = kpo::invariants_of(curl_chain(1000));
  CHECK(inv.crossings == 1000);
  REQUIRE(inv.over);
  CHECK(inv.over->jones == kpo::laurent::constant(1));
  CHECK(inv.over->alexander == kpo::laurent::constant(1));
  CHECK(inv.over->knot()->name == "0_1");
  CHECK(inv.bracket_virtual == kpo::laurent::constant(1));
  // ... and an overhand knot tied in a rope full of curls is still a trefoil.
  std::mt19937_64 rng(3);
  const pdata overhand = pdata::parse("1 2 3 4\n3 4 1 2\n4 3 3 4\n");
  const kpo::rope_invariants o = kpo::invariants_of(with_curls(overhand, 500, rng));
  REQUIRE(o.over);
  CHECK(o.over->knot()->name == "3_1");
}

TEST_CASE("Invariants of diagrams beyond the size limit are refused by name",
          "[topology][simplify][limits][error]") {
  const pdata big = kpo::testing::random_realisable_state(200, 9);
  CHECK_THROWS_AS(kpo::invariants_of(big), kpo::invalid_input);
  CHECK_THROWS_WITH(kpo::invariants_of(big),
                    Contains("after removing curls") && Contains("limit of 100"));
  // 10^6 columns: half a million curls finish (unknot); a long twist that keeps its crossings
  // is refused by the limit instead of running for ever.
  const kpo::rope_invariants curls = kpo::invariants_of(curl_chain(500000));
  CHECK(curls.over->jones == kpo::laurent::constant(1));
  // σ(p) = p + m for p ≤ m (the Gauss code 1 2 … m 1 2 … m): no curl anywhere.
  constexpr int m = 500000;
  std::vector<int> sigma(2 * m), attr(2 * m);
  for (int p = 1; p <= m; ++p) {
    sigma[static_cast<std::size_t>(p - 1)] = p + m;
    sigma[static_cast<std::size_t>(p + m - 1)] = p;
    attr[static_cast<std::size_t>(p - 1)] = 3;
    attr[static_cast<std::size_t>(p + m - 1)] = 4;
  }
  CHECK_THROWS_WITH(kpo::invariants_of(pdata::from_columns(sigma, attr)), Contains("limit"));
}

TEST_CASE("P-data beyond the column limit is refused before it is built",
          "[topology][pdata][limits][error]") {
  std::string row;
  row.reserve(2 * static_cast<std::size_t>(kpo::pdata_max_columns) + 8);
  for (int i = 0; i <= kpo::pdata_max_columns; ++i) row += "1 ";
  CHECK_THROWS_WITH(pdata::parse(row + "\n1\n1\n"), Contains("more than the limit of 1048576"));
  const std::vector<int> many(static_cast<std::size_t>(kpo::pdata_max_columns) + 2, 1);
  CHECK_THROWS_WITH(pdata::from_columns(many, many), Contains("limit"));
}

TEST_CASE("P-data and move errors escape raw bytes", "[topology][pdata][error]") {
  const std::string nasty = std::string("1 2\n2 \x01\x00\xff", 9) + "\n3 4\n";
  try {
    (void)pdata::parse(nasty);
    FAIL("accepted");
  } catch (const kpo::invalid_pdata& e) {
    const std::string msg = e.what();
    CHECK_THAT(msg, Contains("\\x01\\x00\\xff"));
    for (const char c : msg) CHECK(static_cast<unsigned char>(c) >= 0x20);
  }
  try {
    static constexpr char text[] = "R1 s=\x07\x00 first=upper sign=+";
    (void)kpo::parse_move(std::string(text, sizeof text - 1));
    FAIL("accepted");
  } catch (const kpo::invalid_move& e) {
    CHECK_THAT(e.what(), Contains("\\x07\\x00"));
  }
}
