// Closed diagrams, PD import, cutting open, and the virtual / over / under closures
// (docs/invariants.md#closures).
#include "kpo/topology/closure.hpp"

#include <catch2/catch.hpp>

#include "kpo/topology/jones.hpp"
#include "kpo/topology/knot_table.hpp"

using kpo::closed_diagram;
using kpo::pdata;

TEST_CASE("closed diagram: PD import follows KnotInfo's convention",
          "[topology][closure][example]") {
  // 3_1's PD code has writhe +3: the right-handed trefoil, alternating over/under.
  const closed_diagram t = closed_diagram::parse_pd("[[1,5,2,4],[3,1,4,6],[5,3,6,2]]");
  CHECK(t.crossings() == 3);
  CHECK(t.writhe() == 3);
  CHECK(t.is_classical());
  for (int p = 1; p < t.size(); ++p) CHECK(t.is_upper(p) != t.is_upper(p + 1));
  CHECK(t.code() == pdata::parse("1 2 3 4 5 6\n4 5 6 1 2 3\n4 3 4 3 4 3\n"));
  // The same code written in KnotTheory` style, with labels shifted: the walk recovers it.
  const closed_diagram t2 =
      closed_diagram::parse_pd("PD[X[11,15,12,14], X[13,11,14,16], X[15,13,16,12]]");
  CHECK(t2 == t);
  // 4_1 is amphichiral: writhe 0, two crossings of each sign.
  CHECK(kpo::find_knot("4_1")->diagram().writhe() == 0);
  CHECK(closed_diagram::parse_pd("[]").empty());
  CHECK(closed_diagram{}.is_classical());
}

TEST_CASE("closed diagram: malformed PD codes", "[topology][closure][error]") {
  CHECK_THROWS_WITH(closed_diagram::parse_pd("[[1,5,2,4],[3,1,4,6],[5,3,6]]"),
                    Catch::Contains("multiple of four"));
  CHECK_THROWS_WITH(closed_diagram::parse_pd("[[1,5,2,4],[3,1,4,6],[5,3,6,7]]"),
                    Catch::Contains("label"));
  // Two disjoint curls: a two-component link.
  CHECK_THROWS_WITH(closed_diagram::parse_pd("[[1,1,2,2],[3,3,4,4]]"),
                    Catch::Contains("components"));
  // Edge 2 enters crossing 2 at its outgoing under slot.
  CHECK_THROWS_AS(closed_diagram::parse_pd("[[1,5,2,4],[6,1,2,3],[5,3,6,4]]"), kpo::invalid_input);
}

TEST_CASE("closed diagram: cutting open and closing again", "[topology][closure][property]") {
  for (const auto& e : kpo::knot_table()) {
    if (e.crossing_number() > 8) continue;
    const closed_diagram d = e.diagram();
    CAPTURE(e.name());
    CHECK(kpo::over_closure(d.cut_open(1)) == d);
    CHECK(kpo::under_closure(d.cut_open(1)) == d);
    CHECK(kpo::virtual_closure(d.cut_open(1)) == d);
    for (int arc = 1; arc <= d.size(); ++arc) {
      const pdata p = d.cut_open(arc);
      CHECK(p.writhe() == d.writhe());
      // The ends share a face, so no closing crossing is needed.
      CHECK(kpo::over_closure(p).crossings() == d.crossings());
    }
    CHECK(d.mirror().mirror() == d);
    CHECK(d.mirror().writhe() == -d.writhe());
  }
  CHECK(closed_diagram{}.cut_open(1).empty());
  CHECK_THROWS_AS(closed_diagram::parse_pd("[[1,5,2,4],[3,1,4,6],[5,3,6,2]]").cut_open(7),
                  kpo::invalid_input);
}

TEST_CASE("closures: an overhand knot tied in a rope", "[topology][closure][example]") {
  // The end crosses over the rope's start (a loop), then dives under the loop: under, over,
  // over, under along the rope. Lifting the ends and joining them gives the trefoil;
  // pushing them down gives the unknot; the virtual closure is a two-crossing unknot.
  const pdata overhand = pdata::parse("1 2 3 4\n3 4 1 2\n4 3 3 4\n");
  const kpo::planar_map m(overhand);
  REQUIRE(m.is_realisable());
  CHECK(m.start_face() != m.end_face());  // the end lies inside the loop
  const closed_diagram over = kpo::over_closure(overhand);
  const closed_diagram under = kpo::under_closure(overhand);
  CHECK(over.crossings() == 3);
  CHECK(under.crossings() == 3);
  CHECK(over.is_classical());
  CHECK(under.is_classical());
  CHECK(over.writhe() == 3);
  for (int p = 1; p < over.size(); ++p) CHECK(over.is_upper(p) != over.is_upper(p + 1));
  CHECK(kpo::jones(over) == kpo::laurent::parse("t+t^3-t^4"));
  CHECK(kpo::jones(under) == kpo::laurent::constant(1));
  CHECK(kpo::virtual_closure(overhand).crossings() == 2);
  // The over closure of the mirror is the mirror of the under closure.
  CHECK(kpo::over_closure(kpo::mirror(overhand)) == under.mirror());
  CHECK(kpo::under_closure(kpo::mirror(overhand)) == over.mirror());
}

TEST_CASE("closures: the rope with no crossings closes into the circle",
          "[topology][closure][example]") {
  for (auto k :
       {kpo::closure_kind::virtual_join, kpo::closure_kind::over, kpo::closure_kind::under})
    CHECK(kpo::close(pdata{}, k).empty());
  CHECK(kpo::to_string(kpo::closure_kind::under) == "under");
}

TEST_CASE("closures: over/under need a realisable rope", "[topology][closure][error]") {
  const pdata virtual_rope = pdata::parse("1 2 3 4 5 6\n4 5 6 1 2 3\n2 3 4 1 4 3\n");
  CHECK_THROWS_AS(kpo::over_closure(virtual_rope), kpo::invalid_pdata);
  CHECK_THROWS_WITH(kpo::under_closure(virtual_rope), Catch::Contains("not realisable"));
  CHECK_FALSE(kpo::virtual_closure(virtual_rope).is_classical());
}

TEST_CASE("closed diagram: oriented Gauss code", "[topology][closure][example]") {
  // Regina's documentation writes the left-hand trefoil as "+>1 -<2 +>3 -<1 +>2 -<3".
  const closed_diagram left = kpo::find_knot("3_1")->diagram().mirror();
  CHECK(left.writhe() == -3);
  const std::string g = left.oriented_gauss();
  CHECK(g.size() == std::string("-<1 +>2 -<3 +>1 -<2 +>3").size());
  // Over passages of negative crossings read '>', under passages '<'.
  for (std::size_t i = 0; i < g.size(); i += 4) CHECK((g[i] == '+') == (g[i + 1] == '>'));
}
