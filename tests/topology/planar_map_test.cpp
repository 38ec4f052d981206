// Planar map of a P-data (docs/invariants.md#planar-map): rotation system, faces, realisability,
// dual routes.
#include "kpo/topology/planar_map.hpp"

#include <catch2/catch.hpp>
#include <set>

#include "kpo/topology/closed_diagram.hpp"
#include "kpo/topology/knot_table.hpp"

using kpo::pdata;
using kpo::planar_map;

namespace {
// Structural checks every map must pass, realisable or not.
void check_map_structure(const pdata& p) {
  const planar_map m(p);
  CAPTURE(p);
  REQUIRE(m.segments() == p.size() + 1);
  std::multiset<int> seen;
  for (int f = 0; f < m.faces(); ++f) {
    const auto darts = m.face_darts(f);
    REQUIRE_FALSE(darts.empty());
    for (std::size_t i = 0; i < darts.size(); ++i) {
      CHECK(m.face_of(darts[i]) == f);
      CHECK(m.next_in_face(darts[i]) == darts[(i + 1) % darts.size()]);
      seen.insert(darts[i]);
    }
  }
  CHECK(static_cast<int>(seen.size()) == m.darts());
  CHECK(std::set<int>(seen.begin(), seen.end()).size() == seen.size());  // a partition
  // The terminal tips: the face turns round them.
  CHECK(m.next_in_face(planar_map::backward_dart(1)) == planar_map::forward_dart(1));
  CHECK(m.next_in_face(planar_map::forward_dart(m.segments())) ==
        planar_map::backward_dart(m.segments()));
  for (int s = 1; s <= m.segments(); ++s)
    for (int u = 1; u <= m.segments(); ++u) CHECK(m.share_face(s, u) == m.share_face(u, s));
}
}  // namespace

TEST_CASE("planar map: the rope with no crossings has one face", "[topology][planar][example]") {
  const planar_map m{pdata{}};
  CHECK(m.faces() == 1);
  CHECK(m.is_realisable());
  CHECK(m.start_face() == m.end_face());
  CHECK(m.dual_route(0, 0).empty());
  check_map_structure(pdata{});
}

TEST_CASE("planar map: every curl is realisable and bounds its own face",
          "[topology][planar][example]") {
  // One crossing between passages 1 and 2: segment 2 is the curl's loop, whichever the sign
  // and the vertical order.
  for (const char* attr : {"1 2", "2 1", "3 4", "4 3"}) {
    const pdata p = pdata::parse(std::string("1 2\n2 1\n") + attr + "\n");
    const planar_map m(p);
    CAPTURE(attr);
    CHECK(m.faces() == 2);
    CHECK(m.is_realisable());
    CHECK(m.left_face(2) != m.right_face(2));
    CHECK(m.start_face() == m.end_face());  // both terminals outside the loop
    check_map_structure(p);
  }
}

TEST_CASE("planar map: Fig. 3.3 is a rope on a table", "[topology][planar][example]") {
  const pdata fig = pdata::parse("1 2 3 4 5 6\n4 5 6 1 2 3\n3 1 2 4 2 1\n");
  const planar_map m(fig);
  CHECK(m.faces() == 4);
  CHECK(m.is_realisable());
  CHECK(kpo::is_realisable(fig));
  check_map_structure(fig);
}

TEST_CASE("planar map: the sign fixes the rotation, a wrong sign is not realisable",
          "[topology][planar][example]") {
  // The trefoil cut open is realisable; flipping the sign of one crossing (keeping its
  // over/under) gives a signed Gauss code no planar curve has.
  const pdata trefoil = pdata::parse("1 2 3 4 5 6\n4 5 6 1 2 3\n4 3 4 3 4 3\n");
  CHECK(kpo::is_realisable(trefoil));
  const pdata flipped = pdata::parse("1 2 3 4 5 6\n4 5 6 1 2 3\n2 3 4 1 4 3\n");
  const planar_map m(flipped);
  CHECK_FALSE(m.is_realisable());
  CHECK(m.faces() < 4);  // the rotation system lives on a torus
  check_map_structure(flipped);
  // A clasp of two strands (passages 1, 3 and 2, 4): half of the sixteen (vertical, sign)
  // choices are not planar.
  int realisable = 0;
  for (int a = 1; a <= 4; ++a)
    for (int b = 1; b <= 4; ++b) {
      const int a2 = a % 2 ? a + 1 : a - 1, b2 = b % 2 ? b + 1 : b - 1;  // partner's attr
      const pdata p =
          pdata::from_columns(std::vector<int>{3, 4, 1, 2}, std::vector<int>{a, b, a2, b2});
      realisable += kpo::is_realisable(p) ? 1 : 0;
      check_map_structure(p);
    }
  CHECK(realisable == 8);
}

TEST_CASE("planar map: faces of cut-open table knots", "[topology][planar][property]") {
  for (const auto& e : kpo::knot_table()) {
    if (e.crossing_number() > 7) continue;
    const kpo::closed_diagram d = e.diagram();
    for (int arc = 1; arc <= d.size(); ++arc) {
      const pdata p = d.cut_open(arc);
      const planar_map m(p);
      CAPTURE(e.name(), arc);
      CHECK(m.is_realisable());
      CHECK(m.faces() == p.crossings() + 1);
      CHECK(m.start_face() == m.end_face());  // the cut arc's two sides merged
      check_map_structure(p);
    }
  }
}

TEST_CASE("planar map: dual routes are shortest and consistent", "[topology][planar][property]") {
  const pdata p = kpo::find_knot("7_4")->diagram().cut_open(3);
  const planar_map m(p);
  for (int from = 0; from < m.faces(); ++from)
    for (int to = 0; to < m.faces(); ++to) {
      const auto route = m.dual_route(from, to);
      int f = from;
      for (int d : route) {
        CHECK(m.face_of(d) == f);
        f = m.face_of(planar_map::twin(d));
      }
      CHECK(f == to);
      const auto back = m.dual_route(to, from);
      CHECK(back.size() == route.size());  // the dual graph is undirected
      std::set<int> segs;
      for (int d : route) segs.insert(planar_map::dart_segment(d));
      CHECK(segs.size() == route.size());  // a shortest route crosses a segment once
    }
}
