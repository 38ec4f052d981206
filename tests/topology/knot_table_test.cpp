// KnotInfo data: PD code → closed diagram → cut open → P-data → invariants equal the table
// under its chirality convention (V is the Jones polynomial of the PD code's own knot).
#include "kpo/topology/knot_table.hpp"

#include <catch2/catch.hpp>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "data_paths.hpp"
#include "kpo/topology/alexander.hpp"
#include "kpo/topology/invariants.hpp"

using kpo::laurent;

namespace {
struct knotinfo_row {
  std::string name, pd, jones, alexander;
  std::int64_t determinant = 0;
};

// The KnotInfo export's CSV: name,crossing_number,"pd",jones,alexander,determinant.
std::vector<knotinfo_row> read_knotinfo_csv(const std::string& path) {
  std::ifstream in(path);
  std::vector<knotinfo_row> rows;
  std::string line;
  std::getline(in, line);  // header
  while (std::getline(in, line)) {
    if (line.empty()) continue;
    std::vector<std::string> f;
    std::string cur;
    bool quoted = false;
    for (char c : line) {
      if (c == '"')
        quoted = !quoted;
      else if (c == ',' && !quoted)
        f.push_back(std::move(cur)), cur.clear();
      else
        cur += c;
    }
    f.push_back(cur);
    REQUIRE(f.size() == 6);
    rows.push_back({f[0], f[2], f[3], f[4], std::stoll(f[5])});
  }
  return rows;
}

bool has_candidate(const kpo::knot_invariants& k, const std::string& name) {
  for (const auto& c : k.candidates)
    if (c.name == name) return c.mirror != std::optional<bool>(true);
  return false;
}

// Checks one KnotInfo row through the whole pipeline; returns true if everything matched.
bool check_row(const knotinfo_row& row, int cuts) {
  CAPTURE(row.name);
  const laurent jones = laurent::parse(row.jones);
  const laurent alexander = kpo::conway_normalised(laurent::parse(row.alexander));
  const kpo::closed_diagram d = kpo::closed_diagram::parse_pd(row.pd);
  bool ok = d.is_classical();
  for (int c = 0; c < cuts && ok; ++c) {
    const int arc = 1 + (c * d.size()) / cuts;
    const kpo::pdata rope = d.cut_open(arc);
    const kpo::rope_invariants inv = kpo::invariants_of(rope);
    ok = inv.realisable && inv.over && inv.under;
    for (const auto* k : {&*inv.over, &*inv.under}) {
      if (!ok) break;
      ok = k->jones == jones && k->alexander == alexander && k->determinant == row.determinant &&
           has_candidate(*k, row.name);
    }
    CHECK(ok);
  }
  return ok;
}
}  // namespace

TEST_CASE("KnotInfo subset (committed): pipeline reproduces the table",
          "[topology][knot_table][example]") {
  const auto rows = read_knotinfo_csv(kpo_test::test_data_dir() + "/knotinfo_subset.csv");
  REQUIRE(rows.size() == 25);
  for (const auto& row : rows) {
    CHECK(check_row(row, 3));
    // The text forms round-trip verbatim.
    CHECK(laurent::parse(row.jones).to_knotinfo("+ ") == row.jones);
    CHECK(laurent::parse(row.alexander).to_knotinfo("+") == row.alexander);
    // The shipped table agrees with the CSV.
    const auto e = kpo::find_knot(row.name);
    REQUIRE(e);
    CHECK(e->pd_code() == row.pd);
    CHECK(e->jones() == laurent::parse(row.jones));
    CHECK(e->alexander() == kpo::conway_normalised(laurent::parse(row.alexander)));
    CHECK(e->determinant() == row.determinant);
  }
}

TEST_CASE("KnotInfo full table (optional): all 249 knots match",
          "[topology][knot_table][example]") {
  const std::string path = kpo_test::shared_data_dir() + "/knotinfo/knots.csv";
  if (!std::ifstream(path)) {
    WARN("skipped: " << path << " not found");
    return;
  }
  const auto rows = read_knotinfo_csv(path);
  REQUIRE(rows.size() == 249);
  int matched = 0;
  for (const auto& row : rows) matched += check_row(row, 1) ? 1 : 0;
  CHECK(matched == 249);
}

TEST_CASE("knot table: every shipped entry's own PD code reproduces its invariants",
          "[topology][knot_table][property]") {
  const auto table = kpo::knot_table();
  REQUIRE(table.size() == 250);
  CHECK(table.front().name() == "0_1");
  for (const auto& e : table) {
    CAPTURE(e.name());
    const auto k = kpo::invariants_of(e.diagram());
    CHECK(k.jones == e.jones());
    CHECK(k.alexander == e.alexander());
    CHECK(has_candidate(k, std::string(e.name())));
    CHECK(e.diagram().crossings() == e.crossing_number());
  }
}

TEST_CASE("knot table: names, mirrors and ambiguity", "[topology][knot_table][example]") {
  const auto name_of = [](const kpo::closed_diagram& d) { return kpo::invariants_of(d).knot(); };
  const auto right = kpo::find_knot("3_1")->diagram();
  CHECK(name_of(right) == kpo::knot_match{"3_1", false});
  CHECK(name_of(right.mirror()) == kpo::knot_match{"3_1", true});
  // Amphichiral: the Jones polynomial is symmetric, chirality is not reported.
  CHECK(name_of(kpo::find_knot("4_1")->diagram()) == kpo::knot_match{"4_1", std::nullopt});
  // Chiral with a symmetric Jones polynomial: the invariants cannot tell the mirror.
  CHECK(name_of(kpo::find_knot("9_42")->diagram()) == kpo::knot_match{"9_42", std::nullopt});
  CHECK(name_of(kpo::closed_diagram{}) == kpo::knot_match{"0_1", std::nullopt});
  // Pairs the invariants do not separate: every candidate is reported, no name is chosen.
  const auto k816 = kpo::invariants_of(kpo::find_knot("8_16")->diagram());
  CHECK_FALSE(k816.knot());
  CHECK(k816.candidates == std::vector<kpo::knot_match>{{"8_16", false}, {"10_156", false}});
  const auto k51 = kpo::invariants_of(kpo::find_knot("5_1")->diagram());
  CHECK(k51.candidates == std::vector<kpo::knot_match>{{"5_1", false}, {"10_132", true}});
  // Beyond the table: the connected sum of two trefoils (3_1 # 3_1) has V = V(3_1)^2.
  const auto t31 = *kpo::find_knot("3_1");
  CHECK(kpo::lookup_knot(t31.jones().pow(2), t31.alexander().pow(2)).empty());
  CHECK_FALSE(kpo::find_knot("11_1"));
}
