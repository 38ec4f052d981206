// Legal moves (docs/invariants.md#legal-moves): enumeration against brute force, and the invariants
// that Reidemeister moves keep, checked with kpo's own random generators (kpo/testing/*.hpp).
#include "kpo/topology/legal_moves.hpp"

#include <catch2/catch.hpp>
#include <set>

#include "kpo/testing/catch2.hpp"
#include "kpo/testing/generators.hpp"
#include "kpo/topology/bracket.hpp"
#include "kpo/topology/invariants.hpp"

using kpo::move;
using kpo::pdata;

namespace {
// Every applicable move whose result is realisable, by trying all parameters.
std::vector<move> brute_force_legal(const pdata& p) {
  std::vector<move> all;
  const int segs = p.size() + 1;
  for (int s = 1; s <= segs; ++s)
    for (auto v : {kpo::level::upper, kpo::level::lower})
      for (int sign : {1, -1}) {
        all.push_back(kpo::r1_move{s, v, sign});
        all.push_back(kpo::cs_move{s, v, sign});
        all.push_back(kpo::ce_move{s, v, sign});
        for (int u = s; u <= segs; ++u)
          for (auto top : {kpo::r2_top::s, kpo::r2_top::u})
            for (auto pr : {kpo::r2_pairing::parallel, kpo::r2_pairing::antiparallel})
              all.push_back(kpo::r2_move{s, u, top, pr, sign});
      }
  for (int i = 2; i <= p.size(); ++i)
    for (int j = 2; j <= p.size(); ++j)
      for (int k = 2; k <= p.size(); ++k) all.push_back(kpo::r3_move{i, j, k});
  std::vector<move> legal;
  for (const move& m : all)
    if (kpo::applicable(p, m) && kpo::is_realisable(kpo::apply(p, m))) legal.push_back(m);
  std::sort(legal.begin(), legal.end());
  legal.erase(std::unique(legal.begin(), legal.end()), legal.end());
  return legal;
}

struct closure_values {
  kpo::laurent virtual_bracket, over_jones, under_jones, over_alexander, under_alexander;
  friend bool operator==(const closure_values&, const closure_values&) = default;
};

closure_values values_of(const pdata& p) {
  const auto over = kpo::over_closure(p), under = kpo::under_closure(p);
  return {kpo::normalised_bracket(kpo::virtual_closure(p)), kpo::jones(over), kpo::jones(under),
          kpo::alexander(over), kpo::alexander(under)};
}
}  // namespace

TEST_CASE("legal moves: the face-based enumeration equals brute force",
          "[topology][legal][property]") {
  kpo::testing::engine rng(1);
  for (int it = 0; it < 60; ++it) {
    const pdata p = kpo::testing::random_realisable_state(it % 6, rng);
    CAPTURE(p);
    const auto legal = kpo::legal_moves(p);
    CHECK(legal == brute_force_legal(p));
    for (const move& m : legal) CHECK(kpo::is_legal(p, m));
    // Every curl is legal: 4 per segment.
    CHECK(kpo::legal_moves(p, {true, false, false, false, false}).size() ==
          static_cast<std::size_t>(4 * (p.size() + 1)));
  }
}

TEST_CASE("legal moves: the rope with no crossings", "[topology][legal][example]") {
  const auto moves = kpo::legal_moves(pdata{});
  // R1: 4; R2 on the single segment folded over itself: 8 choices, all planar; Cs and Ce:
  // each terminal crosses the one segment from either side, over or under.
  std::size_t r1 = 0, r2 = 0, cs = 0, ce = 0;
  for (const move& m : moves) {
    r1 += std::holds_alternative<kpo::r1_move>(m);
    r2 += std::holds_alternative<kpo::r2_move>(m);
    cs += std::holds_alternative<kpo::cs_move>(m);
    ce += std::holds_alternative<kpo::ce_move>(m);
  }
  CHECK(r1 == 4);
  CHECK(cs == 4);
  CHECK(ce == 4);
  CHECK(r2 == kpo::legal_moves(pdata{}, {false, true, false, false, false}).size());
  CHECK(r2 > 0);
  CHECK_THROWS_AS(kpo::legal_moves(pdata::parse("1 2 3 4 5 6\n4 5 6 1 2 3\n2 3 4 1 4 3\n")),
                  kpo::invalid_pdata);
}

TEST_CASE("legal moves: Reidemeister moves keep every closure's invariants",
          "[topology][legal][property]") {
  const auto walk =
      GENERATE(kpo::testing::legal_walks(0, 9, 6, 30, kpo::move_kinds::reidemeister(), 42));
  CAPTURE(walk.start);
  const closure_values before = values_of(walk.start);
  for (std::size_t i = 0; i < walk.moves.size(); ++i) {
    CAPTURE(kpo::to_string(walk.moves[i]), walk.states[i + 1]);
    CHECK(values_of(walk.states[i + 1]) == before);
  }
}

TEST_CASE("legal moves: a Cross move can change the knot", "[topology][legal][example]") {
  // The end terminal dives under the loop of a curl: the over closure becomes a trefoil.
  const pdata curl = pdata::parse("1 2\n2 1\n4 3\n");
  const pdata overhand = kpo::apply(curl, kpo::ce_move{2, kpo::level::lower, 1});
  CHECK(kpo::is_legal(curl, kpo::ce_move{2, kpo::level::lower, 1}));
  CHECK(overhand == pdata::parse("1 2 3 4\n3 4 1 2\n4 3 3 4\n"));
  CHECK(kpo::jones(kpo::over_closure(curl)) == kpo::laurent::constant(1));
  CHECK(kpo::invariants_of(overhand).over->knot() == kpo::knot_match{"3_1", false});
  // With the opposite sign the same Cross move is not legal (the terminal would have to
  // cross from the loop's other side, where it is not).
  CHECK_FALSE(kpo::is_legal(curl, kpo::ce_move{2, kpo::level::lower, -1}));
}

TEST_CASE("mirror images invert the Jones polynomial", "[topology][legal][property]") {
  const pdata p = GENERATE(kpo::testing::realisable_states(0, 12, 40, 7));
  const pdata q = kpo::mirror(p);
  CAPTURE(p);
  REQUIRE(kpo::is_realisable(q));
  CHECK(kpo::jones(kpo::over_closure(q)) == kpo::jones(kpo::under_closure(p)).substitute_power(-1));
  CHECK(kpo::jones(kpo::under_closure(q)) == kpo::jones(kpo::over_closure(p)).substitute_power(-1));
  CHECK(kpo::normalised_bracket(kpo::virtual_closure(q)) ==
        kpo::normalised_bracket(kpo::virtual_closure(p)).substitute_power(-1));
  CHECK(kpo::alexander(kpo::over_closure(q)) == kpo::alexander(kpo::under_closure(p)));
}

TEST_CASE("fast Jones equals the state sum on random diagrams up to 14 crossings",
          "[topology][legal][property]") {
  const pdata p = GENERATE(kpo::testing::realisable_states(0, 14, 60, 3));
  CAPTURE(p);
  for (auto kind :
       {kpo::closure_kind::virtual_join, kpo::closure_kind::over, kpo::closure_kind::under}) {
    const auto d = kpo::close(p, kind);
    if (d.crossings() > 14) continue;  // the closing arc may add crossings
    CHECK(kpo::normalised_bracket(d) == kpo::normalised_bracket_state_sum(d));
    if (kind != kpo::closure_kind::virtual_join) CHECK(kpo::jones(d) == kpo::jones_state_sum(d));
  }
  // A virtual diagram of the same size, for the non-planar case of the programme.
  kpo::testing::engine rng(static_cast<std::uint64_t>(p.size()));
  const pdata v = kpo::testing::random_pdata(p.crossings(), rng);
  CHECK(kpo::kauffman_bracket(kpo::virtual_closure(v)) ==
        kpo::kauffman_bracket_state_sum(kpo::virtual_closure(v)));
}

TEST_CASE("legal moves: every legal R3 and R2 keeps every closure's invariants",
          "[topology][legal][property]") {
  kpo::testing::engine rng(2024);
  std::size_t r3_count = 0, r2_count = 0;
  for (int it = 0; it < 40; ++it) {
    const pdata p = kpo::testing::random_realisable_state(4 + it % 8, rng);
    const closure_values before = values_of(p);
    CAPTURE(p);
    for (const move& m : kpo::legal_moves(p, {false, false, true, false, false})) {
      CAPTURE(kpo::to_string(m));
      CHECK(values_of(kpo::apply(p, m)) == before);
      ++r3_count;
    }
    const auto r2 = kpo::legal_moves(p, {false, true, false, false, false});
    for (std::size_t i = 0; i < r2.size(); i += 7) {  // a sample of the (many) R2 moves
      CAPTURE(kpo::to_string(r2[i]));
      CHECK(values_of(kpo::apply(p, r2[i])) == before);
      ++r2_count;
    }
  }
  CHECK(r3_count >= 10);
  CHECK(r2_count >= 100);
}
