// Movement primitives (docs/topology.md#moves): hand-worked examples of every kind, the R3 types
// A–H, the transition functions, the text form, and bad parameters.
#include "kpo/topology/moves.hpp"

#include <catch2/catch.hpp>
#include <map>

#include "random_moves.hpp"

using kpo::level;
using kpo::parse_move;
using kpo::pdata;

namespace {

pdata rows(std::vector<int> sigma, std::vector<int> attr) {
  return pdata::from_columns(sigma, attr);
}

const pdata fig33 = rows({4, 5, 6, 1, 2, 3}, {3, 1, 2, 4, 2, 1});

template <class F>
std::string move_error_of(F&& f) {
  try {
    f();
  } catch (const kpo::invalid_move& e) {
    return e.what();
  } catch (const std::exception& e) {
    FAIL("wrong exception type: " << e.what());
  }
  FAIL("no exception thrown");
  return {};
}

// The eight R3 types on segments i=2 (top, passages 1 2), j=4 (middle, 3 4), k=6 (bottom,
// 5 6): σ from the thesis' list (§3.3.4), attributes from the levels and from signs chosen
// to obey the sign rule with sign(TM) = +.
const std::map<char, pdata> r3_states{
    {'A', rows({3, 5, 1, 6, 2, 4}, {3, 3, 4, 3, 4, 4})},  // σ(i-1)=j-1 σ(i)=k-1 σ(j)=k   + + +
    {'B', rows({3, 6, 1, 5, 4, 2}, {3, 1, 4, 1, 2, 2})},  // σ(i-1)=j-1 σ(i)=k   σ(j)=k-1 + - -
    {'C', rows({4, 5, 6, 1, 2, 3}, {3, 1, 3, 4, 2, 4})},  // σ(i-1)=j   σ(i)=k-1 σ(j-1)=k + - +
    {'D', rows({4, 6, 5, 1, 3, 2}, {3, 3, 1, 4, 2, 4})},  // σ(i-1)=j   σ(i)=k   σ(j-1)=k-1 + + -
    {'E', rows({5, 3, 2, 6, 1, 4}, {3, 3, 4, 1, 4, 2})},  // σ(i-1)=k-1 σ(i)=j-1 σ(j)=k   + + -
    {'F', rows({6, 3, 2, 5, 4, 1}, {1, 3, 4, 3, 4, 2})},  // σ(i-1)=k   σ(i)=j-1 σ(j)=k-1 + - +
    {'G', rows({5, 4, 6, 2, 1, 3}, {1, 3, 1, 4, 2, 2})},  // σ(i-1)=k-1 σ(i)=j   σ(j-1)=k + - -
    {'H', rows({6, 4, 5, 2, 3, 1}, {3, 3, 3, 4, 4, 4})},  // σ(i-1)=k   σ(i)=j   σ(j-1)=k-1 + + +
};

}  // namespace

TEST_CASE("R1 on Fig. 3.3, worked by hand", "[topology][moves][example]") {
  // new passages 3, 4 (a curl, passage 3 upper, sign +); old p >= 3 becomes p+2
  const pdata after = kpo::apply(fig33, parse_move("R1 s=3 first=upper sign=+"));
  CHECK(after == rows({6, 7, 4, 3, 8, 1, 2, 5}, {3, 1, 3, 4, 2, 4, 2, 1}));
  CHECK(after.writhe() == fig33.writhe() + 1);
  // a curl at either end of the rope, and the empty rope
  CHECK(kpo::apply(pdata{}, kpo::r1_move{1, level::lower, -1}) == rows({2, 1}, {2, 1}));
  CHECK(kpo::apply(fig33, kpo::r1_move{7, level::lower, 1}) ==
        rows({4, 5, 6, 1, 2, 3, 8, 7}, {3, 1, 2, 4, 2, 1, 4, 3}));
}

TEST_CASE("R2 on Fig. 3.3, both pairings, worked by hand", "[topology][moves][example]") {
  // s=2, u=5: p<2 stays, 2<=p<5 -> p+2, p>=5 -> p+4; new 2,3 (lower) and 7,8 (upper)
  const pdata anti = kpo::apply(fig33, parse_move("R2 s=2 u=5 top=u pairing=antiparallel sign=-"));
  CHECK(anti == rows({6, 8, 7, 9, 10, 1, 3, 2, 4, 5}, {3, 2, 4, 1, 2, 4, 3, 1, 2, 1}));
  const pdata par = kpo::apply(fig33, parse_move("R2 s=2 u=5 top=u pairing=parallel sign=-"));
  CHECK(par == rows({6, 7, 8, 9, 10, 1, 2, 3, 4, 5}, {3, 2, 4, 1, 2, 4, 1, 3, 2, 1}));
  CHECK(anti.writhe() == fig33.writhe());
  CHECK(par.writhe() == fig33.writhe());
}

TEST_CASE("R2 with s = u folds one segment over itself", "[topology][moves][example]") {
  CHECK(kpo::apply(pdata{}, parse_move("R2 s=1 u=1 top=s pairing=parallel sign=+")) ==
        rows({3, 4, 1, 2}, {3, 1, 4, 2}));
  CHECK(kpo::apply(pdata{}, parse_move("R2 s=1 u=1 top=s pairing=antiparallel sign=+")) ==
        rows({4, 3, 2, 1}, {3, 1, 2, 4}));
  CHECK(kpo::apply(pdata{}, parse_move("R2 s=1 u=1 top=u pairing=antiparallel sign=+")) ==
        rows({4, 3, 2, 1}, {4, 2, 1, 3}));
  // inside Fig. 3.3, on segment 4 (between passages 3 and 4): new 4..7, old 4.. -> +4
  CHECK(kpo::apply(fig33, parse_move("R2 s=4 u=4 top=s pairing=antiparallel sign=+")) ==
        rows({8, 9, 10, 7, 6, 5, 4, 1, 2, 3}, {3, 1, 2, 3, 1, 2, 4, 4, 2, 1}));
}

TEST_CASE("Cross moves on Fig. 3.3, worked by hand", "[topology][moves][example]") {
  // Cs s=3 under: new 1 (lower) paired with 4; old p<3 -> p+1, p>=3 -> p+2
  // (docs/topology.md#corrections, item 1)
  CHECK(kpo::apply(fig33, parse_move("Cs s=3 terminal=under sign=-")) ==
        rows({4, 6, 7, 1, 8, 2, 3, 5}, {2, 3, 1, 1, 2, 4, 2, 1}));
  // Ce s=2 over: new 8 (upper) paired with 2; old p>=2 -> p+1
  CHECK(kpo::apply(fig33, parse_move("Ce s=2 terminal=over sign=+")) ==
        rows({5, 8, 6, 7, 1, 3, 4, 2}, {3, 4, 1, 2, 4, 2, 1, 3}));
}

TEST_CASE("Cs s=1 equals R1 s=1 and Ce s=n+1 equals R1 s=n+1", "[topology][moves][example]") {
  for (const pdata& p : {pdata{}, fig33}) {
    for (const int sign : {1, -1}) {
      const int n1 = p.size() + 1;
      CHECK(kpo::apply(p, kpo::cs_move{1, level::upper, sign}) ==
            kpo::apply(p, kpo::r1_move{1, level::upper, sign}));
      CHECK(kpo::apply(p, kpo::cs_move{1, level::lower, sign}) ==
            kpo::apply(p, kpo::r1_move{1, level::lower, sign}));
      // the end terminal's passage is the second one of the curl
      CHECK(kpo::apply(p, kpo::ce_move{n1, level::upper, sign}) ==
            kpo::apply(p, kpo::r1_move{n1, level::lower, sign}));
      CHECK(kpo::apply(p, kpo::ce_move{n1, level::lower, sign}) ==
            kpo::apply(p, kpo::r1_move{n1, level::upper, sign}));
    }
  }
}

TEST_CASE("R3 types A-H: recognised, flipped A<->H B<->G C<->F D<->E",
          "[topology][moves][example]") {
  const kpo::r3_move m{2, 4, 6};
  const std::map<char, char> flip{{'A', 'H'}, {'B', 'G'}, {'C', 'F'}, {'D', 'E'},
                                  {'E', 'D'}, {'F', 'C'}, {'G', 'B'}, {'H', 'A'}};
  for (const auto& [type, state] : r3_states) {
    CAPTURE(type);
    const auto got = kpo::r3_type_of(state, m);
    REQUIRE(got.has_value());
    CHECK(static_cast<char>(*got) == type);
    CHECK(kpo::r3_sign_rule_holds(state, m));
    CHECK(static_cast<char>(kpo::r3_flipped(*got)) == flip.at(type));
    const pdata after = kpo::apply(state, m);
    CHECK(after == r3_states.at(flip.at(type)));
    CHECK(kpo::apply(after, m) == state);  // R3 is an involution
    CHECK(after.writhe() == state.writhe());
    CHECK(kpo::r3_moves(state) == std::vector<kpo::r3_move>{m});
  }
}

TEST_CASE("R3 on the thesis' Fig. 3.3: a type F triangle", "[topology][moves][example]") {
  // segment 2 (passages 1, 2) is upper-upper, segment 4 (3, 4) lower-lower, segment 6 (5, 6)
  // lower-upper: top i=2, middle j=6, bottom k=4. σ(1)=4 meets the bottom (x_T=0), σ(2)=5=j-1
  // (x_M=1), the bottom meets the top at 4=k (x_B=0): type F, signs TM -, TB +, MB -.
  const kpo::r3_move m{2, 6, 4};
  CHECK(kpo::r3_type_of(fig33, m) == kpo::r3_type::F);
  CHECK(kpo::r3_sign_rule_holds(fig33, m));
  const pdata after = kpo::apply(fig33, m);
  CHECK(after == rows({6, 3, 2, 5, 4, 1}, {1, 3, 4, 2, 1, 2}));
  CHECK(kpo::r3_type_of(after, m) == kpo::r3_type::C);
  CHECK(kpo::r3_moves(fig33) == std::vector<kpo::r3_move>{m});
}

TEST_CASE("R3 with a broken sign rule or no triangle is rejected", "[topology][moves][error]") {
  const kpo::r3_move m{2, 4, 6};
  // type A with the middle-bottom crossing's sign flipped: a triangle, but not a face
  const pdata bad = rows({3, 5, 1, 6, 2, 4}, {3, 3, 4, 1, 4, 2});
  CHECK(kpo::r3_type_of(bad, m) == kpo::r3_type::A);
  CHECK_FALSE(kpo::r3_sign_rule_holds(bad, m));
  CHECK_FALSE(kpo::applicable(bad, kpo::move{m}));
  CHECK(kpo::r3_moves(bad).empty());
  CHECK_THAT(move_error_of([&] { (void)kpo::apply(bad, m); }), Catch::Contains("sign rule"));
  // wrong roles, overlapping segments, out of range
  CHECK_FALSE(kpo::r3_type_of(r3_states.at('A'), kpo::r3_move{4, 2, 6}).has_value());
  CHECK_THAT(move_error_of([&] {
               (void)kpo::apply(r3_states.at('A'), kpo::r3_move{4, 2, 6});
             }),
             Catch::Contains("top segment i=4"));
  CHECK_THAT(move_error_of([&] {
               (void)kpo::apply(r3_states.at('A'), kpo::r3_move{2, 3, 6});
             }),
             Catch::Contains("share a passage"));
  CHECK_THAT(move_error_of([&] {
               (void)kpo::apply(r3_states.at('A'), kpo::r3_move{1, 4, 6});
             }),
             Catch::Contains("i=1 is out of range 2..6"));
  CHECK_THAT(move_error_of([&] {
               (void)kpo::apply(r3_states.at('A'), kpo::r3_move{2, 4, 7});
             }),
             Catch::Contains("k=7"));
  CHECK_THAT(move_error_of([&] {
               (void)kpo::apply(fig33, kpo::r3_move{2, 4, 6});
             }),
             Catch::Contains("bottom segment k=6"));
}

TEST_CASE("bad move parameters name the problem", "[topology][moves][error]") {
  CHECK_THAT(
      move_error_of([] { (void)kpo::apply(fig33, parse_move("R1 s=8 first=upper sign=+")); }),
      Catch::Contains("s=8 is out of range 1..7"));
  CHECK_THAT(
      move_error_of([] { (void)kpo::apply(fig33, parse_move("R1 s=0 first=upper sign=+")); }),
      Catch::Contains("s=0"));
  CHECK_THAT(move_error_of([] {
               (void)kpo::apply(fig33, parse_move("R2 s=3 u=2 top=s pairing=parallel sign=+"));
             }),
             Catch::Contains("must not exceed u=2"));
  CHECK_THAT(move_error_of([] {
               (void)kpo::apply(fig33, parse_move("R2 s=1 u=9 top=s pairing=parallel sign=+"));
             }),
             Catch::Contains("u=9"));
  CHECK_THAT(
      move_error_of([] { (void)kpo::apply(fig33, parse_move("Cs s=8 terminal=over sign=+")); }),
      Catch::Contains("s=8"));
  CHECK_THAT(
      move_error_of([] { (void)kpo::apply(fig33, parse_move("Ce s=0 terminal=over sign=+")); }),
      Catch::Contains("s=0"));
  CHECK_THAT(move_error_of([] {
               (void)kpo::apply(fig33, kpo::r1_move{1, level::upper, 2});
             }),
             Catch::Contains("sign 2"));
  CHECK_THAT(move_error_of([] {
               (void)kpo::apply(pdata{}, kpo::cs_move{2, level::upper, 1});
             }),
             Catch::Contains("out of range 1..1"));
}

TEST_CASE("move text form: print and parse", "[topology][moves][example]") {
  for (const char* text :
       {"R1 s=3 first=upper sign=+", "R1 s=1 first=lower sign=-",
        "R2 s=2 u=5 top=u pairing=antiparallel sign=-", "R2 s=1 u=1 top=s pairing=parallel sign=+",
        "R3 i=2 j=6 k=4", "Cs s=1 terminal=over sign=-", "Ce s=7 terminal=under sign=+"})
    CHECK(kpo::to_string(parse_move(text)) == text);
  // any parameter order, extra blanks, +1/-1 signs
  CHECK(parse_move("  R1\tsign=-1 first=lower  s=4 ") ==
        kpo::move{kpo::r1_move{4, level::lower, -1}});
  CHECK(parse_move("Cs terminal=under s=2 sign=+1") == kpo::move{kpo::cs_move{2, level::lower, 1}});
}

TEST_CASE("malformed move text throws invalid_move naming the token", "[topology][moves][error]") {
  const auto msg = [](const char* text) { return move_error_of([&] { (void)parse_move(text); }); };
  CHECK_THAT(msg(""), Catch::Contains("empty move"));
  CHECK_THAT(msg("R4 s=1"), Catch::Contains("unknown kind 'R4'"));
  CHECK_THAT(msg("R1 s=1 first=upper"), Catch::Contains("missing parameter 'sign'"));
  CHECK_THAT(msg("R1 s=1 s=2 first=upper sign=+"), Catch::Contains("'s' given twice"));
  CHECK_THAT(msg("R1 s=x first=upper sign=+"), Catch::Contains("s='x' is not an integer"));
  CHECK_THAT(msg("R1 s=1 first=up sign=+"), Catch::Contains("first must be upper or lower"));
  CHECK_THAT(msg("R1 s=1 first=upper sign=0"), Catch::Contains("sign must be"));
  CHECK_THAT(msg("R1 s=1 first=upper sign=+ u=2"), Catch::Contains("unknown parameter 'u'"));
  CHECK_THAT(msg("R1 s=1 first=upper sign"), Catch::Contains("not of the form key=value"));
  CHECK_THAT(msg("R2 s=1 u=1 top=x pairing=parallel sign=+"),
             Catch::Contains("top must be s or u"));
  CHECK_THAT(msg("R2 s=1 u=1 top=s pairing=crossed sign=+"),
             Catch::Contains("pairing must be parallel or antiparallel"));
  CHECK_THAT(msg("Ce s=1 terminal=upper sign=+"),
             Catch::Contains("terminal must be over or under"));
  CHECK_THAT(msg("R3 i=2 j=4"), Catch::Contains("missing parameter 'k'"));
}

TEST_CASE("transition functions undo the moves (one column deletion)",
          "[topology][moves][example]") {
  const pdata r1 = kpo::apply(fig33, parse_move("R1 s=3 first=upper sign=+"));
  CHECK(kpo::transition_r1(r1, 3) == fig33);
  CHECK_FALSE(kpo::transition_r1(r1, 2).has_value());  // σ(2) = 7, not 3
  const pdata r2 = kpo::apply(fig33, parse_move("R2 s=2 u=5 top=u pairing=antiparallel sign=-"));
  CHECK(kpo::transition_r2(r2, 2, 5) == fig33);
  CHECK_FALSE(kpo::transition_r2(r2, 2, 4).has_value());
  const pdata cs = kpo::apply(fig33, parse_move("Cs s=3 terminal=under sign=-"));
  CHECK(kpo::transition_cs(cs, 3) == fig33);
  CHECK_FALSE(kpo::transition_cs(cs, 2).has_value());
  const pdata ce = kpo::apply(fig33, parse_move("Ce s=2 terminal=over sign=+"));
  CHECK(kpo::transition_ce(ce, 2) == fig33);
  CHECK_FALSE(kpo::transition_ce(ce, 3).has_value());
  // R_III removes the six triangle passages; both sides of an R3 agree on the rest
  const pdata r3 = kpo::apply(fig33, kpo::r3_move{2, 6, 4});
  CHECK(kpo::transition_r3(r3, 2, 6, 4) == pdata{});
  CHECK(kpo::transition_r3(fig33, 2, 6, 4) == pdata{});
  CHECK_FALSE(kpo::transition_r3(fig33, 2, 4, 6).has_value());
  // an R2 pattern needs one vertical position and opposite signs on passages i, i+1
  CHECK_FALSE(kpo::transition_r2(rows({3, 4, 1, 2}, {3, 3, 4, 4}), 1, 1).has_value());
  CHECK(kpo::transition_r2(rows({3, 4, 1, 2}, {3, 1, 4, 2}), 1, 1) == pdata{});
}

TEST_CASE("transition functions reject indices out of range", "[topology][moves][error]") {
  CHECK_THAT(move_error_of([] { (void)kpo::transition_r1(fig33, 6); }),
             Catch::Contains("R_I(P|6)"));
  CHECK_THAT(move_error_of([] { (void)kpo::transition_r1(fig33, 0); }),
             Catch::Contains("R_I(P|0)"));
  CHECK_THAT(move_error_of([] { (void)kpo::transition_r2(fig33, 3, 2); }),
             Catch::Contains("R_II(P|3,2)"));
  CHECK_THAT(move_error_of([] { (void)kpo::transition_r2(fig33, 1, 4); }),
             Catch::Contains("R_II(P|1,4)"));
  CHECK_THAT(move_error_of([] { (void)kpo::transition_r3(fig33, 1, 4, 6); }),
             Catch::Contains("R_III"));
  CHECK_THAT(move_error_of([] { (void)kpo::transition_cs(pdata{}, 1); }), Catch::Contains("C_s"));
  CHECK_THAT(move_error_of([] { (void)kpo::transition_ce(fig33, 6); }), Catch::Contains("C_e"));
}

TEST_CASE("inverse transition after apply is the identity, on random states",
          "[topology][moves][property]") {
  kpo::test::rng g(20240601);
  for (int trial = 0; trial < 400; ++trial) {
    const pdata p = kpo::test::random_state(g, kpo::test::uniform(g, 0, 25));
    const kpo::move m = kpo::test::random_move(p, g);
    CAPTURE(p, kpo::to_string(m));
    const pdata q = kpo::apply(p, m);
    if (const auto* r1 = std::get_if<kpo::r1_move>(&m)) {
      CHECK(kpo::transition_r1(q, r1->s) == p);
      CHECK(q.writhe() == p.writhe() + r1->sign);
    } else if (const auto* r2 = std::get_if<kpo::r2_move>(&m)) {
      CHECK(kpo::transition_r2(q, r2->s, r2->u) == p);
      CHECK(q.writhe() == p.writhe());
    } else if (const auto* r3 = std::get_if<kpo::r3_move>(&m)) {
      CHECK(kpo::apply(q, m) == p);
      CHECK(kpo::transition_r3(q, r3->i, r3->j, r3->k) ==
            kpo::transition_r3(p, r3->i, r3->j, r3->k));
      CHECK(kpo::r3_type_of(q, *r3) == kpo::r3_flipped(*kpo::r3_type_of(p, *r3)));
      CHECK(q.writhe() == p.writhe());
    } else if (const auto* cs = std::get_if<kpo::cs_move>(&m)) {
      CHECK(kpo::transition_cs(q, cs->s) == p);
    } else {
      CHECK(kpo::transition_ce(q, std::get<kpo::ce_move>(m).s) == p);
    }
    CHECK(parse_move(kpo::to_string(m)) == m);
  }
}

TEST_CASE("planted triangles of every type give legal R3 moves", "[topology][moves][property]") {
  kpo::test::rng g(7);
  for (int trial = 0; trial < 200; ++trial) {
    const auto type = static_cast<kpo::r3_type>('A' + trial % 8);
    const pdata base = kpo::test::random_state(g, kpo::test::uniform(g, 0, 10));
    const pdata p = kpo::test::plant_triangle(base, g, type);
    CAPTURE(p, static_cast<char>(type));
    const auto all = kpo::r3_moves(p);
    REQUIRE_FALSE(all.empty());
    bool found = false;
    for (const auto& m : all) found = found || kpo::r3_type_of(p, m) == type;
    CHECK(found);
  }
}
